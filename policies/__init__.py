"""Agents: prompts and their parsers, OpenAI-compatible LLM clients and server pools, server launch specs, the scripted teacher and the student policy.

Modules (import them directly; this package imports nothing, so `policies.budget` stays light for train/):
    errors          PolicyError > ParseError, ContextExceeded, RequestRejected, ServerUnavailable, SpecError
    client          ChatClient (async, one server), ChatResult
    pool            ServerPool: sticky per trajectory, least-outstanding for new ones, failover
    specs           UrlSpec / VllmSpec / HfServeSpec and parse_teacher_spec (the CLI's --teacher strings)
    server          ServerProcess (start, health, stop, restart a server), discover_model, pool_for_urls
    budget          fit_tree: a tree cut to a token budget (shared with train/)
    parsing         parse_reply: reasoning + one action, lenient only where real models vary
    demos, teacher_prompt   the teacher's few-shot prompt (three booking demonstrations)
    student_prompt  the fine-tuning prompt (task, previous actions, URL, tree)
    base            Decision, Policy (the one-method contract), current_episode
    chat_policy     what teacher and student share: budget planning, asking, parsing into a Decision
    teacher         LLMTeacher;  student: StudentPolicy
    episode         run_episode: the observe / act / record loop and how episodes end
"""
