"""GPU placement of LLM servers and where the judges' model runs (no GPU here: shapes, routing, specs).

The release of a stopped server's placement group runs on the shared Ray in test_llm_server.py
(with a CPU bundle standing in for the GPUs this machine lacks); here the bundle shapes are checked
as data, and the judges' routing against real scripted servers.
"""

from __future__ import annotations

import pytest

from actors.errors import PipelineError
from actors.judge_servers import resolve_judge_llm
from actors.llm_server import server_placement
from policies.pool import RoutedClient, ServerPool
from policies.specs import HfServeSpec, parse_teacher_spec
from tests.policies.test_pool import Tagged


@pytest.mark.parametrize("tp", [1, 2, 4, 8])
def test_a_vllm_server_reserves_its_tensor_parallel_gpus_as_one_bundle_on_one_node(tp):
    bundles, strategy = server_placement(parse_teacher_spec(f"vllm:meta-llama/Llama-3.3-70B-Instruct;tp={tp};replicas=3"))
    assert bundles == [{"GPU": tp, "CPU": 1}]  # the actor (and its `vllm serve`) gets all tp GPUs
    assert strategy == "STRICT_PACK"


def test_a_cpu_server_reserves_nothing(tmp_path):
    assert server_placement(HfServeSpec(path=str(tmp_path))) is None


def test_judges_share_the_teachers_servers_or_name_their_own():
    shared = resolve_judge_llm("teacher", ["http://a:8000/v1", "http://b:8000/v1"], "llama-70b")
    assert (shared.urls, shared.model, shared.servers) == (["http://a:8000/v1", "http://b:8000/v1"], "llama-70b", [])
    assert shared.judge_cfg() == {"llm_urls": shared.urls, "llm_model": "llama-70b"}
    own = resolve_judge_llm("http://j1:9000/v1,http://j2:9000/v1;model=gemma-27b", ["http://a:8000/v1"], "llama")
    assert (own.urls, own.model, own.servers) == (["http://j1:9000/v1", "http://j2:9000/v1"], "gemma-27b", [])
    assert resolve_judge_llm(None, [], None) is None
    with pytest.raises(PipelineError, match="shares the teacher's servers"):
        resolve_judge_llm("teacher", [], None)  # a scripted teacher has no servers to share


def judge_messages(task: str, url: str, page: str) -> list[dict]:
    """The llm judge's shape: task, constraints, then what changes from step to step."""
    user = f"TASK: {task}\n\nCONSTRAINTS:\n- location: \"Paris\"\n\nCURRENT URL: {url}\n\nTREE:\n{page}"
    return [{"role": "system", "content": "judge rules"}, {"role": "user", "content": user}]


async def test_a_judged_trajectory_sticks_to_one_server_and_other_tasks_spread():
    with Tagged("a") as a, Tagged("b") as b:
        from policies.client import ChatClient

        client = RoutedClient(ServerPool([ChatClient(s.url, "m") for s in (a, b)]))
        first = [(await client.chat(judge_messages(f"task {i}", "http://x/0", "page 0"))).text for i in range(4)]
        assert sorted(first) == ["a", "a", "b", "b"]
        for i, server in enumerate(first):  # later steps: the same opening, another page
            for step in range(1, 4):
                assert (await client.chat(judge_messages(f"task {i}", f"http://x/{step}", f"page {step}"))).text == server
        await client.aclose()


def test_a_judge_actor_given_several_urls_routes_over_all_of_them():
    from actors.judging import JudgeImpl

    impl = JudgeImpl("llm", {"llm_urls": ["http://127.0.0.1:9/v1", "http://127.0.0.1:10/v1"], "llm_model": "m"})
    client = impl.judge.client
    assert isinstance(client, RoutedClient) and [c.base_url for c in client.pool.clients] == [
        "http://127.0.0.1:9/v1", "http://127.0.0.1:10/v1"]
    assert client.model == "m"


def test_collect_gives_the_judges_the_teachers_servers_or_one_clear_error():
    from actors.resources import _judge_cfg, _judge_llm
    from rollwright.config import CollectConfig

    teacher = ["http://t1:8000/v1", "http://t2:8000/v1"]
    rule_only = CollectConfig(tasks="x", out="r", judges=["rule"], judge_llm="vllm:never-started")
    assert _judge_llm(rule_only, teacher, "m") is None  # no llm judge: no servers, whatever the spec
    shared = CollectConfig(tasks="x", out="r", judges=["rule", "llm"], judge_llm="teacher")
    jl = _judge_llm(shared, teacher, "llama-70b")
    assert _judge_cfg("llm", shared, jl) == {"llm_urls": teacher, "llm_model": "llama-70b"}
    assert _judge_cfg("rule", shared, jl) == {}
    with pytest.raises(PipelineError, match="needs --judge-llm: teacher"):
        _judge_cfg("llm", CollectConfig(tasks="x", out="r", judges=["llm"]), None)


def test_judge_servers_a_collect_starts_bind_where_llm_host_resolves(monkeypatch):
    """`llm_host: auto` is a setting, not an address: the judges' own servers get what it resolves to."""
    import actors.llm_server
    import actors.placement
    from actors.resources import _judge_llm
    from rollwright.config import CollectConfig

    asked: list[str] = []

    def fake_start(spec_text, host="127.0.0.1"):  # test double: starting vLLM needs a GPU
        asked.append(host)
        return ["http://x:1/v1"], [], "judge-model"

    monkeypatch.setattr(actors.llm_server, "start_servers", fake_start)
    cfg = CollectConfig(tasks="x", out="r", judges=["llm"], judge_llm="vllm:/models/j", llm_host="auto")
    for nodes, want in ((False, "127.0.0.1"), (True, "node")):
        monkeypatch.setattr(actors.placement, "multi_node", lambda n=nodes: n)
        assert _judge_llm(cfg, [], None).urls == ["http://x:1/v1"]
        assert asked[-1] == want
    url = CollectConfig(tasks="x", out="r", judges=["llm"], judge_llm="http://j:9/v1;model=m", llm_host="auto")
    assert _judge_llm(url, [], None).urls == ["http://j:9/v1"] and len(asked) == 2  # a URL starts nothing
