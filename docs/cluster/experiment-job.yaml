# One ramp-sim experiment as a Kubernetes Indexed Job: pod i runs shard i of N.
# ramp-sim takes the shard from JOB_COMPLETION_INDEX and the count from
# RAMP_SHARD_COUNT, which must equal `completions` (Kubernetes does not pass
# the completions to the pod). Each pod writes its part to the shared volume;
# every trial's row is there as soon as it ends and the pod runs with --resume,
# so a pod restarted after an eviction or a node loss runs only the trials it
# had not finished. Then, once the Job is complete, in any pod on the volume:
#   ramp-sim merge --out /results/hill30 /results/hill30-parts/part*
# The image holds the repository (config/, scripts) and build/bin/ramp-sim
# built in it (scripts/setup's Debian packages: MuJoCo, yaml-cpp, ...).
apiVersion: batch/v1
kind: Job
metadata:
  name: ramp-experiment
spec:
  completionMode: Indexed
  completions: 8
  parallelism: 8
  backoffLimit: 16
  template:
    spec:
      restartPolicy: OnFailure
      containers:
        - name: ramp-sim
          image: registry.example.org/ramp-sim:latest
          workingDir: /ramp
          command: ["/bin/sh", "-c"]
          args:
            - >-
              exec build/bin/ramp-sim experiment --scenario config/scenarios/hill30.yaml
              --pipelines p1,p2,p3,ramp25,ramp60,ramp75 --trials 300 --seed 1 --jobs 8
              --no-figures --resume --out /results/hill30-parts/part$JOB_COMPLETION_INDEX
          env:
            - name: RAMP_SHARD_COUNT
              value: "8"  # = completions
          resources:
            requests: {cpu: "8", memory: 8Gi}
            limits: {cpu: "8", memory: 8Gi}
          volumeMounts:
            - name: results
              mountPath: /results
      volumes:
        - name: results
          persistentVolumeClaim:
            claimName: ramp-results
