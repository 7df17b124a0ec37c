"""A robustness study: the paper's sweep over variants of the details the paper leaves
open (arena layout, width, depth, network size, bumpers, noise), with each of the paper's
claims judged in every variant.

Variants that share their structure (:func:`aspjax.sweep.config.structure`) run as ONE
batched rollout (:func:`aspjax.sweep.rollout.run` with ``variants``): their differences are
per-trial data. Each structure is one program, run in ``out/programs/<k>/`` with its own
checkpoint, so a stopped study resumes where it stopped.
"""

from __future__ import annotations

import csv
import dataclasses
import pathlib
import time
from typing import Callable

import numpy as np

from aspjax.sim.arenas import get_arena
from aspjax.sweep import rollout, tables
from aspjax.sweep.claims import HOLDS, OTHER_COLLISION_DEFINITIONS, VERDICTS, claims, reduction_claims
from aspjax.sweep.config import DATA_KEYS, STRUCTURE_KEYS, SweepConfig, pose_label, structure, variant_configs

#: Colours of the verdicts in claims.png (green holds, amber in between, red fails).
VERDICT_COLOURS = {"agrees": "#2e7d32", "agrees pooled, not per start": "#81c784", "same direction, different size": "#ffb300",
                   "partly": "#ffe082", "disagrees": "#c62828", "n/a": "#bdbdbd"}


@dataclasses.dataclass
class StudyResults:
    config: SweepConfig
    names: list[str]  # variant names, in order
    configs: list[SweepConfig]  # each variant's config
    results: list  # per program: rollout.Results (its ids.variant indexes ``programs[k]``)
    programs: list[list[int]]  # per program: the indices of its variants
    timing: dict


def programs_of(configs: list[SweepConfig]) -> list[list[int]]:
    """Variant indices grouped by structure, in order of first appearance: one compiled program each."""
    groups: dict[str, list[int]] = {}
    for i, c in enumerate(configs):
        groups.setdefault(structure(c), []).append(i)
    return list(groups.values())


def run_study(config: SweepConfig, out: pathlib.Path, on_progress: Callable | None = None, on_note=lambda m: None,
              devices: int | None = None, on_program: Callable[[int, int, list[str]], None] = lambda k, n, names: None) -> StudyResults:
    """Run every variant of ``config`` (its ``variants:`` section), one program per structure."""
    t0 = time.perf_counter()
    named = variant_configs(config)
    names, configs = [n for n, _ in named], [c for _, c in named]
    programs = programs_of(configs)
    results, compile_s, trace_s, compute_s, steps = [], 0.0, 0.0, 0.0, 0.0
    for k, members in enumerate(programs):
        on_program(k, len(programs), [names[i] for i in members])
        group = [configs[i] for i in members]
        res = rollout.run(group[0], out / "programs" / str(k), on_progress=on_progress, devices=devices, on_note=on_note, variants=group)
        results.append(res)
        compile_s += res.timing["compile_s"]
        trace_s += res.timing["trace_s"]
        compute_s += res.timing["compute_s"]
        steps += res.timing["steps_this_run"] * len(res.ids)
    timing = {"programs": len(programs), "compile_s": compile_s, "trace_s": trace_s, "compute_s": compute_s,
              "env_steps_per_s": steps / compute_s if compute_s else 0.0, "wall_s": time.perf_counter() - t0,
              "trials": sum(len(r.ids) for r in results)}
    return StudyResults(config, names, configs, results, programs, timing)


def variant_view(study: StudyResults, v: int) -> rollout.Results:
    """The trials of variant ``v`` as a Results of its own config (what tables and claims read)."""
    k = next(i for i, members in enumerate(study.programs) if v in members)
    res = study.results[k]
    rows = np.flatnonzero(res.ids.variant == study.programs[k].index(v))
    return rollout.Results(study.configs[v], res.ids.take(rows), {m: x[rows] for m, x in res.metrics.items()}, {},
                           res.failed[rows], res.failed_step[rows], res.timing, res.network, start_poses=res.start_poses[rows])


#: docs/modelling.md, "The paper sweep's arena": the AR-0 criterion and its thresholds.
BASELINE_REACH = 0.5  # at least this fraction of AR-0 trials spend time in a dead end
BASELINE_TIE = 0.02  # free-time fractions this close are a tie, broken by the smaller explored area
GEOMETRY_KEYS = ("arena", "corridor_width", "dead_end_depth")


