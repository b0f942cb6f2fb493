# One collect as a RayJob: KubeRay brings up the cluster of raycluster-collect.yaml (the same spec,
# tests/deploy checks it), runs the entrypoint on its head, and deletes the cluster when it ends.
#   kubectl apply -f deploy/kuberay/rayjob-collect.yaml
#   kubectl logs -f job/rollwright-collect        # the submitter's pod follows the driver's log
# The entrypoint is the laptop's command, unchanged: the collect starts the offline web on every browser
# pod itself (one sites host per pod, beside its pools), so no pod serves pages to another.
# A stopped job is resumed by applying it again with --resume added (docs/concepts/exactly-once.md).
apiVersion: ray.io/v1
kind: RayJob
metadata:
  name: rollwright-collect
  labels:
    app.kubernetes.io/name: rollwright
spec:
  entrypoint: >-
    rollwright collect --config /opt/rollwright/deploy/collect.yaml
  submissionMode: K8sJobMode
  shutdownAfterJobFinishes: true
  ttlSecondsAfterFinished: 600
  activeDeadlineSeconds: 172800           # two days, then KubeRay stops it (resume with --resume)
  backoffLimit: 0
  rayClusterSpec:
    rayVersion: "2.61.0"
    enableInTreeAutoscaling: true
    autoscalerOptions:
      upscalingMode: Default
      idleTimeoutSeconds: 600
      resources:
        limits: {cpu: "1", memory: 1Gi}
        requests: {cpu: 500m, memory: 512Mi}
    headGroupSpec:
      rayStartParams:
        dashboard-host: "0.0.0.0"
        num-cpus: "0"
      template:
        spec:
          containers:
            - name: ray-head
              image: rollwright:0.1.0
              resources:
                limits: {cpu: "8", memory: 32Gi}
                requests: {cpu: "8", memory: 32Gi}
              ports:
                - {containerPort: 6379, name: gcs-server}
                - {containerPort: 8265, name: dashboard}
                - {containerPort: 10001, name: client}
              env:
                - {name: HF_HUB_DISABLE_UPDATE_CHECK, value: "1"}
    workerGroupSpecs:
      - groupName: browsers
        replicas: 2
        minReplicas: 1
        maxReplicas: 64
        rayStartParams:
          num-cpus: "16"
        template:
          spec:
            containers:
              - name: ray-worker
                image: rollwright:0.1.0
                resources:
                  limits: {cpu: "16", memory: 64Gi}
                  requests: {cpu: "16", memory: 64Gi}
                volumeMounts:
                  - {name: dshm, mountPath: /dev/shm}
            volumes:
              - name: dshm                        # Chromium's shared memory: the default 64 MiB crashes tabs
                emptyDir: {medium: Memory, sizeLimit: 8Gi}
      - groupName: gpus
        replicas: 0
        minReplicas: 0
        maxReplicas: 4
        rayStartParams:
          num-gpus: "8"
        template:
          spec:
            containers:
              - name: ray-worker
                image: rollwright:0.1.0-gpu
                resources:
                  limits: {cpu: "32", memory: 480Gi, nvidia.com/gpu: "8"}
                  requests: {cpu: "32", memory: 480Gi, nvidia.com/gpu: "8"}
                env:
                  - {name: HF_HOME, value: /var/cache/huggingface}  # weights on the hf-cache volume
                  - name: HF_TOKEN                # gated models (Llama) need a token; the secret is yours to make
                    valueFrom:
                      secretKeyRef: {name: hf-token, key: token, optional: true}
                volumeMounts:
                  - {name: dshm, mountPath: /dev/shm}
                  - {name: hf-cache, mountPath: /var/cache/huggingface}
            volumes:
              - name: dshm                        # NCCL between the tensor-parallel ranks
                emptyDir: {medium: Memory, sizeLimit: 64Gi}
              - name: hf-cache                    # model weights, downloaded once per pod
                emptyDir: {sizeLimit: 400Gi}
            tolerations:
              - {key: nvidia.com/gpu, operator: Exists, effect: NoSchedule}
