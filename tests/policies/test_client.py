"""ChatClient against real HTTP servers: the scripted double for protocol edge cases, `transformers serve` for real."""

import asyncio

import pytest

from policies.client import ChatClient
from policies.errors import ContextExceeded, RequestRejected, ServerUnavailable
from tests.support.scripted_llm import ScriptedLLM

MSG = [{"role": "user", "content": "hello"}]


def failing_then(n_fail: int, status: int, reply: str = "fine"):
    seen = {"n": 0}

    def answer(body):
        seen["n"] += 1
        return (status, {"error": {"message": "overloaded"}}) if seen["n"] <= n_fail else reply
    return answer


async def test_sampling_parameters_and_token_counts_reach_the_server():
    with ScriptedLLM("four little words here") as llm:
        client = ChatClient(llm.url, "m1")
        r = await client.chat(MSG, temperature=0.7, top_p=0.9, max_tokens=33, seed=5, stop=["\n\n"])
        body = llm.requests[0]
        assert (body["model"], body["temperature"], body["top_p"], body["max_tokens"], body["seed"], body["stop"]) == \
            ("m1", 0.7, 0.9, 33, 5, ["\n\n"])
        assert r.text == "four little words here" and r.completion_tokens == 4 and r.prompt_tokens > 0
        assert r.attempts == 1 and r.latency_ms > 0
        await client.aclose()


async def test_images_become_content_parts_of_the_last_user_message():
    png, jpg = b"\x89PNG\r\n\x1a\n" + b"0" * 10, b"\xff\xd8\xff" + b"1" * 10
    with ScriptedLLM("ok") as llm:
        client = ChatClient(llm.url, "vlm")
        msgs = [{"role": "system", "content": "judge"}, {"role": "user", "content": "is it Paris?"}]
        await client.chat(msgs, images=[png, jpg])
        content = llm.requests[0]["messages"][1]["content"]
        assert content[0] == {"type": "text", "text": "is it Paris?"}
        assert content[1]["image_url"]["url"].startswith("data:image/png;base64,")
        assert content[2]["image_url"]["url"].startswith("data:image/jpeg;base64,")
        assert msgs[1]["content"] == "is it Paris?"  # the caller's messages are left alone
        await client.aclose()


@pytest.mark.parametrize("status", [429, 500, 503])
async def test_retries_429_and_5xx_then_succeeds(status):
    with ScriptedLLM(failing_then(2, status)) as llm:
        client = ChatClient(llm.url, "m", backoff_s=0.01)
        r = await client.chat(MSG)
        assert r.text == "fine" and r.attempts == 3 and len(llm.requests) == 3
        await client.aclose()


async def test_gives_up_after_max_retries_with_the_last_status():
    with ScriptedLLM(failing_then(100, 503)) as llm:
        client = ChatClient(llm.url, "m", max_retries=2, backoff_s=0.01)
        with pytest.raises(ServerUnavailable) as e:
            await client.chat(MSG)
        assert e.value.status == 503 and "overloaded" in str(e.value) and len(llm.requests) == 3
        await client.aclose()


async def test_no_retry_on_4xx_and_context_errors_are_typed():
    with ScriptedLLM(failing_then(100, 404)) as llm:
        client = ChatClient(llm.url, "m", backoff_s=0.01)
        with pytest.raises(RequestRejected) as e:
            await client.chat(MSG)
        assert e.value.status == 404 and len(llm.requests) == 1
        await client.aclose()
    vllm_msg = {"object": "error", "message": "This model's maximum context length is 8192 tokens. However, you "
                                              "requested 9000 tokens", "code": 400}
    with ScriptedLLM(lambda body: (400, vllm_msg)) as llm:
        client = ChatClient(llm.url, "m", backoff_s=0.01)
        with pytest.raises(ContextExceeded):
            await client.chat(MSG)
        assert len(llm.requests) == 1
        await client.aclose()


async def test_retry_after_header_is_honoured_within_the_cap():
    with ScriptedLLM(failing_then(1, 429)) as llm:
        client = ChatClient(llm.url, "m", backoff_s=5.0, backoff_cap_s=0.05)  # cap keeps the test quick
        r = await client.chat(MSG)
        assert r.attempts == 2
        await client.aclose()


