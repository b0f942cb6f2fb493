"""One judge question to the real SmolLM2-135M, served the way collect serves it (issue 22 item 5).

Why: the prompts and parsers were written against scripted replies; this holds them against what a
real chat model writes through `transformers serve`. The model is weak, so only the path is asserted:
the reply comes back and becomes a verdict, judged or unjudged with its reason, never an exception.
About 20-40 s on 2 CPU cores (model start included)."""

import pytest

from rollwright.models import is_fetched

pytestmark = pytest.mark.slow

MODEL = "smollm2-135m"


@pytest.mark.skipif(not is_fetched(MODEL), reason=f"{MODEL} is not fetched: run `rollwright model fetch {MODEL}`")
async def test_a_served_smollm2_answer_goes_through_the_judge_parser(smollm2_server):
    from judge.llm_judge import LLMJudge
    from rollwright.schema import Constraint, Step, Task

    task = Task(task_id="kyoto", site="staylane", start_url="http://staylane.test/",
                intent="On StayLane, show me hotels in Kyoto.",
                constraints=[Constraint(name="location", value="Kyoto", kind="location")])
    page = Step(t=0, url="http://staylane.test/search?q=Kyoto", axtree="[1] [heading] [Hotels in Kyoto]")
    async with smollm2_server.client(timeout_s=120, max_retries=0) as client:
        verdict = await LLMJudge(client, retries=0, max_tokens=48).judge(task, page, [])
    assert verdict.judge == "llm" and [c.name for c in verdict.constraints] == ["location"]
    assert (verdict.status, verdict.error is None) in (("judged", True), ("unjudged", False))
    assert verdict.error is None or "judge LLM failed" not in verdict.error  # the server answered
