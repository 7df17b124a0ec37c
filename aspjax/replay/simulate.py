"""Re-simulating one trial of a sweep, step by step, with the numbers of its trials.csv row.

A trial's rounding depends on the block it ran in (docs/metrics.md), so the trial is
re-run together with the rest of its block, exactly as the sweep ran it, and only its own
per-step record is kept.
"""

from __future__ import annotations

import dataclasses
import pathlib

import jax
import jax.numpy as jnp
import numpy as np

from aspjax import compile_cache, numerics
from aspjax.config import ConfigError
from aspjax.metrics import degree_of_association
from aspjax.sweep.builder import build_program
from aspjax.columns import pose_label
from aspjax.sweep.config import SweepConfig, load_config
from aspjax.sweep.identity import trial_identities
from aspjax.trial import measured_step


@dataclasses.dataclass(frozen=True)
class TrialReplay:
    """One trial's per-step record (arrays of (steps, ...)), after each control step."""

    config: SweepConfig
    index: int  # row in trials.csv
    start_pose: np.ndarray  # (3,)
    pose: np.ndarray  # (steps, 3)
    touch: np.ndarray  # (steps, 5) bumpers u1..u5 read at the step
    conditioned: np.ndarray  # (steps, q) the conditioned inputs c (the stimulus's: aspjax.stimulus)
    collisions: np.ndarray  # (steps,) collisions so far
    path_length: np.ndarray  # (steps,) metres so far
    association: np.ndarray  # (steps,) degree of association
    env: object  # the world the trial ran in (aspjax.sim.Env, padded as in the sweep)

    @property
    def arena(self):
        return self.env.arena


def load_sweep(folder: str | pathlib.Path) -> SweepConfig:
    """The config a sweep folder was run with (its resolved.yaml)."""
    path = pathlib.Path(folder) / "resolved.yaml"
    if not path.is_file():
        raise ConfigError(f"{folder}: no resolved.yaml here (not an aspjax-sweep output folder)")
    config = load_config(path, on_note=lambda message: None)  # an old-form resolved.yaml replays as it ran
    if config.variants is not None:
        raise ConfigError(f"{folder} holds a study (a variants: section); replay runs the trials of one sweep (run a variant as its own config)")
    return config


def recorded_row(folder: str | pathlib.Path, index: int) -> dict[str, str] | None:
    """Row ``index`` of the sweep's trials.csv (None if the file or the row is missing)."""
    import csv

    path = pathlib.Path(folder) / "trials.csv"
    if not path.is_file():
        return None
    with path.open(newline="") as f:
        for row in csv.DictReader(f):
            if row.get("trial") == str(index):
                return row
    return None


def find_trial(config: SweepConfig, start: int, rate: float, seed: int) -> int:
    """The trials.csv row of (start pose, rate, seed); ConfigError naming what exists."""
    ids = trial_identities(config)
    hit = np.flatnonzero((ids.pose_number == start) & np.isclose(ids.rate, rate) & (ids.seed == seed))
    if len(hit) != 1:
        raise ConfigError(f"no trial start {pose_label(start)}, rate {rate:g}, seed {seed} in this sweep: start poses {[pose_label(p) for p in config.pose_numbers]}, "
                          f"rates {[float(r) for r in config.rates]}, seeds 0..{config.seeds - 1}")
    return int(hit[0])


def replay_trial(config: SweepConfig, index: int) -> TrialReplay:
    """Re-run trial ``index`` of ``config`` with its block and return its per-step record.
    Traced once per program as the sweep's chunks are (:func:`aspjax.compile_cache.compile_traced`):
    with a cache on, a later replay of any trial of the sweep reads the stored trace."""
    from aspjax.sweep.processes import TrialLayout, trial_sharding
    from aspjax.sweep.program import blockwise, program_description

    program = build_program([config])  # as the sweep builds it: world and network are per-trial data
    trial, env = program.trial, program.built[0].env
    ids = trial_identities(config)
    block = config.trials_per_block
    sharding = trial_sharding(1)
    order = TrialLayout(sharding, len(ids), block).order
    rows = order[(index // block) * block:(index // block + 1) * block]  # the trial's block, padding included
    keys = jnp.asarray(ids.key_data(config.base_seed)[rows])
    rates = jnp.asarray(ids.rate[rows])
    starts = program.trial_starts(config, ids)
    poses = jnp.asarray(starts[rows])
    params = jax.tree_util.tree_map(jnp.asarray, program.trial_params(ids.variant[rows]))  # passed as data, as in the sweep

    def run_one(pose, rate, raw_key, p):
        key = jax.random.wrap_key_data(raw_key)

        def one_step(c, _):
            c, record = measured_step(trial, c, rate, key, p)
            metrics = c[1]
            out = (record.pose, record.touch, record.conditioned, metrics.collisions, metrics.path_length,
                   degree_of_association(record.weights, p.w_init, p.w_target))
            return c, out

        carry = (trial.init(pose, rate, p), trial.init_metrics(pose))
        return jax.lax.scan(one_step, carry, None, length=config.total_steps)[1]

    description = {**program_description(program, [config]), "steps": config.total_steps}
    run = compile_cache.compile_traced(blockwise(jax.vmap(run_one), block, sharding), (poses, rates, keys, params), name="replay",
                                       description=description, compiler_options=numerics.COMPILER_OPTIONS)[0]
    out = jax.tree_util.tree_map(lambda x: np.asarray(x)[index % block], run(poses, rates, keys, params))
    return TrialReplay(config, index, starts[index].astype(np.float64), *out, env=env)
