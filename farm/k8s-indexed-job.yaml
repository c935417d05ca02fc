# A Kubernetes Indexed Job: pod i renders shard i+1 of 8 into a shared volume.
# Merge afterwards with: strahl merge -o out.png /render/part-*.png
apiVersion: batch/v1
kind: Job
metadata:
  name: strahl-render
spec:
  completions: 8
  parallelism: 8
  completionMode: Indexed
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: strahl
          image: your-registry/strahl:latest
          command: ["/bin/sh", "-c"]
          args:
            - >-
              strahl +I/scenes/scene.pov +W1920 +H1080 +A0.3
              +O/render/part-$((JOB_COMPLETION_INDEX + 1)).png
              --shard $((JOB_COMPLETION_INDEX + 1))/8 -V
          volumeMounts:
            - { name: scenes, mountPath: /scenes, readOnly: true }
            - { name: render, mountPath: /render }
      volumes:
        - name: scenes
          persistentVolumeClaim: { claimName: strahl-scenes }
        - name: render
          persistentVolumeClaim: { claimName: strahl-render }
