"""The kinematic drive's physics in closed form (aspjax/sim/closed_form.py) against MJX's
generic step: the next state agrees to float32 rounding in and out of contact, with one
colliding sphere and with six, with every pair kept (4 walls) and the deepest 4 of 240, and models it does not describe are refused by name."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from aspjax.sim import closed_form, geometry, make_env, robot
from aspjax.sim import env as env_module
from aspjax.sim.arenas import WALL_RADIUS

#: The robot's centre this far past touching a wall, or short of it (m): in contact with one,
#: two, three or four walls, and free; deeper overlaps put the centre near a wall's centre
#: line, where the contact normal is ill-defined in any implementation.
OVERLAP, CLEARANCE = 0.01, 0.03
STATES = 600


def _states_near_walls(env, n: int, seed: int = 0):
    """``(poses (n, 3), wheel speeds (n, 2))``: the body's centre at a random point of a random
    wall, on either side, from OVERLAP inside to CLEARANCE outside, and no deeper into any
    other wall; random heading and speeds."""
    rng = np.random.default_rng(seed)
    walls = env.arena.walls
    reach = robot.BODY_RADIUS + WALL_RADIUS
    poses = []
    while len(poses) < n:
        w = walls[rng.integers(len(walls))]
        along = w[2:] - w[:2]
        normal = np.array([-along[1], along[0]]) / np.linalg.norm(along)
        centre = w[:2] + rng.uniform(0, 1) * along + rng.choice([-1.0, 1.0]) * (reach + rng.uniform(-OVERLAP, CLEARANCE)) * normal
        if (geometry.point_segment_distance(centre[None], walls, xp=np)[0] - reach).min() < -OVERLAP:
            continue
        yaw = rng.uniform(-np.pi, np.pi)
        poses.append([*(centre - robot.BODY_OFFSET_X * np.array([np.cos(yaw), np.sin(yaw)])), yaw])  # the axle, ahead of the body's centre
    return jnp.asarray(np.array(poses), jnp.float32), jnp.asarray(rng.uniform(-10, 10, (n, 2)), jnp.float32)


# (arena, bumper colliders, the most simultaneous contacts the sample must reach): the open
# box's corners are rarely touched by the sampler, its four walls all kept as MJX keeps them
@pytest.mark.parametrize("arena, bumper_colliders, most", [("bay", False, 2), ("horseshoe", True, 2), ("openbox", False, 1)])
def test_the_closed_form_is_mjx_step_to_float32_rounding(arena, bumper_colliders, most):
    env = make_env(arena, bumper_colliders=bumper_colliders)
    assert len(closed_form.planar_body(env.mjx_model).spheres) == (6 if bumper_colliders else 1)
    poses, speeds = _states_near_walls(env, STATES)
    fields = env.world.model_fields

    def both(pose, wheel_speeds):
        data = env.reset(pose).data
        data = data.replace(qvel=env.body_velocity(data.qpos, wheel_speeds))
        model = env.mjx_model.replace(**{name: jnp.asarray(value) for name, value in fields.items()})  # as Env.step: per-trial walls
        ours, theirs = closed_form.physics_step(model, data), env_module.physics_step(model, data)
        return ours.qpos, theirs.qpos, ours.qvel, theirs.qvel, (theirs._impl.efc_force != 0).sum(), theirs._impl.contact.dist.min()

    qpos, qpos_mjx, qvel, qvel_mjx, active, deepest = (np.asarray(x) for x in jax.jit(jax.vmap(both))(poses, speeds))
    # the sample holds every number of simultaneous contacts MJX's solver sees, and free states
    assert set(np.unique(active)) >= set(range(most + 1)), np.bincount(active)
    assert deepest.min() < -0.005  # and states well into the walls
    # float32 rounding of one step: a few ulps of a 1-m position, of a 1-m/s contact velocity
    np.testing.assert_allclose(qpos, qpos_mjx, rtol=0, atol=1e-5)
    np.testing.assert_allclose(qvel, qvel_mjx, rtol=0, atol=5e-4)
    moving = np.abs(qvel_mjx).max(1) > 0.1
    assert np.median(np.abs(qvel - qvel_mjx).max(1)[moving]) < 1e-6  # most states agree to the last bits


def test_the_step_is_the_same_bits_whatever_shares_its_batch():
    """A sweep holds a program's walls as constants where every trial has the same, as
    per-trial data where they differ, padded to the program's most walls: the step must
    round alike in all three (a division by a wall's value shared by the batch is what XLA
    compiles otherwise: closed_form.deepest_contacts multiplies by the reciprocal)."""
    from aspjax import numerics

    plain, padded = make_env("corridor"), make_env("corridor", n_walls=41)
    poses, speeds = _states_near_walls(plain, 1000, seed=2)

    def step(env, fields):
        def one(pose, wheel_speeds, fields):
            data = env.reset(pose).data
            model = env.mjx_model if fields is None else env.mjx_model.replace(**fields)
            return closed_form.physics_step(model, data.replace(qvel=env.body_velocity(data.qpos, wheel_speeds))).qpos
        return np.asarray(numerics.jit(jax.vmap(one, (0, 0, None if fields is None else 0)))(poses, speeds, fields))

    def per_trial(env):
        return {name: jnp.broadcast_to(jnp.asarray(value), (len(poses),) + np.shape(value)) for name, value in env.world.model_fields.items()}

    constants = step(plain, None)
    for name, got in (("per-trial walls", step(plain, per_trial(plain))), ("padded per-trial walls", step(padded, per_trial(padded)))):
        assert got.tobytes() == constants.tobytes(), f"{name}: {int((got != constants).any(1).sum())} of {len(poses)} states differ"


def test_contact_rows_reproduce_mjx_where_mjx_resolves_them():
    """Deepest pairs and their distances: the same pairs, the same distances to rounding."""
    env = make_env("corridor")
    poses, _ = _states_near_walls(env, 200, seed=1)
    body = closed_form.planar_body(env.mjx_model)
    model = env.mjx_model

    def both(pose):
        data = env_module.physics_step(model, env.reset(pose).data)  # the contacts of the state it steps from
        ours, _, _ = closed_form.deepest_contacts(body, model, pose, *closed_form.capsule_walls(body, model))
        return ours, data._impl.contact.dist

    ours, theirs = (np.asarray(x) for x in jax.jit(jax.vmap(both))(poses))
    np.testing.assert_allclose(ours, theirs, rtol=0, atol=1e-6)


def test_the_capsules_are_the_arenas_walls():
    env = make_env("corridor")
    body = closed_form.planar_body(env.mjx_model)
    segments, radii = closed_form.capsule_walls(body, env.mjx_model)
    ends = np.sort(np.asarray(segments).reshape(-1, 2, 2), axis=1)  # a capsule's axis may run either way
    np.testing.assert_allclose(ends, np.sort(env.arena.walls.reshape(-1, 2, 2), axis=1), atol=1e-6)
    np.testing.assert_allclose(np.asarray(radii), WALL_RADIUS, rtol=1e-6)


def test_models_it_does_not_describe_are_refused_by_name():
    with pytest.raises(ValueError, match="frictionless contacts"):
        closed_form.planar_body(make_env("bay", drive="dynamic").mjx_model)  # the dynamic drive's walls have friction
