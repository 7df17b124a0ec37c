"""What a trial measures, as a fold over its step records (definitions in docs/metrics.md).

:func:`accumulate` adds one :class:`aspjax.trial.StepRecord` to the per-trial
:class:`Metrics`, outside the physics/network/plasticity step (as Brax sums
``state.metrics`` in a wrapper around the environment's step). :func:`trial_columns` turns
the final accumulators into the columns of ``trials.csv``.
"""

from __future__ import annotations

import dataclasses

import jax
import jax.numpy as jnp
import numpy as np

from aspjax.numerics import jit_small, ordered_sum
from aspjax.sim import geometry, robot
from aspjax.sim.arenas import HALF_SIZE

GRID_CELL = 0.05  # m, explored-area grid
GRID_N = int(round(2 * HALF_SIZE / GRID_CELL))  # 40 x 40 cells over the floor
TRAP_RADIUS = 0.3  # m
TRAP_SECONDS = 60.0
TRAP_COLLISIONS = 3  # collisions within one confinement that make it a trap
REFRACTORY_SECONDS = 1.0  # s: a contact starting sooner after the last one is the same collision
REST_SPEED = 0.01  # m/s: slower than this ...
REST_TURN_RATE = 0.05  # rad/s: ... and turning slower than this, untouched, is "at rest"



@jax.tree_util.register_dataclass
@dataclasses.dataclass(frozen=True)
class Metrics:
    """Per-trial accumulators."""

    collisions: jax.Array  # int32: rising edges of "any bumper touching"
    contact_steps: jax.Array  # int32: steps with any bumper touching
    path_length: jax.Array  # float: metres travelled by the axle centre
    dead_end_steps: jax.Array  # int32: steps with the axle centre in a dead-end zone
    dead_end_turn_steps: jax.Array  # int32: ... of which turning dominates (|wr - wl| > |wr + wl|)
    visited: jax.Array  # bool (GRID_N * GRID_N,): cells the body centre has been in
    trap_anchor: jax.Array  # (2,) the point the robot has stayed near since trap_since
    trap_since: jax.Array  # int32
    confined_step: jax.Array  # int32: first step at which it had stayed 60 s within 0.3 m; -1 never
    failed_step: jax.Array  # int32: first step with a non-finite state; -1 never
    touching: jax.Array  # bool: any bumper touching at the last step (for the onsets)
    trap_collisions: jax.Array  # int32: collisions since trap_since
    trapped_step: jax.Array  # int32: first step confined with >= TRAP_COLLISIONS collisions in the stay; -1 never
    collisions_refractory: jax.Array  # int32: onsets more than REFRACTORY_SECONDS after the last contact
    last_touch_step: jax.Array  # int32: the last step with a bumper touching
    rest_steps: jax.Array  # int32: steps at rest (not moving, not turning, not touching)
    first_collisions: jax.Array  # int32: collisions up to the phases' boundary (Sonar.boundary_step; 0 without phases)
    first_contact_steps: jax.Array  # int32: contact steps up to the boundary


def body_centre(pose: jax.Array) -> jax.Array:
    """World position of the body circle's centre (0.0447 m behind the axle)."""
    return geometry.to_world(pose, jnp.asarray([[robot.BODY_OFFSET_X, 0.0]], pose.dtype))[0]


def grid_index(xy: jax.Array) -> jax.Array:
    """Flat index of the explored-area cell holding ``xy`` (clipped to the floor; NaN -> 0)."""
    ij = jnp.floor((xy + HALF_SIZE) / GRID_CELL)
    ij = jnp.clip(jnp.where(jnp.isfinite(ij), ij, 0), 0, GRID_N - 1).astype(jnp.int32)
    return ij[1] * GRID_N + ij[0]


def degree_of_association(w: jax.Array, w_init: jax.Array, w_target: jax.Array) -> jax.Array:
    """How far ASP (Eq. 8) has moved w from w' toward w'' (Eq. 5): the mean of
    |w - w'| / |w'' - w'| over the sensitised entries (|w'' - w'| > 0); 0 to 1."""
    span = jnp.abs(w_target - w_init)
    mask = span > 1e-12
    ratio = jnp.where(mask, jnp.abs(w - w_init) / jnp.where(mask, span, 1.0), 0.0)
    count = ordered_sum(ordered_sum(mask.astype(ratio.dtype)))  # exact: small integers
    return ordered_sum(ordered_sum(ratio)) / jnp.maximum(count, 1.0)


