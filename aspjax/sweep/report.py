"""Writing a sweep's results: CSV tables, summary.md, and the figures."""

from __future__ import annotations

import csv
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from aspjax.sim import make_env
from aspjax.sim.draw import setup_axes
from aspjax.sweep.config import SweepConfig, dump_config

#: The paper's reported reductions in collisions against AR 0 (Section 4.2).
PAPER_REDUCTION = {0.01: 70.0, 1.0: 96.0}
AGREE_POINTS = 15.0  # a reduction within this many percentage points of the paper's "agrees"

METRIC_COLUMNS = [
    "collisions",
    "contact_time_s",
    "explored_area_m2",
    "path_length_m",
    "dead_end_time_s",
    "dead_end_turning_time_s",
    "trapped",
    "trapped_at_s",
    "mean_conditioned_weight",
    "degree_of_association",
]
SUMMARY_METRICS = [m for m in METRIC_COLUMNS if m != "trapped_at_s"]


def write_trials_csv(path: pathlib.Path, res) -> None:
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["trial", "start_pose", "rate", "seed", *METRIC_COLUMNS, "failed", "failed_step"])
        for i in range(len(res.ids)):
            row = [i, int(res.ids.pose_number[i]), _rate_str(res.ids.rate[i]), int(res.ids.seed[i])]
            for m in METRIC_COLUMNS:
                v = res.metrics[m][i]
                row.append(int(v) if m in ("collisions", "trapped") else ("" if np.isnan(v) else f"{float(v):.6g}"))
            row += [int(res.failed[i]), int(res.failed_step[i])]
            w.writerow(row)


def _rate_str(rate) -> str:
    return f"{float(rate):g}"


def group_stats(res) -> list[dict]:
    """Mean and std of every metric per (rate, start pose), and per rate over all poses,
    counting finished (not failed) trials only."""
    rows = []
    ok = ~res.failed
    rates = list(res.config.rates)
    poses = list(res.config.start_poses)
    base = {}
    for rate in rates:
        for pose in poses + ["all"]:
            sel = ok & np.isclose(res.ids.rate, rate) & ((res.ids.pose_number == pose) if pose != "all" else True)
            row = {"rate": rate, "start_pose": pose, "n": int(sel.sum())}
            for m in SUMMARY_METRICS:
                v = res.metrics[m][sel].astype(np.float64)
                row[f"{m}_mean"] = float(v.mean()) if len(v) else np.nan
                row[f"{m}_std"] = float(v.std(ddof=1)) if len(v) > 1 else np.nan
            rows.append(row)
            if rate == 0.0:
                base[pose] = row["collisions_mean"]
    for row in rows:
        b = base.get(row["start_pose"], np.nan)
        row["collisions_change_pct"] = 100.0 * (row["collisions_mean"] - b) / b if b and np.isfinite(b) else np.nan
    return rows


def write_summary_csv(path: pathlib.Path, rows: list[dict]) -> None:
    keys = list(rows[0].keys())
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()})


def _get(rows, rate, pose):
    for r in rows:
        if np.isclose(r["rate"], rate) and r["start_pose"] == pose:
            return r
    return None


def _pm(r, m, fmt="{:.1f}"):
    if r is None or not np.isfinite(r[f"{m}_mean"]):
        return "n/a"
    std = r[f"{m}_std"]
    return (fmt + " ± " + fmt).format(r[f"{m}_mean"], std if np.isfinite(std) else 0.0)


