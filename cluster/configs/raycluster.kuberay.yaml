# A KubeRay RayCluster for rollwright: a CPU head (driver, sites, sink), CPU workers for
# browser pools, GPU workers for vLLM servers. Submit with:
#   rollwright submit --address http://<head-svc>:8265 -- rollwright collect --config collect.yaml
apiVersion: ray.io/v1
kind: RayCluster
metadata:
  name: rollwright
spec:
  rayVersion: "2.61.0"
  headGroupSpec:
    rayStartParams:
      dashboard-host: "0.0.0.0"
      num-cpus: "4"
    template:
      spec:
        containers:
          - name: ray-head
            image: rollwright:latest        # this project + Chromium (apt-get install chromium)
            resources:
              limits: {cpu: "4", memory: 16Gi}
            ports:
              - {containerPort: 6379, name: gcs}
              - {containerPort: 8265, name: dashboard}
  workerGroupSpecs:
    - groupName: browsers
      replicas: 4
      minReplicas: 1
      maxReplicas: 32
      rayStartParams: {num-cpus: "8"}
      template:
        spec:
          containers:
            - name: ray-worker
              image: rollwright:latest
              resources:
                limits: {cpu: "8", memory: 32Gi}   # ~80 MiB PSS per concurrent episode, plus Chromium
    - groupName: gpus
      replicas: 2
      minReplicas: 0
      maxReplicas: 4
      rayStartParams: {num-gpus: "8"}
      template:
        spec:
          containers:
            - name: ray-worker
              image: rollwright:latest-vllm     # pip install 'rollwright[vllm]'
              resources:
                limits: {cpu: "32", memory: 256Gi, nvidia.com/gpu: "8"}
