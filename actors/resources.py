"""Bringing up what one collect needs: sites, tasks, LLM servers, browser pools, judges, sink.

Why apart from the loop: the driver loop (actors.driver) only moves
references; this module decides what runs where, and tears it all down in
reverse order, so a failed start leaves no process behind.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any
from urllib.parse import urlparse

from actors.specs import PolicySpec, PoolSpec
from rollwright.config import CollectConfig, settings


@dataclass
class Resources:
    tasks: list[Any]
    pools: list[Any]
    judges: list[Any]
    curator: Any
    sink: Any
    policy_label: str
    sites: Any = None
    sites_info: dict[str, Any] = field(default_factory=dict)
    servers: list[Any] = field(default_factory=list)
    gate: Any = None  # the HostGate actor when politeness is on
    layout: Any = None  # several nodes: the per-node groups of sites and pools (actors.placement.Layout)

    def politeness_summary(self) -> dict[str, Any]:
        """The gate's per-host figures ({} without politeness); read before shutdown takes the gate."""
        if self.gate is None:
            return {}
        import ray

        try:
            return ray.get(self.gate.summary.remote(), timeout=30)
        except Exception:  # a gate that died took its figures with it; the run's records stand
            return {}

    def shutdown(self) -> None:
        import ray

        for pool in self.pools:
            try:
                ray.get(pool.shutdown.remote(), timeout=30)
            except Exception:  # a dead pool has nothing to close
                pass
        from actors.llm_server import stop_servers

        stop_servers(self.servers)  # processes, actors and placement groups: the next server gets the GPUs
        if self.sites is not None:
            try:
                ray.get(self.sites.stop.remote(), timeout=30)
            except Exception:
                pass
        if self.layout is not None:
            self.layout.stop_sites()
        for a in [*self.pools, *self.judges, self.curator, self.sink, *self.servers, self.sites, self.gate]:
            if a is not None:
                ray.kill(a, no_restart=True)


def offline_hosts(variant_names: list[str] | tuple[str, ...] = ()) -> list[str]:
    """The hosts of the 20 hand-made sites, then those of the variants named (nothing else is allowed)."""
    from sites.catalog import SITES, site_by_name

    return [s.host for s in SITES] + [site_by_name(n).host for n in variant_names]


def task_variants(tasks: list[Any]) -> list[str]:
    """The names of the generated sites (variants) the tasks start on, in first-seen order.

    A variant's host is its name under .test and the name says its seed and index, so the sites host
    rebuilds exactly these (sites.variants.variant_named); a .test host that names no variant is not one."""
    from sites.variants import variant_named

    names: dict[str, None] = {}
    for t in tasks:
        host = urlparse(t.start_url).hostname or ""
        if host.endswith(".test") and variant_named(host[: -len(".test")]) is not None:
            names[host[: -len(".test")]] = None
    return list(names)


def _on_offline_web(task: Any, hosts: set[str]) -> bool:
    return (urlparse(task.start_url).hostname or "") in hosts


def _sites_from_address(address: str, variant_names: list[str] | None = None) -> dict[str, Any]:
    """`--sites http://127.0.0.1:PORT[,oracle=URL]`: sites someone else is running (with the variants the tasks
    name: `rollwright sites serve --variants N --variant-seed S` must serve them)."""
    main, _, oracle = address.partition(",oracle=")
    u = urlparse(main if "://" in main else f"http://{main}")
    hosts = offline_hosts(variant_names or [])
    return {"port": u.port or 80, "host_map": {h: u.hostname or "127.0.0.1" for h in hosts}, "hosts": hosts,
            "oracle_url": oracle or None}


def _with_port(tasks: list[Any], port: int, hosts: list[str] | None = None) -> list[Any]:
    """Tasks from a file name a port; the offline web collect started listens on another."""
    on_web = set(hosts or offline_hosts())
    out = []
    for t in tasks:
        u = urlparse(t.start_url)
        if u.hostname in on_web and u.port != port:
            t = t.model_copy(update={"start_url": u._replace(netloc=f"{u.hostname}:{port}").geturl()})
        out.append(t)
    return out


def load_tasks_for(cfg: CollectConfig, port: int | None) -> list[Any]:
    from tasks.sets import load_tasks

    kw: dict[str, Any] = {}
    if port:
        kw["port"] = port
    if cfg.today:
        import datetime as dt

        kw["today"] = dt.date.fromisoformat(cfg.today)
    tasks = load_tasks(cfg.tasks, **kw)
    return tasks[: cfg.limit] if cfg.limit else tasks


