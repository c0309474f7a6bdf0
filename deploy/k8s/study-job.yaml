# A parameter study as an Indexed Job: the NDJSON batch lines of
# /study/requests.ndjson (one {"endpoint","request"} a line, docs/api.md,
# "Batches") cut into SHARDS slices, one pod a slice: pod i answers the
# lines whose number n has (n - 1) mod SHARDS = i with `ftmd batch`, in
# order, and writes them to /study/results/shard-i.ndjson (through a .part
# file renamed at the end, so that a shard file is whole or absent).  A
# failed pod is retried for its own index only.  Copy the requests into the
# claim first (a pod mounting it and `kubectl cp`); gather the shards from
# it when the Job completes.  Change SHARDS in the three places marked.
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: ftmd-study
  labels: {app.kubernetes.io/name: ftmd-study}
spec:
  # Every shard's pod mounts it at once, possibly on different nodes.
  accessModes: [ReadWriteMany]
  resources:
    requests: {storage: 1Gi}
---
apiVersion: batch/v1
kind: Job
metadata:
  name: ftmd-study
  labels: {app.kubernetes.io/name: ftmd-study}
spec:
  completionMode: Indexed
  completions: 4          # SHARDS
  parallelism: 4
  backoffLimit: 8
  template:
    metadata:
      labels: {app.kubernetes.io/name: ftmd-study}
    spec:
      restartPolicy: Never
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001    # the claim is writable by the image's user
        seccompProfile: {type: RuntimeDefault}
      containers:
        - name: shard
          image: ftmd:0.1.0
          env:
            - {name: SHARDS, value: "4"}   # SHARDS
          # JOB_COMPLETION_INDEX is set by the Job controller (0..SHARDS-1).
          command:
            - sh
            - -ec
            - |
              in=/study/requests.ndjson
              [ -r "$in" ] || { echo "no $in" >&2; exit 2; }
              mkdir -p /study/results
              out=/study/results/shard-$JOB_COMPLETION_INDEX.ndjson
              # Exit 1: some lines were refused, each answered on its line.
              awk -v i="$JOB_COMPLETION_INDEX" -v n="$SHARDS" '(NR - 1) % n == i' "$in" |
                  ftmd batch --threads 2 >"$out.part" || [ $? -eq 1 ]
              mv "$out.part" "$out"
          resources:
            requests: {cpu: "2", memory: 256Mi}
            limits: {cpu: "2", memory: 256Mi}
          volumeMounts:
            - {name: study, mountPath: /study}
          securityContext:
            runAsNonRoot: true
            readOnlyRootFilesystem: true
            allowPrivilegeEscalation: false
            capabilities: {drop: [ALL]}
      volumes:
        - name: study
          persistentVolumeClaim: {claimName: ftmd-study}
