"""The kinematic drive's physics step in closed form: MuJoCo's contact model for this robot
written out for what it is, a rigid planar body (x, y, yaw) whose spheres touch capsule walls.

``mjx.step`` runs MuJoCo's generic pipeline: the body tree's kinematics and composite
inertia, every sphere-wall pair's collision and its contact frame, the contacts' Jacobians
through the tree, then the solver and the Euler integrator. For this model every stage but
the solver has a short closed form:

- **inertia** (Featherstone's composite rigid body for one body): the robot's mass ``m`` at
  ``c``, its centre of mass from the axle centre in the world (``BODY_OFFSET_X`` along the
  heading), and its own inertia ``I`` about the vertical give the joint-space mass matrix
  ``[[m, 0, -m c_y], [0, m, m c_x], [-m c_y, m c_x, I + m |c|^2]]``;
- **bias force** (Coriolis and centrifugal, MuJoCo's ``qfrc_bias``): ``-m w^2 c`` on the slides
  for a yaw rate ``w``, none on the hinge;
- **contacts**: each colliding sphere against each wall's centre segment (MuJoCo's
  sphere-capsule test: the closest point, the normal, the signed distance), the
  ``max_contact_points`` deepest kept, each one frictionless row ``J = -n . (dp/dq)`` with
  ``dp/dq`` the rigid body's point Jacobian ``[e_x, e_y, e_z x (p - axle)]``;
- **constraint parameters**: MJX's own impedance and reference (``constraint._kbi``) from
  the geoms' solref and solimp and the body's ``invweight0``;
- **solver and integrator**: MJX's own Newton solver (``solver.solve``, one iteration and
  one line-search step, as configured in model.py) on these rows, then semi-implicit Euler.

The result is MuJoCo's step to float32 rounding, not bit for bit: the closed forms round
otherwise than the tree's quaternions and frames (tests/test_closed_form.py bounds the
difference on states in and out of contact), and the same bits whatever shares its batch:
walls shared by the batch (a program's constants) or per trial, padded or not. It is the
kinematic drive's step (``env.kinematic_physics_step``); the dynamic drive's frictional
contacts stay with MJX's (``env.physics_step``). docs/modelling.md ("Physics") gives the
choice and its measured agreement; docs/speed.md its cost.
"""

from __future__ import annotations

import dataclasses

import jax
import jax.numpy as jnp
import mujoco
import numpy as np
from mujoco.mjx._src import constraint, math, solver

from aspjax import numerics
from aspjax.sim import lean_stages, small_linalg

#: MuJoCo's ``math.closest_segment_point`` guards a zero-length segment with this.
_SEGMENT_EPSILON = 1e-6


@dataclasses.dataclass(frozen=True)
class PlanarBody:
    """What the closed form needs of a compiled model, read from it (:func:`planar_body`)."""

    mass: float  # kg
    com_x: float  # m, the centre of mass on the robot's x axis from the axle centre (negative: behind it)
    inertia: float  # kg m^2, about the vertical through the centre of mass
    invweight: float  # MuJoCo's body_invweight0 (translation), the contact rows' weight
    spheres: tuple[int, ...]  # the robot's colliding geoms (spheres), read from the model at each step
    solref: np.ndarray  # (2,) the robot-wall contacts' (equal for every pair here)
    solimp: np.ndarray  # (5,)
    max_contacts: int  # the deepest pairs kept (the model's max_contact_points, at most every pair)
    timestep: float  # s
    n_walls: int  # the world body's capsules, the model's first geoms


