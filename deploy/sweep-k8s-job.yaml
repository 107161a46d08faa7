# A sweep as a Kubernetes Indexed Job: 16 pods, one shard each, results on a shared volume.
# The image: `bash deploy/build-image.sh` (FROM scratch, the binary and its libraries; push it
# where the cluster pulls from and set `image`). The spec and the .ssp it names go on the
# volume (the spec's `system` relative to it). Then:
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
          image: localhost/flexarm-cosim:0.1.0
          # the image has no shell: the binary takes its shard from JOB_COMPLETION_INDEX itself
          # (an image with a shell may run deploy/sweep-k8s-entry.sh instead)
          args: ["sweep", "/results/spec.toml", "--out", "/results/sweep",
                 "--shard-env", "JOB_COMPLETION_INDEX/16"]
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
