"""Curation: prefixes, stop rules, hindsight relabelling (METHOD.md's New Orleans example), data sets."""

from judge.base import csr_of
from judge.curate import curate, example_id
from judge.relabel import template_task
from policies.student_prompt import student_target
from rollwright.schema import ConstraintVerdict, Verdict
from tests.judge.helpers import NOLA, step, task, traj


def _vs(tr, rows, judge="rule"):
    out = []
    for s, ms in zip(tr.steps, rows):
        cons = [ConstraintVerdict(name=c.name, ground_truth=c.value, matching=bool(m)) for c, m in zip(NOLA, ms)]
        out.append(Verdict(traj_id=tr.traj_id, judge=judge, t=s.t, constraints=cons, csr=csr_of(cons)))
    return {judge: out}


def _tr(actions):
    return traj([step(i, a, url=f"http://x.test/p{i}", tree=f"[1] [heading] [page {i}]") for i, a in enumerate(actions)])


def test_third_action_lowering_csr_keeps_two():
    tr = _tr(["click [1]", "click [2]", "click [3]", "stop []"])
    exs = curate(tr, _vs(tr, [[0, 0, 0, 0], [1, 0, 0, 0], [1, 1, 0, 0], [1, 0, 0, 0]]))
    assert [e.t for e in exs] == [0, 1] and all(not e.relabelled and e.prefix_len == 2 for e in exs)
    assert exs[0].task == tr.task.intent
    assert exs[1].prompt.startswith("TASK: ") and "1. click [1]" in exs[1].prompt and "http://x.test/p1" in exs[1].prompt
    assert exs[1].target == student_target("reasoning for step 1", "click [2]")


def test_stop_kept_only_at_full_csr():
    tr = _tr(["click [1]", "stop [done]"])
    exs = curate(tr, _vs(tr, [[1, 0, 0, 0], [1, 1, 1, 1]]))
    assert [e.t for e in exs] == [0, 1] and exs[1].target.endswith("```stop [done]```") and not exs[1].relabelled
    # the stop comes after the best page: dropped, the prefix ends before it
    tr2 = _tr(["click [1]", "click [2]", "stop []"])
    exs2 = curate(tr2, _vs(tr2, [[0, 0, 0, 0], [1, 1, 1, 1], [1, 1, 0, 1]]))
    assert [e.t for e in exs2] == [0] and not any("stop" in e.target for e in exs2)


def test_zero_cmax_keeps_nothing():
    tr = _tr(["click [1]", "stop []"])
    assert curate(tr, _vs(tr, [[0, 0, 0, 0], [0, 0, 0, 0]])) == []


def test_new_orleans_hindsight_relabelling():
    tr = _tr(["type [4] [New Orleans]", "click [7]", "stop [done]"])
    # the final page: location and date met, guest count not shown, a results page (no selection)
    exs = curate(tr, _vs(tr, [[0, 0, 0, 0], [1, 0, 0, 0], [1, 1, 0, 0]]))
    new = "On hilton.com, search for hotels in New Orleans on February 8"
    assert [e.t for e in exs] == [0, 1, 2] and all(e.relabelled and e.task == new for e in exs)
    assert all(e.prompt.startswith(f"TASK: {new}\n") for e in exs)
    assert "search for hotels in New Orleans on February 8" in exs[2].target and "stop [done]" in exs[2].target
    assert exs[0].target == student_target("reasoning for step 0", "type [4] [New Orleans]")


def test_template_reads_like_a_task():
    t = task(intent="On Nestaway, find a vacation rental in Aspen from January 8, 2027 to January 12, 2027 "
                    "for 8 guests that allows pets", site="nestaway")
    from rollwright.schema import Constraint as C

    sat = [C(name="location", value="Aspen", kind="location"), C(name="start_date", value="2027-01-08", kind="date"),
           C(name="end_date", value="2027-01-12", kind="date"), C(name="pet_friendly", value=True, kind="amenity")]
    assert template_task(t, sat) == ("On Nestaway, search for vacation rentals in Aspen from January 8, 2027 to "
                                     "January 12, 2027 with pets allowed")


def test_agreement_gates_curation():
    tr = _tr(["click [1]", "click [2]", "stop []"])
    rule = _vs(tr, [[0, 0, 0, 0], [1, 1, 0, 0], [1, 1, 1, 1]], "rule")
    llm = _vs(tr, [[0, 0, 0, 0], [1, 1, 0, 0], [1, 1, 0, 1]], "llm")  # disagree on guests at the stop
    both = {**rule, **llm}
    assert [e.t for e in curate(tr, both, agree=["rule"])] == [0, 1, 2]
    exs = curate(tr, both, agree=["rule", "llm"])
    assert [e.t for e in exs] == [0] and not exs[0].relabelled  # the disputed stop page is never t'


def test_datasets_and_deterministic_ids():
    tr = _tr(["click [1]", "click [2]", "stop []"])
    tr.steps[1].parse_error = "no action"
    vs = _vs(tr, [[0, 0, 0, 0], [1, 1, 0, 0], [1, 1, 0, 0]])
    assert [e.t for e in curate(tr, vs, dataset="all")] == [0, 2]  # the unparsed step is never an example
    assert curate(tr, vs, dataset="success") == []
    ok = _vs(tr, [[0, 0, 0, 0], [1, 1, 0, 0], [1, 1, 1, 1]])
    assert [e.dataset for e in curate(tr, ok, dataset="success")] == ["success", "success"]
    a, b = curate(tr, ok), curate(tr, ok)
    assert [e.example_id for e in a] == [e.example_id for e in b]
    assert len({e.example_id for e in a + curate(tr, ok, dataset="all")}) == 4
    assert a[0].example_id == example_id(tr.traj_id, "partial", 0, tr.task.intent)
