"""The one builder: a config (one variant) -> its world, network, bound trial and start
poses (:func:`build`). The sweep's programs (:func:`aspjax.sweep.program.build_program`),
the replay, the closed-loop figures, the memory plan and the benchmarks all build here,
and nothing outside :mod:`aspjax.sim` but :func:`make_world` calls ``make_env``.
"""

from __future__ import annotations

import dataclasses

import jax
import numpy as np

from aspjax import compile_cache
from aspjax.sim import Env, make_env
from aspjax.sim.arenas import random_start_poses
from aspjax.columns import RANDOM_POSE_BASE
from aspjax.sweep.config import SweepConfig
from aspjax.train.io import load_params
from aspjax.train.network import Params
from aspjax.train.reflex import train_touch_network, train_touch_networks
from aspjax.trial import Trial, make_trial, padded_hidden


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


def load_networks(config: SweepConfig) -> list[Params]:
    """Every reflex network of ``config``, in ``config.network_seeds`` order: the one of
    :func:`load_network` without ``networks:``; else one per training seed, each trained with
    ``config.train`` but its seed, all that are not stored yet in one ``vmap``-ped jit
    (:func:`aspjax.train.reflex.train_touch_networks`) and each stored on its own, so a
    network is the same bits whichever others it was trained beside."""
    seeds = config.network_seeds
    if seeds is None:
        return [load_network(config)]
    trains = [dataclasses.replace(config.train, seed=s) for s in seeds]
    missing = [t for t in trains if t not in _TRAINED]
    if missing:
        batch = {}  # trained on first use, only if some network is not in the stored results

        def trained(t):
            if not batch:
                stacked = train_touch_networks(config.train, [m.seed for m in missing])
                batch.update({m: jax.tree_util.tree_map(lambda x, i=i: x[i], stacked) for i, m in enumerate(missing)})
            return batch[t]

        for t in missing:
            _TRAINED[t] = compile_cache.stored_result("touch-networks", dataclasses.asdict(t), lambda t=t: trained(t))
    return [_TRAINED[t] for t in trains]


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
