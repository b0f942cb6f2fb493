# One collect config for every place it runs; only flags change (docs/guides/deploy.md):
#   laptop:  rollwright collect --config deploy/collect.yaml --policy scripted --limit 20 --concurrency 4 --out runs/try
#   ray up:  rollwright submit --address http://HEAD:8265 -- rollwright collect --config deploy/collect.yaml
#   KubeRay: the same command is the entrypoint of deploy/kuberay/rayjob-collect.yaml
# Sized for the paper's scale (150k trajectories) on 4 nodes of 8 GPUs: `rollwright plan` says what it takes.
collect:
  tasks: generated:75000:1
  episodes_per_task: 2               # seeds 0 and 1: 150,000 trajectories
  policy: llm
  # 4 vLLM servers of 8 GPUs each, one per GPU node (a server's GPUs are one placement-group bundle)
  teacher: "vllm:meta-llama/Llama-3.3-70B-Instruct;tp=8;replicas=4"
  llm_host: node                     # servers bind their node's address: pools on other nodes reach them
  concurrency: 256
  per_pool: 8
  max_steps: 30
  screenshots: final
  judges: [rule]
  # an LLM judge beside the rule judge, on the teacher's own servers:
  #   judges: [rule, llm]
  #   judge_llm: teacher
  # or on servers of its own (GPUs beyond the teacher's):
  #   judge_llm: "vllm:google/gemma-3-27b-it;tp=2;replicas=2"
  out: s3://my-bucket/runs/collect-150k
  windows:
    sink_batch_rows: 256
  faults:
    episode_timeout_s: 1800