def planar_body(mjx_model) -> PlanarBody:
    """The :class:`PlanarBody` of ``mjx_model`` (model.build_mjcf's robot: one body on two
    slides and a hinge, its colliding geoms spheres, the world's capsules first, a limit on
    the contacts); a ValueError names what does not fit."""
    m = mjx_model
    group, n_walls = lean_stages.sphere_capsule_group(m), lean_stages.world_geoms(m)
    if group is None or n_walls is None:
        raise ValueError("the closed form needs the world's capsules first and the robot's spheres after, every pair tested, as the only colliding pairs")
    _, pairs, limit = group
    spheres = tuple(int(i) for i in np.unique(pairs[:, 0]))  # MJX orders a pair sphere first
    if set(pairs[:, 1].tolist()) != set(range(n_walls)) or len(pairs) != len(spheres) * n_walls:
        raise ValueError("the closed form needs every colliding sphere against every wall")
    max_contacts = len(pairs) if limit < 0 else min(limit, len(pairs))  # MJX keeps the deepest `limit` pairs, or all of them
    if m.nbody != 2 or m.nv != 3 or tuple(np.asarray(m.jnt_type)) != (2, 2, 3) or (np.asarray(m.geom_bodyid)[list(spheres)] != 1).any():
        raise ValueError("the closed form needs one body on slide x, slide y and hinge yaw, its spheres on it")
    solref, solimp = np.asarray(m.geom_solref), np.asarray(m.geom_solimp)
    if not (np.all(solref == solref[0]) and np.all(solimp == solimp[0])):
        raise ValueError("the closed form needs one solref and solimp for every geom")
    if np.asarray(m.geom_margin).any() or np.asarray(m.geom_gap).any() or (np.asarray(m.geom_condim) != 1).any():
        raise ValueError("the closed form needs frictionless contacts (condim 1) without margin or gap")
    if m.opt.integrator != mujoco.mjtIntegrator.mjINT_EULER or np.asarray(m.dof_armature).any() or np.asarray(m.dof_damping).any():
        raise ValueError("the closed form needs the Euler integrator and joints without armature or damping")
    if not m.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_GRAVITY and np.asarray(m.opt.gravity).any():
        raise ValueError("the closed form needs gravity off (the plane's problem has none)")
    ipos, inertia = np.asarray(m.body_ipos)[1], np.asarray(m.body_inertia)[1]
    if ipos[1] != 0.0 or not np.allclose(np.asarray(m.body_iquat)[1], [1, 0, 0, 0]):
        raise ValueError("the closed form needs the centre of mass on the robot's x axis, principal axes aligned")
    return PlanarBody(mass=float(np.asarray(m.body_mass)[1]), com_x=float(ipos[0]), inertia=float(inertia[2]),
                      invweight=float(np.asarray(m.body_invweight0)[1, 0]), spheres=spheres, solref=solref[0],
                      solimp=solimp[0], max_contacts=max_contacts, timestep=float(m.opt.timestep), n_walls=n_walls)


def mass_matrix_and_bias(body: PlanarBody, yaw: jax.Array, yaw_rate: jax.Array):
    """``(M (3, 3), qfrc_bias (3,))`` of the planar body at heading ``yaw`` turning at
    ``yaw_rate`` (the module's docstring gives both)."""
    dtype = yaw.dtype
    m = jnp.asarray(body.mass, dtype)
    com_x, com_y = body.com_x * jnp.cos(yaw), body.com_x * jnp.sin(yaw)
    zero = jnp.zeros((), dtype)
    rot = body.inertia + m * (com_x * com_x + com_y * com_y)
    mass = jnp.stack([jnp.stack([m, zero, -m * com_y]), jnp.stack([zero, m, m * com_x]),
                      jnp.stack([-m * com_y, m * com_x, rot])])
    spin = m * yaw_rate * yaw_rate
    return mass, jnp.stack([-spin * com_x, -spin * com_y, zero])


def capsule_walls(body: PlanarBody, model):
    """``(segments (W, 4), radii (W,))`` of the world's capsules in ``model`` (their fields may
    be per-trial data): the centre segments' ends in the plane, as MJX's sphere-capsule test
    places them (the axis from the geom's quaternion, scaled by its half-length)."""
    count = body.n_walls
    axis = jax.vmap(math.quat_to_mat)(model.geom_quat[:count])[:, :2, 2] * model.geom_size[:count, 1:2]
    centre = model.geom_pos[:count, :2]
    return jnp.concatenate([centre - axis, centre + axis], axis=1), model.geom_size[:count, 0]


