"""Top-down pictures of the arenas: walls, dead-end zones, start poses, the robot's
footprint, bumpers and sonar rays.

    python -m aspjax.draw.arenas [--out docs]     # writes arena_corridor.png, arena_openbox.png
"""

from __future__ import annotations

import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

from aspjax.draw.world import draw_robot, setup_axes
from aspjax.sim.arenas import ARENAS, CORRIDOR_WIDTH, get_arena


def draw_arena(name: str, path: pathlib.Path) -> None:
    arena = get_arena(name)
    fig, ax = plt.subplots(figsize=(6, 6))
    setup_axes(ax, arena)
    for i, pose in enumerate(arena.start_poses):
        draw_robot(ax, arena, pose, label=str(i + 1))
    title = {"corridor": f"corridor: curved corridor ({CORRIDOR_WIDTH} m) with two dead ends (shaded)", "openbox": "openbox: the authors' experiment-1 world"}
    ax.set_title(title.get(name, name), fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description="Draw each arena top-down.")
    parser.add_argument("--out", default="docs", help="folder for arena_<name>.png")
    args = parser.parse_args(argv)
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    for name in ARENAS:
        path = out / f"arena_{name}.png"
        draw_arena(name, path)
        print(f"wrote {path}")


if __name__ == "__main__":
    main()
