# Ray's cluster launcher (`ray up`) on AWS: the same three kinds of node as the KubeRay manifests.
#   ray up deploy/ray-cluster.aws.yaml
#   ray dashboard deploy/ray-cluster.aws.yaml &          # forwards the head's 8265 to this machine
#   rollwright submit --address http://127.0.0.1:8265 -- rollwright collect --config deploy/collect.yaml
# The collect starts the offline web on every browser node itself (one sites host per node, beside its
# pools), so page traffic never crosses machines.
# Every node runs the project's image (Dockerfile, Dockerfile.gpu) pushed where the nodes can pull it.
cluster_name: rollwright
max_workers: 68
upscaling_speed: 1.0
idle_timeout_minutes: 10

provider:
  type: aws
  region: us-west-2
  cache_stopped_nodes: false

auth:
  ssh_user: ubuntu

docker:
  image: rollwright:0.1.0                  # e.g. 123456789012.dkr.ecr.us-west-2.amazonaws.com/rollwright:0.1.0
  container_name: rollwright
  pull_before_run: true
  run_options:
    - --shm-size=8g                        # Chromium's shared memory
    - --ulimit nofile=65536:65536

available_node_types:
  head:
    # the driver and the sink; no CPUs for Ray, so no browser pool lands here
    resources: {CPU: 0}
    node_config:
      InstanceType: m6i.2xlarge
  browsers:
    # browser pools, scaled on their CPU demand (`rollwright plan` prints how many a run needs)
    min_workers: 1
    max_workers: 64
    resources: {}
    node_config:
      InstanceType: c6i.4xlarge            # 16 vCPU, 32 GiB
  gpus:
    # vLLM servers: a server is a placement group of tensor-parallel-size GPUs on one node
    min_workers: 0
    max_workers: 4
    resources: {}
    node_config:
      InstanceType: p4d.24xlarge           # 8 x A100 40GB, the paper's GPU
    docker:
      worker_image: rollwright:0.1.0-gpu
      worker_run_options:
        - --gpus all
        - --shm-size=64g                   # NCCL between the tensor-parallel ranks

head_node_type: head

head_start_ray_commands:
  - ray stop
  - ray start --head --port=6379 --num-cpus=0 --dashboard-host=0.0.0.0 --autoscaling-config=~/ray_bootstrap_config.yaml --disable-usage-stats

worker_start_ray_commands:
  - ray stop
  - ray start --address=$RAY_HEAD_IP:6379 --disable-usage-stats