def deepest_contacts(body: PlanarBody, model, qpos: jax.Array, walls: jax.Array, wall_radii: jax.Array):
    """``(dist (K,), normal (K, 2), point (K, 2))`` of the ``max_contacts`` deepest sphere-wall
    pairs (sphere-major order; the deepest first) for the capsules of centre segments
    ``walls`` (W, 4) and radii ``wall_radii`` (W,): MuJoCo's sphere-capsule distance (negative
    in contact), the normal from the sphere towards the wall and the contact point midway
    into the overlap. The spheres' places and radii are ``model``'s."""
    dtype = qpos.dtype
    spheres = np.asarray(body.spheres)
    cos, sin = jnp.cos(qpos[2]), jnp.sin(qpos[2])
    local = jnp.concatenate([model.geom_pos[spheres, :2], model.geom_size[spheres, :1]], axis=1).astype(dtype)
    centre = jnp.stack([qpos[0] + cos * local[:, 0] - sin * local[:, 1], qpos[1] + sin * local[:, 0] + cos * local[:, 1]], -1)
    start, segment = walls[:, :2], walls[:, 2:] - walls[:, :2]  # (W, 2)
    rel = centre[:, None, :] - start  # (k, W, 2)
    # times the reciprocal, not divided: XLA divides by a wall's value shared by the batch (a
    # program's constant walls) as this multiplication, and by per-trial walls exactly, so a
    # plain division rounds a trial by the program it is in (tests/test_closed_form.py)
    inverse_length_sq = 1.0 / (segment[:, 0] * segment[:, 0] + segment[:, 1] * segment[:, 1] + _SEGMENT_EPSILON)
    along = (rel[..., 0] * segment[:, 0] + rel[..., 1] * segment[:, 1]) * inverse_length_sq
    closest = start + jnp.clip(along, 0.0, 1.0)[..., None] * segment
    gap = closest - centre[:, None, :]
    norm = jnp.sqrt(gap[..., 0] * gap[..., 0] + gap[..., 1] * gap[..., 1])
    normal = jnp.where((norm == 0.0)[..., None], jnp.asarray([1.0, 0.0], dtype), gap / jnp.where(norm == 0.0, 1.0, norm)[..., None])
    radius = local[:, 2:3]
    dist = norm - (radius + wall_radii)
    _, idx = jax.lax.top_k(-dist.reshape(-1), k=body.max_contacts)
    sphere = idx // walls.shape[0]
    dist, normal = dist.reshape(-1)[idx], normal.reshape(-1, 2)[idx]
    point = centre[sphere] + normal * (radius[sphere] + dist[:, None] * 0.5)
    return dist, normal, point


def step(body: PlanarBody, model, data):
    """One physics step of ``data`` (its ``qvel`` set by the kinematic drive) in ``model``:
    ``data`` with the next ``qpos``, ``qvel``, ``qacc`` and ``time``; its other fields are
    not advanced (the engine reads the pose alone)."""
    qpos, qvel = data.qpos, data.qvel
    dtype = qpos.dtype
    mass, bias = mass_matrix_and_bias(body, qpos[2], qvel[2])
    qfrc_smooth = -bias
    qacc_smooth = small_linalg.cho_solve(small_linalg.cho_factor(mass), qfrc_smooth)

    dist, normal, point = deepest_contacts(body, model, qpos, *capsule_walls(body, model))
    active = dist < 0
    lever_x, lever_y = point[:, 0] - qpos[0], point[:, 1] - qpos[1]  # e_z x (p - axle) = (-lever_y, lever_x)
    jac = -jnp.stack([normal[:, 0], normal[:, 1], normal[:, 1] * lever_x - normal[:, 0] * lever_y], -1)
    jac = jac * active[:, None]
    pos_aref = dist * active
    # MJX's make_constraint, row by row: impedance, stiffness and damping from solref/solimp
    k, b, imp = jax.vmap(lambda pos: constraint._kbi(model, jnp.asarray(body.solref, dtype), jnp.asarray(body.solimp, dtype), pos))(dist)
    r = jnp.maximum(body.invweight * (1 - imp) / imp, mujoco.mjMINVAL)
    aref = -b * numerics.matvec(jac, qvel) - k * imp * pos_aref  # a fixed order, whatever the batch (numerics.py)

    solved = data.tree_replace({"qfrc_smooth": qfrc_smooth, "qacc_smooth": qacc_smooth, "_impl.M": mass, "_impl.efc_J": jac,
                                "_impl.efc_D": 1 / r, "_impl.efc_aref": aref})
    with small_linalg.unrolled_cholesky():
        qacc = solver.solve(model, solved).qacc
    qvel_next = qvel + qacc * body.timestep  # MuJoCo's Euler: semi-implicit in velocity
    return data.replace(qpos=qpos + qvel_next * body.timestep, qvel=qvel_next, qacc=qacc, time=data.time + body.timestep)


def physics_step(model, data):
    """:func:`step` with ``model``'s :func:`planar_body`: a drop-in for ``env.physics_step``
    (``mjx.step``) on the kinematic drive's models."""
    return step(planar_body(model), model, data)


__all__ = ["PlanarBody", "capsule_walls", "deepest_contacts", "mass_matrix_and_bias", "physics_step", "planar_body", "step"]
