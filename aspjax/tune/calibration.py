"""Each rule's rate, calibrated before the rules are compared (docs/rules.md): a fitness
that counts contact and exploration, of every rule at every rate of a log grid, on the
tune's training layouts only, with a 95 % interval over the units (layout x start pose;
over several reflex networks, the networks crossed with them: the pigeonhole bootstrap),
the chosen rate (the best rate that did not diverge), the set of rates whose interval
overlaps the best one's (the curve's flat set) and the contest's grid from them.

The fitness, stated before the run (docs/rules.md): the tune's per-metre cost
(:mod:`aspjax.tune.fitness`), ``(collisions + contact_weight x contact s) / metres``,
divided by the share of the reflex's explored area the rule keeps, ``mean explored area /
mean explored area at rate 0``, the sums and means over a rule's trials at one rate; lower
is better. Halving the area explored costs as much as doubling the contact per metre, so a
rule cannot score by circling in open space. A rate *diverges* where a trial's weights
or its metrics are not finite or its mean conditioned weight's magnitude exceeds
:data:`DIVERGED_WEIGHT`; it is reported, and never chosen. The command is
``python -m aspjax.commands.calibrate``.
"""

from __future__ import annotations

import csv
import pathlib

import numpy as np

from aspjax.columns import rate_str
from aspjax.reports.statistics import CONFIDENCE, RESAMPLES, drawn_units, percentile_interval, stream
from aspjax.tune.fitness import CONTACT_WEIGHT

#: How a calibration study names its variants: "<rule> @ <layout>" (configs/rules_calibration.yaml).
SEPARATOR = " @ "
COLUMNS = ("rule", "rate", "fitness", "low", "high", "per_metre", "explored_area_m2", "units", "diverged", "max_abs_weight", "flat", "chosen")
#: A trial diverged when its weights are not finite or their mean's magnitude exceeds this
#: (the trained network's conditioned weights w' are 0; no bounded rule's exceeded 0.81 in
#: the 60-s calibration of 2026-12-23, the 300-s one is judged by the bound set before it).
DIVERGED_WEIGHT = 10.0
#: Each ablation and the rule it takes one ingredient from (docs/rules.md): the contest runs
#: an ablation at its parent's calibrated rate too, so that the two compare at one rate.
ABLATION_PARENTS = {"asp_touch_target": "asp", "asp table1_mirrored": "asp", "asp table1_shuffled": "asp",
                    "rescorla_wagner_touch": "rescorla_wagner", "rescorla_wagner_s": "rescorla_wagner_touch"}
#: Positive rates of each rule in the contest (configs/rules.yaml), beside rate 0.
CONTEST_RATES = 4


def _diverged(at: list[dict]) -> tuple[int, float]:
    """(trials that diverged, the largest |mean conditioned weight|) of one rate's trials."""
    degree = np.array([float(r["degree_of_association"]) for r in at])
    weight = np.abs(np.array([float(r["mean_conditioned_weight"]) for r in at]))
    bad = ~np.isfinite(degree) | ~np.isfinite(weight) | (np.nan_to_num(weight, nan=np.inf) > DIVERGED_WEIGHT)
    return int(bad.sum()), float(np.max(np.where(np.isfinite(weight), weight, np.inf))) if len(at) else float("nan")


