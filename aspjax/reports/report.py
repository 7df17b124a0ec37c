"""The one writer of a run's results, a plain sweep's and a study's alike: ``trials.csv``
(:mod:`~aspjax.reports.tables`); for a run of one variant its report, ``summary.csv``,
``summary.md`` with the claims (:mod:`~aspjax.reports.claims`) and the figures
(:mod:`~aspjax.reports.figures`, and the stimulus's own); for a study the claims per variant
(:mod:`~aspjax.reports.study`)."""

from __future__ import annotations

import dataclasses
import pathlib
from typing import Callable

import numpy as np

from aspjax.columns import pose_label, rate_str
from aspjax.reports import figures, study, tables
from aspjax.reports import statistics as st
from aspjax.reports.stimuli import stimulus_figures, stimulus_lines
from aspjax.reports.claims import AGREE_POINTS, PAPER_REDUCTION, claims, is_paper_setup
from aspjax.reports.placebo import false_alarm_lines, placebo_verdicts
from aspjax.reports.tables import crossing, find_row, interval, mean_std, unit_values


#: Start poses up to which summary.md gives each its own column (more: summary.csv has them).
MAX_START_COLUMNS = 6


def _robust(row, metric, fmt="{:.1f}") -> str:
    """``median / IQM / mean [95 % interval]`` of a group row."""
    if row is None or not np.isfinite(row[metric].mean):
        return "n/a"
    return f"{fmt.format(row[metric].median)} / {fmt.format(row[metric].iqm)} / {fmt.format(row[metric].mean)} {interval(row, metric, fmt)}"


#: summary.md's own section headings; any other is a stimulus's (it reads traces).
OWN_SECTIONS = ("## Collisions per run (Fig. 2)", "## Other metrics (all start poses)", "## The paper's claims, point by point")


def _carried_sections(path: pathlib.Path) -> list[str]:
    """A stimulus's sections of the previous summary.md at ``path`` (each a heading, its text
    and one table), for a report rewritten without traces."""
    if not path.exists():
        return []
    out, inside, in_table = [], False, False
    for line in path.read_text().splitlines():
        if line.startswith("## "):
            inside, in_table = line not in OWN_SECTIONS, False
            if inside:
                out += ["", line]
            continue
        if inside:
            if in_table and not line.startswith("|"):
                inside = False
                continue
            in_table = in_table or line.startswith("|")
            out.append(line)
    return out


def _cell_lines(res, cross) -> list[str]:
    """The per-cell view of each reduction against AR 0 (cells.png draws AR 1's)."""
    cfg = res.config
    out = []
    for rate in [r for r in cfg.rates if r > 0]:
        if 0.0 not in cfg.rates:
            break
        c = st.cell_reductions(unit_values(res, "collisions", 0.0), unit_values(res, "collisions", rate), cross,
                               st.stream(cfg.base_seed, cfg.statistics_key(), "cell reductions", rate))
        out.append(f"AR {rate_str(rate)}: median {c['median']:.0f} % [{c['low']:.0f}, {c['high']:.0f}] (IQR {c['q1']:.0f} to {c['q3']:.0f}); "
                   f"raised in {c['raised']} of {c['cells']} cells ({100 * c['raised'] / max(1, c['cells']):.0f} %)")
    return ["", "Per (network, start) cell, the reduction of mean collisions against AR 0 (95 % interval of the median: networks and starts "
            "drawn, pigeonhole; cells.png draws AR 1's): " + "; ".join(out) + "."] if out else []


def _seed_list(seeds) -> str:
    seeds = list(seeds)
    return f"{seeds[0]}-{seeds[-1]}" if seeds == list(range(seeds[0], seeds[-1] + 1)) and len(seeds) > 2 else ", ".join(map(str, seeds))


