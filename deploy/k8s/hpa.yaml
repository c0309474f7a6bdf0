# More pods when the computations keep the CPUs busy: each pod runs at most
# FTMD_THREADS computations at once and answers 503 beyond --queue-wait, so
# CPU utilisation is the load signal.
apiVersion: autoscaling/v2
kind: HorizontalPodAutoscaler
metadata:
  name: ftmd
spec:
  scaleTargetRef: {apiVersion: apps/v1, kind: Deployment, name: ftmd}
  minReplicas: 2
  maxReplicas: 10
  metrics:
    - type: Resource
      resource:
        name: cpu
        target: {type: Utilization, averageUtilization: 70}
