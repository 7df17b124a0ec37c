"""Closed-loop check of the trained reflex: one 5-minute trial per start pose at
association rate 0 (no ASP) in each arena, trajectory drawn with collision points.

    python -m aspjax.draw.closed_loop [--params reflex.npz] [--out docs] [--seed 0]

Without --params a network is trained on the fly with the default TrainConfig.
Writes closed_loop_<arena>.png.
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


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--params", help="trained network (aspjax-train); default: train one now")
    parser.add_argument("--out", default="docs")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--seconds", type=float, default=robot.TRIAL_STEPS * robot.CONTROL_DT)
    args = parser.parse_args(argv)
    try:
        net = load_params(args.params)[0] if args.params else train_touch_network(TrainConfig())
    except ParamsFileError as err:
        print(f"closed_loop: error: {err}", file=sys.stderr)
        return 2
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    steps = int(round(args.seconds / robot.CONTROL_DT))
    for arena in ARENAS:
        env = make_env(arena)
        n = len(env.start_poses)
        fig, axes = plt.subplots(1, n, figsize=(5.2 * n, 5.6), squeeze=False)
        for i, pose in enumerate(env.start_poses):
            key = jax.random.fold_in(jax.random.key(args.seed), i)
            _, metrics, records = run_single(env, net, TABLE_1_SENSITIVITY, pose, 0.0, key, steps)
            draw_trace(axes[0, i], env.arena, records, metrics, f"{arena}, start {i + 1}, AR 0, {args.seconds:.0f} s", env.config.control_dt)
        axes[0, 0].legend(loc="upper right", fontsize=7)
        fig.tight_layout()
        path = out / f"closed_loop_{arena}.png"
        fig.savefig(path, dpi=100)
        plt.close(fig)
        print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