def init_metrics(pose: jax.Array) -> Metrics:
    """Accumulators of a trial starting (at rest, touching nothing) at ``pose``."""
    pose = jnp.asarray(pose, jnp.float32)
    return Metrics(
        collisions=jnp.int32(0),
        contact_steps=jnp.int32(0),
        path_length=jnp.float32(0.0),
        dead_end_steps=jnp.int32(0),
        dead_end_turn_steps=jnp.int32(0),
        visited=jnp.zeros(GRID_N * GRID_N, bool).at[grid_index(body_centre(pose))].set(True),
        trap_anchor=pose[:2],
        trap_since=jnp.int32(0),
        confined_step=jnp.int32(-1),
        failed_step=jnp.int32(-1),
        touching=jnp.bool_(False),
        trap_collisions=jnp.int32(0),
        trapped_step=jnp.int32(-1),
        collisions_refractory=jnp.int32(0),
        last_touch_step=jnp.int32(-(2**30)),
        rest_steps=jnp.int32(0),
        first_collisions=jnp.int32(0),
        first_contact_steps=jnp.int32(0),
    )


def accumulate(m: Metrics, record, dead_end_zones: jax.Array, control_dt: float, boundary_step: int = 0) -> Metrics:
    """``m`` with one step's :class:`aspjax.trial.StepRecord` added.

    ``dead_end_zones`` (z, 4) boxes x_min, y_min, x_max, y_max of the arena (empty boxes
    pad the table); ``control_dt`` the step in seconds (the time thresholds are in seconds);
    ``boundary_step`` where a paradigm's second phase begins (the first phase's counts stop).
    """
    trap_steps = int(round(TRAP_SECONDS / control_dt))
    refractory_steps = int(round(REFRACTORY_SECONDS / control_dt))
    t, pose, speeds = record.step, record.pose, record.speeds
    touching = jnp.any(record.touch > 0)
    onset = touching & ~m.touching
    zones = dead_end_zones
    in_zone = jnp.any(
        (pose[0] >= zones[:, 0]) & (pose[1] >= zones[:, 1]) & (pose[0] <= zones[:, 2]) & (pose[1] <= zones[:, 3])
    ) if zones.shape[0] else jnp.bool_(False)
    turning = jnp.abs(speeds[1] - speeds[0]) > jnp.abs(speeds[1] + speeds[0])
    far = distance(pose[:2], m.trap_anchor) > TRAP_RADIUS
    since = jnp.where(far, t, m.trap_since)
    confined_now = (t - since >= trap_steps) & (m.confined_step < 0)
    trap_collisions = jnp.where(far, 0, m.trap_collisions) + onset.astype(jnp.int32)
    trapped_now = (t - since >= trap_steps) & (trap_collisions >= TRAP_COLLISIONS) & (m.trapped_step < 0)
    separate = onset & (t - 1 - m.last_touch_step > refractory_steps)  # t - 1: the step the touch was read
    finite = jnp.all(jnp.isfinite(pose)) & jnp.all(jnp.isfinite(record.weights))
    moved = record.moved
    at_rest = ~touching & (moved < REST_SPEED * control_dt) & (record.turned < REST_TURN_RATE * control_dt)
    if boundary_step > 0:  # a static int: without phases the per-step code counts nothing more
        first = t <= boundary_step
        first_collisions = m.first_collisions + (onset & first).astype(jnp.int32)
        first_contact_steps = m.first_contact_steps + (touching & first).astype(jnp.int32)
    else:
        first_collisions, first_contact_steps = m.first_collisions, m.first_contact_steps
    return Metrics(
        collisions=m.collisions + onset.astype(jnp.int32),
        contact_steps=m.contact_steps + touching.astype(jnp.int32),
        path_length=m.path_length + jnp.where(jnp.isfinite(moved), moved, 0.0),
        dead_end_steps=m.dead_end_steps + in_zone.astype(jnp.int32),
        dead_end_turn_steps=m.dead_end_turn_steps + (in_zone & turning).astype(jnp.int32),
        visited=m.visited.at[grid_index(body_centre(pose))].set(True),
        trap_anchor=jnp.where(far, pose[:2], m.trap_anchor),
        trap_since=since,
        confined_step=jnp.where(confined_now, t, m.confined_step),
        failed_step=jnp.where(~finite & (m.failed_step < 0), t, m.failed_step),
        touching=touching,
        trap_collisions=trap_collisions,
        trapped_step=jnp.where(trapped_now, t, m.trapped_step),
        collisions_refractory=m.collisions_refractory + separate.astype(jnp.int32),
        last_touch_step=jnp.where(touching, t - 1, m.last_touch_step),
        rest_steps=m.rest_steps + at_rest.astype(jnp.int32),
        first_collisions=first_collisions,
        first_contact_steps=first_contact_steps,
    )


