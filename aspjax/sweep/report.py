"""Writing a sweep's results: the tables (:mod:`~aspjax.sweep.tables`), ``summary.md``
with the claims (:mod:`~aspjax.sweep.claims`), and the figures (:mod:`~aspjax.sweep.figures`)."""

from __future__ import annotations

import pathlib

import numpy as np

from aspjax.sweep import figures, tables
from aspjax.sweep.claims import AGREE_POINTS, OTHER_COLLISION_DEFINITIONS, PAPER_REDUCTION, claims, is_paper_setup, reduction_claims
from aspjax.sim.arenas import get_arena
from aspjax.sweep.config import pose_label
from aspjax.sweep.figures import record_times
from aspjax.sweep.tables import find_row, mean_std, rate_str


def write_summary_md(path: pathlib.Path, res, rows) -> None:
    """summary.md: Fig. 2 as a table, the other metrics, the experiment's own section and,
    for the paper's set-up, its claims beside ours."""
    cfg = res.config
    lines = [f"# Sweep `{cfg.name}`: {len(res.ids)} trials", ""]
    arena = get_arena(cfg.arena, cfg.corridor_width, cfg.dead_end_depth).label
    lines.append(f"{arena} arena, start poses {[pose_label(p) for p in cfg.pose_numbers]}, ARs {list(cfg.rates)}, {cfg.seeds} seeds, {cfg.duration:g} s each. "
                 f"Failed trials: {int(res.failed.sum())}. Mean ± std over seeds. Written by `aspjax-sweep`; metric definitions in docs/metrics.md.")
    lines += ["", "## Collisions per run (Fig. 2)", ""]
    header = "| AR | " + " | ".join(f"start {pose_label(p)}" for p in cfg.pose_numbers) + " | all | change vs AR 0 | paper |"
    lines += [header, "|" + "---|" * (len(cfg.pose_numbers) + 4)]
    for rate in cfg.rates:
        cells = [mean_std(find_row(rows, rate, p), "collisions") for p in cfg.pose_numbers]
        allr = find_row(rows, rate, "all")
        change = allr["collisions_change_pct"]
        paper = f"-{PAPER_REDUCTION[rate]:.0f}%" if rate in PAPER_REDUCTION else ""
        lines.append(f"| {rate_str(rate)} | " + " | ".join(cells) + f" | {mean_std(allr, 'collisions')} | {'' if rate == 0 else f'{change:+.0f}%'} | {paper} |")
    lines += ["", "## Other metrics (all start poses)", ""]
    names = [("explored_area_m2", "explored area (m²)", "{:.2f}"), ("contact_time_s", "contact time (s)", "{:.1f}"), ("path_length_m", "path (m)", "{:.1f}"),
             ("dead_end_time_s", "in dead ends (s)", "{:.1f}"), ("dead_end_turning_time_s", "turning in dead ends (s)", "{:.1f}"), ("rest_time_s", "at rest (s)", "{:.1f}"),
             ("confined", "confined (fraction)", "{:.2f}"), ("trapped", "trapped (fraction)", "{:.2f}"), ("collisions_refractory", "collisions, 1 s refractory", "{:.1f}"),
             ("degree_of_association", "degree of association", "{:.2f}")]
    lines += ["| AR | " + " | ".join(n for _, n, _ in names) + " |", "|" + "---|" * (len(names) + 1)]
    for rate in cfg.rates:
        r = find_row(rows, rate, "all")
        lines.append(f"| {rate_str(rate)} | " + " | ".join(mean_std(r, m, f) for m, _, f in names) + " |")
    if cfg.blind_after is not None:
        lines += dissociation_section(res)
    if cfg.conditioned == "bell":
        lines += bell_section(res)
    if is_paper_setup(cfg):
        lines += ["", "## The paper's claims, point by point", "", "| paper | ours | verdict | likely reasons |", "|---|---|---|---|"]
        others = [c for m in OTHER_COLLISION_DEFINITIONS for c in reduction_claims(cfg, rows, m)]
        for _, claim, ours, verdict, reason in claims(cfg, rows) + others:
            lines.append(f"| {claim} | {ours} | **{verdict}** | {reason} |")
        lines += ["", f"'agrees' for a reduction means within {AGREE_POINTS:.0f} percentage points of the paper's. The set-up follows the paper and shared/FACTS.md; nothing was tuned toward the paper's numbers (docs/modelling.md)."]
    elif cfg.dissociation_rate > 0:
        lines += ["", f"This sweep adds the CS-without-US dissociation term (beta = {cfg.dissociation_rate:g}, docs/modelling.md), which the paper leaves out; compare with the beta = 0 sweep of the same set-up."]
    if res.failed.any():
        lines += ["", f"**{int(res.failed.sum())} trial(s) failed** (non-finite state); see the `failed` and `failed_step` columns of trials.csv."]
    path.write_text("\n".join(lines) + "\n")


