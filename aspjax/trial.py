"""One conditioning trial as pure functions: sense -> network (Eq. 9 clamp) -> wheels ->
physics -> ASP update (Eq. 8) -> metric accumulators, every control step.

``make_trial`` binds the static parts (world, trained network, sensitivity); the
returned ``init`` and ``step`` take the per-trial values (start pose, association rate,
key) as arguments, so a sweep is ``jit(vmap(scan(step)))``. Each step's randomness is
``fold_in(trial_key, step)``: a trial's result depends only on its own key, never on
what shares its batch, and a resumed run draws the same numbers.
"""

from __future__ import annotations

import dataclasses
from typing import Callable, NamedTuple

import jax
import jax.numpy as jnp
import numpy as np

from aspjax.numerics import matvec, ordered_sum
from aspjax.plasticity import asp_update, target_weights
from aspjax.sim import geometry, robot
from aspjax.sim.arenas import HALF_SIZE
from aspjax.sim.env import Env, State
from aspjax.train.network import N_TOUCH, Params, readout, trained_bounds
from aspjax.plasticity import clamp_net

GRID_CELL = 0.05  # m, explored-area grid
GRID_N = int(round(2 * HALF_SIZE / GRID_CELL))  # 40 x 40 cells over the floor
TRAP_RADIUS = 0.3  # m
TRAP_SECONDS = 60.0


@jax.tree_util.register_dataclass
@dataclasses.dataclass(frozen=True)
class Metrics:
    """Per-trial accumulators (definitions in docs/metrics.md)."""

    collisions: jax.Array  # int32: rising edges of "any bumper touching"
    contact_steps: jax.Array  # int32: steps with any bumper touching
    path_length: jax.Array  # float: metres travelled by the axle centre
    dead_end_steps: jax.Array  # int32: steps with the axle centre in a dead-end zone
    dead_end_turn_steps: jax.Array  # int32: ... of which turning dominates (|wr - wl| > |wr + wl|)
    visited: jax.Array  # bool (GRID_N * GRID_N,): cells the body centre has been in
    trap_anchor: jax.Array  # (2,) the point the robot has stayed near since trap_since
    trap_since: jax.Array  # int32
    trapped_step: jax.Array  # int32: first step at which it had stayed 60 s within 0.3 m; -1 never
    failed_step: jax.Array  # int32: first step with a non-finite state; -1 never


@jax.tree_util.register_dataclass
@dataclasses.dataclass(frozen=True)
class TrialState:
    sim: State
    w: jax.Array  # (H, 16) conditioned weights
    touching: jax.Array  # bool: any bumper touching at the last step
    step: jax.Array  # int32 control steps done
    metrics: Metrics
    speeds: jax.Array  # (2,) wheel speeds commanded at the last step
    conditioned: jax.Array  # (q,) conditioned inputs c at the last step


class StepLog(NamedTuple):
    """What one step records when a full trace is asked for (figures of single trials)."""

    pose: jax.Array  # (3,) after the step
    collision: jax.Array  # bool: a collision began at this step
    touching: jax.Array  # bool
    speeds: jax.Array  # (2,) commanded wheel speeds
    association: jax.Array  # degree of association after this step's update
    conditioned: jax.Array  # (q,) conditioned inputs c of this step
    weights: jax.Array  # (H, q) conditioned weights after this step's update


@dataclasses.dataclass(frozen=True)
class BellSchedule:
    """The authors' experiment 1 (shared/FACTS.md): five phases of ``phase_seconds`` each.

    1 before association: the key is pressed ``pressed`` s every ``period`` s;
    2 during association: pressed whenever a collision happens (a bumper touches);
    3 after association: both; 4 dissociation: never pressed; 5 after dissociation:
    pressed ``pressed`` s every ``period`` s, only while there is no collision.
    Time past the fifth phase stays in phase 5.
    """

    phase_seconds: float = 60.0
    period: float = 10.0
    pressed: float = 3.0

    def phase(self, seconds: jax.Array) -> jax.Array:
        """Phase index 0..4 at time ``seconds``."""
        return jnp.clip(jnp.floor(seconds / self.phase_seconds), 0, 4).astype(jnp.int32)

    def bell(self, seconds: jax.Array, touching: jax.Array) -> jax.Array:
        """1.0 while the key is pressed at ``seconds`` given the current touch state."""
        periodic = jnp.mod(seconds, self.period) < self.pressed
        choices = jnp.stack([periodic, touching, periodic | touching, jnp.bool_(False), periodic & ~touching])
        return choices[self.phase(seconds)].astype(jnp.float32)


class Trial(NamedTuple):
    init: Callable[[jax.Array], TrialState]
    step: Callable[..., tuple[TrialState, StepLog]]
    w_init: jax.Array
    w_target: jax.Array