def claims(res, rows) -> list[tuple[str, str, str, str]]:
    """(paper's claim, ours, verdict, likely reasons) point by point, from the numbers."""
    cfg = res.config
    out = []
    base = _get(rows, 0.0, "all")
    trapped = lambda rate, pose="all": _get(rows, rate, pose)["trapped_mean"] * 100 if _get(rows, rate, pose) else np.nan
    contact0 = base["contact_time_s_mean"] / cfg.duration * 100 if base else np.nan
    baseline_note = (
        f"At AR 0, {trapped(0.0):.0f}% of trials end trapped and the robot touches a wall {contact0:.0f}% of the time; "
        "a collision is a bumper onset, so pressing a wall for a long time counts once, and head-on or rear-quarter "
        "contacts are invisible to the bumpers (docs/modelling.md)."
    )
    path0 = base["path_length_m_mean"] if base else np.nan

    def motion_note(rate):
        r = _get(rows, rate, "all")
        if r is None or not r["path_length_m_mean"] < 0.5 * path0:
            return ""
        return (f" At AR {rate:g} the robot travels only {r['path_length_m_mean']:.1f} m in {cfg.duration:.0f} s (AR 0: {path0:.1f} m): "
                "the learned sonar response, a graded 'virtual touch', cancels the reflex's forward drive and the robot comes to rest "
                "facing a wall, so part of the drop in collisions is a drop in motion.")

    def per_start(rate):
        return ", ".join(f"start {p}: {-_get(rows, rate, p)['collisions_change_pct']:.0f}%" for p in cfg.start_poses)

    for rate, paper in PAPER_REDUCTION.items():
        r = _get(rows, rate, "all")
        if r is None or base is None:
            continue
        ours = -r["collisions_change_pct"]
        verdict = "agrees" if abs(ours - paper) <= AGREE_POINTS else ("same direction, different size" if ours > 0 else "disagrees")
        if verdict == "agrees" and any(abs(-_get(rows, rate, p)["collisions_change_pct"] - paper) > AGREE_POINTS for p in cfg.start_poses):
            verdict = "agrees pooled, not per start"
        reason = baseline_note + motion_note(rate)
        out.append((f"AR {rate:g}: about {paper:.0f}% fewer collisions than AR 0",
                    f"{ours:.0f}% fewer pooled ({_pm(r, 'collisions')} vs {_pm(base, 'collisions')}); {per_start(rate)} fewer", verdict,
                    reason + " The pooled mean is dominated by start 3's corner trap at AR 0."))

    # AR 0.001 worse than the larger rates, from trapping, persistent from start 3
    positive = [x for x in cfg.rates if x > 0.001]
    r001 = _get(rows, 0.001, "all")
    if r001 is not None and positive:
        others = [_get(rows, x, "all")["collisions_mean"] for x in positive]
        worse = r001["collisions_mean"] > max(others)
        t3 = trapped(0.001, 3) if 3 in cfg.start_poses else np.nan
        t_other = np.nanmean([trapped(0.001, p) for p in cfg.start_poses if p != 3]) if len(cfg.start_poses) > 1 else np.nan
        ours = f"{_pm(r001, 'collisions')} vs {', '.join(f'{o:.1f}' for o in others)} at AR {', '.join(f'{x:g}' for x in positive)}; trapped {t3:.0f}% of runs from start 3, {t_other:.0f}% from the others"
        verdict = "agrees" if worse and t3 > t_other else ("partly" if worse or t3 > t_other else "disagrees")
        reason = (
            "At AR 0.001 the association grows slowly (degree "
            f"{r001['degree_of_association_mean']:.2f} after {cfg.duration:.0f} s), so the robot behaves much as at AR 0; "
            "our start 3 faces a corner, which the touch reflex alone cannot leave (it backs straight out and drives straight back)."
        )
        out.append(("AR 0.001 worse than the other positive ARs, because the robot gets trapped in a corner (persistently from start 3)", ours, verdict, reason))

    # explored area about doubled
    pos_rates = [x for x in cfg.rates if x >= 0.01]
    if base is not None and pos_rates:
        areas = [_get(rows, x, "all")["explored_area_m2_mean"] for x in pos_rates]
        ratio = np.mean(areas) / base["explored_area_m2_mean"]
        verdict = "agrees" if 1.6 <= ratio <= 2.5 else ("same direction, different size" if ratio > 1 else "disagrees")
        out.append(
            ("Explored area about doubled with ASP", f"x{ratio:.2f} (AR >= 0.01: {np.mean(areas):.2f} m² vs AR 0: {base['explored_area_m2_mean']:.2f} m²)", verdict,
             "Explored area is the floor swept by the body on a 5 cm grid; " + ("trapped AR-0 robots sweep little, so the ratio is large." if ratio > 2.5 else "the AR-0 robot already travels far in our arena." if ratio < 1.6 else "—"))
        )

    # more time turning carefully in the dead ends as AR grows
    turn = [_get(rows, x, "all")["dead_end_turning_time_s_mean"] for x in cfg.rates]
    dead = [_get(rows, x, "all")["dead_end_time_s_mean"] for x in cfg.rates]
    increasing = all(b >= a for a, b in zip(turn, turn[1:]))
    out.append(
        ("The higher the AR, the more time spent turning carefully in the dead ends",
         "turning in dead ends (s): " + ", ".join(f"{t:.1f}" for t in turn) + "; in dead ends (s): " + ", ".join(f"{d:.1f}" for d in dead) + f" for AR {', '.join(_rate_str(x) for x in cfg.rates)}",
         "agrees" if increasing else ("partly" if turn[-1] > turn[0] else "disagrees"),
         "Turning = the commanded wheel speeds turn more than they drive (|wr - wl| > |wr + wl|) with the axle in a dead-end zone. " + ("" if increasing else "Trapped AR-0 robots also spend long in the dead ends, which blurs the trend."))
    )

    # lines close regardless of start position for AR >= 0.01
    spread, close = [], []
    for x in pos_rates:
        means = [_get(rows, x, p)["collisions_mean"] for p in cfg.start_poses]
        spread.append(np.max(means) - np.min(means))
        close.append(spread[-1] <= max(5.0, 0.5 * np.mean(means)))
    if spread:
        out.append(
            ("For AR 0.01-1 the collision counts are about the same from every start position, with low standard deviation",
             "spread of the per-start means: " + ", ".join(f"{s:.1f}" for s in spread) + f" collisions for AR {', '.join(_rate_str(x) for x in pos_rates)}",
             "agrees" if all(close) else ("partly" if any(close) else "disagrees"),
             "Our three start poses are our own choice (no world file is public). Large spreads and standard deviations come from a few "
             "trials that bump repeatedly in a dead-end corner before the association is strong enough (see trials.csv).")
        )
    return out


