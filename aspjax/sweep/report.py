"""The one writer of a run's results, a plain sweep's and a study's alike: ``trials.csv``
(:mod:`~aspjax.sweep.tables`); for a run of one variant its report, ``summary.csv``,
``summary.md`` with the claims (:mod:`~aspjax.sweep.claims`) and the figures
(:mod:`~aspjax.sweep.figures`, and the stimulus's own); for a study the claims per variant
(:mod:`~aspjax.sweep.study`)."""

from __future__ import annotations

import pathlib
from typing import Callable

from aspjax import numerics
from aspjax.metrics import rate_str
from aspjax.plasticity import RULES
from aspjax.sweep import figures, study, tables
from aspjax.sweep.claims import AGREE_POINTS, OTHER_COLLISION_DEFINITIONS, PAPER_REDUCTION, claims, is_paper_setup, reduction_claims
from aspjax.sweep.config import pose_label
from aspjax.sweep.tables import find_row, mean_std


def write_summary_md(path: pathlib.Path, res, rows, name: str | None = None) -> None:
    """summary.md of one variant ``res``: Fig. 2 as a table, the other metrics, the
    stimulus's own section and, for the paper's set-up, its claims beside ours. ``name``:
    the run's (default: the variant's config's)."""
    cfg = res.config
    lines = [f"# Sweep `{name or cfg.name}`: {len(res.ids)} trials", ""]
    arena = cfg.world.arena_geometry().label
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
    lines += cfg.stimulus.report_lines(res)
    if is_paper_setup(cfg):
        lines += ["", "## The paper's claims, point by point", "", "| paper | ours | verdict | likely reasons |", "|---|---|---|---|"]
        others = [c for m in OTHER_COLLISION_DEFINITIONS for c in reduction_claims(cfg, rows, m)]
        for _, claim, ours, verdict, reason in claims(cfg, rows) + others:
            lines.append(f"| {claim} | {ours} | **{verdict}** | {reason} |")
        lines += ["", f"'agrees' for a reduction means within {AGREE_POINTS:.0f} percentage points of the paper's. The set-up follows the paper and shared/FACTS.md; nothing was tuned toward the paper's numbers (docs/modelling.md)."]
    elif cfg.rule.kind == "asp" and (beta := cfg.rule.parameters()["dissociation_rate"]) > 0:
        lines += ["", f"This sweep adds the CS-without-US dissociation term (beta = {beta:g}, docs/modelling.md), which the paper leaves out; compare with the beta = 0 sweep of the same set-up."]
    elif cfg.rule.kind != "asp":
        lines += ["", f"This sweep runs the plasticity rule `{cfg.rule.kind}` instead of ASP (docs/rules.md); its rates are the rule's {RULES[cfg.rule.kind].rate_means}."]
    if res.failed.any():
        lines += ["", f"**{int(res.failed.sum())} trial(s) failed** (non-finite state); see the `failed` and `failed_step` columns of trials.csv."]
    made = numerics.provenance()
    lines += ["", f"_{made[0].upper() + made[1:]}: compiled so that AVX-512 and AVX2 processors agree (docs/metrics.md, Reproducibility)._"]
    path.write_text("\n".join(lines) + "\n")


def sweep_files(res, name: str) -> dict[str, Callable[[pathlib.Path], None]]:
    """The report of one variant ``res`` (of the run ``name``): file name -> writer."""
    rows = tables.group_stats(res)
    files = {
        "summary.csv": lambda p: tables.write_summary_csv(p, rows),
        "summary.md": lambda p: write_summary_md(p, res, rows, name),
        "fig2.png": lambda p: figures.plot_metric_by_rate(p, res, rows, "collisions", "collisions per run (symlog)", "Count of all detected collisions during a complete run (cf. paper Fig. 2)", log=True),
        "explored_area.png": lambda p: figures.plot_metric_by_rate(p, res, rows, "explored_area_m2", "explored area (m²)", "Floor area swept by the robot's body"),
        "association.png": lambda p: figures.plot_association(p, res),
        "trajectories.png": lambda p: figures.plot_trajectories(p, res),
    }
    files.update({file: (lambda p, plot=plot: plot(p, res)) for file, plot in res.config.stimulus.figures().items()})
    return files


def write_outputs(out: pathlib.Path, res) -> list[pathlib.Path]:
    """Every result file of a run; returns their paths. ``trials.csv`` always (a study's
    names each trial's variant); a run of one variant adds its report (summary.*, the
    figures), a study its claims per variant (variants.csv, claims.*). (``resolved.yaml``
    is written by the CLI when the run starts.)"""
    out.mkdir(parents=True, exist_ok=True)
    files = {"trials.csv": lambda p: tables.write_trials_csv(p, res)}
    if len(res.names) == 1:
        files.update(sweep_files(res.variant(0), res.config.name))
    if res.is_study:
        files.update(study.study_files(res))
    paths = []
    for name, write in files.items():
        write(out / name)
        paths.append(out / name)
    return paths
