# rollwright collect --config cluster/configs/collect.example.yaml  (flags override any key)
collect:
  tasks: generated:200:0
  policy: scripted            # scripted | llm | student | module:factory
  # teacher: vllm:meta-llama/Llama-3.3-70B-Instruct;tp=4;replicas=2   # policy llm
  episodes_per_task: 1
  max_steps: 30
  screenshots: final          # none | final | all
  concurrency: 16
  per_pool: 8                 # episodes per Chromium
  judges: [rule, oracle]
  curate: true
  agree: [rule, oracle]
  out: runs/collect-200
  faults:
    step_timeout_s: 60
    episode_timeout_s: 900
    max_attempts: 3
    actor_retries: 3
  windows:
    judge_window: 32
    sink_window: 64
    sink_batch_rows: 32
