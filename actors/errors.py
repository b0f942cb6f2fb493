"""Errors of the pipeline layer.

    PipelineError
    ├── StepTimeout        one observe / act / policy call ran past its deadline
    ├── EpisodeTimeout     a whole episode ran past its deadline
    ├── EpisodeBlocked     a bot-check page the agent did not get past
    ├── PolicyNotAvailable the named policy's package has not landed or is misconfigured
    ├── RunExists          OUT already holds trajectories and --resume was not given
    └── ServerFailed       an LLM server process would not come up healthy

Episode-level errors are caught at the episode boundary (actors.episode) and
recorded on the trajectory as status `error` / `blocked` with the reason; the
rest reach the CLI, which prints one line.
"""

from __future__ import annotations


class PipelineError(Exception):
    """Base of the pipeline's errors."""


class StepTimeout(PipelineError):
    pass


class EpisodeTimeout(PipelineError):
    pass


class EpisodeBlocked(PipelineError):
    pass


class PolicyNotAvailable(PipelineError):
    pass


class RunExists(PipelineError):
    pass


class ServerFailed(PipelineError):
    pass
