"""A compiled program of a run: the variants that share their structure (:func:`programs_of`),
built together with their per-trial data stacked (:func:`build_program` -> :class:`Program`),
what its stored trace depends on (:func:`program_description`), and how its trials' time is
cut into chunks (:func:`chunk_plan`) and its trials into waves (:func:`wave_blocks`).
Its init and chunk functions come from the one program factory, :mod:`aspjax.rollout`.
"""

from __future__ import annotations

from typing import NamedTuple

import jax
import numpy as np

from aspjax.plasticity.rules import rule_code
from aspjax.rollout import shared_params
from aspjax.sweep.builder import Built, build, hidden_width, load_networks
from aspjax.sweep.config import SweepConfig, structure
from aspjax.sweep.identity import Identities
from aspjax.trial import Trial, TrialParams


def chunk_plan(config: SweepConfig) -> list[tuple[int, int]]:
    """Chunks as (records, tail steps): each chunk runs records * record_every + tail steps.

    Prefers a chunk length that divides the trial evenly (one compile); otherwise the last
    chunk is shorter (a second compile).
    """
    total, every = config.total_steps, config.record_every
    target = max(every, int(round(config.chunk_seconds / config.control_dt / every)) * every)
    candidates = [c for c in range(every, total + 1, every) if total % c == 0 and 0.5 * target <= c <= 1.5 * target]
    chunk = min(candidates, key=lambda c: abs(c - target)) if candidates else min(target, total)
    plan, done = [], 0
    while done < total:
        n = min(chunk, total - done)
        plan.append((n // every, n % every))
        done += n
    return plan


def trace_records(config: SweepConfig) -> int:
    """Trace records of one trial: one per ``record_every`` control steps (:func:`chunk_plan`)."""
    return sum(records for records, _ in chunk_plan(config))


#: Trials simulated together before their results are written out and the next wave
#: starts: memory is bounded by the wave, not the sweep (docs/speed.md). About the
#: paper sweep's 450, so that a sweep of any size peaks where the paper's does.
WAVE_TRIALS = 512


def wave_blocks(n_trials: int, block: int, wave_trials: int = WAVE_TRIALS) -> int:
    """Blocks per wave: the largest divisor of the sweep's block count that holds at most
    ``wave_trials`` trials (at least one block). A divisor, so every wave has the same
    padded shape and one compiled chunk serves them all; the waves are consecutive runs
    of blocks, the same whatever the device layout."""
    n_blocks = -(-n_trials // block)
    return max(b for b in range(1, n_blocks + 1) if n_blocks % b == 0 and (b == 1 or b * block <= wave_trials))


def wave_count(n_trials: int, block: int, wave_trials: int = WAVE_TRIALS) -> int:
    """How many waves of :func:`wave_blocks` blocks the sweep runs in."""
    return -(-n_trials // (wave_blocks(n_trials, block, wave_trials) * block))


def program_description(program, configs: list[SweepConfig]) -> dict:
    """What a program's trace depends on besides its arguments' shapes and the code
    (:func:`aspjax.compile_cache.trace_key`): every variant's structure (all of its config but
    the per-trial data) and the digest of the arrays the trial closes over (its first
    variant's MJX model and trial params: ``Trial.description``) and the code of a rule of one's own
    (:func:`aspjax.plasticity.rules.rule_code`), so that a stored trace is never used for
    a program that would trace differently; and whether its variants share one
    :class:`TrialParams`, which its chunk then holds as constants (:func:`aspjax.rollout.shared_params`:
    the digest is of the first variant's)."""
    return {"structures": [structure(c) for c in configs], "constants": program.trial.description["constants"], "record_every": configs[0].record_every,
            "block": configs[0].trials_per_block, "rule_code": rule_code(configs[0].rule.kind),
            "shared_params": shared_params(program.params) is not None}



def programs_of(configs: list[SweepConfig]) -> list[list[int]]:
    """Variant indices grouped by structure and padded hidden width, in order of first
    appearance: one compiled program each. The width too, because a layer of 16 and one of
    32 round differently (:data:`aspjax.trial.HIDDEN_PAD`): so every variant computes bit
    for bit what it computes alone."""
    groups: dict[tuple[str, int], list[int]] = {}
    for i, c in enumerate(configs):
        groups.setdefault((structure(c), hidden_width(c)), []).append(i)
    return list(groups.values())


class Program(NamedTuple):
    """The variants of one compiled program: the bound trial (the structure they share),
    the :class:`TrialParams` of each (variant, network) slot stacked on a leading axis
    (variant-major; one slot a variant without ``networks:``), its start poses, and each
    slot's :class:`Built` (its world padded to the program's)."""

    members: tuple[int, ...]  # the variants' indices in the run
    trial: Trial
    params: TrialParams  # (V * N, ...) leaves, N networks a variant
    start_poses: np.ndarray  # (V, P, 3), P = config.pose_numbers
    built: tuple[Built, ...]  # (V * N,) slots, variant-major
    network_seeds: tuple[tuple[int, ...] | None, ...] = ()  # each variant's training seeds (SweepConfig.network_seeds)

    def local(self, variant: np.ndarray) -> np.ndarray:
        """Each run variant index's position in this program."""
        return np.searchsorted(np.asarray(self.members), variant)

    def trial_starts(self, config: SweepConfig, ids: Identities) -> np.ndarray:
        """(n, 3) each trial's start pose, from its variant and pose number."""
        return self.start_poses[self.local(ids.variant), np.searchsorted(np.asarray(config.pose_numbers), ids.pose_number)]

    def slots(self, ids: Identities) -> np.ndarray:
        """(n,) each trial's (variant, network) slot in :attr:`params`."""
        local = self.local(ids.variant)
        if ids.network is None:
            return local
        per = len(self.network_seeds[0])
        slot = np.full(len(ids), -1, np.int64)
        for v, seeds in enumerate(self.network_seeds):
            for j, seed in enumerate(seeds):
                slot[(local == v) & (ids.network == seed)] = v * per + j
        if (slot < 0).any():
            raise ValueError(f"trial {int(np.flatnonzero(slot < 0)[0])}'s network {int(ids.network[slot < 0][0])} is none of its variant's {self.network_seeds}")
        return slot

    def trial_params(self, ids: Identities) -> TrialParams:
        """Each trial's :class:`TrialParams` (host arrays, trial axis first), from its variant
        and network."""
        rows = self.slots(ids)
        return jax.tree_util.tree_map(lambda x: x[rows], self.params)


def build_program(configs: list[SweepConfig], members: tuple[int, ...] | None = None) -> Program:
    """One compiled program's variants ``configs`` (their run indices ``members``, default
    0, 1, ...), which share every structural setting (:func:`aspjax.sweep.config.structure`):
    each :func:`build`\\ -t with walls, zones and hidden units padded to the largest, once
    for each of its networks (:func:`aspjax.sweep.builder.load_networks`), its world and
    network as per-trial data."""
    first = configs[0]
    for c in configs[1:]:
        if structure(c) != structure(first):
            raise ValueError(f"variant {c.name!r} differs from {first.name!r} in more than data (aspjax.sweep.config.DATA_KEYS): "
                             "start poses, rates, seeds, duration, bumpers, ...; variants of one program share them")
        if hidden_width(c) != hidden_width(first):
            raise ValueError(f"variant {c.name!r} runs {hidden_width(c)} hidden units (padded), {first.name!r} {hidden_width(first)}: "
                             "variants of one program share the padded width (programs_of)")
    arenas = [c.world.arena_geometry() for c in configs]
    n_walls = max(len(a.walls) for a in arenas)
    n_zones = max(max(1, len(a.dead_end_zones)) for a in arenas)
    networks = [load_networks(c) for c in configs]
    hidden = max(int(net.w1.shape[0]) for nets in networks for net in nets)
    built = tuple(build(c, n_walls, n_zones, hidden, net) for c, nets in zip(configs, networks) for net in nets)
    stacked = jax.tree_util.tree_map(lambda *x: np.stack([np.asarray(v) for v in x]), *[b.trial.params for b in built])
    per = len(networks[0])
    poses = np.stack([b.start_poses for b in built[::per]])
    return Program(tuple(range(len(configs))) if members is None else tuple(members), built[0].trial, stacked, poses, built,
                   tuple(c.network_seeds for c in configs))