def body_centre(pose: jax.Array) -> jax.Array:
    """World position of the body circle's centre (0.0447 m behind the axle)."""
    return geometry.to_world(pose, jnp.asarray([[robot.BODY_OFFSET_X, 0.0]], pose.dtype))[0]


def degree_of_association(w: jax.Array, w_init: jax.Array, w_target: jax.Array) -> jax.Array:
    """Mean of |w - w'| / |w'' - w'| over the sensitised entries (|w'' - w'| > 0); 0 to 1."""
    span = jnp.abs(w_target - w_init)
    mask = span > 1e-12
    ratio = jnp.where(mask, jnp.abs(w - w_init) / jnp.where(mask, span, 1.0), 0.0)
    count = ordered_sum(ordered_sum(mask.astype(ratio.dtype)))  # exact: small integers
    return ordered_sum(ordered_sum(ratio)) / jnp.maximum(count, 1.0)


def make_trial(
    env: Env,
    net: Params,
    sensitivity,
    clamp: bool = True,
    conditioned: str = "sonar",
    bell: BellSchedule | None = None,
    blind_after: float | None = None,
    dissociation_rate: float = 0.0,
) -> Trial:
    """Bind world, trained network and sensitivity matrix S (q, 5) into ``init`` / ``step``.

    ``conditioned`` picks the conditioned inputs c: ``"sonar"`` (the paper's 16 distance
    sensors, raw / 1024, q = 16; from ``blind_after`` seconds on they read 0) or ``"bell"``
    (one binary input following ``bell``, the authors' experiment 1; q = 1, appended with
    zero weights). ``dissociation_rate`` is beta of :func:`aspjax.plasticity.asp_update`.

    ``init(pose) -> TrialState``; ``step(state, rate, key) -> (state, StepLog)`` with the
    association rate alpha (Eq. 2) and the trial's key.
    """
    if conditioned not in ("sonar", "bell"):
        raise ValueError(f"conditioned must be 'sonar' or 'bell', got {conditioned!r}")
    sensitivity = jnp.asarray(sensitivity, jnp.float32)
    w_us = net.w1[:, :N_TOUCH]
    if conditioned == "sonar":
        w_init = net.w1[:, N_TOUCH:]
    else:
        w_init = jnp.zeros((net.w1.shape[0], 1), net.w1.dtype)  # the bell, appended at w' = 0
        bell = bell or BellSchedule()
    if sensitivity.shape != (w_init.shape[1], N_TOUCH):
        raise ValueError(f"sensitivity must be ({w_init.shape[1]}, {N_TOUCH}) for {conditioned}, got {sensitivity.shape}")
    blind_step = None if blind_after is None else int(round(blind_after / env.config.control_dt))
    w_target = target_weights(w_us, sensitivity)  # Eq. 5
    lo, hi = trained_bounds(net)  # Eq. 9, from the weights as trained
    zones = jnp.asarray(env.arena.dead_end_zones, jnp.float32)
    trap_steps = int(round(TRAP_SECONDS / env.config.control_dt))

    def init(pose: jax.Array) -> TrialState:
        pose = jnp.asarray(pose, jnp.float32)
        sim = env.reset(None, pose)
        metrics = Metrics(
            collisions=jnp.int32(0),
            contact_steps=jnp.int32(0),
            path_length=jnp.float32(0.0),
            dead_end_steps=jnp.int32(0),
            dead_end_turn_steps=jnp.int32(0),
            visited=jnp.zeros(GRID_N * GRID_N, bool).at[grid_index(body_centre(pose))].set(True),
            trap_anchor=pose[:2],
            trap_since=jnp.int32(0),
            trapped_step=jnp.int32(-1),
            failed_step=jnp.int32(-1),
        )
        return TrialState(
            sim=sim, w=w_init, touching=jnp.bool_(False), step=jnp.int32(0), metrics=metrics,
            speeds=jnp.zeros(2, jnp.float32), conditioned=jnp.zeros(w_init.shape[1], jnp.float32),
        )

    def step(state: TrialState, rate: jax.Array, key: jax.Array) -> tuple[TrialState, StepLog]:
        key_sonar, key_slip = jax.random.split(jax.random.fold_in(key, state.step))
        touch, sonar = env.sense(state.sim, key_sonar)
        touching = jnp.any(touch > 0)
        if conditioned == "sonar":
            c = sonar / robot.SONAR_MAX_RESPONSE
            if blind_step is not None:
                c = jnp.where(state.step >= blind_step, 0.0, c)
        else:
            c = bell.bell(state.step * env.config.control_dt, touching)[None]
        net_in = matvec(w_us, touch) + matvec(state.w, c) + net.b1  # Eq. 1 with the current conditioned weights
        if clamp:
            net_in = clamp_net(net_in, lo, hi)  # Eq. 9
        speeds = readout(net, net_in)
        old_pose = state.sim.pose
        sim = env.step(state.sim, speeds, key_slip)
        w = asp_update(state.w, w_init, w_target, touch, c, sensitivity, rate, dissociation_rate)  # Eq. 8
        t = state.step + 1

        onset = touching & ~state.touching
        pose = sim.pose
        m = state.metrics
        moved = _distance(pose[:2], old_pose[:2])
        in_zone = jnp.any(
            (pose[0] >= zones[:, 0]) & (pose[1] >= zones[:, 1]) & (pose[0] <= zones[:, 2]) & (pose[1] <= zones[:, 3])
        ) if zones.shape[0] else jnp.bool_(False)
        turning = jnp.abs(speeds[1] - speeds[0]) > jnp.abs(speeds[1] + speeds[0])
        far = _distance(pose[:2], m.trap_anchor) > TRAP_RADIUS
        anchor = jnp.where(far, pose[:2], m.trap_anchor)
        since = jnp.where(far, t, m.trap_since)
        trapped_now = (t - since >= trap_steps) & (m.trapped_step < 0)
        finite = jnp.all(jnp.isfinite(pose)) & jnp.all(jnp.isfinite(w))
        metrics = Metrics(
            collisions=m.collisions + onset.astype(jnp.int32),
            contact_steps=m.contact_steps + touching.astype(jnp.int32),
            path_length=m.path_length + jnp.where(jnp.isfinite(moved), moved, 0.0),
            dead_end_steps=m.dead_end_steps + in_zone.astype(jnp.int32),
            dead_end_turn_steps=m.dead_end_turn_steps + (in_zone & turning).astype(jnp.int32),
            visited=m.visited.at[grid_index(body_centre(pose))].set(True),
            trap_anchor=anchor,
            trap_since=since,
            trapped_step=jnp.where(trapped_now, t, m.trapped_step),
            failed_step=jnp.where(~finite & (m.failed_step < 0), t, m.failed_step),
        )
        new = TrialState(sim=sim, w=w, touching=touching, step=t, metrics=metrics, speeds=speeds, conditioned=c)
        log = StepLog(
            pose=pose, collision=onset, touching=touching, speeds=speeds,
            association=degree_of_association(w, w_init, w_target), conditioned=c, weights=w,
        )
        return new, log

    return Trial(init=init, step=step, w_init=w_init, w_target=w_target)


