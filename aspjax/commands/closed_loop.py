"""Closed-loop check of the trained reflex: one 5-minute trial per start pose at
association rate 0 (no ASP) in each arena, trajectory drawn with collision points.

    python -m aspjax.commands.closed_loop [--params reflex.npz] [--out docs] [--seed 0] [--config configs/paper.yaml]

Without --params each config's network is trained on the fly (the arenas' defaults: TrainConfig()).
Writes closed_loop_<arena>.png for each arena at its defaults (its named start poses, or
three seeded random ones where it has none), and closed_loop_<config name>.png for the
arena and starts of ``--config``. Every world and trial is built by
:func:`aspjax.sweep.build`, as a sweep builds them.
"""

from __future__ import annotations

import dataclasses
import pathlib
import sys

import jax
import numpy as np

from aspjax.commands.common import CliParser
from aspjax.draw.world import draw_robot, setup_axes
from aspjax.figure import subplots
from aspjax.metrics import collision_onsets, explored_area
from aspjax.sim import ARENAS, EnvConfig, robot
from aspjax.sweep.builder import build
from aspjax.columns import pose_label
from aspjax.sweep.config import SweepConfig, load_config
from aspjax.train.io import ParamsFileError, load_params
from aspjax.rollout import rollout_trial


def draw_trace(ax, arena, records, m, title: str, control_dt: float) -> None:
    """One trial's path with its collisions (bumper onsets) and final pose; ``records`` is
    its per-step :class:`aspjax.trial.StepRecord`, ``m`` its final metrics."""
    setup_axes(ax, arena)
    pose = np.asarray(records.pose)
    touching = np.asarray(records.touch).any(axis=1)
    coll = collision_onsets(touching)
    ax.plot(pose[:, 0], pose[:, 1], color="tab:green", lw=0.7, alpha=0.8)
    ax.scatter(pose[coll, 0], pose[coll, 1], s=14, color="black", marker="x", zorder=5, label="collision (bumper onset)")
    draw_robot(ax, arena, pose[-1], rays=False)
    dt = control_dt
    ax.set_title(
        f"{title}\n{int(m.collisions)} collisions, in contact {touching.mean() * 100:.0f}% of the time, "
        f"path {float(m.path_length):.1f} m, swept {float(explored_area(np.asarray(m.visited))):.2f} m$^2$",
        fontsize=8,
    )
    if int(m.trapped_step) >= 0:
        ax.annotate(f"trapped from {int(m.trapped_step) * dt:.0f} s", (0.02, 0.02), xycoords="axes fraction", fontsize=8, color="tab:red")
    elif int(m.confined_step) >= 0:
        ax.annotate(f"confined (not bumping) from {int(m.confined_step) * dt:.0f} s", (0.02, 0.02), xycoords="axes fraction", fontsize=8, color="tab:orange")


def main(argv: list[str] | None = None) -> int:
    """The command (the module's doc): its exit code."""
    parser = CliParser(prog="python -m aspjax.commands.closed_loop", description=__doc__.splitlines()[0])
    parser.add_argument("--params", help="trained network (aspjax-train); default: train one now")
    parser.add_argument("--out", default="docs")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--seconds", type=float, default=robot.TRIAL_STEPS * robot.CONTROL_DT)
    parser.add_argument("--config", default="configs/paper.yaml", help="also draw this sweep config's arena and starts")
    args = parser.parse_args(argv)
    try:
        if args.params:
            load_params(args.params)  # a bad file is one line before anything runs
    except ParamsFileError as err:
        print(f"closed_loop: error: {err}", file=sys.stderr)
        return 2
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    steps = int(round(args.seconds / robot.CONTROL_DT))
    jobs = []
    for arena in ARENAS:
        named = len(EnvConfig(arena=arena).arena_geometry().start_poses)
        starts = {"start_poses": tuple(range(1, named + 1))} if named else {"start_poses": (), "random_starts": 3}
        jobs.append((arena, SweepConfig(world=EnvConfig(arena=arena), **starts)))
    if args.config:
        config = load_config(args.config)
        jobs.append((config.name, config))
    for name, config in jobs:
        built = build(config if args.params is None else dataclasses.replace(config, network=args.params))
        env, trial = built.env, built.trial
        starts = [(pose_label(p), pose) for p, pose in zip(config.pose_numbers, built.start_poses)]
        n = len(starts)
        fig, axes = subplots(1, n, figsize=(5.2 * n, 5.6), squeeze=False)
        for i, (label, pose) in enumerate(starts):
            key = jax.random.fold_in(jax.random.key(args.seed), i)
            _, metrics, records = rollout_trial(trial, pose, 0.0, key, steps)
            draw_trace(axes[0, i], env.arena, records, metrics, f"{env.arena.label}, start {label}, AR 0, {args.seconds:.0f} s", env.config.control_dt)
        axes[0, 0].legend(loc="upper right", fontsize=7)
        fig.tight_layout()
        path = out / f"closed_loop_{name}.png"
        fig.savefig(path, dpi=100)
        print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
