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

from aspjax.decoding import InvalidValue, data_field, decode, require, structure_field, to_plain
from aspjax.sim import closed_form, drive, geometry, lean_stages, robot, small_linalg
from aspjax.sim.arenas import ARENAS, WALL_RADIUS, Arena, get_arena, padded_walls, padded_zones
from aspjax.sim.model import build_model


MAX_SUBSTEPS = 64


@dataclasses.dataclass(frozen=True)
class EnvConfig:
    """One description of a world (the sweep config's ``world:`` section): its geometry, the
    robot's timing, noise and drive. ``make_env(world)`` builds it; ``make_env("bay",
    **fields)`` is a shorthand. Each field that a study may vary says its role
    (:func:`aspjax.decoding.field_roles`): per-trial ``data`` (one compiled program serves
    every value: walls, noise) or program ``structure`` (one program per value)."""

    arena: str = data_field("corridor")  # a layout of aspjax.sim.arenas.ARENAS
    corridor_width: float | None = data_field(None)  # m, wall face to wall face; null: the layout's default (0.7)
    dead_end_depth: float | None = data_field(None)  # m, straight length of each dead end; null: the layout's default (0.2)
    control_dt: float = robot.CONTROL_DT  # s per control step
    substeps: int = 1  # physics steps per control step (docs/modelling.md)
    slip_noise: float = data_field(robot.SLIP_NOISE)  # +- fraction of each wheel's commanded speed
    sonar_noise: float = data_field(robot.SONAR_NOISE)  # lookup-table noise fraction at the range
    max_wheel_speed: float = robot.MAX_WHEEL_SPEED  # rad/s
    bumper_colliders: bool = structure_field(False)  # True: the bumper spheres collide with the walls, as in Webots (docs/modelling.md)
    drive: str = structure_field("kinematic")  # "kinematic": wheels set the velocity; "dynamic": they push through friction (drive.py)

    def __post_init__(self):
        require(self.arena in ARENAS, "arena", f"has unknown value {self.arena!r}; valid: {', '.join(sorted(ARENAS))}")
        try:
            self.arena_geometry()
        except ValueError as err:
            raise InvalidValue("corridor_width" if "width" in str(err) else "dead_end_depth", f"is out of range: {err}") from None
        require(0 < self.control_dt <= 1.0, "control_dt", f"must be in (0, 1] seconds, got {self.control_dt!r}")
        require(1 <= self.substeps <= MAX_SUBSTEPS, "substeps",
                f"must be in 1..{MAX_SUBSTEPS} (each substep is traced and compiled into the step), got {self.substeps!r}")
        require(0.0 <= self.slip_noise < 1.0, "slip_noise", f"must be in [0, 1), got {self.slip_noise!r}")
        require(0.0 <= self.sonar_noise < 1.0, "sonar_noise", f"must be in [0, 1), got {self.sonar_noise!r}")
        require(self.drive in drive.DRIVES, "drive", f"must be one of {', '.join(drive.DRIVES)}, got {self.drive!r}")
        require(0 < self.max_wheel_speed <= 100.0, "max_wheel_speed",
                f"must be in (0, 100] rad/s (the Pioneer 2's is {robot.MAX_WHEEL_SPEED:g}), got {self.max_wheel_speed!r}")

    def arena_geometry(self) -> Arena:
        """The :class:`aspjax.sim.arenas.Arena` this world's geometry fields describe."""
        return get_arena(self.arena, self.corridor_width, self.dead_end_depth)


#: The mjx.Model fields that change with the arena's walls (every other field is the same
#: for arenas with the same number of walls): they are per-trial data, so trials in
#: different arenas run in one compiled program (as MuJoCo Playground batches models).
#: (``_impl.geom_rbound_hfield`` differs too, but is static and read for height fields only.)
WALL_MODEL_FIELDS = ("geom_pos", "geom_quat", "geom_size", "geom_rbound", "geom_aabb")


