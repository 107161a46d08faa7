# A sweep as a Kubernetes Indexed Job: 16 pods, one shard each, results on a shared volume.
# Build an image with flexarm-cosim, deploy/sweep-k8s-entry.sh and the .ssp files, set
# `image` and the volume, then:
#   kubectl apply -f deploy/sweep-k8s-job.yaml
#   kubectl wait --for=condition=complete job/flexarm-sweep --timeout=2h
#   flexarm-cosim merge /results/sweep/shard-*-of-16.csv --out /results/sweep/sweep.csv
# (the merge can also run as a second Job once this one is complete).
apiVersion: batch/v1
kind: Job
metadata:
  name: flexarm-sweep
spec:
  completionMode: Indexed
  completions: 16
  parallelism: 16
  backoffLimitPerIndex: 1
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: shard
          image: flexarm-cosim:latest
          command: ["/opt/flexarm/sweep-k8s-entry.sh"]
          env:
            - name: SWEEP_SHARDS
              value: "16"
            - name: SWEEP_SPEC
              value: /results/spec.toml
            - name: SWEEP_OUT
              value: /results/sweep
          resources:
            requests:
              cpu: "1"
              memory: 256Mi
          volumeMounts:
            - name: results
              mountPath: /results
      volumes:
        - name: results
          persistentVolumeClaim:
            claimName: flexarm-results
