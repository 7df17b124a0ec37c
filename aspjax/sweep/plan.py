"""The plan of a run: its variants grouped into compiled programs and built once
(:func:`planned_programs`), where each program keeps its checkpoint and traces
(:func:`program_folder`), what its checkpoint must match (:func:`program_fingerprint`),
and the memory the run will need at its peak (:func:`memory_plan`)."""

from __future__ import annotations

import hashlib
import pathlib
from typing import NamedTuple

import jax
import jax.numpy as jnp

from aspjax.sweep.config import SweepConfig, variant_configs
from aspjax.sweep.processes import padded_trials
from aspjax.rollout import trace_sample
from aspjax.sweep.program import WAVE_TRIALS, Program, build_program, programs_of, trace_records, wave_blocks
from aspjax.trial import blank_record


def program_fingerprint(configs: list[SweepConfig]) -> str:
    """What a program's checkpoint must match: its one config's fingerprint, or a hash of
    its variants' (a checkpoint of other variants is never resumed)."""
    if len(configs) == 1:
        return configs[0].fingerprint()
    return hashlib.sha256(" ".join(c.fingerprint() for c in configs).encode()).hexdigest()


def program_folder(out_dir, k: int, n_programs: int) -> pathlib.Path | None:
    """Where program ``k`` of ``n_programs`` keeps its checkpoint and traces: the output
    folder itself for a run of one program, else ``programs/<k>/`` in it."""
    if out_dir is None:
        return None
    return pathlib.Path(out_dir) if n_programs == 1 else pathlib.Path(out_dir) / "programs" / str(k)


class Plan(NamedTuple):
    """A run's variants (names and configs, in the run's order) and its compiled programs,
    each built once (:func:`planned_programs`)."""

    names: list[str]
    configs: list[SweepConfig]
    programs: list[Program]


def planned_programs(config: SweepConfig) -> Plan:
    """The run's :class:`Plan`: variant names, configs and built programs (:func:`build_program`), in the
    run's order. Built anew on every call: a program holds the worlds and networks as they
    are now (a network file rewritten between two runs of one process is read again)."""
    named = variant_configs(config)
    names, configs = [n for n, _ in named], [c for _, c in named]
    programs = [build_program([configs[i] for i in members], tuple(members)) for members in programs_of(configs)]
    return Plan(names, configs, programs)


def memory_plan(config: SweepConfig, n_devices: int, wave_trials: int = WAVE_TRIALS, planned: Plan | None = None) -> int:
    """Bytes a run of ``config`` is expected to need at its peak, from the programs and waves
    it will run: for each program, the shapes of one trial's state and trace sample
    (``jax.eval_shape`` and :func:`aspjax.trial.blank_record`: no step is traced or run) and
    its trial counts give a fixed base for JAX and the compiled program, the wave's state
    (on the devices and its checkpoint copy) and traces (as gathered, concatenated and
    saved); the largest program counts, plus every trial's trials.csv row and the rows of
    one rate that a figure reads back. ``planned``: :func:`planned_programs` of ``config``,
    when built already. Calibrated in benchmarks/sweep_memory.py."""
    _, configs, programs = planned or planned_programs(config)
    nbytes = lambda tree: sum(x.size * x.dtype.itemsize for x in jax.tree_util.tree_leaves(tree))
    base, waves, read_back = 1 << 30, [], []
    for program in programs:
        first = configs[program.members[0]]
        trial = program.trial
        params = jax.tree_util.tree_map(lambda x: x[0], program.params)
        carry = jax.eval_shape(lambda p: (trial.init(p, jnp.float32(0.0), params), trial.init_metrics(p)), jnp.zeros(3, jnp.float32))
        sample = jax.eval_shape(lambda c: trace_sample(params, blank_record(c[0]), c[1], trial.stimulus), carry)
        n, block = first.n_trials * len(program.members), first.trials_per_block
        wave = wave_blocks(n, block, wave_trials) * block
        wave_padded = padded_trials(min(n, wave), n_devices, block)
        trace_row = trace_records(first) * nbytes(sample)
        waves.append(wave_padded * (3 * nbytes(carry) + nbytes(params) + 3 * trace_row))
        read_back.append(-(-first.n_trials // len(first.rates)) * trace_row)
    n_all = config.n_trials * len(configs)
    return int(base + max(waves) + n_all * 400 + max(read_back))
