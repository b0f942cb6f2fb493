"""deploy/ray-cluster.aws.yaml (`ray up`) against the config schema the installed Ray ships.

The schema is ray/autoscaler/ray-schema.json inside the installed package (where `ray.autoscaler.__file__`
lies), found without importing Ray so the check stays fast; a Ray upgrade that changes the schema
fails here first.
"""

from __future__ import annotations

import importlib.util
import json
import re
from pathlib import Path

import jsonschema
import yaml

ROOT = Path(__file__).resolve().parents[2]
LAUNCHER = ROOT / "deploy" / "ray-cluster.aws.yaml"


def ray_schema() -> dict:
    spec = importlib.util.find_spec("ray")
    assert spec and spec.origin, "ray is not installed"
    return json.loads((Path(spec.origin).parent / "autoscaler" / "ray-schema.json").read_text())


def errors(cfg: dict) -> list[str]:
    v = jsonschema.Draft7Validator(ray_schema())
    return sorted(f"{'.'.join(map(str, e.absolute_path)) or '<root>'}: {e.message}" for e in v.iter_errors(cfg))


def config() -> dict:
    return yaml.safe_load(LAUNCHER.read_text())


def test_the_launcher_file_validates_against_rays_schema():
    assert errors(config()) == []


def test_the_schema_check_refuses_a_wrong_file():
    cfg = config()
    cfg["available_node_types"]["browsers"]["min_worker"] = 1   # misspelt
    cfg["idle_timeout_minutes"] = "ten"
    found = errors(cfg)
    assert any("'min_worker' was unexpected" in e for e in found) and any("idle_timeout_minutes" in e for e in found)


def test_node_types_are_those_of_the_kuberay_cluster():
    cfg = config()
    types = cfg["available_node_types"]
    assert cfg["head_node_type"] in types and set(types) == {"head", "browsers", "gpus"}
    assert types["head"]["resources"] == {"CPU": 0}  # no browser pool on the head
    assert 0 <= types["browsers"]["min_workers"] < types["browsers"]["max_workers"]
    assert sum(t.get("max_workers", 0) for t in types.values()) <= cfg["max_workers"]
    assert types["gpus"]["docker"]["worker_image"].endswith("-gpu") and not cfg["docker"]["image"].endswith("-gpu")
    head = " ".join(cfg["head_start_ray_commands"])
    assert "--num-cpus=0" in head
    # no node serves the offline web to others: the collect starts a sites host beside each node's pools
    starts = " ".join(head.split() + [c for k in ("worker_start_ray_commands", "setup_commands") for c in cfg.get(k, [])])
    assert "sites serve" not in starts and not re.search(r"\b8700\b", starts)
