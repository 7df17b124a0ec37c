"""How much a broad phase could take off the sonar's ray-wall tests: for each arena of the
committed configs, the walls within the sonar's reach of a robot (``SONAR_RANGE`` past the
farthest sonar site, plus the wall's radius), at every free point of a 1-cm grid.

    python benchmarks/ray_reach.py [CONFIG ...]

A wall beyond that reach cannot change a reading: the response is exactly 0 from
``SONAR_RANGE`` on (``env.sonar_response``), so testing only the walls in reach would keep
every bit. But XLA's shapes are static: a broad phase must test as many walls as the worst
free point has in reach (a per-cell table padded to its largest list, or a top-k of the
nearest), so its gain is bounded by ``1 - worst / walls``, before the cost of the gather.
Prints, per config, the walls, the worst and the mean count in reach, and that bound.
"""

from __future__ import annotations

import argparse

import numpy as np

from aspjax.sim import robot
from aspjax.sim.env import WALL_RADIUS
from aspjax.sweep.config import load_config

FREE = 0.15  # m from every wall's centre line: where the robot's centre can be (its body is 0.22 m)


def segment_distances(points: np.ndarray, walls: np.ndarray) -> np.ndarray:
    """(P, N) distance from each point to each wall's centre segment."""
    a, s = walls[:, :2], walls[:, 2:] - walls[:, :2]
    t = np.clip(((points[:, None, :] - a) * s).sum(-1) / (s * s).sum(-1), 0.0, 1.0)
    return np.linalg.norm(points[:, None, :] - (a + t[..., None] * s), axis=-1)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("configs", nargs="*", default=["configs/paper.yaml", "configs/paper_corridor.yaml"])
    args = parser.parse_args()
    reach = robot.SONAR_RANGE + float(np.max(np.hypot(*robot.SONAR_XY.T))) + WALL_RADIUS
    print(f"reach: {reach:.3f} m from the robot's centre (sonar range {robot.SONAR_RANGE} m past its farthest site)")
    for path in args.configs:
        walls = np.asarray(load_config(path).world.arena_geometry().walls, np.float64)
        xs = np.arange(walls[:, [0, 2]].min(), walls[:, [0, 2]].max(), 0.01)
        ys = np.arange(walls[:, [1, 3]].min(), walls[:, [1, 3]].max(), 0.01)
        points = np.stack(np.meshgrid(xs, ys), -1).reshape(-1, 2)
        counts = []
        for lo in range(0, len(points), 20_000):
            d = segment_distances(points[lo:lo + 20_000], walls)
            free = d.min(1) >= FREE
            counts.append((d[free] <= reach).sum(1))
        counts = np.concatenate(counts)
        worst = int(counts.max())
        print(f"{path}: {len(walls)} walls; in reach at {len(counts):,} free points: worst {worst}, mean {counts.mean():.1f}; "
              f"a static broad phase tests at least {worst} of {len(walls)}: at most {100 * (1 - worst / len(walls)):.0f} % fewer ray-wall pairs")


if __name__ == "__main__":
    main()
