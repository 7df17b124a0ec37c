"""The robot world as pure functions over an ``mjx.Data`` (jit- and vmap-friendly).

``make_env`` builds an :class:`Env`; ``Env.reset``, ``Env.step`` and ``Env.sense`` are
pure. The sensors are computed in closed form in the sensor plane (geometry.py) rather
than with MJX's rangefinder and touch sensors, which are 10-40x more expensive here
(shared/MJX-NOTES.md); tests check them against MuJoCo C's ``mj_ray``.
"""

from __future__ import annotations

import contextlib
import dataclasses
import io
from typing import Any

import jax
import jax.numpy as jnp
import mujoco
import numpy as np

# mujoco-mjx 3.17 prints "Failed to import warp" to stdout when the optional GPU backend
# is absent (always, on CPU); keep it out of our commands' output.
with contextlib.redirect_stdout(io.StringIO()):
    from mujoco import mjx

from aspjax.config import decode, require, to_plain
from aspjax.sim import geometry, robot
from aspjax.sim.arenas import Arena, get_arena
from aspjax.sim.model import build_model


MAX_SUBSTEPS = 64


@dataclasses.dataclass(frozen=True)
class EnvConfig:
    """World settings (the sweep config's ``world:`` section); ``make_env(arena, **overrides)``
    accepts exactly these fields."""

    control_dt: float = robot.CONTROL_DT  # s per control step
    substeps: int = 1  # physics steps per control step (docs/modelling.md)
    slip_noise: float = robot.SLIP_NOISE  # +- fraction of each wheel's commanded speed
    sonar_noise: float = robot.SONAR_NOISE  # lookup-table noise fraction at the range
    max_wheel_speed: float = robot.MAX_WHEEL_SPEED  # rad/s

    def __post_init__(self):
        require(0 < self.control_dt <= 1.0, "control_dt", f"must be in (0, 1] seconds, got {self.control_dt!r}")
        require(1 <= self.substeps <= MAX_SUBSTEPS, "substeps",
                f"must be in 1..{MAX_SUBSTEPS} (each substep is traced and compiled into the step), got {self.substeps!r}")
        require(0.0 <= self.slip_noise < 1.0, "slip_noise", f"must be in [0, 1), got {self.slip_noise!r}")
        require(0.0 <= self.sonar_noise < 1.0, "sonar_noise", f"must be in [0, 1), got {self.sonar_noise!r}")
        require(0 < self.max_wheel_speed <= 100.0, "max_wheel_speed",
                f"must be in (0, 100] rad/s (the Pioneer 2's is {robot.MAX_WHEEL_SPEED:g}), got {self.max_wheel_speed!r}")


@jax.tree_util.register_dataclass
@dataclasses.dataclass(frozen=True)
class State:
    """Simulation state: the MJX data (qpos = x, y, yaw of the axle centre)."""

    data: mjx.Data

    @property
    def pose(self) -> jax.Array:
        return self.data.qpos[:3]


def sonar_response(distance: jax.Array, noise_fraction: float = 0.0, key: jax.Array | None = None) -> jax.Array:
    """Webots lookup table [0 m -> 1024 (noise 0), 0.5 m -> 0 (noise 0.1)].

    Response ``1024 (1 - d / 0.5)``, 0 beyond 0.5 m; Gaussian noise of standard deviation
    ``(noise fraction interpolated at d) * response`` (Webots' lookup-table semantics),
    clipped to [0, 1024].
    """
    frac = jnp.clip(distance / robot.SONAR_RANGE, 0.0, 1.0)
    response = robot.SONAR_MAX_RESPONSE * (1.0 - frac)
    if key is None:
        return response
    sigma = noise_fraction * frac * response
    noisy = response + sigma * jax.random.normal(key, distance.shape, distance.dtype)
    return jnp.clip(noisy, 0.0, robot.SONAR_MAX_RESPONSE)


def sonar_distances(arena: Arena, pose, xp=jnp):
    """(16,) distance from each sonar site of the robot at ``pose`` along its ray to the
    nearest wall of ``arena`` (1e6 if none); ``xp=numpy`` for host code (figures)."""
    dtype = pose.dtype
    origins = geometry.to_world(pose, xp.asarray(robot.SONAR_XY, dtype), xp=xp)
    dirs = geometry.directions(pose, xp.asarray(robot.SONAR_ANGLE, dtype), xp=xp)
    return geometry.ray_stadium_distance(origins, dirs, xp.asarray(arena.walls, dtype), arena.wall_radius, xp=xp)


