"""Drawing primitives: walls, dead-end zones, the robot's footprint, bumpers and sonar rays
(to their first hit, at most 0.5 m), from an :class:`aspjax.sim.Arena` and poses. matplotlib
is imported when something is drawn (aspjax/figure.py says why)."""

from __future__ import annotations

import numpy as np

from aspjax.sim import robot
from aspjax.sim.arenas import HALF_SIZE, Arena


def draw_walls(ax, arena: Arena, color="0.35") -> None:
    """Each capsule wall as a filled stadium (one collection: the curved walls are many
    segments, and a patch each made the trajectory figure take ~1 s)."""
    from matplotlib import patches
    from matplotlib.collections import PatchCollection

    r = arena.wall_radius
    shapes = []
    for x0, y0, x1, y1 in arena.walls:
        d = np.array([x1 - x0, y1 - y0])
        n = np.array([-d[1], d[0]]) / np.linalg.norm(d) * r
        quad = [(x0 + n[0], y0 + n[1]), (x1 + n[0], y1 + n[1]), (x1 - n[0], y1 - n[1]), (x0 - n[0], y0 - n[1])]
        shapes.append(patches.Polygon(quad, closed=True))
        shapes += [patches.Circle((cx, cy), r) for cx, cy in ((x0, y0), (x1, y1))]
    ax.add_collection(PatchCollection(shapes, facecolor=color, edgecolor="none", linewidths=0))


def draw_robot(ax, arena: Arena, pose: np.ndarray, label: str | None = None, rays: bool = True) -> None:
    """Footprint, bumpers and (optionally) sonar rays, to their first hit in ``arena``, of
    the robot at ``pose``."""
    from matplotlib import patches

    from aspjax.sim import geometry, sonar_distances  # the closed-form sensors (JAX's and NumPy's): only the robot needs them

    body = geometry.to_world(pose, np.array([[robot.BODY_OFFSET_X, 0.0]]), xp=np)[0]
    ax.add_patch(patches.Circle(body, robot.BODY_RADIUS, fill=False, ec="tab:red", lw=1.2))
    heading = np.array([np.cos(pose[2]), np.sin(pose[2])])
    ax.arrow(pose[0], pose[1], 0.15 * heading[0], 0.15 * heading[1], width=0.008, color="tab:red", length_includes_head=True)
    for centre in geometry.to_world(pose, robot.BUMPER_XY, xp=np):
        ax.add_patch(patches.Circle(centre, robot.BUMPER_RADIUS, color="tab:blue", alpha=0.45, lw=0))
    if rays:
        origins = geometry.to_world(pose, robot.SONAR_XY, xp=np)
        dirs = geometry.directions(pose, robot.SONAR_ANGLE, xp=np)
        dist = np.minimum(sonar_distances(arena, np.asarray(pose, np.float64), xp=np), robot.SONAR_RANGE)
        for o, d, length in zip(origins, dirs, dist):
            ax.plot([o[0], o[0] + length * d[0]], [o[1], o[1] + length * d[1]], color="red", lw=0.6, alpha=0.8)
    if label:
        ax.annotate(label, pose[:2] + np.array([0.0, 0.27]), ha="center", fontsize=11, weight="bold")


def setup_axes(ax, arena: Arena) -> None:
    """The floor of ``arena`` with its walls and (shaded) dead-end zones, equal aspect."""
    from matplotlib import patches

    for x0, y0, x1, y1 in arena.dead_end_zones:
        ax.add_patch(patches.Rectangle((x0, y0), x1 - x0, y1 - y0, color="gold", alpha=0.18, lw=0))
    draw_walls(ax, arena)
    m = HALF_SIZE + 0.08
    ax.set_xlim(-m, m)
    ax.set_ylim(-m, m)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