def calibration_rows(trials: list[dict], base_seed: int = 0, n_resamples: int = RESAMPLES) -> list[dict]:
    """One row per (rule, rate) of a calibration study's trials.csv rows: the fitness (the
    module's doc), its percentile interval over resampled units (each a layout and start
    pose, all its seeds; with a ``network`` column, each a (network, layout x start) cell,
    networks and layout-start pairs drawn independently:
    :func:`~aspjax.reports.statistics.drawn_units`), the trials that diverged, ``chosen`` on
    each rule's best positive rate that did not diverge (ties: the smaller rate) and
    ``flat`` on every such rate whose interval overlaps the chosen one's."""
    rule_of = lambda r: r["variant"].split(SEPARATOR)[0]
    rules = list(dict.fromkeys(sorted(rule_of(r) for r in trials)))
    out = []
    for rule in rules:
        mine = [r for r in trials if rule_of(r) == rule]
        rates = sorted({float(r["rate"]) for r in mine})
        unit_names = sorted({(int(r.get("network") or 0), r["variant"], r["start_pose"]) for r in mine})  # network-major
        unit_of = {u: i for i, u in enumerate(unit_names)}
        n_net = len({u[0] for u in unit_names})
        crossed = (n_net, len(unit_names) // n_net) if n_net > 1 else None
        zero_area = [float(r["explored_area_m2"]) for r in mine if float(r["rate"]) == 0.0]
        area_0 = float(np.mean(zero_area)) if zero_area else 1.0  # the reflex's: a constant of the rule
        rows = []
        for rate in rates:
            at = [r for r in mine if float(r["rate"]) == rate]
            unit = np.array([unit_of[(int(r.get("network") or 0), r["variant"], r["start_pose"])] for r in at])
            col = {m: np.array([float(r[m]) for r in at]) for m in ("collisions", "contact_time_s", "path_length_m", "explored_area_m2")}
            cost = col["collisions"] + CONTACT_WEIGHT * col["contact_time_s"]
            parts = (cost, col["path_length_m"], col["explored_area_m2"], np.ones(len(at)))
            per_unit = np.stack([np.bincount(unit, weights=x, minlength=len(unit_names)) for x in parts])  # (4, units)
            fitness = lambda s: (s[0] / np.maximum(s[1], 1e-3)) * area_0 / np.maximum(s[2] / np.maximum(s[3], 1), 1e-6)
            draws = drawn_units(stream(base_seed, "calibration", rule, rate), n_resamples, len(unit_names), crossed)
            low, high = percentile_interval(fitness(per_unit[:, draws].sum(axis=-1)), CONFIDENCE)
            diverged, max_weight = _diverged(at)
            totals = per_unit.sum(axis=1)
            rows.append({"rule": rule, "rate": rate, "fitness": float(fitness(totals)), "low": low, "high": high,
                         "per_metre": float(totals[0] / max(totals[1], 1e-3)), "explored_area_m2": float(totals[2] / max(totals[3], 1)),
                         "units": len(unit_names), "diverged": diverged, "max_abs_weight": max_weight, "flat": False, "chosen": False})
        eligible = [row for row in rows if row["rate"] > 0 and row["diverged"] == 0]
        if eligible:
            best = min(eligible, key=lambda row: (row["fitness"], row["rate"]))
            best["chosen"] = True
            for row in eligible:
                row["flat"] = bool(row["low"] <= best["high"] and best["low"] <= row["high"])
        out += rows
    return out


def chosen_rates(rows: list[dict]) -> dict[str, float]:
    """rule -> its calibrated rate."""
    return {row["rule"]: row["rate"] for row in rows if row["chosen"]}


def flat_sets(rows: list[dict]) -> dict[str, list[float]]:
    """rule -> the rates whose interval overlaps the chosen rate's, ascending."""
    return {rule: sorted(r["rate"] for r in rows if r["rule"] == rule and r["flat"]) for rule in chosen_rates(rows)}


def optimum_place(rows: list[dict], rule: str) -> str:
    """Where a rule's chosen rate lies on its grid: ``interior``, ``lowest rate`` or, at the
    top, ``top, the next rate diverges`` / ``top of the admissible range``."""
    mine = [r for r in rows if r["rule"] == rule and r["rate"] > 0]
    chosen = next(i for i, r in enumerate(mine) if r["chosen"])
    if chosen == 0:
        return "lowest rate"
    if chosen < len(mine) - 1:
        return "interior" if mine[chosen + 1]["diverged"] == 0 else "top, the next rate diverges"
    return "top of the admissible range"


def contest_rates(rows: list[dict], n_positive: int = CONTEST_RATES) -> dict[str, list[float]]:
    """rule -> its grid in the contest (docs/rules.md): 0, the chosen rate, both ends of
    the flat set, an ablation's parent's chosen rate, then the grid's other eligible rates
    nearest the chosen one (by position; above first) until ``n_positive`` positive rates."""
    chosen, flat = chosen_rates(rows), flat_sets(rows)
    grids = {}
    for rule, best in chosen.items():
        eligible = [r["rate"] for r in rows if r["rule"] == rule and r["rate"] > 0 and r["diverged"] == 0]
        want = [best, flat[rule][0], flat[rule][-1]] + ([chosen[ABLATION_PARENTS[rule]]] if ABLATION_PARENTS.get(rule) in chosen else [])
        at = eligible.index(best)
        want += sorted(eligible, key=lambda r: (abs(eligible.index(r) - at), -r))
        grids[rule] = [0.0] + sorted(list(dict.fromkeys(want))[:n_positive])
    return grids


def write_calibration(folder: str | pathlib.Path, base_seed: int = 0) -> list[dict]:
    """calibration.csv, calibration.md and calibration.png of a calibration study's folder,
    from its trials.csv alone; returns the rows (:func:`calibration_rows`)."""
    folder = pathlib.Path(folder)
    with open(folder / "trials.csv") as f:
        trials = list(csv.DictReader(f))
    rows = calibration_rows(trials, base_seed)
    with open(folder / "calibration.csv", "w", newline="") as f:
        writer = csv.DictWriter(f, COLUMNS, lineterminator="\n")
        writer.writeheader()
        for row in rows:
            writer.writerow({k: (f"{v:.6g}" if isinstance(v, float) else int(v) if isinstance(v, bool) else v) for k, v in row.items()})
    (folder / "calibration.md").write_text("\n".join(calibration_lines(rows)) + "\n")
    _plot(folder / "calibration.png", rows)
    return rows


def calibration_lines(rows: list[dict]) -> list[str]:
    """calibration.md."""
    chosen, flat, grids = chosen_rates(rows), flat_sets(rows), contest_rates(rows)
    rules = list(dict.fromkeys(row["rule"] for row in rows))
    fmt = lambda r: f"{r['fitness']:.3f} [{r['low']:.3f}, {r['high']:.3f}]"
    lines = ["# Each rule's calibrated rate", "",
             f"The fitness, stated before the run (docs/rules.md): (collisions + {CONTACT_WEIGHT:g} x contact s) per metre driven, divided by "
             "the share of the reflex's explored area the rule keeps (mean explored area / mean explored area at rate 0), over a rule's "
             f"trials at one rate (lower is better), on the tune's training layouts only; {int(CONFIDENCE * 100)} % intervals over "
             f"{rows[0]['units']} units ((network, layout x start) cells, networks and layout-start pairs crossed: the pigeonhole bootstrap). "
             "The chosen rate is each rule's best "
             f"positive rate at which no trial diverged (its weights not finite, or their mean's magnitude over {DIVERGED_WEIGHT:g}); "
             "the flat set is every such rate whose interval overlaps the chosen one's; the contest runs each rule at rate 0 and the "
             f"grid below (the chosen rate, the flat set's ends, an ablation's parent's rate, then the nearest rates: {CONTEST_RATES} "
             "positive rates).", "",
             "| rule | rate 0 | chosen rate | fitness there | where the optimum lies | flat set | rates that diverged | the contest's rates |",
             "|---|---|---|---|---|---|---|---|"]
    for rule in rules:
        mine = [r for r in rows if r["rule"] == rule]
        zero = next((r for r in mine if r["rate"] == 0.0), None)
        if rule not in chosen:
            lines.append(f"| {rule} | {fmt(zero) if zero else '-'} | none: every rate diverged | | | | | |")
            continue
        best = next(r for r in mine if r["chosen"])
        diverged = ", ".join(f"{rate_str(r['rate'])} ({r['diverged']} trials)" for r in mine if r["diverged"]) or "none"
        lines.append(f"| {rule} | {fmt(zero) if zero else '-'} | {rate_str(chosen[rule])} | {fmt(best)} | {optimum_place(rows, rule)} | "
                     f"{', '.join(rate_str(r) for r in flat[rule])} | {diverged} | {', '.join(rate_str(r) for r in grids[rule])} |")
    return lines


def _plot(path: pathlib.Path, rows: list[dict]) -> None:
    from aspjax.figure import subplots

    chosen = chosen_rates(rows)
    fig, ax = subplots(figsize=(8.5, 5.5))
    for rule in dict.fromkeys(row["rule"] for row in rows):
        mine = [r for r in rows if r["rule"] == rule and r["rate"] > 0]
        x = np.array([r["rate"] for r in mine])
        y = np.array([r["fitness"] for r in mine])
        line, = ax.plot(x, y, marker="o", ms=3, label=rule)
        ax.fill_between(x, [r["low"] for r in mine], [r["high"] for r in mine], color=line.get_color(), alpha=0.12)
        bad = [r for r in mine if r["diverged"]]
        ax.plot([r["rate"] for r in bad], [r["fitness"] for r in bad], ls="none", marker="x", ms=9, color=line.get_color())
        if rule in chosen:
            ax.plot([chosen[rule]], [y[list(x).index(chosen[rule])]], marker="*", ms=12, color=line.get_color())
    zero = [r for r in rows if r["rate"] == 0.0]
    if zero:
        ax.axhline(zero[0]["fitness"], color="k", ls=":", lw=1, label="rate 0 (the reflex)")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("the rule's rate")
    ax.set_ylabel("(collisions + contact s) per metre / share of the reflex's area")
    ax.set_title("Calibration on the training layouts (star: the chosen rate; x: a rate that diverged)")
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
