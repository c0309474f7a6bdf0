# A voluntary disruption (a node drained, a cluster upgrade) keeps at least
# one ftmd pod serving; with the HPA's minimum of 2 one may go at a time.
apiVersion: policy/v1
kind: PodDisruptionBudget
metadata:
  name: ftmd
  labels: {app.kubernetes.io/name: ftmd}
spec:
  minAvailable: 1
  selector:
    matchLabels: {app.kubernetes.io/name: ftmd}
