# An `ascent montecarlo` campaign as a Kubernetes Indexed Job: one pod per shard, the shard
# number K = $JOB_COMPLETION_INDEX + 1 (the index runs 0..completions-1, shards 1..N), each
# writing /data/mc/shard-K on a shared volume. The Slurm equivalent is examples/slurm/.
#
#   kubectl apply -f examples/kubernetes/montecarlo-job.yaml
#   kubectl wait --for=condition=complete job/ascent-mc --timeout=24h
#   kubectl apply -f examples/kubernetes/montecarlo-merge.yaml     # /data/mc/merged
#
# The merge is a second Job, applied once this one is complete (a Job has no dependency on
# another Job): `ascent montecarlo merge` checks that every shard is there once and writes
# the files the whole campaign flown on one machine writes, byte for byte.
#
# Keep `completions` and MC_SHARDS equal. The volume (a ReadWriteMany claim, e.g. NFS or CephFS)
# holds the ascent binary at /data/bin/ascent (a static or glibc build for the image below) and
# the scenario; or build an image with ascent in it and set ASCENT and `image`.
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: ascent-mc-data
spec:
  accessModes: [ReadWriteMany]
  resources:
    requests:
      storage: 10Gi
---
apiVersion: batch/v1
kind: Job
metadata:
  name: ascent-mc
spec:
  completionMode: Indexed
  completions: 4            # = MC_SHARDS
  parallelism: 4            # pods at a time
  backoffLimitPerIndex: 2   # Kubernetes >= 1.29; drop it on older clusters (backoffLimit then)
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: shard
          image: debian:bookworm-slim
          env:
            - { name: ASCENT, value: /data/bin/ascent }
            - { name: MC_RUNS, value: "1000000" }
            - { name: MC_SEED, value: "1" }
            - { name: MC_SHARDS, value: "4" }
            - { name: MC_SCENARIO, value: /data/seed-dispersed.toml }
            - { name: MC_OUT, value: /data/mc }
            - { name: MC_THREADS, value: "2" }   # = the CPU request
          command: ["/bin/sh", "-c"]
          args:
            - |
              set -eu
              K=$((JOB_COMPLETION_INDEX + 1))
              mkdir -p "$MC_OUT"
              exec "$ASCENT" montecarlo --runs "$MC_RUNS" --seed "$MC_SEED" \
                --scenario "$MC_SCENARIO" --shard "$K/$MC_SHARDS" --threads "$MC_THREADS" \
                --out "$MC_OUT/shard-$K" --quiet
          resources:
            requests: { cpu: "2", memory: 1Gi }
            limits: { cpu: "2", memory: 2Gi }
          volumeMounts:
            - { name: data, mountPath: /data }
      volumes:
        - name: data
          persistentVolumeClaim:
            claimName: ascent-mc-data
