"""Planar geometry of the sensors against capsule walls.

Everything in the arena lies in one horizontal plane (docs/modelling.md), where a capsule
wall is a "stadium": the points within ``radius`` of its centre segment. A ray in that
plane meets it exactly where MuJoCo's ``mj_ray`` meets the 3-D capsule (tested).

The functions take an ``xp`` module (``jax.numpy`` by default, ``numpy`` for host code)
so that host-side baselines use the same formulas.
"""

from __future__ import annotations

import jax.numpy as jnp

_NO_HIT = 1e6  # a finite "infinity" keeps min/where gradients and dtypes simple


def ray_stadium_distance(origin, direction, walls, radius, xp=jnp):
    """Distance along each ray to the first wall it meets, or ``_NO_HIT``.

    Worked in each wall's own frame (along / across its centre segment). A ray from
    outside a stadium can first meet only the flat side facing its origin or a round end,
    so one side is tested per wall.

    Args:
      origin: (..., R, 2) ray origins, outside every wall.
      direction: (..., R, 2) unit ray directions.
      walls: (N, 4) wall centre segments x0, y0, x1, y1.
      radius: wall half-thickness.

    Returns:
      (..., R) distances (>= 0); 0 for an origin inside a wall (a sensor pushed into it).
    """
    a = walls[:, :2]
    seg = walls[:, 2:] - a
    length = xp.sqrt(seg[:, 0] * seg[:, 0] + seg[:, 1] * seg[:, 1])  # (N,)
    ux, uy = seg[:, 0] / length, seg[:, 1] / length  # along; across is (-uy, ux)
    rel_x = origin[..., :, None, 0] - a[:, 0]  # (..., R, N)
    rel_y = origin[..., :, None, 1] - a[:, 1]
    dx, dy = direction[..., :, None, 0], direction[..., :, None, 1]
    o_al = rel_x * ux + rel_y * uy
    o_ac = rel_y * ux - rel_x * uy
    d_al = dx * ux + dy * uy
    d_ac = dy * ux - dx * uy

    # flat side facing the origin, at across = +-radius
    side = xp.where(o_ac >= 0, radius, -radius)
    toward = d_ac * side < 0
    t_side = (side - o_ac) / xp.where(toward, d_ac, 1.0)
    s = o_al + t_side * d_al
    hit_side = toward & (t_side >= 0) & (s >= 0) & (s <= length)
    best = xp.where(hit_side, t_side, _NO_HIT)

    inside = (xp.abs(o_ac) < radius) & (o_al >= 0) & (o_al <= length)

    # round ends, in the world frame (the same quadratic; ~2x faster than in the wall's
    # frame when the walls are per-trial data: docs/speed.md)
    r2 = radius * radius
    far_x = origin[..., :, None, 0] - walls[:, 2]  # (..., R, N): from the end at along = length
    far_y = origin[..., :, None, 1] - walls[:, 3]
    for ex, ey in ((rel_x, rel_y), (far_x, far_y)):  # rel_*: from the end at along = 0
        half_b = ex * dx + ey * dy
        c = ex * ex + ey * ey - r2
        disc = half_b * half_b - c
        root = -half_b - xp.sqrt(xp.maximum(disc, 0.0))
        best = xp.minimum(best, xp.where((disc >= 0) & (root >= 0), root, _NO_HIT))
        inside = inside | (c < 0)
    return xp.min(xp.where(inside, 0.0, best), axis=-1)


def point_segment_distance(points, walls, xp=jnp):
    """Distance from each point to each wall's centre segment.

    Args:
      points: (..., P, 2).
      walls: (N, 4).

    Returns:
      (..., P, N) distances.
    """
    px, py = points[..., :, None, 0], points[..., :, None, 1]  # (..., P, 1)
    ax, ay = walls[:, 0], walls[:, 1]
    sx, sy = walls[:, 2] - ax, walls[:, 3] - ay
    # components written out, not xp.sum: see aspjax/numerics.py
    t = xp.clip(((px - ax) * sx + (py - ay) * sy) / (sx * sx + sy * sy), 0.0, 1.0)
    dx, dy = px - (ax + t * sx), py - (ay + t * sy)
    return xp.sqrt(dx * dx + dy * dy)


def to_world(pose, local_xy, xp=jnp):
    """Robot-frame points (P, 2) to the world, for poses (..., 3) = (x, y, yaw)."""
    c, s = xp.cos(pose[..., 2]), xp.sin(pose[..., 2])
    x = pose[..., None, 0] + c[..., None] * local_xy[:, 0] - s[..., None] * local_xy[:, 1]
    y = pose[..., None, 1] + s[..., None] * local_xy[:, 0] + c[..., None] * local_xy[:, 1]
    return xp.stack([x, y], axis=-1)


def directions(pose, local_angle, xp=jnp):
    """Unit world directions (..., P, 2) of robot-frame angles (P,)."""
    angle = pose[..., None, 2] + local_angle
    return xp.stack([xp.cos(angle), xp.sin(angle)], axis=-1)
