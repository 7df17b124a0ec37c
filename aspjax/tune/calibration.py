"""Each rule's rate, calibrated before the rules are compared (docs/rules.md): the tune's
per-metre fitness of every rule at every rate of a log grid, on the tune's training
layouts only, with a 95 % interval over the units (layout x start pose; over several
reflex networks, the networks crossed with them: the pigeonhole bootstrap), and the chosen
rate, the grid's best positive rate.

The fitness is the tune's own (:mod:`aspjax.tune.fitness`, stated before any calibration
run): ``(collisions + contact_weight x contact seconds) / metres driven``, the sums over a
rule's trials at one rate; lower is better. The command is ``python -m
aspjax.commands.calibrate``.
"""

from __future__ import annotations

import csv
import pathlib

import numpy as np

from aspjax.columns import rate_str
from aspjax.reports.statistics import CONFIDENCE, RESAMPLES, drawn_units, percentile_interval, stream
from aspjax.tune.fitness import CONTACT_WEIGHT, per_metre_fitness

#: How a calibration study names its variants: "<rule> @ <layout>" (configs/rules_calibration.yaml).
SEPARATOR = " @ "
COLUMNS = ("rule", "rate", "fitness", "low", "high", "units", "chosen")


def calibration_rows(trials: list[dict], base_seed: int = 0, n_resamples: int = RESAMPLES) -> list[dict]:
    """One row per (rule, rate) of a calibration study's trials.csv rows: the fitness, its
    percentile interval over resampled units (each a layout and start pose, all its seeds;
    with a ``network`` column, each a (network, layout x start) cell, the networks and the
    layout-start pairs drawn independently: :func:`~aspjax.reports.statistics.drawn_units`),
    and ``chosen`` on each rule's best positive rate (ties: the smaller rate)."""
    rules = sorted({r["variant"].split(SEPARATOR)[0] for r in trials})
    rates = sorted({float(r["rate"]) for r in trials})
    out = []
    for rule in rules:
        mine = [r for r in trials if r["variant"].split(SEPARATOR)[0] == rule]
        unit_names = sorted({(int(r.get("network") or 0), r["variant"], r["start_pose"]) for r in mine})  # network-major
        unit_of = {u: i for i, u in enumerate(unit_names)}
        n_net = len({u[0] for u in unit_names})
        crossed = (n_net, len(unit_names) // n_net) if n_net > 1 else None
        rows = []
        for rate in rates:
            at = [r for r in mine if float(r["rate"]) == rate]
            unit = np.array([unit_of[(int(r.get("network") or 0), r["variant"], r["start_pose"])] for r in at])
            columns = {m: np.array([float(r[m]) for r in at]) for m in ("collisions", "contact_time_s", "path_length_m")}
            cost = columns["collisions"] + CONTACT_WEIGHT * columns["contact_time_s"]
            per_unit = np.stack([np.bincount(unit, weights=x, minlength=len(unit_names)) for x in (cost, columns["path_length_m"])])  # (2, units)
            point = per_metre_fitness(columns, np.zeros(len(at), np.int64), 1)[0]
            draws = drawn_units(stream(base_seed, "calibration", rule, rate), n_resamples, len(unit_names), crossed)
            resampled = per_unit[:, draws].sum(axis=-1)  # (2, B)
            low, high = percentile_interval(resampled[0] / np.maximum(resampled[1], 1e-3), CONFIDENCE)
            rows.append({"rule": rule, "rate": rate, "fitness": point, "low": low, "high": high, "units": len(unit_names), "chosen": False})
        positive = [row for row in rows if row["rate"] > 0]
        best = min(positive, key=lambda row: (row["fitness"], row["rate"]))
        best["chosen"] = True
        out += rows
    return out


def chosen_rates(rows: list[dict]) -> dict[str, float]:
    """rule -> its calibrated rate."""
    return {row["rule"]: row["rate"] for row in rows if row["chosen"]}


def write_calibration(folder: str | pathlib.Path, base_seed: int = 0) -> list[dict]:
    """calibration.csv, calibration.md and calibration.png of a calibration study's folder,
    from its trials.csv alone; returns the rows (:func:`calibration_rows`)."""
    from aspjax.figure import subplots

    folder = pathlib.Path(folder)
    with open(folder / "trials.csv") as f:
        trials = list(csv.DictReader(f))
    rows = calibration_rows(trials, base_seed)
    with open(folder / "calibration.csv", "w", newline="") as f:
        writer = csv.DictWriter(f, COLUMNS, lineterminator="\n")
        writer.writeheader()
        for row in rows:
            writer.writerow({k: (f"{v:.6g}" if isinstance(v, float) else int(v) if isinstance(v, bool) else v) for k, v in row.items()})
    rules = list(dict.fromkeys(row["rule"] for row in rows))
    chosen = chosen_rates(rows)
    units = rows[0]["units"]
    lines = ["# Each rule's calibrated rate", "",
             f"The tune's per-metre fitness, (collisions + {CONTACT_WEIGHT:g} x contact s) per metre driven over a rule's trials at "
             f"one rate (lower is better), on the tune's training layouts only; {int(CONFIDENCE * 100)} % intervals over {units} units "
             "(layout x start pose, or (network, layout x start) cells with networks and layout-start pairs crossed: the pigeonhole bootstrap). The chosen rate is each rule's best positive rate; rate 0 is the trained reflex, the same "
             "trials under every rule.", "",
             "| rule | rate 0 | chosen rate | fitness at the chosen rate |", "|---|---|---|---|"]
    for rule in rules:
        zero = next(r for r in rows if r["rule"] == rule and r["rate"] == 0.0) if any(r["rule"] == rule and r["rate"] == 0.0 for r in rows) else None
        best = next(r for r in rows if r["rule"] == rule and r["chosen"])
        base = f"{zero['fitness']:.3f} [{zero['low']:.3f}, {zero['high']:.3f}]" if zero else "-"
        lines.append(f"| {rule} | {base} | {rate_str(chosen[rule])} | {best['fitness']:.3f} [{best['low']:.3f}, {best['high']:.3f}] |")
    (folder / "calibration.md").write_text("\n".join(lines) + "\n")
    fig, ax = subplots(figsize=(8, 5))
    for rule in rules:
        mine = [r for r in rows if r["rule"] == rule and r["rate"] > 0]
        x = np.array([r["rate"] for r in mine])
        y = np.array([r["fitness"] for r in mine])
        line, = ax.plot(x, y, marker="o", ms=3, label=rule)
        ax.fill_between(x, [r["low"] for r in mine], [r["high"] for r in mine], color=line.get_color(), alpha=0.12)
        ax.plot([chosen[rule]], [y[list(x).index(chosen[rule])]], marker="*", ms=12, color=line.get_color())
    zero = [r for r in rows if r["rate"] == 0.0]
    if zero:
        ax.axhline(zero[0]["fitness"], color="k", ls=":", lw=1, label="rate 0 (the reflex)")
    ax.set_xscale("log")
    ax.set_xlabel("the rule's rate")
    ax.set_ylabel("(collisions + contact s) per metre")
    ax.set_title("Calibration on the training layouts (star: the chosen rate)")
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(folder / "calibration.png", dpi=110)
    return rows
