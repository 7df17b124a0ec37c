"""Two of MJX's stages for this model, without work it does not need: the same bits as
``mjx.step`` (tests/test_sim.py compares every field of the next state).

- **Kinematics.** MJX's ``smooth.kinematics`` places every geom in the world frame every
  step, the 16 walls of the world body too, whose frames never change. Here the bodies'
  frames are MJX's own (its kinematics run with no geoms); a world-body geom's frame is
  ``support.local_to_global`` of the world body's own frame (``body_pos[0]``,
  ``body_quat[0]``, what MJX's body tree returns for it unchanged) and so, with the model
  compiled in, a constant of the program; the robot's geoms are placed as MJX places them.
- **Collision.** MJX's ``collision_driver.collision`` computes every sphere-capsule
  pair's distance, point and contact frame, then keeps the ``max_contact_points`` deepest
  (``top_k``) and gathers every field of the contact at them. Here the frame
  (``math.make_frame``: a normalisation and two cross products per pair) is made only for
  the kept pairs, from their gathered normals. Every other field is gathered as MJX
  gathers it, and the walls' frames are read from the data as MJX reads them. Constants in
  either place move bits: the walls' frames above let XLA fold the segment arithmetic
  (distances moved by an ulp), and the mixed solref and solimp, the same for every pair
  here, broadcast from one row let it fold ``pow(x, 2)`` into ``x * x`` in the contact
  impedance (shallow contacts moved). The test catches both.

Each kept value is computed by the same operations on the same values as MJX's. Any other
model (several kinds of pair, explicit pairs, a broad phase, no limit on the contacts;
mocap bodies, or world geoms after a body's) runs MJX's own stage. The stages call MJX's
own private helpers (``_geom_groups``, ``_contact_groups``, ``_sphere_sphere``) of the
pinned mujoco-mjx; the test is what says they still mean what they meant.
"""

from __future__ import annotations

import contextlib
import threading

import jax
import jax.numpy as jnp
import numpy as np
from mujoco.mjx._src import collision_driver, math, smooth, support
from mujoco.mjx._src.collision_primitive import _sphere_sphere
from mujoco.mjx._src.types import GeomType

_SWAP_LOCK = threading.RLock()


def world_geoms(m) -> int | None:
    """How many geoms of ``m`` belong to the world body, when they come first (the lean
    kinematics' precondition), else None."""
    bodyid = np.asarray(m.geom_bodyid)
    count = int((bodyid == 0).sum())
    if m.nmocap or count == 0 or (bodyid[:count] != 0).any():
        return None
    return count


def world_geom_frames(m, count: int):
    """``(pos (count, 3), mat (count, 3, 3))`` of the first ``count`` geoms, those of the
    world body, as MJX's kinematics computes them from the world body's frame."""
    pos = jnp.broadcast_to(m.body_pos[0], (count, 3))
    quat = jnp.broadcast_to(m.body_quat[0], (count, 4))
    return jax.vmap(support.local_to_global)(pos, quat, m.geom_pos[:count], m.geom_quat[:count])


def kinematics(m, d):
    """``smooth.kinematics(m, d)``, the same bits, with the world body's geoms placed from
    the model alone (:func:`world_geom_frames`); MJX's own stage where :func:`world_geoms` is None."""
    count = world_geoms(m)
    if count is None or not m.ngeom:
        return _MJX_KINEMATICS(m, d)
    d = _MJX_KINEMATICS(m.replace(ngeom=0), d)  # the bodies, joints and sites; no geoms
    world_pos, world_mat = world_geom_frames(m, count)
    bodies = m.geom_bodyid[count:]
    pos, mat = jax.vmap(support.local_to_global)(d.xpos[bodies], d.xquat[bodies], m.geom_pos[count:], m.geom_quat[count:])
    return d.replace(geom_xpos=jnp.concatenate([world_pos, pos]), geom_xmat=jnp.concatenate([world_mat, mat]))


def sphere_capsule_group(m):
    """``(FunctionKey, geom pairs (n, 3), contact limit)`` of ``m`` when its only colliding
    pairs are spheres against capsules, every one tested (no explicit pairs, no
    ``max_geom_pairs``), else None. The limit is -1 when the model sets none."""
    groups = collision_driver._geom_groups(m)
    if len(groups) != 1:
        return None
    (key, pairs), = groups.items()
    pairs = np.array(pairs)
    if (tuple(int(t) for t in key.types) != (int(GeomType.SPHERE), int(GeomType.CAPSULE)) or (pairs[:, 2] != -1).any()
            or collision_driver._numeric(m, "max_geom_pairs") > -1):
        return None
    return key, pairs, collision_driver._numeric(m, "max_contact_points")


def lean_group(m):
    """The one sphere-capsule group of ``m`` (its FunctionKey, geom pairs and contact
    limit) when the lean stage applies to it (:func:`sphere_capsule_group`, with fewer
    contacts kept than pairs), else None."""
    group = sphere_capsule_group(m)
    if group is None or not -1 < group[2] < len(group[1]):
        return None
    return group


def collision(m, d):
    """``collision_driver.collision(m, d)``, the same contacts, for a model with one
    sphere-capsule group (:func:`lean_group`); MJX's own stage otherwise."""
    group = lean_group(m) if d._impl.ncon else None
    if group is None:
        return _MJX_COLLISION(m, d)
    key, pairs, limit = group
    contact = collision_driver._contact_groups(m, d)[key]
    sphere, cap = pairs[:, 0], pairs[:, 1]

    def dist_pos_normal(sphere_pos, sphere_size, cap_pos, cap_mat, cap_size):
        # collision_primitive.sphere_capsule up to its make_frame
        segment = cap_mat[:, 2] * cap_size[1]
        pt = math.closest_segment_point(cap_pos - segment, cap_pos + segment, sphere_pos)
        return _sphere_sphere(sphere_pos, sphere_size[0], pt, cap_size[0])

    # the walls' frames read from the data, as MJX reads them: taken as the model's constants
    # (world_geom_frames), XLA folds the segment arithmetic and moves the distances' last bits
    dist, pos, normal = jax.vmap(dist_pos_normal)(d.geom_xpos[sphere], m.geom_size[sphere], d.geom_xpos[cap], d.geom_xmat[cap],
                                                  m.geom_size[cap])
    _, idx = jax.lax.top_k(-dist, k=limit)
    kept = jax.tree_util.tree_map(lambda x: x[idx], contact.replace(dist=dist, pos=pos, frame=normal))
    kept = kept.replace(frame=jax.vmap(math.make_frame)(kept.frame))
    return d.tree_replace({"_impl.contact": kept})


_MJX_COLLISION = collision_driver.collision
_MJX_KINEMATICS = smooth.kinematics


@contextlib.contextmanager
def lean_stages():
    """Within this context MJX's forward pass calls :func:`kinematics` and :func:`collision`
    for those stages (trace ``mjx.step`` inside it). Other threads entering the context
    wait; MJX's own stages are back on exit."""
    with _SWAP_LOCK:
        smooth.kinematics, collision_driver.collision = kinematics, collision
        try:
            yield
        finally:
            smooth.kinematics, collision_driver.collision = _MJX_KINEMATICS, _MJX_COLLISION


__all__ = ["collision", "kinematics", "lean_group", "lean_stages", "sphere_capsule_group", "world_geom_frames", "world_geoms"]
