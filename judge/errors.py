"""What can go wrong while judging or curating, as one small tree.

    JudgeError                  anything the judge package raises on purpose
    ├── AnswerUnparseable       an LLM/VLM reply holds no usable JSON verdict (retried, then recorded as `unjudged`)
    ├── JudgeUnavailable        the judge's LLM server failed after its retries (recorded as `unjudged`)
    ├── MissingInput            the judge needs an input the step lacks (screenshot, oracle state, constraints)
    ├── ExtractionFailed        constraint extraction gave nothing usable after its retries
    └── BadJudgeConfig          an unknown judge name, an inputs spec that cannot be parsed, a missing LLM URL

Judges never turn a failure into a silent 0 or 1: `judge.base.unjudged` builds
the Verdict that records the error, and CSR/SR arithmetic skips it.
"""

from __future__ import annotations


class JudgeError(Exception):
    """Base of every error this package raises on purpose."""


class AnswerUnparseable(JudgeError):
    """No verdict could be read from the reply; the message quotes where parsing stopped."""


class JudgeUnavailable(JudgeError):
    """The LLM behind a judge did not answer usefully."""


class MissingInput(JudgeError):
    """A step or task lacks what this judge reads."""


class ExtractionFailed(JudgeError):
    """The extraction LLM gave no usable constraints."""


class BadJudgeConfig(JudgeError, ValueError):
    """A judge name, inputs spec or option that cannot be used."""
