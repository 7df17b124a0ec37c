"""The paper's arenas as wall segments (defined once; the MJCF, the ray cast and the
figures all read them).

World frame: z up, the 2 m x 2 m floor is [-1, 1]^2. Every wall is a capsule lying in the
sensor plane: its centre line is a segment, its half-thickness WALL_RADIUS. Wall faces are
what the numbers below describe; centre lines sit WALL_RADIUS behind them.
"""

from __future__ import annotations

import dataclasses

import numpy as np

WALL_RADIUS = 0.025  # m: 5 cm thick walls
HALF_SIZE = 1.0  # m: the floor is 2 m x 2 m

# corridor arena (paper, Section 4): see docs/modelling.md for the layout and its reasons
CORRIDOR_WIDTH = 0.7  # m, wall face to wall face (docs/modelling.md: turning room)
OBSTACLE_MIN = -0.2  # obstacle faces: x, y in [OBSTACLE_MIN, OBSTACLE_MAX]
OBSTACLE_MAX = HALF_SIZE - CORRIDOR_WIDTH  # 0.3
INNER_ARC_RADIUS = 0.3  # rounded top-right corner of the obstacle (face radius)
ARC_CENTRE = (OBSTACLE_MAX - INNER_ARC_RADIUS, OBSTACLE_MAX - INNER_ARC_RADIUS)  # (0, 0)
ARC_SEGMENTS = 8  # capsules per 90 degrees of arc


@dataclasses.dataclass(frozen=True)
class Arena:
    """Static description of an arena."""

    name: str
    walls: np.ndarray  # (n, 4) capsule centre lines x0, y0, x1, y1 (m)
    start_poses: np.ndarray  # (k, 3) x, y, yaw (m, m, rad)
    dead_end_zones: np.ndarray  # (z, 4) boxes x_min, y_min, x_max, y_max (m)
    wall_radius: float = WALL_RADIUS


def _box_walls(half: float) -> list[tuple[float, float, float, float]]:
    c = half + WALL_RADIUS
    return [(-c, -c, c, -c), (c, -c, c, c), (c, c, -c, c), (-c, c, -c, -c)]


def _arc(cx, cy, radius, a0, a1, n):
    angles = np.linspace(a0, a1, n + 1)
    pts = np.stack([cx + radius * np.cos(angles), cy + radius * np.sin(angles)], axis=1)
    return [tuple(np.concatenate([pts[i], pts[i + 1]])) for i in range(n)]


def _corridor() -> Arena:
    r = WALL_RADIUS
    lo, hi = OBSTACLE_MIN + r, OBSTACLE_MAX - r  # obstacle centre lines
    cx, cy = ARC_CENTRE
    rin = INNER_ARC_RADIUS - r
    rout = INNER_ARC_RADIUS + CORRIDOR_WIDTH + r
    walls = _box_walls(HALF_SIZE)
    # central obstacle: left, bottom, right (up to the arc), arc, top (from the arc)
    walls += [(lo, lo, lo, hi), (lo, lo, hi, lo), (hi, lo, hi, cy)]
    walls += _arc(cx, cy, rin, 0.0, np.pi / 2, ARC_SEGMENTS)
    walls += [(cx, hi, lo, hi)]
    # outer curved wall closing the corridor's top-right corner
    walls += _arc(cx, cy, rout, 0.0, np.pi / 2, ARC_SEGMENTS)
    # divider across the corridor at 45 degrees: two dead ends
    d = np.array([np.cos(np.pi / 4), np.sin(np.pi / 4)])
    a = np.array([cx, cy]) + d * (INNER_ARC_RADIUS)
    b = np.array([cx, cy]) + d * (INNER_ARC_RADIUS + CORRIDOR_WIDTH)
    walls += [(a[0], a[1], b[0], b[1])]
    start_poses = np.array(
        [
            [-0.60, 0.65, 0.0],  # 1: open area, top-left, facing along the top branch of the corridor
            [0.65, -0.60, np.pi / 2],  # 2: open area, bottom-right, facing the right branch
            [-0.70, -0.70, -3 * np.pi / 4],  # 3: facing into the bottom-left corner
        ]
    )
    zones = np.array(
        [
            [OBSTACLE_MIN, OBSTACLE_MAX, HALF_SIZE, HALF_SIZE],  # top branch
            [OBSTACLE_MAX, OBSTACLE_MIN, HALF_SIZE, HALF_SIZE],  # right branch
        ]
    )
    return Arena("corridor", np.array(walls, dtype=np.float64), start_poses, zones)


def _openbox() -> Arena:
    # Authors' world: translation (-0.67, 0, -0.60), rotation -2.918 rad about Webots' y (up)
    # axis. Webots (x, -z) -> our (x, y); forward = Webots x (docs/modelling.md).
    start = np.array([[-0.67, 0.60, -2.918]])
    return Arena("openbox", np.array(_box_walls(HALF_SIZE), dtype=np.float64), start, np.zeros((0, 4)))


ARENAS = {"corridor": _corridor, "openbox": _openbox}


def get_arena(name: str) -> Arena:
    """The arena called ``name``; a ValueError naming the valid ones otherwise."""
    if name not in ARENAS:
        raise ValueError(f"unknown arena {name!r}; valid arenas: {', '.join(sorted(ARENAS))}")
    return ARENAS[name]()
