# ftmd as a Deployment: the container of the README's "Kubernetes" section
# (probes, limits, preStop, security), checked against it by
# tests/deploy/check_k8s.py.  Requests equal limits (Guaranteed QoS) so that
# FTMD_THREADS matches the CPUs the pod really gets, and so that the
# HorizontalPodAutoscaler (hpa.yaml) has a CPU request to measure against.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: ftmd
  labels: {app.kubernetes.io/name: ftmd}
spec:
  replicas: 2
  selector:
    matchLabels: {app.kubernetes.io/name: ftmd}
  template:
    metadata:
      labels: {app.kubernetes.io/name: ftmd}
    spec:
      # The server drains in at most 5 s after SIGTERM; 30 s (the default)
      # covers the 5 s preStop sleep too.
      terminationGracePeriodSeconds: 30
      containers:
        - name: ftmd
          image: ftmd:0.1.0
          ports: [{name: http, containerPort: 8080}]
          env: [{name: FTMD_THREADS, value: "2"}]
          resources:
            requests: {cpu: "2", memory: 256Mi}
            limits: {cpu: "2", memory: 256Mi}   # 64 MiB cache + threads
          livenessProbe: {httpGet: {path: /healthz, port: 8080}}
          readinessProbe: {httpGet: {path: /readyz, port: 8080}, periodSeconds: 2}
          lifecycle: {preStop: {exec: {command: [sleep, "5"]}}}
          securityContext: {runAsNonRoot: true, readOnlyRootFilesystem: true}
