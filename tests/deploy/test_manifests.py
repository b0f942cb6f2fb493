"""The KubeRay manifests in deploy/kuberay/ against KubeRay's CRD schemas, and against each other.

Validation is strict (tests/deploy/kube_schema.py): an unknown key fails as `kubectl apply` would fail
it. Beyond the schema: the job's cluster is the long-lived cluster's, the GPU pods fit the teacher's
tensor-parallel servers, images and Ray versions agree with the Dockerfiles, and every entrypoint is a
rollwright command with flags it has.
"""

from __future__ import annotations

import functools
import re
import shlex
from pathlib import Path
from typing import Any

import pytest
import yaml

from rollwright.config import load_config
from tests.deploy.kube_schema import ROOT, errors

Loader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)  # libyaml's parser where there is one: 10x faster

KUBERAY = ROOT / "deploy" / "kuberay"
MANIFESTS = sorted(KUBERAY.glob("*.yaml"))
IMAGE_ROOT = "/opt/rollwright"  # the checkout inside the images (Dockerfile's WORKDIR)


def load(name: str) -> dict:
    return yaml.load((KUBERAY / name).read_text(), Loader=Loader)


def cluster_spec(m: dict) -> dict:
    return m["spec"]["rayClusterSpec"] if m["kind"] == "RayJob" else m["spec"]


def containers(spec: dict) -> list[dict]:
    groups = [spec["headGroupSpec"], *spec.get("workerGroupSpecs", [])]
    return [c for g in groups for c in g["template"]["spec"]["containers"]]


def test_there_are_manifests_for_a_cluster_a_collect_and_a_training_job():
    assert {p.name for p in MANIFESTS} >= {"raycluster-collect.yaml", "rayjob-collect.yaml", "rayjob-train.yaml"}


@pytest.mark.parametrize("path", MANIFESTS, ids=lambda p: p.name)
def test_each_manifest_validates_against_its_crd(path):
    m = yaml.load(path.read_text(), Loader=Loader)
    assert m["apiVersion"] == "ray.io/v1"
    assert errors(m) == []
    assert re.fullmatch(r"[a-z0-9]([-a-z0-9]*[a-z0-9])?", m["metadata"]["name"]) and len(m["metadata"]["name"]) <= 40


def test_the_check_refuses_what_the_api_server_would():
    m = load("raycluster-collect.yaml")
    browsers = m["spec"]["workerGroupSpecs"][0]
    browsers["minReplica"] = browsers.pop("minReplicas")            # a misspelt key
    m["spec"]["workerGroupSpecs"][1]["replicas"] = "two"             # a wrong type
    del m["spec"]["headGroupSpec"]["template"]["spec"]["containers"]  # a required field
    found = errors(m)
    assert any("'minReplica' was unexpected" in e for e in found)
    assert any(e.startswith("spec.workerGroupSpecs.1.replicas") for e in found)
    assert any("'containers' is a required property" in e for e in found)


def test_the_collect_job_brings_up_the_long_lived_clusters_spec():
    assert load("rayjob-collect.yaml")["spec"]["rayClusterSpec"] == load("raycluster-collect.yaml")["spec"]


