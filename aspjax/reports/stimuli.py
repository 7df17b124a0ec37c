"""Each conditioned stimulus's part of a report: its summary.md section and its figures
(the sonars' blinding, experiment 1's bell), read from a run's traces. The stimuli's
per-step code is :mod:`aspjax.stimulus`; this module imports no JAX and reads the
stimulus object it is given (its ``kind``, ``blind_after``, ``schedule``, ``phase_names``)."""

from __future__ import annotations

from typing import Callable

import numpy as np

from aspjax.columns import rate_str
from aspjax.figure import subplots


def stimulus_lines(stimulus, res) -> list[str]:
    """summary.md's section of ``stimulus`` (a config's ``stimulus``) from ``res``'s traces."""
    lines, _ = _PARTS.get(stimulus.kind, (lambda stimulus, res: [], None))
    return lines(stimulus, res)


def stimulus_figures(stimulus) -> dict[str, Callable]:
    """``stimulus``'s figures of a sweep: file name -> ``plot(path, res)``."""
    _, figures = _PARTS.get(stimulus.kind, (None, lambda stimulus: {}))
    return {name: (lambda path, res, plot=plot: plot(stimulus, path, res)) for name, plot in figures(stimulus).items()}


def _sonar_figures(sonar) -> dict[str, Callable]:
    return {"dissociation.png": plot_dissociation} if sonar.blind_after is not None else {}


def _sonar_lines(sonar, res) -> list[str]:
    """summary.md's section of the sonars: collisions and association before and after
    the blinding (none without it)."""
    if sonar.blind_after is None:
        return []
    cfg, half = res.config, sonar.blind_after
    t = res.record_times()
    i_half = np.flatnonzero(t <= half)[-1]
    lines = ["", f"## Blinded from {half:g} s: association and collisions before and after", "",
             "| AR | association at blinding | association at the end | collisions/min before | collisions/min after |", "|---|---|---|---|---|"]
    for rate in cfg.rates:
        sel = res.select(rate=rate)
        a = res.traces["association"][sel]
        c = res.traces["collisions"][sel].astype(np.float64)
        per_min_before = c[:, i_half] / (half / 60.0)
        per_min_after = (c[:, -1] - c[:, i_half]) / ((cfg.duration - half) / 60.0)
        lines.append(f"| {rate_str(rate)} | {a[:, i_half].mean():.2f} ± {a[:, i_half].std():.2f} | {a[:, -1].mean():.2f} ± {a[:, -1].std():.2f} | "
                     f"{per_min_before.mean():.1f} ± {per_min_before.std():.1f} | {per_min_after.mean():.1f} ± {per_min_after.std():.1f} |")
    return lines

def plot_dissociation(sonar, path, res, window_s: float = 15.0) -> None:
    """Association and collisions per minute over time, the blinding marked."""
    cfg = res.config
    t = res.record_times()
    per = max(1, int(round(window_s / (cfg.record_every * cfg.control_dt))))
    fig, (ax_a, ax_c) = subplots(2, 1, figsize=(7, 6), sharex=True)
    for rate in cfg.rates:
        sel = res.select(rate=rate)
        line = ax_a.plot(t, res.traces["association"][sel].mean(0), label=f"AR {rate_str(rate)}")[0]
        c = res.traces["collisions"][sel].astype(np.float64).mean(0)
        edges = np.arange(0, len(t) + 1, per)
        cum = np.concatenate([[0.0], c])[np.minimum(edges, len(t))]
        rate_per_min = np.diff(cum) / (per * cfg.record_every * cfg.control_dt / 60.0)
        ax_c.step(t[np.minimum(edges[1:], len(t)) - 1], rate_per_min, where="pre", color=line.get_color())
    for a in (ax_a, ax_c):
        a.axvline(sonar.blind_after, color="k", ls="--", lw=0.8)
        a.grid(alpha=0.3)
    ax_a.annotate("sonars blinded", (sonar.blind_after, 0.95), xytext=(5, 0), textcoords="offset points", fontsize=8)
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


def record_phase(stimulus, res) -> np.ndarray:
    """The schedule's phase of each trace record (its own step's time)."""
    cfg = res.config
    return stimulus.schedule.phase(res.record_times() - cfg.record_every * cfg.control_dt, xp=np)

def _bell_lines(stimulus, res) -> list[str]:
    """Per phase of experiment 1: mean speed sum with and without the bell."""
    cfg = res.config
    phase = record_phase(stimulus, res)
    lines = ["", "## Experiment 1 (bell), per phase", "",
             "Mean sum of the wheel speeds (rad/s) while the bell rings without a collision, and while nothing happens; degree of association at the end of the phase.", "",
             "| AR | phase | bell, no collision | no bell, no collision | association |", "|---|---|---|---|---|"]
    for rate in cfg.rates:
        sel = res.select(rate=rate)
        for k, name in enumerate(stimulus.phase_names):
            m = phase == k
            if not m.any():
                continue
            spd, bell, touch = res.traces["speed_sum"][sel][:, m], res.traces["conditioned"][sel][:, m] > 0.5, res.traces["touching"][sel][:, m]
            with_bell = spd[bell & ~touch]
            quiet = spd[~bell & ~touch]
            assoc = res.traces["association"][sel][:, np.flatnonzero(m)[-1]].mean()
            fmt = lambda v: f"{v.mean():.2f}" if v.size else "-"
            lines.append(f"| {rate_str(rate)} | {name} | {fmt(with_bell)} | {fmt(quiet)} | {assoc:.2f} |")
    return lines

def plot_bell(stimulus, path, res, seed: int = 0) -> None:
    """Like the authors' figure: sum of wheel speeds, key presses and collisions shaded,
    phases labelled; below, the bell's conditioned weights. One trial per rate."""
    cfg = res.config
    seconds = stimulus.schedule.phase_seconds
    t = res.record_times() - cfg.record_every * cfg.control_dt
    n = len(cfg.rates)
    fig, axes = subplots(2 * n, 1, figsize=(12, 3.2 * n), sharex=True, gridspec_kw={"height_ratios": [2, 1] * n})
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
                a.axvline(p * seconds, color="grey", lw=0.8, ls="--")
        if k == 0:
            for p, name in enumerate(["before assoc.", "during assoc.", "after assoc.", "dissociation", "after dissoc."]):
                ax.annotate(name, ((p + 0.5) * seconds, 7.2), ha="center", fontsize=8)
            ax.legend(loc="lower left", fontsize=7, ncol=3)
    axes[-1].set_xlabel("time (s)")
    fig.suptitle("Experiment 1 (bell), as in the authors' figure; lower panels: degree of association of the bell's weights", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=100)


#: Each stimulus kind's (summary.md section, figures); a kind without an entry has neither.
_PARTS = {"sonar": (_sonar_lines, _sonar_figures), "bell": (_bell_lines, lambda stimulus: {"bell.png": plot_bell})}