def baseline_table(study: StudyResults) -> list[dict]:
    """Per geometry-only variant (every setting but the geometry as in the study's base), its
    AR-0 numbers and the criterion of docs/modelling.md; exactly one row has ``chosen``.
    Reads AR-0 trials only: no ASP outcome enters the choice."""
    base = dataclasses.replace(study.config, variants=None, name="base")
    strip = lambda c: dataclasses.replace(c, name="base", variants=None, **{k: getattr(base, k) for k in GEOMETRY_KEYS})
    rows = []
    for v, (name, cfg) in enumerate(zip(study.names, study.configs)):
        if strip(cfg) != base:
            continue
        view = variant_view(study, v)
        at0 = (view.ids.rate == 0.0) & ~view.failed
        arena = get_arena(cfg.arena, cfg.corridor_width, cfg.dead_end_depth)
        rows.append({"variant": name, "arena": cfg.arena, "corridor_width_m": arena.corridor_width, "dead_end_depth_m": arena.dead_end_depth,
                     "ar0_trials": int(at0.sum()),
                     "reaches_dead_end": float(np.mean(view.metrics["dead_end_time_s"][at0] > 0)),
                     "free_fraction": float(np.mean(view.metrics["free_time_s"][at0]) / cfg.duration),
                     "contact_fraction": float(np.mean(view.metrics["contact_time_s"][at0]) / cfg.duration),
                     "explored_area_m2": float(np.mean(view.metrics["explored_area_m2"][at0]))})
    eligible = [r for r in rows if r["reaches_dead_end"] >= BASELINE_REACH]
    for r in rows:
        r["meets_reach"] = r in eligible
        r["chosen"] = False
    if eligible:
        best = max(r["free_fraction"] for r in eligible)
        tied = [r for r in eligible if r["free_fraction"] >= best - BASELINE_TIE]
        min(tied, key=lambda r: r["explored_area_m2"])["chosen"] = True
    return rows


def varied_keys(config: SweepConfig) -> list[str]:
    """The keys the study varies, in the order they first appear."""
    spec = config.variants or {}
    keys = list((spec.get("grid") or {}).keys())
    for v in spec.get("named") or []:
        keys += [k for k in v if k != "name" and k not in keys]
    return keys


def _value(cfg: SweepConfig, key: str):
    """``cfg``'s value of a dotted key; the geometry keys resolved (null -> the layout's default)."""
    if key in ("corridor_width", "dead_end_depth"):
        return getattr(get_arena(cfg.arena, cfg.corridor_width, cfg.dead_end_depth), key)
    node = cfg
    for part in key.split("."):
        node = getattr(node, part)
    return node


