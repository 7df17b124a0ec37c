"""A sweep's figures: Fig. 2 and the explored area by rate, association over time, one
trajectory per rate, and the bell and blinding experiments' time courses."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from aspjax.draw import setup_axes
from aspjax.sim.arenas import get_arena
from aspjax.sweep.config import pose_label
from aspjax.sweep.tables import find_row, rate_str


def record_times(res) -> np.ndarray:
    """Simulated time (s) at the end of each trace record."""
    cfg = res.config
    return (np.arange(res.traces["collisions"].shape[1]) + 1) * cfg.record_every * cfg.control_dt


def _rate_axis(ax, rates):
    ax.set_xticks(range(len(rates)))
    ax.set_xticklabels([rate_str(r) for r in rates])
    ax.set_xlabel("association rate (AR)")


def plot_metric_by_rate(path, res, rows, metric, ylabel, title, log=False):
    cfg = res.config
    fig, ax = plt.subplots(figsize=(6, 4.2))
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
    plt.close(fig)


def plot_association(path, res):
    cfg = res.config
    t = record_times(res)
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    for rate in cfg.rates:
        sel = np.isclose(res.ids.rate, rate) & ~res.failed
        a = res.traces["association"][sel]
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
    plt.close(fig)


def plot_trajectories(path, res, pose_number=None, seed=0):
    cfg = res.config
    arena = get_arena(cfg.arena, cfg.corridor_width, cfg.dead_end_depth)
    pose_number = pose_number or cfg.pose_numbers[0]
    n = len(cfg.rates)
    fig, axes = plt.subplots(1, n, figsize=(3.6 * n, 3.9), squeeze=False)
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
    plt.close(fig)


def plot_bell(path, res, seed=0):
    """Like the authors' figure: sum of wheel speeds, key presses and collisions shaded,
    phases labelled; below, the bell's conditioned weights. One trial per rate."""
    cfg = res.config
    t = record_times(res) - cfg.record_every * cfg.control_dt
    n = len(cfg.rates)
    fig, axes = plt.subplots(2 * n, 1, figsize=(12, 3.2 * n), sharex=True, gridspec_kw={"height_ratios": [2, 1] * n})
    for k, rate in enumerate(cfg.rates):
        idx = np.flatnonzero(np.isclose(res.ids.rate, rate) & (res.ids.seed == seed))[0]
        ax, axw = axes[2 * k], axes[2 * k + 1]
        bell = res.traces["conditioned"][idx] > 0.5
        touch = res.traces["touching"][idx].astype(bool)
        ax.fill_between(t, -6, 8, where=bell, color="tab:red", alpha=0.3, lw=0, step="post", label="key pressed (bell)")
        ax.fill_between(t, -6, 8, where=touch, facecolor="none", edgecolor="k", hatch="////", lw=0, step="post", label="collision detected")
        ax.step(t, res.traces["speed_sum"][idx], where="post", color="tab:blue", lw=0.8, label="left + right wheel speed")
        ax.set_ylim(-6, 8)
        ax.set_ylabel("rad/s")
        ax.set_title(f"AR {rate_str(rate)}, seed {seed}", fontsize=9, loc="left")
        axw.plot(t, res.traces["association"][idx], color="tab:purple")
        axw.set_ylabel("assoc.")
        axw.set_ylim(-0.05, 1.05)
        for a in (ax, axw):
            for p in range(1, 5):
                a.axvline(p * cfg.bell.phase_seconds, color="grey", lw=0.8, ls="--")
        if k == 0:
            for p, name in enumerate(["before assoc.", "during assoc.", "after assoc.", "dissociation", "after dissoc."]):
                ax.annotate(name, ((p + 0.5) * cfg.bell.phase_seconds, 7.2), ha="center", fontsize=8)
            ax.legend(loc="lower left", fontsize=7, ncol=3)
    axes[-1].set_xlabel("time (s)")
    fig.suptitle("Experiment 1 (bell), as in the authors' figure; lower panels: degree of association of the bell's weights", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def plot_dissociation(path, res, window_s: float = 15.0):
    cfg = res.config
    t = record_times(res)
    per = max(1, int(round(window_s / (cfg.record_every * cfg.control_dt))))
    fig, (ax_a, ax_c) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    for rate in cfg.rates:
        sel = np.isclose(res.ids.rate, rate) & ~res.failed
        line = ax_a.plot(t, res.traces["association"][sel].mean(0), label=f"AR {rate_str(rate)}")[0]
        c = res.traces["collisions"][sel].astype(np.float64).mean(0)
        edges = np.arange(0, len(t) + 1, per)
        cum = np.concatenate([[0.0], c])[np.minimum(edges, len(t))]
        rate_per_min = np.diff(cum) / (per * cfg.record_every * cfg.control_dt / 60.0)
        ax_c.step(t[np.minimum(edges[1:], len(t)) - 1], rate_per_min, where="pre", color=line.get_color())
    for a in (ax_a, ax_c):
        a.axvline(cfg.blind_after, color="k", ls="--", lw=0.8)
        a.grid(alpha=0.3)
    ax_a.annotate("sonars blinded", (cfg.blind_after, 0.95), xytext=(5, 0), textcoords="offset points", fontsize=8)
    ax_a.set_ylabel("degree of association")
    ax_a.set_ylim(-0.02, 1.02)
    ax_a.legend(fontsize=8)
    ax_c.set_ylabel(f"collisions / min ({window_s:g} s bins)")
    ax_c.set_yscale("symlog", linthresh=1)
    ax_c.set_ylim(bottom=0)
    ax_c.set_xlabel("time (s)")
    fig.suptitle("Dissociation: distance sensors read 0 after the blinding (mean over start poses and seeds)", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
