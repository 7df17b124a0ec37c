"""Top-down pictures of the arenas: walls, dead-end zones, start poses, the robot's
footprint, bumpers and sonar rays.

    python -m aspjax.commands.arenas [--out docs]

writes arena_<name>.png for each arena at its defaults (named start poses numbered, three
seeded random ones lettered r1-r3) and arena_family.png: every corridor layout at the
widths and depths of configs/robustness.yaml.
"""

from __future__ import annotations

import pathlib

from aspjax.commands.common import CliParser
from aspjax.draw.world import draw_robot, setup_axes
from aspjax.figure import subplots
from aspjax.sim.arenas import ARENAS, LAYOUTS, get_arena, random_start_poses

FAMILY_WIDTHS = (0.55, 0.7, 0.9)
FAMILY_DEPTHS = (0.1, 0.3)
TITLES = {
    "corridor": "corridor: one curved corridor split by a divider into two dead ends",
    "horseshoe": "horseshoe: corridor over three sides, divider at the top: two dead ends",
    "bay": "bay: curved corridor entered at its middle, closed at both ends",
    "openbox": "openbox: the authors' experiment-1 world",
}


def draw_arena(ax, arena, random_starts: int = 3, seed: int = 0, rays: bool = True) -> None:
    """One arena on ``ax``: its walls, named starts, ``random_starts`` seeded random ones and (``rays``) the sonar rays from the first."""
    setup_axes(ax, arena)
    for i, pose in enumerate(arena.start_poses):
        draw_robot(ax, arena, pose, label=str(i + 1), rays=rays)
    if arena.corridor_width is not None:
        for i, pose in enumerate(random_start_poses(arena, random_starts, seed)):
            draw_robot(ax, arena, pose, label=f"r{i + 1}", rays=rays)


def main(argv: list[str] | None = None) -> None:
    """The command (the module's doc): its exit code."""
    parser = CliParser(prog="python -m aspjax.commands.arenas", description="Draw each arena top-down, and the family of corridor layouts.")
    parser.add_argument("--out", default="docs", help="folder for arena_<name>.png and arena_family.png")
    args = parser.parse_args(argv)
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    for name in ARENAS:
        arena = get_arena(name)
        fig, ax = subplots(figsize=(6, 6))
        draw_arena(ax, arena)
        ax.set_title(TITLES[name] + (f"\n(width {arena.corridor_width:g} m, dead-end depth {arena.dead_end_depth:g} m)" if arena.corridor_width else ""), fontsize=9)
        fig.tight_layout()
        fig.savefig(out / f"arena_{name}.png", dpi=110)
        print(f"wrote {out / f'arena_{name}.png'}")
    cols = [(w, d) for w in FAMILY_WIDTHS for d in FAMILY_DEPTHS]
    fig, axes = subplots(len(LAYOUTS), len(cols), figsize=(2.6 * len(cols), 2.7 * len(LAYOUTS)))
    for row, name in zip(axes, LAYOUTS):
        for ax, (w, d) in zip(row, cols):
            draw_arena(ax, get_arena(name, w, d), rays=False)
            ax.set_title(f"{name} w={w:g} d={d:g}", fontsize=8)
            ax.set_xlabel("")
            ax.set_ylabel("")
            ax.tick_params(labelsize=6)
    fig.suptitle("The arena family: layouts x corridor width w x dead-end depth d (m); r1-r3: seeded random starts", fontsize=10)
    fig.tight_layout()
    fig.savefig(out / "arena_family.png", dpi=90)
    print(f"wrote {out / 'arena_family.png'}")


if __name__ == "__main__":
    main()