@jax.tree_util.register_dataclass
@dataclasses.dataclass(frozen=True)
class World:
    """What differs between the worlds of one compiled program, as arrays: the arena's walls
    (padded to a common count with walls out of reach), its dead-end zones (padded with empty
    boxes), the noise levels and the MJX model's wall fields. Build with :meth:`Env.world`."""

    walls: jax.Array  # (W, 4) capsule centre lines
    dead_end_zones: jax.Array  # (Z, 4)
    slip_noise: jax.Array  # () fraction
    sonar_noise: jax.Array  # () fraction
    model_fields: dict  # WALL_MODEL_FIELDS -> mjx.Model arrays


@jax.tree_util.register_dataclass
@dataclasses.dataclass(frozen=True)
class State:
    """Simulation state: the MJX data (qpos = x, y, yaw of the axle centre)."""

    data: mjx.Data

    @property
    def pose(self) -> jax.Array:
        """(x, y, yaw) of the robot: the first three joint positions."""
        return self.data.qpos[:3]


def physics_step(model: Any, data: mjx.Data) -> mjx.Data:
    """``mjx.step`` with its 3x3 Cholesky factorisations and solves unrolled
    (small_linalg.py: LAPACK's per-matrix calls were a quarter of an env-step on the CPU),
    its kinematics placing the static walls from the model and its collision stage
    without the work on dropped pairs (lean_stages.py); the same bits as ``mjx.step``."""
    with small_linalg.unrolled_cholesky(), lean_stages.lean_stages():
        return mjx.step(model, data)


#: The kinematic drive's physics step: MuJoCo's contact model for this robot in closed form
#: (closed_form.py), ``mjx.step`` to float32 rounding at about a quarter of its cost; the dynamic
#: drive's frictional contacts take :func:`physics_step`.
kinematic_physics_step = closed_form.physics_step


def sonar_response(distance: jax.Array, noise_fraction: float = 0.0, key: jax.Array | None = None,
                   normal: jax.Array | None = None) -> jax.Array:
    """Webots lookup table [0 m -> 1024 (noise 0), 0.5 m -> 0 (noise 0.1)].

    Response ``1024 (1 - d / 0.5)``, 0 beyond 0.5 m; Gaussian noise of standard deviation
    ``(noise fraction interpolated at d) * response`` (Webots' lookup-table semantics),
    clipped to [0, 1024]. The standard normals are ``normal`` if given (drawn ahead:
    :func:`sonar_normals`), else drawn from ``key``; noise-free when both are None.
    """
    frac = jnp.clip(distance / robot.SONAR_RANGE, 0.0, 1.0)
    response = robot.SONAR_MAX_RESPONSE * (1.0 - frac)
    if normal is None and key is None:
        return response
    sigma = noise_fraction * frac * response
    normal = sonar_normals(key, distance.shape, distance.dtype) if normal is None else normal
    noisy = response + sigma * normal
    return jnp.clip(noisy, 0.0, robot.SONAR_MAX_RESPONSE)


def sonar_normals(key: jax.Array, shape: tuple = (len(robot.SONAR_TABLE),), dtype=jnp.float32) -> jax.Array:
    """Standard normals of the sonar noise (:func:`sonar_response`), one per reading: (16,)
    for one control step."""
    return jax.random.normal(key, shape, dtype)


def slip_uniforms(key: jax.Array, slip_noise, dtype=jnp.float32) -> jax.Array:
    """(2,) one control step's slip of the two wheels, uniform in +-``slip_noise`` (:meth:`Env.step`)."""
    return jax.random.uniform(key, (2,), dtype, -slip_noise, slip_noise)


def sonar_distances(arena: Arena | None, pose, xp=jnp, walls=None):
    """(16,) distance from each sonar site of the robot at ``pose`` along its ray to the
    nearest wall of ``arena`` (or of the ``walls`` array; 1e6 if none); ``xp=numpy`` for host
    code (figures)."""
    dtype = pose.dtype
    walls = arena.walls if walls is None else walls
    origins = geometry.to_world(pose, xp.asarray(robot.SONAR_XY, dtype), xp=xp)
    dirs = geometry.directions(pose, xp.asarray(robot.SONAR_ANGLE, dtype), xp=xp)
    if xp is jnp:  # computed once per ray: fused into the ray-wall kernels, XLA redoes their sines for every wall
        origins, dirs = jax.lax.optimization_barrier((origins, dirs))
    return geometry.ray_stadium_distance(origins, dirs, xp.asarray(walls, dtype), WALL_RADIUS, xp=xp)


