# The merge of the Indexed Job in monte_carlo.yaml, applied once that job is complete:
# checks the 8 shard files (every shard once, one configuration, one toolchain) and writes
# /campaign/run/report.md, the report a single `evaluate --monte-carlo 2000` writes; the JSON
# summary `evaluate --json` prints goes to the pod's log.
apiVersion: batch/v1
kind: Job
metadata:
  name: ffsms-monte-carlo-merge
spec:
  backoffLimit: 0
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: merge
          image: ffsms:latest
          workingDir: /ffsms
          command: [./target/release/xtask, merge, /campaign/run, --json, --quiet]
          volumeMounts:
            - name: campaign
              mountPath: /campaign
      volumes:
        - name: campaign
          persistentVolumeClaim:
            claimName: ffsms-campaign
