"""The arenas as wall segments (defined once; the MJCF, the ray cast and the figures all
read them), and seeded random start poses in their free space.

World frame: z up, the 2 m x 2 m floor is [-1, 1]^2. Every wall is a capsule lying in the
sensor plane: its centre line is a segment, its half-thickness WALL_RADIUS. Wall faces are
what the numbers below describe; centre lines sit WALL_RADIUS behind them.

The paper gives its arena only in words: "a narrow and curved corridor leading to two dead
ends" in a 2 m x 2 m box. :data:`LAYOUTS` are three readings of them (docs/modelling.md,
drawn in docs/arena_*.png), each with two parameters: ``corridor_width`` (wall face to wall
face) and ``dead_end_depth`` (the straight length of each dead end's branch, beyond its
curve or mouth).
"""

from __future__ import annotations

import dataclasses
import functools
import zlib

import numpy as np

from aspjax.sim import robot

WALL_RADIUS = 0.025  # m: 5 cm thick walls
HALF_SIZE = 1.0  # m: the floor is 2 m x 2 m

# corridor arena (paper, Section 4): see docs/modelling.md for the layout and its reasons
CORRIDOR_WIDTH = 0.7  # m, wall face to wall face (docs/modelling.md: turning room)
OBSTACLE_MIN = -0.2  # obstacle faces: x, y in [OBSTACLE_MIN, OBSTACLE_MAX]
INNER_ARC_RADIUS = 0.3  # rounded corner of the obstacle (face radius)
ARC_SEGMENTS = 8  # capsules per 90 degrees of arc
WIDTH_RANGE = (0.55, 0.9)  # m: corridor widths a layout accepts (the robot is 0.44 m wide)
DEAD_END_DEPTH = 0.2  # m: the corridor layouts' default dead_end_depth
MIN_DEPTH = 0.1  # m: a shorter dead end is no dead end
MIN_OPEN_STRIP = 0.5  # m: free width kept between a layout's walls and the box (the 0.44 m robot passes)
BAY_MOUTH = 0.46  # m: each leg of the bay's mouth (its chord, 0.65 m, lets the 0.44 m robot in)
START_CLEARANCE = 0.05  # m: random start poses keep body and bumpers this far from every wall

NO_ZONE = (1e3, 1e3, -1e3, -1e3)  # an empty dead-end box (x_min > x_max): pads zone tables


@dataclasses.dataclass(frozen=True)
class Arena:
    """Static description of an arena."""

    name: str
    walls: np.ndarray  # (n, 4) capsule centre lines x0, y0, x1, y1 (m)
    start_poses: np.ndarray  # (k, 3) named start poses x, y, yaw (m, m, rad); k may be 0
    dead_end_zones: np.ndarray  # (z, 4) boxes x_min, y_min, x_max, y_max (m)
    wall_radius: float = WALL_RADIUS
    open_point: tuple[float, float] = (-0.6, -0.6)  # a point of the open area (free-space flood fill)
    corridor_width: float | None = None  # m; None: no corridor (openbox)
    dead_end_depth: float | None = None  # m

    @property
    def label(self) -> str:
        """``corridor`` for the defaults, else ``corridor(w=0.55,d=0.4)``: names a geometry."""
        if self.corridor_width is None:
            return self.name
        return f"{self.name}(w={self.corridor_width:g},d={self.dead_end_depth:g})"


def _box_walls(half: float) -> list[tuple[float, float, float, float]]:
    c = half + WALL_RADIUS
    return [(-c, -c, c, -c), (c, -c, c, c), (c, c, -c, c), (-c, c, -c, -c)]


def _arc(cx, cy, radius, a0, a1, n):
    angles = np.linspace(a0, a1, n + 1)
    pts = np.stack([cx + radius * np.cos(angles), cy + radius * np.sin(angles)], axis=1)
    return [tuple(np.concatenate([pts[i], pts[i + 1]])) for i in range(n)]


def _check(ok: bool, message: str) -> None:
    if not ok:
        raise ValueError(message)