def test_browsers_autoscale_and_gpu_pods_fit_the_teachers_servers():
    spec = load("raycluster-collect.yaml")["spec"]
    assert spec["enableInTreeAutoscaling"] is True
    groups = {g["groupName"]: g for g in spec["workerGroupSpecs"]}
    browsers, gpus = groups["browsers"], groups["gpus"]
    assert 1 <= browsers["minReplicas"] < browsers["maxReplicas"]
    assert spec["headGroupSpec"]["rayStartParams"]["num-cpus"] == "0"  # no browser pool on the head
    (worker,) = gpus["template"]["spec"]["containers"]
    per_pod = int(worker["resources"]["limits"]["nvidia.com/gpu"])
    assert int(gpus["rayStartParams"]["num-gpus"]) == per_pod
    from policies.specs import parse_teacher_spec

    teacher = parse_teacher_spec(load_config(ROOT / "deploy" / "collect.yaml").teacher)
    tp = teacher.tensor_parallel_size
    assert per_pod % tp == 0, "a server's bundle is one node's GPUs: the pod must hold whole servers"
    assert gpus["maxReplicas"] * (per_pod // tp) >= teacher.replicas, "the autoscaler cannot place every server"


def test_images_and_ray_versions_agree_with_the_dockerfiles():
    ray_versions = {re.search(r"ARG RAY_VERSION=(\S+)", (ROOT / f).read_text())[1] for f in ("Dockerfile", "Dockerfile.gpu")}
    assert len(ray_versions) == 1
    for path in MANIFESTS:
        spec = cluster_spec(yaml.load(path.read_text(), Loader=Loader))
        assert {spec["rayVersion"]} == ray_versions, path.name
        for c in containers(spec):
            wants_gpu = "nvidia.com/gpu" in c.get("resources", {}).get("limits", {})
            assert c["image"].endswith("-gpu") or not wants_gpu, f"{path.name}: {c['name']} needs the GPU image"


def entrypoint(name: str) -> list[str]:
    return shlex.split(load(name)["spec"]["entrypoint"])


@functools.cache
def cli() -> Any:
    import typer

    from rollwright.cli import app

    return typer.main.get_command(app)


def command_options(command: str) -> set[str]:
    cmd = cli().commands[command]
    return {opt for p in cmd.params for opt in p.opts if opt.startswith("--")}


def flags(args: list[str]) -> dict[str, str]:
    out, i = {}, 0
    while i < len(args):
        if args[i].startswith("--"):
            out[args[i]] = args[i + 1] if i + 1 < len(args) and not args[i + 1].startswith("--") else ""
        i += 1
    return out


def test_the_collect_entrypoint_is_the_laptop_command_with_the_repositorys_config():
    args = entrypoint("rayjob-collect.yaml")
    assert args[:2] == ["rollwright", "collect"]
    given = flags(args[2:])
    assert set(given) <= command_options("collect")
    config = given["--config"]
    assert config.startswith(IMAGE_ROOT + "/")
    cfg = load_config(ROOT / config.removeprefix(IMAGE_ROOT + "/"), {})
    assert cfg.policy == "llm" and cfg.llm_host == "node" and "://" in cfg.out  # object storage every pod reaches
    # no --sites: the collect starts a sites host on each browser pod, beside its pools (actors.placement),
    # so no pod serves pages to another and no pod runs a sites container
    assert "--sites" not in given and cfg.sites is None
    for name in ("rayjob-collect.yaml", "raycluster-collect.yaml"):
        spec = load(name)["spec"]
        spec = spec.get("rayClusterSpec", spec)
        assert not [c for c in containers(spec) if "sites" in c["name"] or "sites" in " ".join(c.get("command", []))]
        assert not [p for c in containers(spec) for p in c.get("ports", []) if p["containerPort"] == 8700]


def test_the_training_entrypoint_is_rollwright_train_with_flags_it_has():
    args = entrypoint("rayjob-train.yaml")
    assert args[:2] == ["rollwright", "train"]
    given = flags(args[3:])
    assert set(given) <= command_options("train")
    spec = load("rayjob-train.yaml")["spec"]["rayClusterSpec"]
    (gpus,) = spec["workerGroupSpecs"]
    per_pod = int(gpus["rayStartParams"]["num-gpus"])
    assert int(given["--workers"]) * float(given["--gpus-per-worker"]) <= per_pod * gpus["maxReplicas"]
    mounts = {m["mountPath"] for c in containers(spec) for m in c.get("volumeMounts", [])}
    assert Path(given["--base-model"]).parts[1] in {Path(m).parts[1] for m in mounts}
    assert Path(given["--out"]).parts[1] in {Path(m).parts[1] for m in mounts}
