"""Batched conditioning experiments: ``run(config) -> Results`` (a plain sweep is a study of
one variant); the CLI is ``aspjax-sweep``.

What a user builds on: :func:`build` (a config -> its world, network, bound trial and start
poses), :func:`run`, :class:`Results`, :func:`write_outputs`, the config schema
(:class:`SweepConfig`, :func:`load_config`). Modules by job: ``config`` (the schema),
``identity`` (trial identities and keys), ``builder`` (the one builder), ``program`` (a
compiled program's variants, its chunks and waves), ``plan`` (programs, their folders, the
memory plan), ``driver`` (the run over programs, waves and chunks), ``results``,
``checkpoints``, ``processes`` (devices, hosts), ``lock`` (an output folder's lock). The
compiled functions are :mod:`aspjax.rollout`'s; the tables, claims, figures and report
files are :mod:`aspjax.reports` (no JAX), and ``write_outputs`` is re-exported here.

The names are imported on first use, so that importing one submodule (``aspjax.sweep.lock``,
say) loads neither JAX nor the rest.
"""

import importlib

#: name -> the module that defines it
_WHERE = {"Built": "builder", "build": "builder", "Program": "program", "build_program": "program", "ConfigError": "config",
          "SweepConfig": "config", "dump_config": "config", "from_dict": "config", "load_config": "config", "variant_configs": "config",
          "run": "driver", "memory_plan": "plan", "Results": "results", "trial_identities": "identity", "trial_key": "identity"}

__all__ = sorted([*_WHERE, "write_outputs"])


def __getattr__(name):
    if name == "write_outputs":
        from aspjax.reports.report import write_outputs

        return write_outputs
    if name in _WHERE:
        return getattr(importlib.import_module(f"aspjax.sweep.{_WHERE[name]}"), name)
    raise AttributeError(f"module 'aspjax.sweep' has no attribute {name!r}")


def __dir__():
    return __all__
