# One stable address for every ready ftmd pod; any pod answers any request
# with the same bytes (README, "Running many instances"), so no session
# affinity.
apiVersion: v1
kind: Service
metadata:
  name: ftmd
  labels: {app.kubernetes.io/name: ftmd}
spec:
  selector: {app.kubernetes.io/name: ftmd}
  ports:
    - {name: http, port: 80, targetPort: http}
