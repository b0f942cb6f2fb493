"""What can go wrong in `train/`, as a small tree the CLI turns into one clear line.

    TrainError
    ├── ConfigError        a setting that cannot work (batch not divisible, bad dataset name, ...)
    ├── BaseModelError     the base model path is missing or is not a loadable causal LM
    ├── NoExamples         the run has no example rows (for the chosen data set)
    ├── ExampleTooLong     an example whose target alone (plus the fixed prompt) exceeds max_len;
    │                      the data pipeline drops and counts these, it never cuts a target
    └── AdapterError       an adapter folder that cannot be loaded or merged
"""

from __future__ import annotations


class TrainError(Exception):
    """Base of every error `train/` raises on purpose."""


class ConfigError(TrainError):
    pass


class BaseModelError(TrainError):
    pass


class NoExamples(TrainError):
    pass


class ExampleTooLong(TrainError):
    pass


class AdapterError(TrainError):
    pass
