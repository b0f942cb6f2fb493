"""Small serialisable records the driver hands to actors and gets back.

Why separate: they cross process boundaries (driver -> Ray actor) on every
episode, so they stay plain pydantic models with no handles inside; the big
record (the Trajectory, screenshots and all) never travels through the driver.
"""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, Field

from rollwright.schema import Task


class PolicySpec(BaseModel):
    """Enough to build a policy inside a browser actor (see actors.policy_factory)."""

    kind: str = Field("scripted", description="scripted | llm | student | module:factory")
    urls: list[str] = Field(default_factory=list, description="OpenAI-compatible base URLs")
    model: str | None = None
    base_model: str | None = None
    adapter: str | None = None
    options: dict = Field(default_factory=dict)


class PoolSpec(BaseModel):
    """How one browser-pool actor runs its episodes."""

    policy: PolicySpec
    host_map: dict[str, str] = Field(default_factory=dict)
    hosts: list[str] = Field(default_factory=list, description="allowed hosts (offline web); empty: any public")
    oracle_url: str | None = None
    max_steps: int = 30
    screenshots: Literal["none", "final", "all"] = "none"
    step_timeout_s: float = 60.0
    episode_timeout_s: float = 900.0
    max_attempts: int = 3
    blocked_after: int = 3
    recycle_after: int = 100
    chromium: str = "/usr/bin/chromium"


class EpisodeSpec(BaseModel):
    task: Task
    seed: int = 0
    attempt: int = 0


class EpisodeSummary(BaseModel):
    """What the driver sees of a finished episode (the Trajectory stays in the object store)."""

    traj_id: str
    task_id: str
    site: str
    seed: int
    attempt: int
    status: str
    end_reason: str = ""
    steps: int = 0
    crashes: int = 0
    wall_s: float = 0.0
    error: str | None = None
    node: str = ""
