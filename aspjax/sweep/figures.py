"""A sweep's figures: Fig. 2 and the explored area by rate, association over time, one
trajectory per rate. (A stimulus's own figures, the bell's and the blinding's time
courses, are the stimulus's: :mod:`aspjax.stimulus`.) Each reads back only the traces it
draws: one rate's, or one trial's."""

from __future__ import annotations

import numpy as np

from aspjax.draw import setup_axes
from aspjax.figure import subplots
from aspjax.metrics import rate_str
from aspjax.sweep.config import pose_label
from aspjax.sweep.tables import find_row


def _rate_axis(ax, rates):
    ax.set_xticks(range(len(rates)))
    ax.set_xticklabels([rate_str(r) for r in rates])
    ax.set_xlabel("association rate (AR)")


def plot_metric_by_rate(path, res, rows, metric, ylabel, title, log=False):
    cfg = res.config
    fig, ax = subplots(figsize=(6, 4.2))
    xs = np.arange(len(cfg.rates))
    for j, p in enumerate(cfg.pose_numbers):
        means = [find_row(rows, r, p)[f"{metric}_mean"] for r in cfg.rates]
        stds = [find_row(rows, r, p)[f"{metric}_std"] for r in cfg.rates]
        ax.errorbar(xs + (j - 1) * 0.06, means, yerr=np.nan_to_num(stds), marker="o", capsize=3, label=f"position {pose_label(p)}")
    _rate_axis(ax, cfg.rates)
    ax.set_ylabel(ylabel)
    if log:  # start poses can differ by 100x; symlog keeps 0 on the axis
        ax.set_yscale("symlog", linthresh=1)
        ax.set_ylim(bottom=0)
    ax.set_title(title, fontsize=10)
    ax.legend()
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def plot_association(path, res):
    cfg = res.config
    t = res.record_times()
    fig, ax = subplots(figsize=(6.5, 4.2))
    for rate in cfg.rates:
        a = res.traces["association"][res.select(rate=rate)]
        mean, std = a.mean(0), a.std(0)
        line = ax.plot(t, mean, label=f"AR {rate_str(rate)}")[0]
        ax.fill_between(t, mean - std, mean + std, color=line.get_color(), alpha=0.15, lw=0)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("degree of association |w - w'| / |w'' - w'|")
    ax.set_ylim(-0.02, 1.02)
    ax.set_title("Association over time (mean ± std over start poses and seeds)", fontsize=10)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def plot_trajectories(path, res, pose_number=None, seed=0):
    cfg = res.config
    arena = cfg.world.arena_geometry()
    pose_number = pose_number or cfg.pose_numbers[0]
    n = len(cfg.rates)
    fig, axes = subplots(1, n, figsize=(3.6 * n, 3.9), squeeze=False)
    for ax, rate in zip(axes[0], cfg.rates):
        idx = np.flatnonzero(np.isclose(res.ids.rate, rate) & (res.ids.pose_number == pose_number) & (res.ids.seed == seed))[0]
        setup_axes(ax, arena)
        xy = np.concatenate([res.start_poses[idx][None, :2], res.traces["xy"][idx]])
        coll = np.diff(np.concatenate([[0], res.traces["collisions"][idx]])) > 0
        ax.plot(xy[:, 0], xy[:, 1], color="tab:green", lw=0.6)
        ax.scatter(xy[1:][coll, 0], xy[1:][coll, 1], marker="x", color="black", s=12, zorder=5)
        ax.set_title(f"AR {rate_str(rate)}: {int(res.metrics['collisions'][idx])} collisions", fontsize=9)
        ax.set_xlabel("")
        ax.set_ylabel("")
        ax.tick_params(labelsize=6)
    fig.suptitle(f"One trial per rate (start {pose_label(pose_number)}, seed {seed}); x = collision", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