@dataclasses.dataclass(frozen=True, eq=False)
class Env:
    """The Pioneer 2 in one arena. Build with :func:`make_env`."""

    arena: Arena
    config: EnvConfig
    mj_model: mujoco.MjModel
    mjx_model: Any

    n_walls: int  # walls in the model, the arena's padded with walls out of reach
    n_zones: int
    wall_fields: dict  # WALL_MODEL_FIELDS -> host copies of mjx_model's (dtype and shape as MJX has them)

    @property
    def start_poses(self) -> np.ndarray:
        """(k, 3) named start poses (x, y, yaw): 3 for the default ``corridor``, 1 for ``openbox``."""
        return self.arena.start_poses

    @property
    def world(self) -> World:
        """This env's :class:`World` (its arena padded to ``n_walls`` walls, its noise), as
        host (NumPy) arrays: a sweep stacks the worlds of its trials on the host and puts
        them on the devices once, with the wave (aspjax.sweep.driver)."""
        return World(
            walls=np.asarray(padded_walls(self.arena, self.n_walls), np.float32),
            dead_end_zones=np.asarray(padded_zones(self.arena, self.n_zones), np.float32),
            slip_noise=np.float32(self.config.slip_noise),
            sonar_noise=np.float32(self.config.sonar_noise),
            model_fields=dict(self.wall_fields),
        )

    # -- dynamics -------------------------------------------------------------------
    def reset(self, pose: jax.Array) -> State:
        """Robot at rest at ``pose`` = (x, y, yaw)."""
        data = mjx.make_data(self.mjx_model)
        return State(data=data.replace(qpos=jnp.asarray(pose, data.qpos.dtype)))

    def body_velocity(self, pose: jax.Array, wheel_speeds: jax.Array) -> jax.Array:
        """Differential drive: world (vx, vy, yaw rate) from (left, right) wheel speeds in rad/s."""
        return drive.kinematic_velocity(pose, wheel_speeds, xp=jnp)

    def step(self, state: State, wheel_speeds: jax.Array, key: jax.Array | None, world: World | None = None,
             slip: jax.Array | None = None) -> State:
        """One control step: clip to +-max speed, slip noise from ``key``, then physics.

        Kinematic drive: each physics step the wheels set the body velocity and the walls'
        contact constraints remove what would go into them (:data:`kinematic_physics_step`,
        MuJoCo's contact model in closed form). Dynamic drive: each physics step
        the wheels' ground friction is applied as a force (drive.traction_force) and MuJoCo
        integrates the body, walls pushing back with friction (docs/modelling.md).
        ``key=None`` turns slip noise off; ``slip`` gives it drawn ahead
        (:func:`slip_uniforms`). ``world`` (default: this env's) gives the walls and the
        noise level, so one compiled step serves trials in different arenas.
        """
        cfg = self.config
        world = self.world if world is None else world
        dtype = state.data.qpos.dtype
        speeds = jnp.clip(jnp.asarray(wheel_speeds, dtype), -cfg.max_wheel_speed, cfg.max_wheel_speed)
        if slip is not None or key is not None:
            slip = slip_uniforms(key, world.slip_noise, dtype) if slip is None else slip
            speeds = speeds * (1.0 + slip)
        # as JAX arrays: MJX reads NumPy model fields as static and would mix them with traced values
        model = self.mjx_model.replace(**{name: jnp.asarray(value) for name, value in world.model_fields.items()})
        data = state.data
        dt = cfg.control_dt / cfg.substeps
        for _ in range(cfg.substeps):
            if cfg.drive == "dynamic":
                data = data.replace(qfrc_applied=drive.traction_force(data.qpos, data.qvel, speeds, dt, xp=jnp))
                data = physics_step(model, data)
            else:
                data = kinematic_physics_step(model, data.replace(qvel=self.body_velocity(data.qpos, speeds)))
        return State(data=data)

    # -- sensors ----------------------------------------------------------------------
    def sonar_distances(self, pose: jax.Array, world: World | None = None) -> jax.Array:
        """(16,) distance from each sonar site along its ray to the nearest wall (1e6 if none)."""
        return sonar_distances(None, pose, walls=(self.world if world is None else world).walls)

    def bumper_clearance(self, pose: jax.Array, world: World | None = None) -> jax.Array:
        """(5,) gap between each bumper sphere and the nearest wall (negative = overlap)."""
        dtype = pose.dtype
        walls = (self.world if world is None else world).walls
        centres = jax.lax.optimization_barrier(geometry.to_world(pose, jnp.asarray(robot.BUMPER_XY, dtype)))  # as the sonar's
        dist = geometry.point_segment_distance(centres, jnp.asarray(walls, dtype))
        return dist.min(axis=-1) - WALL_RADIUS - robot.BUMPER_RADIUS

    def sense(self, state: State, key: jax.Array | None = None, world: World | None = None,
              normal: jax.Array | None = None) -> tuple[jax.Array, jax.Array]:
        """``(touch, sonar)``: touch (5,) in {0, 1} (u1...u5), sonar (16,) raw in [0, 1024]
        (ds0...ds15 = c1...c16). The noise's normals from ``normal`` (drawn ahead) or
        ``key``; noise-free when both are None."""
        world = self.world if world is None else world
        pose = state.pose
        touch = (self.bumper_clearance(pose, world) < 0.0).astype(pose.dtype)
        sonar = sonar_response(self.sonar_distances(pose, world), world.sonar_noise, key, normal)
        return touch, sonar