def write_summary_md(path: pathlib.Path, res, rows) -> None:
    cfg = res.config
    lines = [f"# Sweep `{cfg.name}`: {len(res.ids)} trials", ""]
    lines.append(f"{cfg.arena} arena, start poses {list(cfg.start_poses)}, ARs {list(cfg.rates)}, {cfg.seeds} seeds, {cfg.duration:g} s each. "
                 f"Failed trials: {int(res.failed.sum())}. Mean ± std over seeds. Written by `aspjax-sweep`; metric definitions in docs/metrics.md.")
    lines += ["", "## Collisions per run (Fig. 2)", ""]
    header = "| AR | " + " | ".join(f"start {p}" for p in cfg.start_poses) + " | all | change vs AR 0 | paper |"
    lines += [header, "|" + "---|" * (len(cfg.start_poses) + 4)]
    for rate in cfg.rates:
        cells = [_pm(_get(rows, rate, p), "collisions") for p in cfg.start_poses]
        allr = _get(rows, rate, "all")
        change = allr["collisions_change_pct"]
        paper = f"-{PAPER_REDUCTION[rate]:.0f}%" if rate in PAPER_REDUCTION else ""
        lines.append(f"| {_rate_str(rate)} | " + " | ".join(cells) + f" | {_pm(allr, 'collisions')} | {'' if rate == 0 else f'{change:+.0f}%'} | {paper} |")
    lines += ["", "## Other metrics (all start poses)", ""]
    names = [("explored_area_m2", "explored area (m²)", "{:.2f}"), ("contact_time_s", "contact time (s)", "{:.1f}"), ("path_length_m", "path (m)", "{:.1f}"),
             ("dead_end_time_s", "in dead ends (s)", "{:.1f}"), ("dead_end_turning_time_s", "turning in dead ends (s)", "{:.1f}"), ("trapped", "trapped (fraction)", "{:.2f}"),
             ("degree_of_association", "degree of association", "{:.2f}")]
    lines += ["| AR | " + " | ".join(n for _, n, _ in names) + " |", "|" + "---|" * (len(names) + 1)]
    for rate in cfg.rates:
        r = _get(rows, rate, "all")
        lines.append(f"| {_rate_str(rate)} | " + " | ".join(_pm(r, m, f) for m, _, f in names) + " |")
    if cfg.blind_after is not None:
        lines += dissociation_section(res)
    if cfg.conditioned == "bell":
        lines += bell_section(res)
    if is_paper_setup(cfg):
        lines += ["", "## The paper's claims, point by point", "", "| paper | ours | verdict | likely reasons |", "|---|---|---|---|"]
        for claim, ours, verdict, reason in claims(res, rows):
            lines.append(f"| {claim} | {ours} | **{verdict}** | {reason} |")
        lines += ["", f"'agrees' for a reduction means within {AGREE_POINTS:.0f} percentage points of the paper's. The set-up follows the paper and shared/FACTS.md; nothing was tuned toward the paper's numbers (docs/modelling.md)."]
    elif cfg.dissociation_rate > 0:
        lines += ["", f"This sweep adds the CS-without-US dissociation term (beta = {cfg.dissociation_rate:g}, docs/modelling.md), which the paper leaves out; compare with the beta = 0 sweep of the same set-up."]
    if res.failed.any():
        lines += ["", f"**{int(res.failed.sum())} trial(s) failed** (non-finite state); see the `failed` and `failed_step` columns of trials.csv."]
    path.write_text("\n".join(lines) + "\n")


