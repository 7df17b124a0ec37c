"""Batched conditioning experiments: ``run(config) -> Results`` (a plain sweep is a study of
one variant); the CLI is ``aspjax-sweep``.

What a user builds on: :func:`build` (a config -> its world, network, bound trial and start
poses), :func:`run`, :class:`Results`, :func:`write_outputs`, the config schema
(:class:`SweepConfig`, :func:`load_config`). Modules by job: ``config`` (the schema),
``identity`` (trial identities and keys), ``builder`` (the one builder), ``program`` (the
blocked chunk program), ``plan`` (programs, their folders, the memory plan), ``driver``
(the run over programs, waves and chunks), ``results``, ``checkpoints``, ``processes``
(devices, hosts), ``reload`` (a finished run read back from its folder). The tables,
claims, figures and report files are :mod:`aspjax.reports` (no JAX); ``write_outputs`` is
re-exported here.
"""

from aspjax.sweep.builder import Built, build
from aspjax.sweep.program import Program, build_program
from aspjax.sweep.config import ConfigError, SweepConfig, dump_config, from_dict, load_config, variant_configs
from aspjax.sweep.driver import run
from aspjax.sweep.plan import memory_plan
from aspjax.sweep.results import Results
from aspjax.sweep.identity import trial_identities, trial_key
from aspjax.reports.report import write_outputs

__all__ = ["Built", "ConfigError", "Program", "Results", "SweepConfig", "build", "build_program", "dump_config", "from_dict",
           "load_config", "memory_plan", "run", "trial_identities", "trial_key", "variant_configs", "write_outputs"]
