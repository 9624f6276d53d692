# A Monte Carlo campaign of the planar study as a Kubernetes Indexed Job: 8 pods, pod K runs
# shard K of 8 (`--shard auto/8`: K from JOB_COMPLETION_INDEX, which Kubernetes sets in an
# Indexed Job; the pods do not see the completion count, so it is given) and writes
# /campaign/run/shard-K-of-8.json on a shared volume; pod 0 also writes the nominal runs' CSV
# files and plots.
#
# The image: the repository built with `cargo build --release -p xtask`, and the controller
# files brought up to date once at build time (`./target/release/xtask evaluate --quiet`), so
# that every pod runs the same files (`merge` refuses shards of different configurations).
# The volume: a ReadWriteMany claim `ffsms-campaign`.
#
#     kubectl apply -f examples/kubernetes/monte_carlo.yaml
#     kubectl wait --for=condition=complete --timeout=2h job/ffsms-monte-carlo
#     kubectl apply -f examples/kubernetes/merge.yaml
#
# `completions`, `parallelism` and the `/8` of --shard must agree; a failed pod is retried
# (backoffLimitPerIndex) and replaces its own shard file.
apiVersion: batch/v1
kind: Job
metadata:
  name: ffsms-monte-carlo
spec:
  completionMode: Indexed
  completions: 8
  parallelism: 8
  backoffLimitPerIndex: 2
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: shard
          image: ffsms:latest
          workingDir: /ffsms
          command:
            - ./target/release/xtask
            - evaluate
            - --monte-carlo
            - "2000"
            - --shard
            - auto/8
            - --out
            - /campaign/run
            - --quiet
          resources:
            requests:
              cpu: "2"
          volumeMounts:
            - name: campaign
              mountPath: /campaign
      volumes:
        - name: campaign
          persistentVolumeClaim:
            claimName: ffsms-campaign