def _corridor(width: float | None = None, depth: float | None = None) -> Arena:
    """A square obstacle in the middle, its top-right corner rounded; the corridor between it
    and the box runs along the top, curves round the corner and runs down the right side; a
    divider across it at 45 degrees makes two dead ends, entered from the left and from below."""
    r = WALL_RADIUS
    width = CORRIDOR_WIDTH if width is None else width
    obstacle_max = HALF_SIZE - width
    cx = cy = obstacle_max - INNER_ARC_RADIUS
    default = width == CORRIDOR_WIDTH and depth in (None, DEAD_END_DEPTH)
    depth = DEAD_END_DEPTH if depth is None else depth
    obstacle_min = OBSTACLE_MIN if default else cx - depth  # the default geometry exactly as before the family
    _check(obstacle_min >= -HALF_SIZE + MIN_OPEN_STRIP,
           f"corridor: dead_end_depth {depth:g} m leaves less than {MIN_OPEN_STRIP} m of open floor; at width {width:g} it must be <= {cx + HALF_SIZE - MIN_OPEN_STRIP:.3g} m")
    lo, hi = obstacle_min + r, obstacle_max - r  # obstacle centre lines
    rin = INNER_ARC_RADIUS - r
    rout = INNER_ARC_RADIUS + width + r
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
    b = np.array([cx, cy]) + d * (INNER_ARC_RADIUS + width)
    walls += [(a[0], a[1], b[0], b[1])]
    start_poses = np.array(
        [
            [-0.60, 0.65, 0.0],  # 1: open area, top-left, facing along the top branch of the corridor
            [0.65, -0.60, np.pi / 2],  # 2: open area, bottom-right, facing the right branch
            [-0.70, -0.70, -3 * np.pi / 4],  # 3: facing into the bottom-left corner
        ]
    ) if default else np.zeros((0, 3))  # named for the default geometry only
    zones = np.array(
        [
            [obstacle_min, obstacle_max, HALF_SIZE, HALF_SIZE],  # top branch
            [obstacle_max, obstacle_min, HALF_SIZE, HALF_SIZE],  # right branch
        ]
    )
    return Arena("corridor", np.array(walls, dtype=np.float64), start_poses, zones, open_point=(-0.75, -0.75),
                 corridor_width=width, dead_end_depth=depth)


def _horseshoe(width: float | None = None, depth: float | None = None) -> Arena:
    """An obstacle block in the upper middle, its two top corners rounded; the corridor runs up
    the left side, curves along the top and down the right side; a divider at the top middle
    makes two dead ends, both entered from the open floor below."""
    r = WALL_RADIUS
    width = CORRIDOR_WIDTH if width is None else width
    depth = DEAD_END_DEPTH if depth is None else depth
    half_block = HALF_SIZE - width  # obstacle x in [-half_block, half_block]
    radius = min(INNER_ARC_RADIUS, half_block)
    cx, cy = half_block - radius, HALF_SIZE - width - radius  # right arc centre (left: -cx)
    y_lo = cy - depth  # bottom face of the obstacle
    _check(y_lo >= -HALF_SIZE + MIN_OPEN_STRIP,
           f"horseshoe: dead_end_depth {depth:g} m leaves less than {MIN_OPEN_STRIP} m of open floor; at width {width:g} it must be <= {cy + HALF_SIZE - MIN_OPEN_STRIP:.3g} m")
    walls = _box_walls(HALF_SIZE)
    lo, hi = -half_block + r, half_block - r
    walls += [(lo, y_lo + r, hi, y_lo + r), (lo, y_lo + r, lo, cy), (hi, y_lo + r, hi, cy)]  # bottom, left and right faces
    walls += _arc(cx, cy, radius - r, 0.0, np.pi / 2, ARC_SEGMENTS) + _arc(-cx, cy, radius - r, np.pi / 2, np.pi, ARC_SEGMENTS)
    if cx > 1e-9:  # the arcs do not meet
        walls += [(-cx, cy + radius - r, cx, cy + radius - r)]  # top face between the arcs
    walls += _arc(cx, cy, radius + width + r, 0.0, np.pi / 2, ARC_SEGMENTS) + _arc(-cx, cy, radius + width + r, np.pi / 2, np.pi, ARC_SEGMENTS)
    walls += [(0.0, cy + radius, 0.0, HALF_SIZE)]  # divider at the top middle
    zones = np.array([[-HALF_SIZE, y_lo, 0.0, HALF_SIZE], [0.0, y_lo, HALF_SIZE, HALF_SIZE]])
    return Arena("horseshoe", np.array(walls, dtype=np.float64), np.zeros((0, 3)), zones, open_point=(0.0, -0.7),
                 corridor_width=width, dead_end_depth=depth)