def write_summary_md(path: pathlib.Path, res, rows, name: str | None = None) -> None:
    """summary.md of one variant ``res``: Fig. 2 as a table, its robust aggregates and
    intervals, the other metrics, the stimulus's own section and, for the paper's set-up,
    its claims beside ours with their intervals and the measured false-alarm rate.
    ``name``: the run's (default: the variant's config's)."""
    cfg = res.config
    k = len(cfg.pose_numbers)
    columns = list(cfg.pose_numbers) if k <= MAX_START_COLUMNS else []
    lines = [f"# Sweep `{name or cfg.name}`: {len(res.ids)} trials", ""]
    arena = cfg.world.arena_geometry().label
    starts = [pose_label(p) for p in cfg.pose_numbers]
    lines.append(f"{arena} arena, {k} start pose{'s' if k > 1 else ''} {starts if columns else f'({starts[0]} ... {starts[-1]})'}, ARs {list(cfg.rates)}, {cfg.seeds} seeds, {cfg.duration:g} s each. "
                 f"Failed trials: {int(res.failed.sum())}. Written by `aspjax-sweep`; metric definitions and the interval rules in docs/metrics.md.")
    cross = crossing(res)
    if cross is not None:
        lines += ["", f"Units: {cross[0]} reflex network{'s' if cross[0] > 1 else ''} (training seed{'s' if cross[0] > 1 else ''} {_seed_list(cfg.network_seeds)}) crossed with the {k} start poses, every network "
                  "from every start; both are random factors, the seeds of one (network, start) cell vary only the sensor and slip noise. A start's "
                  "column: its trials, the networks pooled (interval: BCa bootstrap over them). `all`: pooled over the cells (interval: the pigeonhole "
                  "bootstrap, networks and starts drawn independently, then seeds; docs/metrics.md). The tables' intervals are 95 %, the claims' 99 %."]
        lines += [] if cross[0] < 2 else _cell_lines(res, cross) + ["", "Shares of the collisions' variance (networks / starts / network x start / seeds; the first two are the ICCs per factor): "
                  + "; ".join(f"AR {rate_str(r)}: " + " / ".join(f"{v:.2f}" for v in st.variance_shares(unit_values(res, 'collisions', r), cross).values())
                              for r in cfg.rates) + "."]
    elif k > 1:
        lines += ["", f"Units: the {k} start poses are the independent units; the seeds of one start vary only the sensor and slip noise. "
                  "A start's column: over its seeds (interval: BCa bootstrap over seeds). `all`: pooled over the starts (interval: the two-stage "
                  "bootstrap, starts then seeds). The tables' intervals are 95 %, the claims' 99 % (docs/metrics.md)."]
    else:
        lines += ["", "Units: one start pose, so every interval is over its seeds, which vary only the sensor and slip noise: it says how well "
                  "the seeds pin this start down, nothing about other starts. The tables' intervals are 95 % (docs/metrics.md)."]
    lines += ["", "## Collisions per run (Fig. 2)", "", "Mean ± std (the paper's form)" + ("" if columns else f"; the {k} starts one by one: summary.csv") + ".", ""]
    lines += ["| AR | " + "".join(f"start {pose_label(p)} | " for p in columns) + f"all | change vs AR 0 [95% CI over {'starts' if k > 1 else 'seeds'}] | paper |",
              "|" + "---|" * (len(columns) + 4)]
    for rate in cfg.rates:
        cells = [mean_std(find_row(rows, rate, p), "collisions") for p in columns]
        allr = find_row(rows, rate, "all")
        paper = f"-{PAPER_REDUCTION[rate]:.0f}%" if rate in PAPER_REDUCTION else ""
        change = "" if rate == 0 else st.format_interval(allr.change_pct, *allr.change_ci, "{:+.0f}", "%")
        lines.append(f"| {rate_str(rate)} | " + "".join(f"{c} | " for c in cells) + f"{mean_std(allr, 'collisions')} | {change} | {paper} |")
    lines += ["", "Median / IQM (interquartile mean) / mean [95% CI of the mean]:", "",
              "| AR | " + "".join(f"start {pose_label(p)} (over seeds) | " for p in columns) + (f"all (over {k} starts) |" if k > 1 else "all (over seeds) |"), "|" + "---|" * (len(columns) + 2)]
    for rate in cfg.rates:
        lines.append(f"| {rate_str(rate)} | " + "".join(f"{_robust(find_row(rows, rate, p), 'collisions')} | " for p in columns)
                     + f"{_robust(find_row(rows, rate, 'all'), 'collisions')} |")
    lines += ["", "## Other metrics (all start poses)", "", (f"Pooled over the {k} starts: mean ± std; median; IQM; [95% CI of the mean over starts]." if k > 1 else
                                                                  "Mean ± std; median; IQM; [95% CI of the mean over seeds]."), ""]
    names = [("explored_area_m2", "explored area (m²)", "{:.2f}"), ("contact_time_s", "contact time (s)", "{:.1f}"), ("path_length_m", "path (m)", "{:.1f}"),
             ("dead_end_time_s", "in dead ends (s)", "{:.1f}"), ("dead_end_turning_time_s", "turning in dead ends (s)", "{:.1f}"), ("rest_time_s", "at rest (s)", "{:.1f}"),
             ("confined", "confined (fraction)", "{:.2f}"), ("trapped", "trapped (fraction)", "{:.2f}"), ("collisions_refractory", "collisions, 1 s refractory", "{:.1f}"),
             ("degree_of_association", "degree of association", "{:.2f}")]
    lines += ["| metric | " + " | ".join(f"AR {rate_str(r)}" for r in cfg.rates) + " |", "|" + "---|" * (len(cfg.rates) + 1)]
    for m, words, f in names:
        cells = []
        for rate in cfg.rates:
            r = find_row(rows, rate, "all")
            cells.append(f"{mean_std(r, m, f)}; {f.format(r[m].median)}; {f.format(r[m].iqm)}; {interval(r, m, f)}")
        lines.append(f"| {words} | " + " | ".join(cells) + " |")
    lines += stimulus_lines(cfg.stimulus, res) if len(res.traces) else _carried_sections(path)
    if is_paper_setup(cfg):
        found = claims(res, rows)
        lines += ["", "## The paper's claims, point by point", "",
                  f"Each claim's effect (docs/metrics.md, where every effect, band and the verdict rule are defined) with its 99 % interval over the "
                  + (f"{k} start poses (two-stage bootstrap)" if cross is None else f"{cross[0]} networks x {k} start poses (pigeonhole bootstrap)")
                  + "; the verdict reads that interval: agrees (inside the paper's band), other size, same "
                  "direction (clear of it), no effect (within ±15 around 0), opposite (below 0), inconclusive (too wide to tell). Per start: "
                  "the same effect over that start's seeds. A verdict is printed only where its interval's coverage, measured for this design "
                  "(docs/metrics.md, \"Coverage, measured\"), is within 2 points of 99 %; elsewhere `too few units (coverage N %)`.", "",
                  "| paper | ours: effect [99% CI] | verdict | likely reasons |", "|---|---|---|---|"]
        for c in found:
            lines.append(f"| {c.paper} | {c.ours} | **{c.shown}** | {c.reason} |")
        measured = [c.coverage for c in found if np.isfinite(c.coverage)]
        lines += ["", f"Coverage of these 99 % intervals, measured for this design ({cfg.n_networks} network{'s' if cfg.n_networks > 1 else ''} x {k} "
                  f"starts x {cfg.seeds} seeds; the lower of the two reductions'): **{measured[0]:.1f} %**, "
                  + ("within 2 points of 99 %: the verdicts are printed." if all(c.verdict != st.TOO_FEW_UNITS for c in found)
                     else "not within 2 points of 99 %: no verdict is printed.") if measured else
                  "Coverage of these intervals: not measured (no study over networks and starts to measure it on: docs/metrics.md)."]
        lines += false_alarm_lines(placebo_verdicts(res), {c.key: c.paper for c in found})
        lines += ["", f"A reduction's band is the paper's value ± {AGREE_POINTS:.0f} percentage points. The set-up follows the paper and shared/FACTS.md; "
                  "nothing was tuned toward the paper's numbers (docs/modelling.md)."]
    elif cfg.rule.kind == "asp" and (beta := cfg.rule.parameters()["dissociation_rate"]) > 0:
        lines += ["", f"This sweep adds the CS-without-US dissociation term (beta = {beta:g}, docs/modelling.md), which the paper leaves out; compare with the beta = 0 sweep of the same set-up."]
    elif cfg.rule.kind != "asp":
        lines += ["", f"This sweep runs the plasticity rule `{cfg.rule.kind}` instead of ASP (docs/rules.md); its rates are the rule's {cfg.rule.rate_means}."]
    if res.failed.any():
        lines += ["", f"**{int(res.failed.sum())} trial(s) failed** (non-finite state); see the `failed` and `failed_step` columns of trials.csv."]
    made = res.provenance or "math: unknown"  # the engine and reload always set it
    lines += ["", f"_{made[0].upper() + made[1:]}: compiled so that AVX-512 and AVX2 processors agree (docs/reproducibility.md)._"]
    path.write_text("\n".join(lines) + "\n")


