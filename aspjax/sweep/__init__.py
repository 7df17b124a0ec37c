"""Batched conditioning experiments: ``run(config) -> Results``; the CLI is ``aspjax-sweep``.

Modules: ``config`` (the schema), ``rollout`` (the batched run), ``checkpoints``,
``processes`` (devices, hosts), ``tables``, ``claims``, ``figures``, ``report`` (all outputs).
"""

from aspjax.sweep.config import ConfigError, SweepConfig, dump_config, from_dict, load_config
from aspjax.sweep.report import write_outputs
from aspjax.sweep.rollout import Results, run, trial_identities, trial_key

__all__ = ["ConfigError", "Results", "SweepConfig", "dump_config", "from_dict", "load_config", "run", "trial_identities", "trial_key", "write_outputs"]
