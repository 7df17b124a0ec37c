"""Batched conditioning experiments: ``run(config) -> Results``; the CLI is ``aspjax-sweep``."""

from aspjax.sweep.config import ConfigError, SweepConfig, dump_config, from_dict, load_config
from aspjax.sweep.engine import Results, run, trial_identities, trial_key
from aspjax.sweep.report import write_outputs

__all__ = ["ConfigError", "Results", "SweepConfig", "dump_config", "from_dict", "load_config", "run", "trial_identities", "trial_key", "write_outputs"]