def is_paper_setup(cfg: SweepConfig) -> bool:
    """The paper's Section-4 experiment: sonar conditioning, no blinding, Eq. 8 as published."""
    return cfg.conditioned == "sonar" and cfg.blind_after is None and cfg.dissociation_rate == 0.0


def _record_times(res) -> np.ndarray:
    cfg = res.config
    return (np.arange(res.trace_collisions.shape[1]) + 1) * cfg.record_every * cfg.control_dt


def dissociation_section(res) -> list[str]:
    """Collisions per minute and association before and after the sonars go blind."""
    cfg = res.config
    t = _record_times(res)
    half = cfg.blind_after
    before = t <= half
    lines = ["", f"## Blinded from {half:g} s: association and collisions before and after", "",
             "| AR | association at blinding | association at the end | collisions/min before | collisions/min after |", "|---|---|---|---|---|"]
    for rate in cfg.rates:
        sel = np.isclose(res.ids.rate, rate) & ~res.failed
        a = res.trace_association[sel]
        c = res.trace_collisions[sel].astype(np.float64)
        i_half = np.flatnonzero(before)[-1]
        per_min_before = c[:, i_half] / (half / 60.0)
        per_min_after = (c[:, -1] - c[:, i_half]) / ((cfg.duration - half) / 60.0)
        lines.append(f"| {_rate_str(rate)} | {a[:, i_half].mean():.2f} ± {a[:, i_half].std():.2f} | {a[:, -1].mean():.2f} ± {a[:, -1].std():.2f} | "
                     f"{per_min_before.mean():.1f} ± {per_min_before.std():.1f} | {per_min_after.mean():.1f} ± {per_min_after.std():.1f} |")
    return lines


def bell_section(res) -> list[str]:
    """Per phase of the authors' experiment 1: mean speed sum with and without the bell."""
    cfg = res.config
    t = _record_times(res) - cfg.record_every * cfg.control_dt  # the record's own step time
    phase = np.clip(np.floor(t / cfg.bell.phase_seconds), 0, 4).astype(int)
    names = ["1 before association", "2 during association", "3 after association", "4 dissociation", "5 after dissociation"]
    lines = ["", "## Experiment 1 (bell), per phase", "",
             "Mean sum of the wheel speeds (rad/s) while the bell rings without a collision, and while nothing happens; degree of association at the end of the phase.", "",
             "| AR | phase | bell, no collision | no bell, no collision | association |", "|---|---|---|---|---|"]
    for rate in cfg.rates:
        sel = np.isclose(res.ids.rate, rate) & ~res.failed
        for k, name in enumerate(names):
            m = phase == k
            if not m.any():
                continue
            spd, bell, touch = res.trace_speed_sum[sel][:, m], res.trace_conditioned[sel][:, m] > 0.5, res.trace_touching[sel][:, m]
            with_bell = spd[bell & ~touch]
            quiet = spd[~bell & ~touch]
            assoc = res.trace_association[sel][:, np.flatnonzero(m)[-1]].mean()
            fmt = lambda v: f"{v.mean():.2f}" if v.size else "-"
            lines.append(f"| {_rate_str(rate)} | {name} | {fmt(with_bell)} | {fmt(quiet)} | {assoc:.2f} |")
    return lines


# -- figures -------------------------------------------------------------------------

def _rate_axis(ax, rates):
    ax.set_xticks(range(len(rates)))
    ax.set_xticklabels([_rate_str(r) for r in rates])
    ax.set_xlabel("association rate (AR)")