def policy_spec(cfg: CollectConfig, urls: list[str], model: str | None = None) -> PolicySpec:
    opts: dict[str, Any] = dict(cfg.policy_options)
    return PolicySpec(kind=cfg.policy, urls=urls, model=cfg.model or model, base_model=cfg.student_base,
                      adapter=cfg.student_adapter, options=opts)


def _servers(cfg: CollectConfig) -> Any:
    """URLs for llm/student policies: given ones, or LLMServer actors starting from a spec (a Launch:
    the pools start while the models load, and bring_up waits for them before it returns)."""
    from actors.llm_server import Launch, launch_servers

    if cfg.policy not in ("llm", "student"):
        return Launch([])

    spec = cfg.teacher
    if cfg.policy == "student" and not spec:
        spec = f"hf:{cfg.student_base}" if cfg.student_base else None
    return launch_servers(spec, adapter=cfg.student_adapter if cfg.policy == "student" else None,
                          host=llm_host(cfg.llm_host))


def llm_host(value: str) -> str:
    """`auto`: 127.0.0.1 on one node; on several, the server's node's routable address (`node`), so
    pools on every node reach it through their server pool."""
    if value != "auto":
        return value
    from actors.placement import multi_node

    return "node" if multi_node() else "127.0.0.1"


def bring_up(cfg: CollectConfig, *, sites_info: dict[str, Any] | None = None,
             tasks: list[Any] | None = None, pool_factory: Any = None) -> Resources:
    """Everything one collect needs, started and ready. `sites_info` (port, host_map, hosts,
    oracle_url) names sites already running; `tasks` replaces loading cfg.tasks. `pool_factory`
    (called as actors.browser_pool.make_pool is) starts the pools instead: a benchmark's simulated
    pools (bench/_sim_pool.py), never a setting a collect run offers."""
    import ray

    from actors.browser_pool import make_pool
    from actors.judging import make_curator, make_judge_actor
    from actors.placement import Layout, driver_node, multi_node, pin
    from actors.policy_factory import policy_label
    from actors.runtime import pool_strategies
    from actors.sink import make_sink
    from actors.sites_host import start_sites

    started: list[Any] = []
    layout = Layout.plan(cfg.n_pools()) if multi_node() else None  # several nodes: a group per node
    try:
        sites, info = None, dict(sites_info or {})
        if tasks is None:
            tasks = load_tasks_for(cfg, None)
        elif cfg.limit:
            tasks = tasks[: cfg.limit]
        launch = _servers(cfg)  # LLM servers load their models while the sites and pools start
        started += launch.actors
        live = None
        if cfg.live:  # the open web: no oracle, no host map; sites only where live_resolve points names at them
            live, sites, tasks = _live_setup(cfg, tasks)
            if sites is not None:
                started.append(sites)
        elif sites_info is None:
            variant_names = task_variants(tasks)
            if cfg.sites:
                info = _sites_from_address(cfg.sites, variant_names)
            elif any(_on_offline_web(t, set(offline_hosts(variant_names))) for t in tasks):
                if layout is not None:  # one sites host per node with pools, on its routable address
                    info = layout.start_sites(seed=cfg.sites_seed, today=cfg.today, bot_rate=cfg.bot_rate,
                                              slow_rate=cfg.slow_rate, variant_names=variant_names)
                else:
                    sites, info = start_sites(cfg.sites_seed, cfg.today, cfg.bot_rate, cfg.slow_rate,
                                              variant_names=variant_names)
                    started.append(sites)
            if info:
                tasks = _with_port(tasks, info["port"], info.get("hosts"))
        urls, servers, model = launch.urls, list(launch.actors), launch.model
        judge_llm = _judge_llm(cfg, urls, model)  # the teacher's servers, or servers of its own
        if judge_llm is not None:
            started += judge_llm.servers
            servers = [*servers, *judge_llm.servers]
        pspec = policy_spec(cfg, urls, model)
        f = cfg.faults
        pool_spec = PoolSpec(policy=pspec, host_map=info.get("host_map", {}), hosts=info.get("hosts", []),
                             port=info.get("port"), oracle_url=info.get("oracle_url"), max_steps=cfg.max_steps,
                             screenshots=cfg.screenshots,
                             step_timeout_s=f.step_timeout_s, episode_timeout_s=f.episode_timeout_s,
                             action_timeout_s=f.action_timeout_s,
                             max_attempts=f.max_attempts, blocked_after=f.blocked_after, recycle_after=f.recycle_after,
                             chromium=settings()["chromium"], politeness=cfg.politeness, live=live)
        gate = None
        if cfg.politeness.enabled:  # one gate for the run: the limits hold over every pool
            from actors.host_gate import make_host_gate
            from webenv.politeness import Limits

            gate = make_host_gate(Limits.of(cfg.politeness))
            started.append(gate)
        w = cfg.windows
        # the run folder may be a path on the driver's machine: the sink writes from there. Started before the
        # pools, so its process starts while Chromium does, not under the run's first episodes
        sink = make_sink(cfg.out, w.sink_batch_rows, w.sink_batch_mb, w.sink_flush_s,
                         strategy=pin(driver_node()) if layout is not None else None)
        started.append(sink)
        n = cfg.n_pools()
        per_pool = -(-cfg.concurrency // n)
        make = pool_factory or make_pool
        pool_args: dict[str, Any] = dict(per_pool=per_pool, max_restarts=f.actor_restarts)
        if gate is not None:
            pool_args["gate"] = gate
        if layout is not None:  # each pinned to its node, with that node's sites
            pools = layout.start_pools(pool_spec, make, **pool_args)
        else:
            pools = [make(pool_spec, strategy=strategy, **pool_args) for strategy in pool_strategies(n)]
            started += pools
            ray.get([p.ready.remote() for p in pools], timeout=180)
        launch.wait()  # the LLM servers loaded their models while the pools started
        judges = [make_judge_actor(name, _judge_cfg(name, cfg, judge_llm)) for name in cfg.judges]
        started += judges
        from judge.registry import TRAJECTORY_JUDGES  # one verdict per trajectory: not a per-step agreement

        step_judges = [j for j in cfg.judges if j not in TRAJECTORY_JUDGES]
        curator = make_curator(cfg.agree or step_judges, cfg.dataset) if cfg.curate and step_judges else None
        if curator is not None:
            started.append(curator)
        ray.get(sink.pending.remote(), timeout=180)  # up before the first episode (its start overlapped the pools')
        return Resources(tasks=tasks, pools=pools, judges=judges, curator=curator, sink=sink,
                         policy_label=policy_label(pspec), sites=sites, sites_info=info, servers=servers, gate=gate,
                         layout=layout)
    except BaseException:
        for a in started + (layout.actors() if layout is not None else []):
            try:
                ray.kill(a, no_restart=True)
            except Exception:
                pass
        from actors.llm_server import release_groups

        release_groups(started)  # an LLM server's GPUs go back with it
        raise


def _live_setup(cfg: CollectConfig, tasks: list[Any]) -> tuple[Any, Any, list[Any]]:
    """(the pools' LiveSpec, the sites host started for `live_resolve: offline` names or None, the tasks)."""
    from actors.live import OFFLINE, live_spec, with_offline_port
    from actors.sites_host import start_sites

    sites, port = None, None
    if any(str(v).strip() == OFFLINE for v in cfg.live_resolve.values()):
        sites, info = start_sites(cfg.sites_seed, cfg.today, cfg.bot_rate, cfg.slow_rate)
        port = info["port"]
        tasks = with_offline_port(tasks, cfg, port)
    return live_spec(tasks, cfg, port), sites, tasks


def _judge_llm(cfg: CollectConfig, teacher_urls: list[str], teacher_model: str | None) -> Any:
    """Where the llm/vlm judges' model runs (actors.judge_servers), when a judge needs one."""
    from judge.registry import LLM_JUDGES

    if not any(j.split("@")[0] in LLM_JUDGES for j in cfg.judges):
        return None
    from actors.judge_servers import resolve_judge_llm

    own = (cfg.judge_llm or "").startswith(("vllm:", "hf:"))  # servers to start: bind where llm_host says
    return resolve_judge_llm(cfg.judge_llm, teacher_urls, teacher_model,
                             host=llm_host(cfg.llm_host) if own else "127.0.0.1", model=cfg.model)


def _judge_cfg(name: str, cfg: CollectConfig, judge_llm: Any = None) -> dict[str, Any]:
    if name == "webvoyager":  # a VLM like vlm's, and its own options
        return {**_llm_cfg(name, judge_llm), "k": cfg.webvoyager_judge.k, "answers": cfg.webvoyager_judge.answers}
    return _llm_cfg(name, judge_llm) if name in ("llm", "vlm") else {}


def _llm_cfg(name: str, judge_llm: Any) -> dict[str, Any]:
    """The judge actor's servers and model (`judge_llm`: teacher, URL[,URL...][;model=NAME], vllm:MODEL, hf:PATH)."""
    if judge_llm is None:
        from actors.errors import PipelineError

        raise PipelineError(f"judge {name} needs --judge-llm: teacher, URL[,URL...], vllm:MODEL or hf:PATH")
    return judge_llm.judge_cfg()