def _bay(width: float | None = None, depth: float | None = None) -> Arena:
    """The corridor of ``corridor`` round the top-right corner, but entered through a mouth
    in the middle of its curve (from the open floor inside) and closed at both ends: one
    curved corridor leading to two dead ends."""
    r = WALL_RADIUS
    width = CORRIDOR_WIDTH if width is None else width
    depth = DEAD_END_DEPTH if depth is None else depth
    m = HALF_SIZE - width  # inner wall faces at x = m (right branch) and y = m (top branch)
    end = m - BAY_MOUTH - depth  # where the branches are closed
    _check(end >= -HALF_SIZE + 4 * r, f"bay: dead_end_depth {depth:g} m does not fit; at width {width:g} it must be <= {m - BAY_MOUTH + HALF_SIZE - 4 * r:.3g} m")
    c = m - INNER_ARC_RADIUS
    walls = _box_walls(HALF_SIZE)
    walls += [(end, m - r, m - BAY_MOUTH, m - r), (m - r, end, m - r, m - BAY_MOUTH)]  # inner walls, mouth between
    walls += _arc(c, c, INNER_ARC_RADIUS + width + r, 0.0, np.pi / 2, ARC_SEGMENTS)  # outer curved wall
    walls += [(end - r, m - 2 * r, end - r, HALF_SIZE), (m - 2 * r, end - r, HALF_SIZE, end - r)]  # end caps
    zones = np.array([[end, m, m - BAY_MOUTH, HALF_SIZE], [m, end, HALF_SIZE, m - BAY_MOUTH]])
    return Arena("bay", np.array(walls, dtype=np.float64), np.zeros((0, 3)), zones, open_point=(-0.3, -0.3),
                 corridor_width=width, dead_end_depth=depth)


def _openbox(width: float | None = None, depth: float | None = None) -> Arena:
    _check(width is None and depth is None, "openbox has no corridor: corridor_width and dead_end_depth must be null")
    # Authors' world: translation (-0.67, 0, -0.60), rotation -2.918 rad about Webots' y (up)
    # axis. Webots (x, -z) -> our (x, y); forward = Webots x (docs/modelling.md).
    start = np.array([[-0.67, 0.60, -2.918]])
    return Arena("openbox", np.array(_box_walls(HALF_SIZE), dtype=np.float64), start, np.zeros((0, 4)), open_point=(0.0, 0.0))


#: The corridor layouts (each fits the paper's words), then the authors' experiment-1 box.
LAYOUTS = {"corridor": _corridor, "horseshoe": _horseshoe, "bay": _bay}
ARENAS = {**LAYOUTS, "openbox": _openbox}


def get_arena(name: str, corridor_width: float | None = None, dead_end_depth: float | None = None) -> Arena:
    """The arena called ``name`` with its parameters (None: the layout's default); a
    ValueError naming the valid ones, or the limit broken, otherwise."""
    if name not in ARENAS:
        raise ValueError(f"unknown arena {name!r}; valid arenas: {', '.join(sorted(ARENAS))}")
    if corridor_width is not None:
        _check(WIDTH_RANGE[0] <= corridor_width <= WIDTH_RANGE[1] or name == "openbox",
               f"corridor_width must be in [{WIDTH_RANGE[0]}, {WIDTH_RANGE[1]}] m, got {corridor_width!r}")
    if dead_end_depth is not None:
        _check(dead_end_depth >= MIN_DEPTH or name == "openbox", f"dead_end_depth must be >= {MIN_DEPTH} m, got {dead_end_depth!r}")
    return _built_arena(ARENAS[name], corridor_width, dead_end_depth)


@functools.lru_cache(maxsize=256)
def _built_arena(layout, corridor_width: float | None, dead_end_depth: float | None) -> Arena:
    """Each geometry built once per process (a run asks for its variants' arenas many
    times), keyed by the layout's function, so a layout replaced in ARENAS is built anew."""
    return layout(corridor_width, dead_end_depth)


def padded_walls(arena: Arena, n: int) -> np.ndarray:
    """``arena.walls`` followed by short walls far outside the box up to ``n`` rows: no ray,
    bumper or body ever reaches them, so they change no reading (tests/test_sim.py)."""
    extra = n - len(arena.walls)
    _check(extra >= 0, f"{arena.name} has {len(arena.walls)} walls, more than {n}")
    far = np.array([[20.0 + 2 * i, 20.0, 20.5 + 2 * i, 20.0] for i in range(extra)]).reshape(extra, 4)
    return np.concatenate([arena.walls, far])


