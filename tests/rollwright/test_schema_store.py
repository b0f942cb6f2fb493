from rollwright.schema import Constraint, PageState, Step, Task, Trajectory, traj_id
from rollwright.store import RunStore


def _traj(i: int) -> Trajectory:
    task = Task(task_id=f"t{i}", site="s", start_url="http://x/", intent="find",
                constraints=[Constraint(name="guests", value=2, kind="count"),
                             Constraint(name="start_date", value="2027-01-08", kind="date")])
    st = Step(t=0, url="http://x/", axtree="[1] [button] [Go]", action="click [1]",
              oracle=PageState(site="s", kind="home", facts={"guests": 2}))
    return Trajectory(traj_id=traj_id(task.task_id, "scripted", 0, 0), task=task, policy="scripted", steps=[st])


def test_traj_id_is_deterministic_and_distinct():
    assert traj_id("a", "p", 0, 0) == traj_id("a", "p", 0, 0)
    assert len({traj_id("a", "p", 0, 0), traj_id("a", "p", 0, 1), traj_id("a", "p", 1, 0), traj_id("b", "p", 0, 0)}) == 4


def test_roundtrip_through_parquet(tmp_path):
    store = RunStore(str(tmp_path / "run"))
    store.commit("trajectories", [_traj(1), _traj(2)])
    store.commit("trajectories", [_traj(3)])
    back = list(store.iter_records("trajectories"))
    assert [t.task.task_id for t in back] == ["t1", "t2", "t3"]
    assert back[0].task.constraints[0].value == 2 and back[0].steps[0].oracle.facts == {"guests": 2}
    assert store.ids("trajectories", "traj_id") == {t.traj_id for t in back}


def test_uncommitted_shard_is_invisible(tmp_path):
    store = RunStore(str(tmp_path / "run"))
    store.commit("trajectories", [_traj(1)])
    # a shard file without a manifest line (driver killed between write and commit)
    (tmp_path / "run" / "trajectories" / ".tmp-x.parquet").write_bytes(b"garbage")
    with open(tmp_path / "run" / "trajectories" / "_manifest.jsonl", "a") as f:
        f.write('{"shard": "part-torn')  # torn append
    assert len(list(store.iter_records("trajectories"))) == 1


def test_summary_sections_merge(tmp_path):
    store = RunStore(str(tmp_path / "run"))
    store.update_summary("collect", {"n": 1})
    store.update_summary("judge", {"csr": 0.5})
    assert store.summary() == {"collect": {"n": 1}, "judge": {"csr": 0.5}}