def _distance(a: jax.Array, b: jax.Array) -> jax.Array:
    d = a - b
    return jnp.sqrt(d[0] * d[0] + d[1] * d[1])


def grid_index(xy: jax.Array) -> jax.Array:
    """Flat index of the explored-area cell holding ``xy`` (clipped to the floor; NaN -> 0)."""
    ij = jnp.floor((xy + HALF_SIZE) / GRID_CELL)
    ij = jnp.clip(jnp.where(jnp.isfinite(ij), ij, 0), 0, GRID_N - 1).astype(jnp.int32)
    return ij[1] * GRID_N + ij[0]


def explored_area(visited: np.ndarray) -> np.ndarray:
    """m^2 of floor cells swept by the body: cells whose centre lies within the body radius
    of a visited body-centre cell. ``visited`` (..., GRID_N * GRID_N) bool."""
    grid = np.asarray(visited).reshape(*np.shape(visited)[:-1], GRID_N, GRID_N)
    reach = int(np.ceil(robot.BODY_RADIUS / GRID_CELL))
    swept = np.zeros_like(grid)
    for di in range(-reach, reach + 1):
        for dj in range(-reach, reach + 1):
            if np.hypot(di, dj) * GRID_CELL > robot.BODY_RADIUS:
                continue
            shifted = np.roll(np.roll(grid, di, axis=-2), dj, axis=-1)
            # no wrap-around: blank the rows/columns that rolled in from the far edge
            if di > 0:
                shifted[..., :di, :] = False
            elif di < 0:
                shifted[..., di:, :] = False
            if dj > 0:
                shifted[..., :, :dj] = False
            elif dj < 0:
                shifted[..., :, dj:] = False
            swept |= shifted
    return swept.sum(axis=(-2, -1)) * GRID_CELL**2


def run_single(env: Env, net: Params, sensitivity, pose, rate: float, key: jax.Array, steps: int, clamp: bool = True, **trial_options):
    """One trial with a full per-step trace: ``(final TrialState, StepLog of (steps, ...))``.
    ``trial_options`` go to :func:`make_trial`."""
    trial = make_trial(env, net, sensitivity, clamp, **trial_options)

    @jax.jit
    def go(pose, rate, key):
        return jax.lax.scan(lambda s, _: trial.step(s, rate, key), trial.init(pose), None, length=steps)

    return go(jnp.asarray(pose, jnp.float32), jnp.float32(rate), key)
