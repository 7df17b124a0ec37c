"""One compiled rollout per drive, shared by the physics tests (tests/test_sim.py,
tests/test_small_linalg.py).

Every jitted MJX function costs a test run ~5 s of tracing and compiling on a 2-core
machine. These tests drive their robots through the few programs here instead: the walls are
data (every arena padded to :data:`N_WALLS`, :class:`aspjax.sim.env.World`), the robots a
fixed batch of :data:`ROBOTS` and the steps a fixed horizon per drive and precision, so
the physics tests compile one rollout per (drive, precision), not one per test. The
tests that use them share the xdist group ``sim`` (one worker compiles each once).
"""

import functools

import jax
import numpy as np

from aspjax import numerics
from aspjax.sim import make_env

N_WALLS = 25  # the corridor's; the open box is padded with walls out of reach
ROBOTS = 16
#: control steps of each (drive, float64?) program: the longest run a test needs in it
HORIZON = {("kinematic", False): 3060, ("dynamic", False): 2060, ("kinematic", True): 2000, ("dynamic", True): 313}


def padded_env(arena: str, drive_name: str = "kinematic", **fields):
    """``make_env`` with the walls padded to :data:`N_WALLS`: its world runs in :func:`drive_robots`."""
    return make_env(arena, drive=drive_name, n_walls=N_WALLS, **fields)


def make_rollout(drive_name: str):
    """``rollout(world, poses, commands, keys) -> (qpos, qvel, touch)`` per robot and step,
    jitted as the engine's rollouts are (not cached: traced where it is first called, e.g.
    inside a patch)."""
    host = padded_env("corridor", drive_name)  # the model's structure; the walls come from the world argument

    def one(world, pose, commands, key):
        def body(state, xs):
            command, k = xs
            state = host.step(state, command, k, world)
            return state, (state.data.qpos, state.data.qvel, host.sense(state, None, world)[0])

        return jax.lax.scan(body, host.reset(pose), (commands, jax.random.split(key, commands.shape[0])))[1]

    return numerics.jit(jax.vmap(one, in_axes=(None, 0, 0, 0)))  # the engine's compiler options


@functools.cache
def rollout(drive_name: str, x64: bool):
    """The shared :func:`make_rollout` of a drive and precision."""
    return make_rollout(drive_name)


def rollout_inputs(env, poses, commands, seed: int = 0) -> tuple:
    """The rollout's arguments for ``n <= ROBOTS`` robots at ``poses`` (n, 3) in ``env``'s
    world, driven by ``commands`` ((steps, 2) for all, or (n, steps, 2)), padded to the
    program's robots and horizon (idle robots at the first pose, zero commands)."""
    x64 = jax.config.jax_enable_x64
    dtype = np.float64 if x64 else np.float32
    poses = np.asarray(poses, dtype)
    n = len(poses)
    commands = np.broadcast_to(np.asarray(commands, dtype), (n,) + np.shape(commands)[-2:])
    horizon = HORIZON[env.config.drive, x64]
    steps = commands.shape[1]
    assert env.n_walls == N_WALLS and n <= ROBOTS and steps <= horizon, (env.n_walls, n, steps, horizon)
    full = np.zeros((ROBOTS, horizon, 2), dtype)
    full[:n, :steps] = commands
    starts = np.repeat(poses[:1], ROBOTS, axis=0)
    starts[:n] = poses
    return env.world, starts, full, jax.random.split(jax.random.key(seed), ROBOTS)


def drive_robots(env, poses, commands, seed: int = 0, program=None):
    """(qpos, qvel, touch) after each control step, each (n, steps, ...), of the robots of
    :func:`rollout_inputs`; slip noise at the world's level from one key per robot
    (``seed``), none where the world's ``slip_noise`` is 0. Float64 inside
    ``jax.enable_x64``. ``program``: default the shared :func:`rollout` of ``env``'s drive."""
    n, steps = len(poses), np.shape(commands)[-2]
    program = program or rollout(env.config.drive, bool(jax.config.jax_enable_x64))
    return tuple(np.asarray(x)[:n, :steps] for x in program(*rollout_inputs(env, poses, commands, seed)))