@dataclasses.dataclass(frozen=True, eq=False)
class Env:
    """The Pioneer 2 in one arena. Build with :func:`make_env`."""

    arena: Arena
    config: EnvConfig
    mj_model: mujoco.MjModel
    mjx_model: Any

    @property
    def start_poses(self) -> np.ndarray:
        """(k, 3) start poses (x, y, yaw): k = 3 for ``corridor``, 1 for ``openbox``."""
        return self.arena.start_poses

    # -- dynamics -------------------------------------------------------------------
    def reset(self, pose: jax.Array) -> State:
        """Robot at rest at ``pose`` = (x, y, yaw)."""
        data = mjx.make_data(self.mjx_model)
        return State(data=data.replace(qpos=jnp.asarray(pose, data.qpos.dtype)))

    def body_velocity(self, pose: jax.Array, wheel_speeds: jax.Array) -> jax.Array:
        """Differential drive: world (vx, vy, yaw rate) from (left, right) wheel speeds in rad/s."""
        left, right = wheel_speeds[0], wheel_speeds[1]
        forward = robot.WHEEL_RADIUS * (left + right) / 2.0
        turn = robot.WHEEL_RADIUS * (right - left) / robot.AXLE_LENGTH
        return jnp.stack([forward * jnp.cos(pose[2]), forward * jnp.sin(pose[2]), turn])

    def step(self, state: State, wheel_speeds: jax.Array, key: jax.Array | None) -> State:
        """One control step: clip to +-max speed, slip noise from ``key``, then physics.

        The drive is kinematic: each physics step the wheels set the body velocity and the
        walls' contact constraints remove what would go into them (docs/modelling.md).
        ``key=None`` turns slip noise off.
        """
        cfg = self.config
        dtype = state.data.qpos.dtype
        speeds = jnp.clip(jnp.asarray(wheel_speeds, dtype), -cfg.max_wheel_speed, cfg.max_wheel_speed)
        if key is not None:
            slip = jax.random.uniform(key, (2,), dtype, -cfg.slip_noise, cfg.slip_noise)
            speeds = speeds * (1.0 + slip)
        data = state.data
        for _ in range(cfg.substeps):
            data = data.replace(qvel=self.body_velocity(data.qpos, speeds))
            data = mjx.step(self.mjx_model, data)
        return State(data=data)

    # -- sensors ----------------------------------------------------------------------
    def sonar_distances(self, pose: jax.Array) -> jax.Array:
        """(16,) distance from each sonar site along its ray to the nearest wall (1e6 if none)."""
        return sonar_distances(self.arena, pose)

    def bumper_clearance(self, pose: jax.Array) -> jax.Array:
        """(5,) gap between each bumper sphere and the nearest wall (negative = overlap)."""
        dtype = pose.dtype
        centres = geometry.to_world(pose, jnp.asarray(robot.BUMPER_XY, dtype))
        dist = geometry.point_segment_distance(centres, jnp.asarray(self.arena.walls, dtype))
        return dist.min(axis=-1) - self.arena.wall_radius - robot.BUMPER_RADIUS

    def sense(self, state: State, key: jax.Array | None = None) -> tuple[jax.Array, jax.Array]:
        """``(touch, sonar)``: touch (5,) in {0, 1} (u1...u5), sonar (16,) raw in [0, 1024]
        (ds0...ds15 = c1...c16). Noise-free when ``key`` is None."""
        pose = state.pose
        touch = (self.bumper_clearance(pose) < 0.0).astype(pose.dtype)
        sonar = sonar_response(self.sonar_distances(pose), self.config.sonar_noise, key)
        return touch, sonar


def make_env(arena: str = "corridor", config: EnvConfig | None = None, **overrides: Any) -> Env:
    """The Pioneer 2 world in ``arena`` ("corridor" or "openbox").

    ``config`` (default :class:`EnvConfig`) with ``overrides`` replacing its fields; an
    unknown arena or field, or a value out of range, is a ValueError naming the valid ones.
    """
    arena_def = get_arena(arena)
    config = decode(EnvConfig, {**to_plain(config or EnvConfig()), **overrides}, "make_env")
    mj_model = build_model(arena_def, config.control_dt, config.substeps)
    # The MJX copy has no sensors, sites or bumper spheres: sense() computes them in closed form.
    mjx_source = build_model(arena_def, config.control_dt, config.substeps, sensors=False)
    # on this process's own device: in a multi-process run jax.devices()[0] may be another host's
    mjx_model = mjx.put_model(mjx_source, device=jax.local_devices()[0])
    return Env(arena=arena_def, config=config, mj_model=mj_model, mjx_model=mjx_model)


__all__ = ["Env", "EnvConfig", "State", "make_env", "sonar_distances", "sonar_response"]
