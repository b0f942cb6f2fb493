# A long-lived RayCluster for collections (KubeRay operator, ray.io/v1). Submit work to it with
#   kubectl port-forward svc/rollwright-collect-head-svc 8265:8265 &
#   rollwright submit --address http://127.0.0.1:8265 -- rollwright collect --config deploy/collect.yaml
# or use rayjob-collect.yaml, which brings up this same cluster for one collect and deletes it after.
#
# head      the driver and the sink; no CPUs for Ray, so no browser pool lands on it
# browsers  CPU pods for the browser pools, 1 to 64, scaled by Ray's autoscaler on the pools' CPU demand;
#           the collect starts the offline web on each of them (one sites host per pod, beside its pools),
#           so page traffic never leaves a pod
# gpus      8-GPU pods for vLLM servers: each server is a placement group of one bundle of
#           tensor-parallel-size GPUs (tp=8: one server per pod), scaled from 0 on that demand
apiVersion: ray.io/v1
kind: RayCluster
metadata:
  name: rollwright-collect
  labels:
    app.kubernetes.io/name: rollwright
spec:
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
