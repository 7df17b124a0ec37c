"""The one builder: a config (one variant) -> its world, network, bound trial and start
poses (:func:`build`); the variants of one compiled program -> their shared trial and
stacked per-trial data (:func:`build_program`). The sweep, the study, the replay, the
closed-loop figures, the memory plan and the benchmarks all build here, and nothing
outside :mod:`aspjax.sim` but :func:`make_world` calls ``make_env``.
"""

from __future__ import annotations

import dataclasses
from typing import NamedTuple

import jax
import numpy as np

from aspjax import compile_cache
from aspjax.sim import Env, make_env
from aspjax.sim.arenas import random_start_poses
from aspjax.columns import RANDOM_POSE_BASE
from aspjax.sweep.config import SweepConfig, structure
from aspjax.sweep.identity import Identities
from aspjax.train.io import load_params
from aspjax.train.network import Params
from aspjax.train.reflex import train_touch_network
from aspjax.trial import Trial, TrialParams, make_trial, padded_hidden


def load_network(config: SweepConfig) -> Params:
    """The config's network file, or the touch reflex trained with ``config.train``."""
    return load_params(config.network)[0] if config.network is not None else _trained_network(config.train)


_TRAINED: dict = {}


def _trained_network(train) -> Params:
    """Training is a pure function of its config, so the variants of a study that share a
    ``train:`` section train it once per process (configs/robustness.yaml: 3 networks for
    44 variants; training each anew took 22 s of every run), and a sweep's memory plan and
    its run train it once. Only concrete networks are kept (a caller tracing this under
    ``jax.eval_shape`` gets a traced one)."""
    net = _TRAINED.get(train)
    if net is None:
        net = compile_cache.stored_result("touch-network", dataclasses.asdict(train), lambda: train_touch_network(train))
        if not any(isinstance(leaf, jax.core.Tracer) for leaf in jax.tree_util.tree_leaves(net)):
            _TRAINED[train] = net
    return net


def make_world(config: SweepConfig, n_walls: int | None = None, n_zones: int | None = None) -> Env:
    """The :class:`aspjax.sim.Env` of ``config``'s ``world:`` section, its walls and
    dead-end zones padded to ``n_walls`` / ``n_zones`` (default: its own)."""
    return make_env(config.world, n_walls=n_walls, n_zones=n_zones)


def start_pose_table(config: SweepConfig, env: Env) -> dict[int, np.ndarray]:
    """Pose number -> (x, y, yaw) of every start of ``config`` in ``env``'s arena: the named
    ones, then ``random_starts`` seeded random ones (:func:`aspjax.sim.arenas.random_start_poses`)."""
    table = {p: env.start_poses[p - 1] for p in config.start_poses}
    drawn = random_start_poses(env.arena, config.random_starts, config.base_seed) if config.random_starts else []
    table.update({RANDOM_POSE_BASE + i + 1: pose for i, pose in enumerate(drawn)})
    return table


def bind_trial(config: SweepConfig, env: Env, net: Params, hidden: int | None = None) -> Trial:
    """``config``'s trial in ``env`` with ``net`` (padded to ``hidden`` units): its
    sensitivity, stimulus, Eq. 9 clamp and plasticity rule (:func:`aspjax.trial.make_trial`),
    its :class:`TrialParams` built there, once."""
    return make_trial(env, net, config.sensitivity_matrix(), clamp=config.clamp, stimulus=config.stimulus,
                      rule=config.rule.kind, rule_parameters=config.rule.parameters(), hidden=hidden)


@dataclasses.dataclass(frozen=True, eq=False)
class Built:
    """Everything a variant runs with: its world, its network, its bound trial and the
    (x, y, yaw) of its starts in ``config.pose_numbers`` order."""

    config: SweepConfig
    env: Env
    network: Params
    trial: Trial
    start_poses: np.ndarray  # (P, 3) float32


def build(config: SweepConfig, n_walls: int | None = None, n_zones: int | None = None, hidden: int | None = None,
          network: Params | None = None) -> Built:
    """The world, network, bound trial and start poses that ``config`` (one variant)
    describes; ``n_walls`` / ``n_zones`` / ``hidden`` pad its world and network for a
    program shared with others; ``network``: ``config``'s, when loaded already."""
    env = make_world(config, n_walls, n_zones)
    net = load_network(config) if network is None else network
    table = start_pose_table(config, env)
    poses = np.stack([table[p] for p in config.pose_numbers]).astype(np.float32)
    return Built(config, env, net, bind_trial(config, env, net, hidden), poses)


def hidden_width(config: SweepConfig) -> int:
    """The hidden units ``config``'s network runs with: its own, padded to a multiple of
    :data:`aspjax.trial.HIDDEN_PAD`."""
    own = config.train.hidden if config.network is None else int(load_network(config).w1.shape[0])
    return padded_hidden(own)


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
    each variant's :class:`TrialParams` stacked on a leading axis, its start poses, and
    each variant's :class:`Built` (its world padded to the program's)."""

    members: tuple[int, ...]  # the variants' indices in the run
    trial: Trial
    params: TrialParams  # (V, ...) leaves
    start_poses: np.ndarray  # (V, P, 3), P = config.pose_numbers
    built: tuple[Built, ...]

    def local(self, variant: np.ndarray) -> np.ndarray:
        """Each run variant index's position in this program."""
        return np.searchsorted(np.asarray(self.members), variant)

    def trial_starts(self, config: SweepConfig, ids: Identities) -> np.ndarray:
        """(n, 3) each trial's start pose, from its variant and pose number."""
        return self.start_poses[self.local(ids.variant), np.searchsorted(np.asarray(config.pose_numbers), ids.pose_number)]

    def trial_params(self, variant: np.ndarray) -> TrialParams:
        """Each trial's :class:`TrialParams` (host arrays, trial axis first), from its run variant index."""
        rows = self.local(variant)
        return jax.tree_util.tree_map(lambda x: x[rows], self.params)


def build_program(configs: list[SweepConfig], members: tuple[int, ...] | None = None) -> Program:
    """One compiled program's variants ``configs`` (their run indices ``members``, default
    0, 1, ...), which share every structural setting (:func:`aspjax.sweep.config.structure`):
    each :func:`build`\\ -t with walls, zones and hidden units padded to the largest, its
    world and network as per-trial data."""
    first = configs[0]
    for c in configs[1:]:
        if structure(c) != structure(first):
            raise ValueError(f"variant {c.name!r} differs from {first.name!r} in more than data (aspjax.sweep.config.DATA_KEYS): "
                             "start poses, rates, seeds, duration, bumpers, ...; variants of one program share them")
        if hidden_width(c) != hidden_width(first):
            raise ValueError(f"variant {c.name!r} runs {hidden_width(c)} hidden units (padded), {first.name!r} {hidden_width(first)}: "
                             "variants of one program share the padded width (aspjax.sweep.builder.programs_of)")
    arenas = [c.world.arena_geometry() for c in configs]
    n_walls = max(len(a.walls) for a in arenas)
    n_zones = max(max(1, len(a.dead_end_zones)) for a in arenas)
    networks = [load_network(c) for c in configs]
    hidden = max(int(net.w1.shape[0]) for net in networks)
    built = tuple(build(c, n_walls, n_zones, hidden, net) for c, net in zip(configs, networks))
    stacked = jax.tree_util.tree_map(lambda *x: np.stack([np.asarray(v) for v in x]), *[b.trial.params for b in built])
    poses = np.stack([b.start_poses for b in built])
    return Program(tuple(range(len(configs))) if members is None else tuple(members), built[0].trial, stacked, poses, built)