def make_env(world: EnvConfig | str = "corridor", *, n_walls: int | None = None, n_zones: int | None = None, **fields: Any) -> Env:
    """The Pioneer 2 in the world ``world`` describes: an :class:`EnvConfig`, or the name of
    an arena of :data:`aspjax.sim.arenas.ARENAS` (the other fields at their defaults).

    ``fields`` replace the description's fields (e.g. ``corridor_width=0.9``,
    ``drive="dynamic"``); an unknown arena or field, or a value out of range, is a
    ValueError naming the valid ones. ``n_walls`` / ``n_zones`` pad the walls and dead-end
    zones to a count shared by the worlds of one compiled program (default: the arena's own).
    """
    if isinstance(world, EnvConfig) and not fields:
        config = world  # decoded and checked already: not decoded again
    else:
        base = {"arena": world} if isinstance(world, str) else to_plain(world)
        config = decode(EnvConfig, {**base, **fields}, "make_env")  # an unknown arena or field: one line naming the valid ones
    arena_def = config.arena_geometry()
    n_walls = len(arena_def.walls) if n_walls is None else n_walls
    n_zones = max(1, len(arena_def.dead_end_zones)) if n_zones is None else n_zones
    walls = dataclasses.replace(arena_def, walls=padded_walls(arena_def, n_walls))
    mj_model = build_model(walls, config.control_dt, config.substeps, bumper_colliders=config.bumper_colliders, drive=config.drive)
    # The MJX copy has no sensors or sites (sense() computes them in closed form), and bumper
    # spheres only when they collide.
    mjx_source = build_model(walls, config.control_dt, config.substeps, sensors=False, bumper_colliders=config.bumper_colliders,
                             drive=config.drive)
    # on this process's own device: in a multi-process run jax.devices()[0] may be another host's
    mjx_model = mjx.put_model(mjx_source, device=jax.local_devices()[0])
    # the world's wall fields from the host model, as put_model converts them (its dtype,
    # e.g. float32 without x64, and shape), so the world never leaves the host before a wave
    wall_fields = {name: np.asarray(getattr(mjx_source, name), getattr(mjx_model, name).dtype).reshape(getattr(mjx_model, name).shape)
                   for name in WALL_MODEL_FIELDS}
    return Env(arena=arena_def, config=config, mj_model=mj_model, mjx_model=mjx_model, n_walls=n_walls, n_zones=n_zones,
               wall_fields=wall_fields)


__all__ = ["Env", "EnvConfig", "State", "World", "kinematic_physics_step", "make_env", "physics_step", "sonar_distances", "sonar_response"]