def rate_figures(res, rows) -> dict[str, Callable[[pathlib.Path], None]]:
    """The figures of variant ``res`` that read its group statistics ``rows`` (by rate)."""
    return {
        "fig2.png": lambda p: figures.plot_metric_by_rate(p, res, rows, "collisions", "collisions per run (symlog)", "Count of all detected collisions during a complete run (cf. paper Fig. 2)", log=True),
        "explored_area.png": lambda p: figures.plot_metric_by_rate(p, res, rows, "explored_area_m2", "explored area (m²)", "Floor area swept by the robot's body"),
    }


def trace_figures(res) -> dict[str, Callable[[pathlib.Path], None]]:
    """The other figures of variant ``res``: the cells' and those that draw traces (left out
    without traces, a report from trials.csv alone)."""
    files = {}
    if crossing(res) is not None and crossing(res)[0] > 1 and {0.0, 1.0} <= set(res.config.rates):
        files["cells.png"] = lambda p: figures.plot_cells(p, res)
    if len(res.traces):
        files["association.png"] = lambda p: figures.plot_association(p, res)
        files["trajectories.png"] = lambda p: figures.plot_trajectories(p, res)
        files.update({file: (lambda p, plot=plot: plot(p, res)) for file, plot in stimulus_figures(res.config.stimulus).items()})
    return files


