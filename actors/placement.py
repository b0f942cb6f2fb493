"""Where a collect runs its pieces on a cluster of several nodes: each node with CPUs gets a group of
its own, a sites host and the browser pools that use it, pinned there together.

Why per node: a page's traffic then never leaves its machine. The pool's Chromium maps the sites'
names to its own node's routable address (--host-resolver-rules), its URL policy admits that
origin, host and port, and nothing else, and the oracle stays on the node's loopback, where only
that node's pools read it (for the page states they record; the oracle judge reads the records,
never the oracle). Pools are pinned hard: one restarted elsewhere would still point at the sites of
the node it left. A lost node takes its own group with it; the driver resubmits the group's
episodes to the pools still alive (actors.driver).

A node that joins while a run goes on gets a group too (`Layout.grow`), so it takes episodes.

On one node none of this is used: the sites host binds 127.0.0.1 on the driver's node as before.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from actors.specs import PoolSpec


@dataclass(frozen=True)
class Node:
    node_id: str
    ip: str
    cpus: float


def alive_nodes() -> list[Node]:
    """The cluster's live nodes, in a stable order."""
    import ray

    nodes = [Node(n["NodeID"], n["NodeManagerAddress"], float(n.get("Resources", {}).get("CPU", 0.0)))
             for n in ray.nodes() if n.get("Alive")]
    return sorted(nodes, key=lambda n: n.node_id)


def multi_node() -> bool:
    """More than one live node: services bind routable addresses, each pool node runs its own sites."""
    return len(alive_nodes()) > 1


def pin(node_id: str, soft: bool = False) -> Any:
    from ray.util.scheduling_strategies import NodeAffinitySchedulingStrategy

    return NodeAffinitySchedulingStrategy(node_id, soft=soft)


def driver_node() -> str:
    import ray

    return ray.get_runtime_context().get_node_id()


def for_node(spec: PoolSpec, info: dict[str, Any]) -> PoolSpec:
    """A pool spec whose sites are the ones in `info` (that node's address, port and oracle)."""
    return spec.model_copy(update={"host_map": dict(info["host_map"]), "hosts": list(info["hosts"]),
                                   "port": info["port"], "oracle_url": info.get("oracle_url")})


@dataclass
class NodeGroup:
    node: Node
    sites: Any = None  # the node's SitesHost actor (None: sites given, or none needed)
    info: dict[str, Any] = field(default_factory=dict)
    pools: list[Any] = field(default_factory=list)


