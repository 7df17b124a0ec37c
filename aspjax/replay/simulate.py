"""Re-simulating one trial of a sweep, step by step, with the numbers of its trials.csv row:
the trial's block runs through the sweep's own program factory (:mod:`aspjax.rollout`) with
a record every step, and only the trial's own record is kept.
"""

from __future__ import annotations

import dataclasses
import pathlib

import jax
import numpy as np

from aspjax.columns import pose_label
from aspjax.decoding import ConfigError
from aspjax.metrics import Metrics, degree_of_association
from aspjax.rollout import CompiledProgram, single_device
from aspjax.sweep.config import SweepConfig, load_config
from aspjax.sweep.identity import trial_identities
from aspjax.sweep.processes import TrialLayout
from aspjax.sweep.program import build_program, program_description
from aspjax.trial import StepRecord, TrialParams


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


def find_trial(config: SweepConfig, start: int, rate: float, seed: int, network: int | None = None) -> int:
    """The trials.csv row of (start pose, rate, seed[, network: its training seed, in a run
    over networks]); ConfigError naming what exists."""
    ids = trial_identities(config)
    if (network is None) != (ids.network is None):
        raise ConfigError(f"this sweep runs networks {list(config.network_seeds)}: name one (--network)" if network is None
                          else "this sweep runs one network: leave --network out")
    hit = np.flatnonzero((ids.pose_number == start) & np.isclose(ids.rate, rate) & (ids.seed == seed) & (True if network is None else ids.network == network))
    if len(hit) != 1:
        networks = "" if network is None else f"networks {list(config.network_seeds)}, "
        raise ConfigError(f"no trial start {pose_label(start)}, rate {rate:g}, seed {seed}{'' if network is None else f', network {network}'} in this sweep: "
                          f"{networks}start poses {[pose_label(p) for p in config.pose_numbers]}, rates {[float(r) for r in config.rates]}, seeds 0..{config.seeds - 1}")
    return int(hit[0])


def replay_sample(params: TrialParams, record: StepRecord, metrics: Metrics, stimulus) -> tuple:
    """What a replay keeps of every step (:class:`TrialReplay`'s arrays, in its field order)."""
    return (record.pose, record.touch, record.conditioned, metrics.collisions, metrics.path_length,
            degree_of_association(record.weights, params.w_init, params.w_target))


def replay_trial(config: SweepConfig, index: int) -> TrialReplay:
    """Re-run trial ``index`` of ``config`` and return its per-step record: its block, as the
    sweep built and laid it out, through the sweep's program factory (:mod:`aspjax.rollout`)
    with a record every step, in one chunk. A trial's bits depend neither on its batch nor
    on the chunking (:func:`aspjax.rollout.blockwise`), so with the kinematic drive they are
    the sweep's (tests/test_replay.py); the dynamic drive's last bits depend on the program
    (docs/reproducibility.md). Traced once per program as the sweep's chunks are: with a
    cache on, a later replay of any trial of the sweep reads the stored trace."""
    program = build_program([config])  # as the sweep builds it: world and network are per-trial data
    env = program.built[0].env
    ids = trial_identities(config)
    block = config.trials_per_block
    sharding = single_device()
    order = TrialLayout(sharding, len(ids), block).order
    rows = order[(index // block) * block:(index // block + 1) * block]  # the trial's block, padding included
    put = lambda x: jax.device_put(np.asarray(x), sharding)
    keys, rates = put(ids.key_data(config.base_seed)[rows]), put(ids.rate[rows])
    starts = program.trial_starts(config, ids)
    params = jax.tree_util.tree_map(put, program.trial_params(ids.take(rows)))  # passed as data, as in the sweep
    description = {**program_description(program, [config]), "steps": config.total_steps}
    compiled = CompiledProgram(program.trial, block, sharding, description, name="replay-", params=program.params, sample=replay_sample)
    carry = compiled.init(put(starts[rows]), rates, params)
    _, out = compiled.chunk((config.total_steps, 0), carry, rates, keys, params)
    out = jax.tree_util.tree_map(lambda x: np.asarray(x)[index % block], out)
    return TrialReplay(config, index, starts[index].astype(np.float64), *out, env=env)