def write_study_outputs(out: pathlib.Path, study: StudyResults) -> list[pathlib.Path]:
    """variants.csv, claims.csv, claims.md, claims.png and trials.csv of a study."""
    keys = varied_keys(study.config)
    views = [variant_view(study, v) for v in range(len(study.names))]
    stats = [tables.group_stats(view) for view in views]
    verdicts = [claims(view.config, rows) + [c for m in OTHER_COLLISION_DEFINITIONS for c in reduction_claims(view.config, rows, m)]
                for view, rows in zip(views, stats)]

    def describe(cfg):
        return {"arena": cfg.arena, **{k: _value(cfg, k) for k in keys if k != "arena"}}

    paths = []
    path = out / "variants.csv"
    metrics = tables.SUMMARY_METRICS
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        head = list(describe(study.configs[0]))
        w.writerow(["variant", *head, "rate", "start_pose", "n", *(f"{m}_{s}" for m in metrics for s in ("mean", "std"))])
        for name, cfg, rows in zip(study.names, study.configs, stats):
            d = describe(cfg)
            for r in rows:
                start = pose_label(r["start_pose"]) if r["start_pose"] != "all" else "all"
                w.writerow([name, *(d[h] for h in head), tables.rate_str(r["rate"]), start, r["n"],
                            *(f"{r[f'{m}_{s}']:.6g}" for m in metrics for s in ("mean", "std"))])
    paths.append(path)

    claim_keys = list(dict.fromkeys(c.key for vc in verdicts for c in vc))
    paper_text = {c.key: c.paper for vc in verdicts for c in vc}
    path = out / "claims.csv"
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["variant", "claim", "verdict", "ours", "paper"])
        for name, vc in zip(study.names, verdicts):
            for c in vc:
                w.writerow([name, c.key, c.verdict, c.ours, c.paper])
    paths.append(path)

    table = {(name, c.key): c for name, vc in zip(study.names, verdicts) for c in vc}
    lines = [f"# Robustness study `{study.config.name}`: which of the paper's claims survive the details it leaves open", "",
             f"{len(study.names)} variants x {study.config.n_trials} trials ({len(study.config.pose_numbers)} starts x {len(study.config.rates)} ARs "
             f"x {study.config.seeds} seeds, {study.config.duration:g} s each) = {study.timing['trials']:,} trials in {study.timing['programs']} compiled "
             f"program(s). A claim *holds* in a variant when its verdict is {' or '.join(repr(h) for h in HOLDS)}; verdicts and thresholds as in "
             "summary.md (aspjax/sweep/claims.py). Written by `aspjax-sweep`; per-variant numbers in variants.csv and claims.csv.", "",
             "| claim | holds in | same direction, other size, or partly | disagrees |", "|---|---|---|---|"]
    for key in claim_keys:
        got = [table[(n, key)].verdict for n in study.names if (n, key) in table]
        holds = sum(v in HOLDS for v in got)
        fails = sum(v == "disagrees" for v in got)
        lines.append(f"| {paper_text[key]} | **{holds} of {len(got)}** | {len(got) - holds - fails} | {fails} |")
    for key in claim_keys:
        lines += ["", f"## {paper_text[key]}", ""]
        for k in keys:
            by_value: dict = {}
            for n, cfg in zip(study.names, study.configs):
                if (n, key) in table:
                    by_value.setdefault(str(_value(cfg, k)), []).append(table[(n, key)].verdict in HOLDS)
            if len(by_value) > 1:
                lines.append(f"- by `{k}`: " + ", ".join(f"{v}: {sum(h)}/{len(h)}" for v, h in by_value.items()))
        failing = [n for n in study.names if (n, key) in table and table[(n, key)].verdict not in HOLDS]
        if failing:
            lines.append(f"- does not hold in: {', '.join(failing)}")
            first = table[(failing[0], key)]
            lines.append(f"- e.g. `{failing[0]}`: {first.ours}. Likely reason: {first.reason}")
    path = out / "claims.md"
    path.write_text("\n".join(lines) + "\n")
    paths.append(path)

    baseline = baseline_table(study)
    if baseline:
        path = out / "baseline.csv"
        with open(path, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(baseline[0]))
            w.writeheader()
            for r in baseline:
                w.writerow({k: f"{v:.4g}" if isinstance(v, float) else v for k, v in r.items()})
        paths.append(path)
        chosen = [r for r in baseline if r["chosen"]]
        lines += ["", "## The paper sweep's arena, by the AR-0 baseline alone", "",
                  f"Criterion (docs/modelling.md): at AR 0 at least {BASELINE_REACH:.0%} of trials reach a dead end; then the most time moving "
                  f"freely; ties within {BASELINE_TIE} go to the smaller explored area. AR-0 trials only (baseline.csv).", "",
                  "| variant | reaches a dead end | moving freely | in contact | explored (m²) |", "|---|---|---|---|---|"]
        for r in sorted(baseline, key=lambda r: -r["free_fraction"]):
            mark = " **(chosen)**" if r["chosen"] else "" if r["meets_reach"] else " (fails 1)"
            lines.append(f"| {r['variant']}{mark} | {r['reaches_dead_end']:.2f} | {r['free_fraction']:.2f} | {r['contact_fraction']:.2f} | {r['explored_area_m2']:.2f} |")
        if not chosen:
            lines.append("\nNo geometry meets criterion 1.")
        (out / "claims.md").write_text("\n".join(lines) + "\n")

    path = out / "claims.png"
    _plot_claims(path, study.names, claim_keys, table)
    paths.append(path)

    path = out / "trials.csv"
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["variant", "start_pose", "rate", "seed", *tables.METRIC_COLUMNS, "failed"])
        for name, view in zip(study.names, views):
            for i in range(len(view.ids)):
                row = [name, pose_label(int(view.ids.pose_number[i])), tables.rate_str(view.ids.rate[i]), int(view.ids.seed[i])]
                row += [tables.metric_cell(m, view.metrics[m][i]) for m in tables.METRIC_COLUMNS]
                w.writerow(row + [int(view.failed[i])])
    paths.append(path)
    return paths


def _plot_claims(path, names, claim_keys, table) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import ListedColormap
    from matplotlib.patches import Patch

    order = list(VERDICT_COLOURS)
    grid = np.array([[order.index(table[(n, k)].verdict if (n, k) in table else "n/a") for n in names] for k in claim_keys])
    fig, ax = plt.subplots(figsize=(max(8, 0.38 * len(names) + 3), 0.5 * len(claim_keys) + 2.8))
    ax.imshow(grid, cmap=ListedColormap(list(VERDICT_COLOURS.values())), vmin=-0.5, vmax=len(order) - 0.5, aspect="auto")
    ax.set_xticks(range(len(names)))
    ax.set_xticklabels(names, rotation=70, ha="right", fontsize=7)
    ax.set_yticks(range(len(claim_keys)))
    ax.set_yticklabels(claim_keys, fontsize=8)
    ax.set_title("The paper's claims (rows) in each variant (columns)", fontsize=10)
    ax.legend(handles=[Patch(color=c, label=v) for v, c in VERDICT_COLOURS.items()], fontsize=7, loc="upper left", bbox_to_anchor=(1.0, 1.0))
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


__all__ = ["DATA_KEYS", "STRUCTURE_KEYS", "VERDICTS", "StudyResults", "programs_of", "run_study", "variant_view", "write_study_outputs"]
