"""Closed-loop check of the trained reflex: one 5-minute trial per start pose at
association rate 0 (no ASP) in each arena, trajectory drawn with collision points.

    python -m aspjax.draw.closed_loop [--params reflex.npz] [--out docs] [--seed 0] [--config configs/paper.yaml]

Without --params a network is trained on the fly with the default TrainConfig.
Writes closed_loop_<arena>.png for each arena at its defaults (its named start poses, or
three seeded random ones where it has none), and closed_loop_<config name>.png for the
arena and starts of ``--config``.
"""

from __future__ import annotations

import argparse
import pathlib
import sys

import jax
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from aspjax.draw.world import draw_robot, setup_axes
from aspjax.metrics import collision_onsets, explored_area
from aspjax.plasticity import TABLE_1_SENSITIVITY
from aspjax.sim import ARENAS, make_env, robot
from aspjax.sim.arenas import random_start_poses
from aspjax.sweep.config import load_config, pose_label
from aspjax.sweep.rollout import make_config_env, start_pose_table
from aspjax.train.io import ParamsFileError, load_params
from aspjax.train.reflex import TrainConfig, train_touch_network
from aspjax.trial import run_single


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
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--params", help="trained network (aspjax-train); default: train one now")
    parser.add_argument("--out", default="docs")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--seconds", type=float, default=robot.TRIAL_STEPS * robot.CONTROL_DT)
    parser.add_argument("--config", default="configs/paper.yaml", help="also draw this sweep config's arena and starts")
    args = parser.parse_args(argv)
    try:
        net = load_params(args.params)[0] if args.params else train_touch_network(TrainConfig())
    except ParamsFileError as err:
        print(f"closed_loop: error: {err}", file=sys.stderr)
        return 2
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    steps = int(round(args.seconds / robot.CONTROL_DT))
    jobs = []
    for arena in ARENAS:
        env = make_env(arena)
        named = [(str(i + 1), p) for i, p in enumerate(env.start_poses)]
        jobs.append((arena, env, named or [(f"r{i + 1}", p) for i, p in enumerate(random_start_poses(env.arena, 3, 0))]))
    if args.config:
        config = load_config(args.config)
        env = make_config_env(config)
        table = start_pose_table(config, env)
        jobs.append((config.name, env, [(pose_label(p), table[p]) for p in config.pose_numbers]))
    for name, env, starts in jobs:
        n = len(starts)
        fig, axes = plt.subplots(1, n, figsize=(5.2 * n, 5.6), squeeze=False)
        for i, (label, pose) in enumerate(starts):
            key = jax.random.fold_in(jax.random.key(args.seed), i)
            _, metrics, records = run_single(env, net, TABLE_1_SENSITIVITY, pose, 0.0, key, steps)
            draw_trace(axes[0, i], env.arena, records, metrics, f"{env.arena.label}, start {label}, AR 0, {args.seconds:.0f} s", env.config.control_dt)
        axes[0, 0].legend(loc="upper right", fontsize=7)
        fig.tight_layout()
        path = out / f"closed_loop_{name}.png"
        fig.savefig(path, dpi=100)
        plt.close(fig)
        print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