class SlowLLM(ScriptedLLM):
    """The scripted server with an async pause per request, counting how many overlap."""

    def __init__(self, pause_s: float):
        super().__init__("ok")
        self.pause_s, self.now, self.peak = pause_s, 0, 0

    async def _chat(self, request):
        self.now += 1
        self.peak = max(self.peak, self.now)
        try:
            await asyncio.sleep(self.pause_s)
            return await super()._chat(request)
        finally:
            self.now -= 1


async def test_concurrency_limit_caps_requests_in_flight_at_the_server():
    with SlowLLM(0.05) as llm:
        client = ChatClient(llm.url, "m", max_concurrency=3)
        results = await asyncio.gather(*(client.chat(MSG) for _ in range(12)))
        assert len(results) == 12 and client.in_flight == 0
        assert llm.peak == 3  # the server saw exactly the cap at once, never more
        wide = ChatClient(llm.url, "m", max_concurrency=12)
        llm.peak = 0
        await asyncio.gather(*(wide.chat(MSG) for _ in range(12)))
        assert llm.peak > 3  # and the cap, not the server, was what held the first run back
        await client.aclose()
        await wide.aclose()


async def test_a_server_that_never_answers_times_out_and_is_retried():
    with SlowLLM(2.0) as llm:  # longer than the timeout, short enough for a quick shutdown
        async with ChatClient(llm.url, "m", timeout_s=0.3, max_retries=1, backoff_s=0.01) as client:
            with pytest.raises(ServerUnavailable, match="unavailable after 2 attempts.*Timeout"):
                await client.chat(MSG)
        assert llm.peak >= 1


async def test_connection_refused_retries_then_one_clear_error():
    client = ChatClient("http://127.0.0.1:9", "m", max_retries=2, backoff_s=0.01)
    with pytest.raises(ServerUnavailable) as e:
        await client.chat(MSG)
    assert e.value.status is None and "3 attempts" in str(e.value) and client.requests_sent == 3
    await client.aclose()


# ---------------------------------------------------------------- real transformers serve
async def test_real_server_answers_with_token_counts(hf_server):
    client = hf_server.client()
    r = await client.chat([{"role": "system", "content": "You book hotels."}, MSG[0]], max_tokens=6, seed=1)
    assert r.completion_tokens > 0 and r.prompt_tokens > 0 and r.model == hf_server.model
    assert await client.health()
    await client.aclose()


async def test_real_server_context_exceeded(hf_server):
    client = hf_server.client()
    with pytest.raises(ContextExceeded):
        await client.chat([{"role": "user", "content": "hello " * 3000}], max_tokens=4)
    await client.aclose()


@pytest.mark.slow
async def test_real_server_killed_mid_run_retries_then_fails_clearly(hf_server):
    """Runs last among the policies tests (conftest orders it): it leaves the shared server dead."""
    client = hf_server.client(max_retries=3, backoff_s=0.2, timeout_s=20)
    first = await client.chat(MSG, max_tokens=2)
    assert first.completion_tokens > 0
    running = [asyncio.ensure_future(client.chat(MSG, max_tokens=200)) for _ in range(4)]
    await asyncio.sleep(0.05)
    hf_server.kill()
    outcomes = await asyncio.wait_for(asyncio.gather(*running, return_exceptions=True), 60)  # never a hang
    failed = [o for o in outcomes if isinstance(o, Exception)]
    assert failed, "some requests were in flight when the server died"
    assert all(isinstance(o, ServerUnavailable) for o in failed), outcomes
    assert "unavailable after 4 attempts" in str(failed[0]) and failed[0].status is None
    assert client.requests_sent >= 1 + len(running) + 3 * len(failed)  # each failed one was retried 3 times
    with pytest.raises(ServerUnavailable):  # and a new request after the death fails the same clear way
        await client.chat(MSG, max_tokens=2)
    await client.aclose()


def test_one_client_works_from_two_event_loops_in_turn():
    # judge and task commands may asyncio.run() twice with one client; the session follows the loop
    with ScriptedLLM("again") as llm:
        client = ChatClient(llm.url, "m")
        assert asyncio.run(client.chat(MSG)).text == "again"
        assert asyncio.run(client.chat(MSG)).text == "again"
        asyncio.run(client.aclose())
        assert len(llm.requests) == 2