def padded_zones(arena: Arena, n: int) -> np.ndarray:
    """``arena.dead_end_zones`` followed by empty boxes up to ``n`` rows."""
    return np.concatenate([arena.dead_end_zones, np.tile(NO_ZONE, (n - len(arena.dead_end_zones), 1))]).reshape(n, 4)


def _wall_distance(points: np.ndarray, walls: np.ndarray) -> np.ndarray:
    """Distance from points (..., 2) to the nearest wall face."""
    a, b = walls[:, :2], walls[:, 2:]
    ab = b - a
    t = np.clip(((points[..., None, :] - a) * ab).sum(-1) / (ab * ab).sum(-1), 0.0, 1.0)
    nearest = a + t[..., None] * ab
    return np.linalg.norm(points[..., None, :] - nearest, axis=-1).min(-1) - WALL_RADIUS


def _pose_clearance(arena: Arena, pose: np.ndarray) -> float:
    """Gap between the robot at ``pose`` (body circle and bumper spheres) and the nearest wall."""
    c, s = np.cos(pose[2]), np.sin(pose[2])
    local = np.concatenate([[[robot.BODY_OFFSET_X, 0.0]], robot.BUMPER_XY])
    world = pose[:2] + local @ np.array([[c, s], [-s, c]])
    radii = np.concatenate([[robot.BODY_RADIUS], np.full(len(robot.BUMPER_XY), robot.BUMPER_RADIUS)])
    return float((_wall_distance(world, arena.walls) - radii).min())


def free_space_mask(arena: Arena, cell: float = 0.02) -> tuple[np.ndarray, np.ndarray]:
    """Grid cell centres (N, 2) and whether the robot's body can be centred there and be
    reached from ``arena.open_point`` (flood fill over cells with room for the body)."""
    ticks = np.arange(-HALF_SIZE + cell / 2, HALF_SIZE, cell)
    xy = np.stack(np.meshgrid(ticks, ticks, indexing="ij"), -1)
    room = _wall_distance(xy, arena.walls) >= robot.BODY_RADIUS
    reached = np.zeros_like(room)
    i, j = (int((v + HALF_SIZE) / cell) for v in arena.open_point)
    _check(bool(room[i, j]), f"{arena.name}: its open point {arena.open_point} has no room for the robot")
    frontier = [(i, j)]
    reached[i, j] = True
    while frontier:
        i, j = frontier.pop()
        for a, b in ((i + 1, j), (i - 1, j), (i, j + 1), (i, j - 1)):
            if 0 <= a < room.shape[0] and 0 <= b < room.shape[1] and room[a, b] and not reached[a, b]:
                reached[a, b] = True
                frontier.append((a, b))
    return xy.reshape(-1, 2), reached.reshape(-1)


_FREE_CENTRES: dict = {}


def _free_centres(arena: Arena) -> np.ndarray:
    """The reachable cells' centres of :func:`free_space_mask`, kept per geometry: the tune
    draws new starts every generation."""
    key = (arena.label, np.asarray(arena.walls).tobytes(), tuple(arena.open_point))
    if key not in _FREE_CENTRES:
        centres, free = free_space_mask(arena)
        _FREE_CENTRES[key] = centres[free]
    return _FREE_CENTRES[key]


def random_start_poses(arena: Arena, n: int, seed: int) -> np.ndarray:
    """``n`` start poses (x, y, yaw) drawn uniformly over the free space the robot can reach
    and uniformly in heading, each with body and bumpers at least START_CLEARANCE from every
    wall; seeded by ``seed`` and the arena's geometry (``label``), so every variant of the
    same geometry starts from the same poses and none is hand-picked."""
    rng = np.random.default_rng([seed & 0xFFFFFFFF, (seed >> 32) & 0xFFFFFFFF, zlib.crc32(arena.label.encode())])
    centres = _free_centres(arena)
    cell = 0.02
    poses = []
    for _ in range(100_000):
        body = centres[rng.integers(len(centres))] + rng.uniform(-cell / 2, cell / 2, 2)
        yaw = rng.uniform(-np.pi, np.pi)
        axle = body - robot.BODY_OFFSET_X * np.array([np.cos(yaw), np.sin(yaw)])  # the pose is the axle's
        pose = np.array([axle[0], axle[1], yaw])
        if _pose_clearance(arena, pose) >= START_CLEARANCE:
            poses.append(pose)
            if len(poses) == n:
                return np.array(poses)
    raise ValueError(f"{arena.label}: found only {len(poses)} of {n} start poses clear of the walls")