def dissociation_section(res) -> list[str]:
    """Collisions per minute and association before and after the sonars go blind."""
    cfg = res.config
    t = record_times(res)
    half = cfg.blind_after
    before = t <= half
    lines = ["", f"## Blinded from {half:g} s: association and collisions before and after", "",
             "| AR | association at blinding | association at the end | collisions/min before | collisions/min after |", "|---|---|---|---|---|"]
    for rate in cfg.rates:
        sel = np.isclose(res.ids.rate, rate) & ~res.failed
        a = res.traces["association"][sel]
        c = res.traces["collisions"][sel].astype(np.float64)
        i_half = np.flatnonzero(before)[-1]
        per_min_before = c[:, i_half] / (half / 60.0)
        per_min_after = (c[:, -1] - c[:, i_half]) / ((cfg.duration - half) / 60.0)
        lines.append(f"| {rate_str(rate)} | {a[:, i_half].mean():.2f} ± {a[:, i_half].std():.2f} | {a[:, -1].mean():.2f} ± {a[:, -1].std():.2f} | "
                     f"{per_min_before.mean():.1f} ± {per_min_before.std():.1f} | {per_min_after.mean():.1f} ± {per_min_after.std():.1f} |")
    return lines


def bell_section(res) -> list[str]:
    """Per phase of the authors' experiment 1: mean speed sum with and without the bell."""
    cfg = res.config
    t = record_times(res) - cfg.record_every * cfg.control_dt  # the record's own step time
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
            spd, bell, touch = res.traces["speed_sum"][sel][:, m], res.traces["conditioned"][sel][:, m] > 0.5, res.traces["touching"][sel][:, m]
            with_bell = spd[bell & ~touch]
            quiet = spd[~bell & ~touch]
            assoc = res.traces["association"][sel][:, np.flatnonzero(m)[-1]].mean()
            fmt = lambda v: f"{v.mean():.2f}" if v.size else "-"
            lines.append(f"| {rate_str(rate)} | {name} | {fmt(with_bell)} | {fmt(quiet)} | {assoc:.2f} |")
    return lines


def write_outputs(out: pathlib.Path, res) -> list[pathlib.Path]:
    """Every result file of a sweep (tables, summary.md, figures); returns their paths.
    (``resolved.yaml`` is written by the CLI when the run starts.)"""
    out.mkdir(parents=True, exist_ok=True)
    rows = tables.group_stats(res)
    files = {
        "trials.csv": lambda p: tables.write_trials_csv(p, res),
        "summary.csv": lambda p: tables.write_summary_csv(p, rows),
        "summary.md": lambda p: write_summary_md(p, res, rows),
        "fig2.png": lambda p: figures.plot_metric_by_rate(p, res, rows, "collisions", "collisions per run (symlog)", "Count of all detected collisions during a complete run (cf. paper Fig. 2)", log=True),
        "explored_area.png": lambda p: figures.plot_metric_by_rate(p, res, rows, "explored_area_m2", "explored area (m²)", "Floor area swept by the robot's body"),
        "association.png": lambda p: figures.plot_association(p, res),
        "trajectories.png": lambda p: figures.plot_trajectories(p, res),
    }
    if res.config.conditioned == "bell":
        files["bell.png"] = lambda p: figures.plot_bell(p, res)
    if res.config.blind_after is not None:
        files["dissociation.png"] = lambda p: figures.plot_dissociation(p, res)
    paths = []
    for name, write in files.items():
        write(out / name)
        paths.append(out / name)
    return paths
