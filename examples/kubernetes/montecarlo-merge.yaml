# The merge of the shards written by examples/kubernetes/montecarlo-job.yaml, applied once that
# Job is complete:
#
#   kubectl wait --for=condition=complete job/ascent-mc --timeout=24h
#   kubectl apply -f examples/kubernetes/montecarlo-merge.yaml
#   kubectl logs job/ascent-mc-merge          # the campaign's summary
#
# Writes /data/mc/merged: the whole campaign's files, byte for byte as on one machine.
apiVersion: batch/v1
kind: Job
metadata:
  name: ascent-mc-merge
spec:
  completions: 1
  backoffLimit: 1
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: merge
          image: debian:bookworm-slim
          env:
            - { name: ASCENT, value: /data/bin/ascent }
            - { name: MC_OUT, value: /data/mc }
          command: ["/bin/sh", "-c"]
          args:
            - exec "$ASCENT" montecarlo merge "$MC_OUT"/shard-* --out "$MC_OUT/merged"
          resources:
            requests: { cpu: "1", memory: 1Gi }
          volumeMounts:
            - { name: data, mountPath: /data }
      volumes:
        - name: data
          persistentVolumeClaim:
            claimName: ascent-mc-data