@dataclass
class Layout:
    """The node groups of one run. `sites` holds start_sites' arguments when the run starts its own
    offline web (one host per group), else None (pools use the spec's sites as they are)."""

    nodes: list[Node]
    pools_per_node: list[int]
    sites: dict[str, Any] | None = None
    groups: list[NodeGroup] = field(default_factory=list)
    seen: set[str] = field(default_factory=set)
    spec: PoolSpec | None = None  # the pools' spec before a node's sites go in (set by start_pools)
    make: Callable[..., Any] | None = None
    pool_args: dict[str, Any] = field(default_factory=dict)

    @classmethod
    def plan(cls, n_pools: int) -> Layout:
        """`n_pools` spread round-robin over the live nodes with CPUs (nodes left without a pool get no
        group); every node live now counts as seen, so only a node that joins later grows the run."""
        everyone = alive_nodes()
        workers = [n for n in everyone if n.cpus > 0] or everyone
        counts = [0] * len(workers)
        for i in range(n_pools):
            counts[i % len(workers)] += 1
        keep = [(n, c) for n, c in zip(workers, counts) if c]
        return cls(nodes=[n for n, _ in keep], pools_per_node=[c for _, c in keep],
                   seen={n.node_id for n in everyone})

    def start_sites(self, **sites_args: Any) -> dict[str, Any]:
        """A sites host on every planned node, started side by side; returns the first one's info
        (the tasks' start URLs name its port; each pool loads them on its own node's)."""
        import ray

        from actors.sites_host import start_sites

        self.sites = sites_args
        pending = []
        for node in self.nodes:
            actor, ref = start_sites(**sites_args, node=node.node_id, host="node", wait=False)
            self.groups.append(NodeGroup(node, sites=actor))
            pending.append(ref)
        for group, info in zip(self.groups, ray.get(pending, timeout=180)):
            group.info = info
        return self.groups[0].info

    def start_pools(self, spec: PoolSpec, make: Callable[..., Any], **pool_args: Any) -> list[Any]:
        """The planned pools, each pinned to its node with that node's sites; ready when this returns."""
        import ray

        if not self.groups:
            self.groups = [NodeGroup(n) for n in self.nodes]
        self.spec, self.make, self.pool_args = spec, make, pool_args
        for group, count in zip(self.groups, self.pools_per_node):
            group.pools = self._pools_for(group, count)
        pools = self.pools()
        ray.get([p.ready.remote() for p in pools], timeout=180)
        return pools

    def _pools_for(self, group: NodeGroup, count: int) -> list[Any]:
        assert self.spec is not None and self.make is not None, "start_pools first"
        spec = for_node(self.spec, group.info) if group.info else self.spec
        strategy = pin(group.node.node_id, soft=group.sites is None)  # given sites are reachable from anywhere
        return [self.make(spec, strategy=strategy, **self.pool_args) for _ in range(count)]

    def pools(self) -> list[Any]:
        return [p for g in self.groups for p in g.pools]

    def actors(self) -> list[Any]:
        return [*[g.sites for g in self.groups if g.sites is not None], *self.pools()]

    def joined(self) -> list[Node]:
        """Live nodes with CPUs that were not there when the run planned its groups."""
        return [n for n in alive_nodes() if n.cpus > 0 and n.node_id not in self.seen]

    def grow(self, node: Node) -> list[Any]:
        """A group on a node that joined mid-run: its sites host and pools, ready (blocking: the driver
        calls this off its loop). A node that fails to take them (it died meanwhile) is left out."""
        import ray

        from actors.sites_host import start_sites

        self.seen.add(node.node_id)
        group = NodeGroup(node)
        try:
            if self.sites is not None:
                group.sites, group.info = start_sites(**self.sites, node=node.node_id, host="node")
            group.pools = self._pools_for(group, max(self.pools_per_node))
            ray.get([p.ready.remote() for p in group.pools], timeout=180)
        except Exception:
            for a in [group.sites, *group.pools]:
                if a is not None:
                    ray.kill(a, no_restart=True)
            return []
        self.groups.append(group)
        return group.pools

    def stop_sites(self) -> None:
        import ray

        for g in self.groups:
            if g.sites is not None:
                try:
                    ray.get(g.sites.stop.remote(), timeout=30)
                except Exception:  # a dead node's host has nothing to stop
                    pass
                ray.kill(g.sites, no_restart=True)


class Grower:
    """Gives each node that joins mid-run a group, in a thread of its own, so the driver's loop never
    waits on a starting sites host or Chromium; `poll` (cheap, called every loop turn) hands over the
    pools that are ready. A group still starting when the run ends dies with the driver's job."""

    def __init__(self, layout: Layout, every_s: float = 2.0):
        from concurrent.futures import ThreadPoolExecutor

        self.layout, self.every_s = layout, every_s
        self._threads = ThreadPoolExecutor(1, thread_name_prefix="rollwright-grow")
        self._future: Any = None
        self._next = 0.0

    def poll(self) -> list[tuple[Node, list[Any]]]:
        """(node, its pools, ready) for each node whose group came up since the last call."""
        import time

        ready: list[tuple[Node, list[Any]]] = []
        if self._future is not None and self._future.done():
            try:
                ready = self._future.result()
            except Exception:  # the GCS did not answer this round: the next one asks again
                ready = []
            self._future = None
        if self._future is None and time.monotonic() >= self._next:
            self._next = time.monotonic() + self.every_s
            self._future = self._threads.submit(self._grow)
        return ready

    def _grow(self) -> list[tuple[Node, list[Any]]]:
        grown = [(node, self.layout.grow(node)) for node in self.layout.joined()]
        return [(node, pools) for node, pools in grown if pools]

    def close(self) -> None:
        self._threads.shutdown(wait=False, cancel_futures=True)