def collision_onsets(touching: np.ndarray) -> np.ndarray:
    """The steps at which a collision begins, from per-step "any bumper touching" along the
    last axis: the per-step form of ``Metrics.collisions`` (for figures of single trials)."""
    touching = np.asarray(touching, bool)
    before = np.concatenate([np.zeros_like(touching[..., :1]), touching[..., :-1]], axis=-1)
    return touching & ~before


def distance(a: jax.Array, b: jax.Array) -> jax.Array:
    """Euclidean distance of two points (2,), written out (aspjax/numerics.py)."""
    d = a - b
    return jnp.sqrt(d[0] * d[0] + d[1] * d[1])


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


def trial_columns(m: Metrics, w: np.ndarray, w_init, w_target, hidden, control_dt: float, duration: float,
                  phases: bool = False) -> dict[str, np.ndarray]:
    """The :data:`METRIC_COLUMNS` of trials (host arrays with a leading trial axis) from
    their final accumulators ``m``, conditioned weights ``w`` (n, H, q), w' and w'' (n, H, q)
    and own hidden units ``hidden`` (n,) (rows past them are padding); with ``phases`` the
    :data:`~aspjax.columns.PHASE_COLUMNS` too (a paradigm's second phase)."""
    dt = control_dt
    association = jit_small(jax.vmap(degree_of_association))(w, w_init, w_target)
    w = np.asarray(w).astype(np.float64)
    own = np.arange(w.shape[1])[None, :] < np.asarray(hidden)[:, None]  # (n, H)
    mean_weight = (w * own[:, :, None]).sum(axis=(1, 2)) / (np.asarray(hidden) * w.shape[2])
    columns = {
        "collisions": np.asarray(m.collisions).astype(np.int64),
        "contact_time_s": np.asarray(m.contact_steps) * dt,
        "explored_area_m2": explored_area(m.visited),
        "path_length_m": np.asarray(m.path_length).astype(np.float64),
        "dead_end_time_s": np.asarray(m.dead_end_steps) * dt,
        "dead_end_turning_time_s": np.asarray(m.dead_end_turn_steps) * dt,
        "confined": np.asarray(m.confined_step) >= 0,
        "confined_at_s": np.where(np.asarray(m.confined_step) >= 0, np.asarray(m.confined_step) * dt, np.nan),
        "mean_conditioned_weight": mean_weight,
        # on the host's unpadded arrays: the same numbers whatever the device layout
        "degree_of_association": np.asarray(association).astype(np.float64),
        "trapped": np.asarray(m.trapped_step) >= 0,
        "trapped_at_s": np.where(np.asarray(m.trapped_step) >= 0, np.asarray(m.trapped_step) * dt, np.nan),
        "collisions_refractory": np.asarray(m.collisions_refractory).astype(np.int64),
        "rest_time_s": np.asarray(m.rest_steps) * dt,
        # the rest of the trial: neither touching nor at rest
        "free_time_s": (int(round(duration / dt)) - np.asarray(m.contact_steps) - np.asarray(m.rest_steps)) * dt,
    }
    if phases:
        columns["collisions_second_phase"] = (np.asarray(m.collisions) - np.asarray(m.first_collisions)).astype(np.int64)
        columns["contact_time_second_phase_s"] = (np.asarray(m.contact_steps) - np.asarray(m.first_contact_steps)) * dt
    return columns
