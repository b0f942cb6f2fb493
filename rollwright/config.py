"""Run configuration: one pydantic model per stage, mirroring the YAML file.

Why pydantic: a config comes from flags, from a YAML file, or from both (flags
win), and a wrong value must fail before any actor starts, with a message that
names the key (`collect.concurrency: must be >= 1`), not a traceback from deep
in Ray. Environment variables are read here only (`settings()`), never at
import time elsewhere.

    cfg = load_config("run.yaml", overrides={"out": "runs/x"})   # -> CollectConfig
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator

from rollwright.cli_lists import split_list


class ConfigError(ValueError):
    """A config file or flag is wrong; the message names the key and says why."""


class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=False)


class FaultConfig(_Model):
    step_timeout_s: float = Field(60.0, gt=0, description="deadline for one observe or act, and one policy call")
    action_timeout_s: float = Field(3.0, gt=0, description="how long one click, hover or type waits for its element "
                                                          "to be visible, stable and enabled (raise it on a loaded "
                                                          "machine, where pages render late)")
    episode_timeout_s: float = Field(900.0, gt=0, description="deadline for a whole episode")
    max_attempts: int = Field(3, ge=1, description="browser crashes retried (attempt + 1) before status 'error'")
    actor_retries: int = Field(3, ge=0, description="times an episode is resubmitted after its actor died")
    actor_restarts: int = Field(5, ge=0, description="max_restarts of a browser-pool actor")
    blocked_after: int = Field(3, ge=1, description="consecutive bot-check observations that end an episode as blocked")
    recycle_after: int = Field(100, ge=0, description="restart a pool's Chromium after this many episodes (0: never); "
                                                     "a long-lived browser grows with every context it has held")


class PolitenessConfig(_Model):
    """How hard a run may press on one host (docs/guides/politeness.md says why each default).

    Off by default: on the offline web every host is ours and limits would only slow the benchmarks;
    a live run turns it on (`politeness.enabled: true`). The limits hold run-wide, over every pool."""

    enabled: bool = Field(False, description="apply the limits below (off: the offline web; a live run turns it on)")
    max_concurrent: int = Field(2, ge=1, description="page loads of one host in flight at once, over the whole run")
    min_interval_s: float = Field(1.0, ge=0, description="seconds between the starts of two page loads of one host")
    user_agent_suffix: str = Field("rollwright/{version}", description="appended to Chromium's user agent so a "
                                   "site can tell our traffic apart ({version}: rollwright's); add a contact, e.g. "
                                   "'rollwright/{version} (+mailto:you@example.org)'; empty: none")
    backoff_base_s: float = Field(5.0, gt=0, description="first pause of a host after a 429 or 5xx without "
                                                         "Retry-After; doubles with each one in a row")
    backoff_max_s: float = Field(300.0, gt=0, description="longest pause of a host after 429/5xx without "
                                                         "Retry-After, or after bot checks (a Retry-After is "
                                                         "honoured in full)")
    challenge_backoff_s: float = Field(60.0, ge=0, description="pause of a host after an episode it blocked with a "
                                                               "bot check; doubles with each one")
    budget: int = Field(2000, ge=1, description="page loads per host per run (finite by design); past it a load is "
                                               "refused and the agent reads why")

    def user_agent(self) -> str:
        """The suffix with {version} filled in."""
        from importlib.metadata import PackageNotFoundError, version

        try:
            v = version("rollwright")
        except PackageNotFoundError:
            v = "dev"
        return self.user_agent_suffix.replace("{version}", v).strip()


class WebVoyagerJudgeConfig(_Model):
    """The webvoyager judge (judge.webvoyager): WebVoyager's success protocol over the last k screenshots."""

    k: int = Field(15, ge=1, description="screenshots it sees: the last k of each trajectory (15 in WebVoyager's "
                                         "evaluation)")
    answers: str | None = Field(None, description="reference answers: WebVoyager's reference_answer.json or "
                                                 "{task_id: answer} (tasks/data ships the tasks only)")


class WindowConfig(_Model):
    """Bounds of every stage, so memory stays flat however many tasks a run has."""

    judge_window: int = Field(32, ge=1, description="trajectories waiting for judges and the curator")
    sink_window: int = Field(64, ge=1, description="trajectories handed to the sink but not yet committed")
    sink_batch_rows: int = Field(32, ge=1, description="trajectories per committed shard")
    sink_batch_mb: float = Field(64.0, gt=0, description="flush the sink earlier when its rows exceed this")
    sink_flush_s: float = Field(10.0, gt=0, description="flush at least this often")


