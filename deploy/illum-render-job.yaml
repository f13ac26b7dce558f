# Renders one image in N parts as a Kubernetes Indexed Job: pod k runs
# `illum render --tile k/N` and writes part-k.exr to a shared volume; then
# `illum merge` assembles them (see docs/scale-out.md). Adjust the image,
# the scene, N (completions = parallelism) and the volume to your cluster.
apiVersion: batch/v1
kind: Job
metadata:
  name: illum-render
spec:
  completionMode: Indexed
  completions: 8          # N parts
  parallelism: 8
  backoffLimit: 2
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: illum
          image: illum:latest      # an image with target/release/illum and scenes/
          command: ["sh", "-c"]
          args:
            - >
              illum render /work/scenes/cornell-box.toml --renderer path --spp 4096
              --tile ${JOB_COMPLETION_INDEX}/8
              -o /out/part-${JOB_COMPLETION_INDEX}.exr
          resources:
            requests: { cpu: "2", memory: "2Gi" }
          volumeMounts:
            - { name: out, mountPath: /out }
      volumes:
        - name: out
          persistentVolumeClaim: { claimName: illum-out }