def plot_metric_by_rate(path, res, rows, metric, ylabel, title, log=False):
    cfg = res.config
    fig, ax = plt.subplots(figsize=(6, 4.2))
    xs = np.arange(len(cfg.rates))
    for j, p in enumerate(cfg.start_poses):
        means = [_get(rows, r, p)[f"{metric}_mean"] for r in cfg.rates]
        stds = [_get(rows, r, p)[f"{metric}_std"] for r in cfg.rates]
        ax.errorbar(xs + (j - 1) * 0.06, means, yerr=np.nan_to_num(stds), marker="o", capsize=3, label=f"position {p}")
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
    t = (np.arange(res.trace_association.shape[1]) + 1) * cfg.record_every * cfg.control_dt
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    for rate in cfg.rates:
        sel = np.isclose(res.ids.rate, rate) & ~res.failed
        a = res.trace_association[sel]
        mean, std = a.mean(0), a.std(0)
        line = ax.plot(t, mean, label=f"AR {_rate_str(rate)}")[0]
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
    env = make_env(cfg.arena)
    pose_number = pose_number or cfg.start_poses[0]
    n = len(cfg.rates)
    fig, axes = plt.subplots(1, n, figsize=(3.6 * n, 3.9), squeeze=False)
    for ax, rate in zip(axes[0], cfg.rates):
        idx = np.flatnonzero(np.isclose(res.ids.rate, rate) & (res.ids.pose_number == pose_number) & (res.ids.seed == seed))[0]
        setup_axes(ax, env)
        xy = np.concatenate([env.start_poses[pose_number - 1][None, :2], res.trace_xy[idx]])
        coll = np.diff(np.concatenate([[0], res.trace_collisions[idx]])) > 0
        ax.plot(xy[:, 0], xy[:, 1], color="tab:green", lw=0.6)
        ax.scatter(xy[1:][coll, 0], xy[1:][coll, 1], marker="x", color="black", s=12, zorder=5)
        ax.set_title(f"AR {_rate_str(rate)}: {int(res.metrics['collisions'][idx])} collisions", fontsize=9)
        ax.set_xlabel("")
        ax.set_ylabel("")
        ax.tick_params(labelsize=6)
    fig.suptitle(f"One trial per rate (start {pose_number}, seed {seed}); x = collision", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def plot_bell(path, res, seed=0):
    """Like the authors' figure: sum of wheel speeds, key presses and collisions shaded,
    phases labelled; below, the bell's conditioned weights. One trial per rate."""
    cfg = res.config
    t = _record_times(res) - cfg.record_every * cfg.control_dt
    n = len(cfg.rates)
    fig, axes = plt.subplots(2 * n, 1, figsize=(12, 3.2 * n), sharex=True, gridspec_kw={"height_ratios": [2, 1] * n})
    for k, rate in enumerate(cfg.rates):
        idx = np.flatnonzero(np.isclose(res.ids.rate, rate) & (res.ids.seed == seed))[0]
        ax, axw = axes[2 * k], axes[2 * k + 1]
        bell = res.trace_conditioned[idx] > 0.5
        touch = res.trace_touching[idx].astype(bool)
        ax.fill_between(t, -6, 8, where=bell, color="tab:red", alpha=0.3, lw=0, step="post", label="key pressed (bell)")
        ax.fill_between(t, -6, 8, where=touch, facecolor="none", edgecolor="k", hatch="////", lw=0, step="post", label="collision detected")
        ax.step(t, res.trace_speed_sum[idx], where="post", color="tab:blue", lw=0.8, label="left + right wheel speed")
        ax.set_ylim(-6, 8)
        ax.set_ylabel("rad/s")
        ax.set_title(f"AR {_rate_str(rate)}, seed {seed}", fontsize=9, loc="left")
        axw.plot(t, res.trace_association[idx], color="tab:purple")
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
    t = _record_times(res)
    per = max(1, int(round(window_s / (cfg.record_every * cfg.control_dt))))
    fig, (ax_a, ax_c) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    for rate in cfg.rates:
        sel = np.isclose(res.ids.rate, rate) & ~res.failed
        line = ax_a.plot(t, res.trace_association[sel].mean(0), label=f"AR {_rate_str(rate)}")[0]
        c = res.trace_collisions[sel].astype(np.float64).mean(0)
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


def write_outputs(out: pathlib.Path, res) -> list[pathlib.Path]:
    """Every output file of a sweep; returns their paths."""
    out.mkdir(parents=True, exist_ok=True)
    rows = group_stats(res)
    files = {
        "resolved.yaml": lambda p: p.write_text(dump_config(res.config)),
        "trials.csv": lambda p: write_trials_csv(p, res),
        "summary.csv": lambda p: write_summary_csv(p, rows),
        "summary.md": lambda p: write_summary_md(p, res, rows),
        "fig2.png": lambda p: plot_metric_by_rate(p, res, rows, "collisions", "collisions per run (symlog)", "Count of all detected collisions during a complete run (cf. paper Fig. 2)", log=True),
        "explored_area.png": lambda p: plot_metric_by_rate(p, res, rows, "explored_area_m2", "explored area (m²)", "Floor area swept by the robot's body"),
        "association.png": lambda p: plot_association(p, res),
        "trajectories.png": lambda p: plot_trajectories(p, res),
    }
    if res.config.conditioned == "bell":
        files["bell.png"] = lambda p: plot_bell(p, res)
    if res.config.blind_after is not None:
        files["dissociation.png"] = lambda p: plot_dissociation(p, res)
    paths = []
    for name, write in files.items():
        write(out / name)
        paths.append(out / name)
    return paths
