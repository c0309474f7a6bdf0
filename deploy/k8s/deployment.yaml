# ftmd as a Deployment: the container of the README's "Kubernetes" section
# (probes, limits, preStop, security), checked against it by
# tests/deploy/check_k8s.py.  Requests equal limits (Guaranteed QoS) so that
# FTMD_THREADS matches the CPUs the pod really gets, and so that the
# HorizontalPodAutoscaler (hpa.yaml) has a CPU request to measure against.
# The pod meets the Pod Security Standard "restricted" (non-root, seccomp
# RuntimeDefault, no capability, no privilege escalation; the root
# filesystem read-only: the server writes nothing but its stderr), so the
# namespace may enforce it:
#   kubectl label namespace NS pod-security.kubernetes.io/enforce=restricted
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
      # Prometheus' kubernetes_sd pod role, with the usual relabelling on
      # these annotations, scrapes every pod's own /metrics.
      annotations:
        prometheus.io/scrape: "true"
        prometheus.io/port: "8080"
        prometheus.io/path: /metrics
    spec:
      # The server drains in at most 5 s after SIGTERM; 30 s (the default)
      # covers the 5 s preStop sleep too.
      terminationGracePeriodSeconds: 30
      # The image's unprivileged user (Dockerfile).
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        seccompProfile: {type: RuntimeDefault}
      # Pods spread over zones and nodes, so that losing one takes few.
      topologySpreadConstraints:
        - maxSkew: 1
          topologyKey: topology.kubernetes.io/zone
          whenUnsatisfiable: ScheduleAnyway
          labelSelector:
            matchLabels: {app.kubernetes.io/name: ftmd}
        - maxSkew: 1
          topologyKey: kubernetes.io/hostname
          whenUnsatisfiable: ScheduleAnyway
          labelSelector:
            matchLabels: {app.kubernetes.io/name: ftmd}
      containers:
        - name: ftmd
          image: ftmd:0.1.0
          ports: [{name: http, containerPort: 8080}]
          env:
            - {name: FTMD_THREADS, value: "2"}
            - {name: FTMD_LOG_FORMAT, value: json}
          resources:
            requests: {cpu: "2", memory: 256Mi}
            limits: {cpu: "2", memory: 256Mi}   # 64 MiB cache + threads
          livenessProbe: {httpGet: {path: /healthz, port: 8080}}
          readinessProbe: {httpGet: {path: /readyz, port: 8080}, periodSeconds: 2}
          lifecycle: {preStop: {exec: {command: [sleep, "5"]}}}
          securityContext:
            runAsNonRoot: true
            readOnlyRootFilesystem: true
            allowPrivilegeEscalation: false
            capabilities: {drop: [ALL]}