def sweep_files(res, name: str, rows=None) -> dict[str, Callable[[pathlib.Path], None]]:
    """The report of one variant ``res`` (of the run ``name``): file name -> writer, its
    group statistics ``rows`` computed here unless given."""
    rows = tables.group_stats(res) if rows is None else rows
    files = {
        "summary.csv": lambda p: tables.write_summary_csv(p, rows),
        "summary.md": lambda p: write_summary_md(p, res, rows, name),
    }
    return {**files, **rate_figures(res, rows), **trace_figures(res)}


def prepare(configs) -> None:
    """The work a report of a run of the variants ``configs`` does whatever the run's
    results, done ahead: this module's imports (SciPy's statistics; matplotlib comes with
    the first figure, aspjax/figure.py) and the measured coverage of the claims' designs on the reference folder
    (:func:`aspjax.reports.coverage.measure_ahead`; a plain sweep has claims in the paper's
    setup only, a study's variants each). The CLI runs it in a thread while XLA compiles the
    run, which leaves a core idle; the report reads what it finds done."""
    from aspjax.reports import coverage

    for config in configs if len(configs) > 1 else [c for c in configs if is_paper_setup(c)]:
        coverage.measure_ahead(config)


def as_written(res):
    """``res`` with its metrics as trials.csv holds them (integers, or 6 significant
    digits), so that a report computed in the run and one rewritten from trials.csv
    (``aspjax-report``) are the same bytes."""
    metrics = {}
    for m, values in res.metrics.items():
        cells = [tables.metric_cell(m, v) for v in values]
        metrics[m] = np.array([np.nan if c == "" else float(c) for c in cells], np.float64)
    return dataclasses.replace(res, metrics=metrics)


def write_outputs(out: pathlib.Path, res, trials_csv: bool = True, worker=None) -> list[pathlib.Path]:
    """Every result file of a run; returns their paths. ``trials.csv`` (unless
    ``trials_csv`` is False: a report rewritten from it); a run of one variant adds its
    report (summary.*, the figures), a study its claims per variant (variants.csv,
    claims.*). Every table reads the metrics as trials.csv holds them. (``resolved.yaml``
    is written by the CLI when the run starts.) ``worker``: a started
    :class:`aspjax.commands.figure_worker.FigureWorker`, which draws a variant's figures
    meanwhile; what it does not report drawn is drawn here."""
    out.mkdir(parents=True, exist_ok=True)
    every = res  # trials.csv holds every trial, the placebo's fresh ones included
    files = {"trials.csv": lambda p: tables.write_trials_csv(p, every)} if trials_csv else {}
    res = as_written(res).design()
    elsewhere = []  # the figures the worker draws
    if len(res.names) == 1:
        one = res.variant(0)
        if worker is not None:
            elsewhere = list(trace_figures(one))
            worker.draw_traces(out, one, elsewhere)
        rows = tables.group_stats(one)
        if worker is not None:
            by_rate = list(rate_figures(one, rows))
            worker.draw_rates(rows, by_rate)
            elsewhere += by_rate
        files.update(sweep_files(one, res.config.name, rows))
    if res.is_study:
        files.update(study.study_files(res))
    for name, write in files.items():
        if name not in elsewhere:
            write(out / name)
    drawn = worker.drawn() if elsewhere else []
    for name in elsewhere:
        if name not in drawn:
            files[name](out / name)
    return [out / name for name in files]