class RayConfig(_Model):
    """The Ray a command starts itself (joining a cluster, its own `ray start` settings hold instead)."""

    spill_dir: str | None = Field(None, description="where Ray spills objects when its object store is full: a "
                                  "local directory or s3://BUCKET/PATH (rollwright.spill); default: Ray's session "
                                  "folder, or $ROLLWRIGHT_RAY_SPILL")
    object_store_mb: int = Field(400, ge=75, description="object store size of a Ray started here, in MiB")


class CollectConfig(_Model):
    tasks: str = Field(..., description="task set: bookingarena-local, generated:N:SEED, or a task file")
    policy: str = Field("scripted", description="scripted | llm | student | module:factory")
    policy_options: dict[str, Any] = Field(default_factory=dict, description="keyword arguments for the policy")
    teacher: str | None = Field(None, description="LLM spec: URL[,URL...], vllm:MODEL or hf:PATH (policy llm)")
    model: str | None = Field(None, description="model name sent to the server (default: the server's first)")
    llm_host: str = Field("auto", description="address started LLM servers bind to: auto (127.0.0.1 on one node, "
                                             "the node's routable address on several), node, or an address")
    student_base: str | None = Field(None, description="base model directory (policy student)")
    student_adapter: str | None = Field(None, description="LoRA adapter directory (policy student)")
    episodes_per_task: int = Field(1, ge=1, description="episodes per task, seeds 0..K-1")
    seed: int = Field(0, ge=0, description="first seed")
    max_steps: int = Field(30, ge=1, description="steps per episode")
    screenshots: Literal["none", "final", "all"] = Field("none", description="screenshots kept on steps")
    concurrency: int = Field(4, ge=1, description="episodes in flight, over all browser pools")
    per_pool: int = Field(8, ge=1, description="episodes one Chromium runs at once")
    pools: int | None = Field(None, ge=1, description="browser pools (default: ceil(concurrency / per_pool))")
    address: str | None = Field(None, description="Ray address (default: a local Ray)")
    sites: str | None = Field(None, description="address of running offline sites (default: start them)")
    sites_seed: int = Field(0, description="inventory seed of the offline sites collect starts")
    bot_rate: float = Field(0.0, ge=0, le=1, description="bot-check rate of the sites collect starts")
    slow_rate: float = Field(0.0, ge=0, le=1, description="slow-response rate of the sites collect starts")
    today: str | None = Field(None, description="ISO date the sites and tasks treat as today")
    judges: list[str] = Field(default_factory=list, description="streaming judges: rule, oracle, llm, vlm")
    judge_llm: str | None = Field(None, description="where the llm/vlm judges' model runs: teacher (its servers), "
                                                 "URL[,URL...][;model=NAME], vllm:MODEL[;tp=N][;replicas=N] or hf:PATH")
    curate: bool = Field(False, description="curate examples as trajectories are judged")
    agree: list[str] = Field(default_factory=list, description="judges that must agree for an example")
    dataset: Literal["partial", "success", "all"] = Field("partial", description="which examples to keep")
    limit: int | None = Field(None, ge=1, description="only the first N tasks")
    out: str = Field(..., description="run folder: a local path or a pyarrow URI (s3://, gs://)")
    resume: bool = Field(False, description="skip episodes already committed in OUT")
    progress: Literal["auto", "bar", "lines", "off"] = Field("auto", description="live bar on a terminal, lines otherwise")
    faults: FaultConfig = Field(default_factory=FaultConfig)
    windows: WindowConfig = Field(default_factory=WindowConfig)
    ray: RayConfig = Field(default_factory=RayConfig)
    politeness: PolitenessConfig = Field(default_factory=PolitenessConfig)
    live: bool = Field(False, description="start URLs on the open web (actors.live): no oracle, Chromium through a "
                                          "SafeProxy per pool, politeness on, judges compared with each other")
    live_resolve: dict[str, str] = Field(default_factory=dict, description="FOR TESTS AND PRIVATE MIRRORS ONLY: "
                                         "{public name: 'IP[:PORT]' or 'offline'} resolves those names there in "
                                         "the proxy (a private address only on the port given; 'offline': the "
                                         "offline sites this run starts); other names resolve as usual")
    live_allow: list[str] = Field(default_factory=list, description="host patterns a live run may load besides the "
                                                                    "tasks' own domains (e.g. a site's CDN)")
    webvoyager_judge: WebVoyagerJudgeConfig = Field(default_factory=WebVoyagerJudgeConfig)

    @field_validator("live_resolve", mode="before")
    @classmethod
    def _pairs(cls, v: Any) -> Any:
        if isinstance(v, (str, list, tuple)):  # the flag's form: NAME=ADDR[,NAME=ADDR...], maybe repeated
            out = {}
            for item in split_list(v):
                name, sep, addr = item.partition("=")
                if not sep or not name.strip() or not addr.strip():
                    raise ValueError(f"write NAME=IP[:PORT] (or NAME=offline), not {item!r}")
                out[name.strip()] = addr.strip()
            return out
        return v

    @field_validator("judges", "agree", "live_allow", mode="before")
    @classmethod
    def _split(cls, v: Any) -> Any:
        # a flag repeated, a comma string, or a YAML list: one list of names, first of each kept
        if isinstance(v, str) or (isinstance(v, (list, tuple)) and all(isinstance(x, str) for x in v)):
            return split_list(v)
        return v

    @field_validator("judges")
    @classmethod
    def _known_judges(cls, v: list[str]) -> list[str]:
        bad = [j for j in v if j.split("@")[0] not in {"rule", "oracle", "llm", "vlm", "webvoyager"}]
        if bad:
            raise ValueError(f"unknown judge {bad[0]!r} (rule, oracle, llm, vlm, webvoyager)")
        return v

    def n_pools(self) -> int:
        return self.pools or max(1, -(-self.concurrency // self.per_pool))


def _format(err: ValidationError, section: str) -> str:
    e = err.errors()[0]
    key = ".".join(str(p) for p in (section, *e["loc"]) if p != "")
    msg = e["msg"].removeprefix("Value error, ")
    if e["type"] == "extra_forbidden":
        msg = "unknown key"
    elif e["type"] == "missing":
        msg = "required"
    return f"{key}: {msg}"


def load_config(path: str | os.PathLike | None = None, overrides: dict[str, Any] | None = None,
                section: str = "collect") -> CollectConfig:
    """Read YAML (top level, or under `collect:`), apply non-None overrides, validate."""
    data: dict[str, Any] = {}
    if path:
        import yaml

        p = Path(path)
        if not p.is_file():
            raise ConfigError(f"config file not found: {p}")
        try:
            raw = yaml.safe_load(p.read_text()) or {}
        except yaml.YAMLError as e:
            raise ConfigError(f"{p}: not valid YAML ({str(e).splitlines()[0]})") from None
        if not isinstance(raw, dict):
            raise ConfigError(f"{p}: expected a mapping at the top level")
        data = dict(raw.get(section, raw))
    for k, v in (overrides or {}).items():
        if v is not None:
            data[k] = v
    try:
        return CollectConfig.model_validate(data)
    except ValidationError as e:
        raise ConfigError(_format(e, section)) from None


def settings() -> dict[str, str]:
    """The environment variables rollwright reads, in one place."""
    return {
        "chromium": os.environ.get("ROLLWRIGHT_CHROMIUM", "/usr/bin/chromium"),
        # headless browsers launch this when it exists (webenv.find_chromium); set empty: the one above
        "headless_shell": os.environ.get("ROLLWRIGHT_HEADLESS_SHELL", "/usr/lib/chromium/chromium-headless-shell"),
        "ray_tmp": os.environ.get("ROLLWRIGHT_RAY_TMP", ""),
        "quiet": os.environ.get("ROLLWRIGHT_RAY_VERBOSE", "") == "",
        "ray_spill": os.environ.get("ROLLWRIGHT_RAY_SPILL", ""),
        # object storage (rollwright.objstore): the AWS SDKs' own variable names, so one setting serves
        # pyarrow (run folders), boto3 (Ray's spilling to s3://) and the aws command alike
        "s3_endpoint": os.environ.get("AWS_ENDPOINT_URL_S3") or os.environ.get("AWS_ENDPOINT_URL", ""),
        "s3_region": os.environ.get("AWS_REGION") or os.environ.get("AWS_DEFAULT_REGION", ""),
        "s3_access_key": os.environ.get("AWS_ACCESS_KEY_ID", ""),
        "s3_secret_key": os.environ.get("AWS_SECRET_ACCESS_KEY", ""),
        "s3_session_token": os.environ.get("AWS_SESSION_TOKEN", ""),
    }
