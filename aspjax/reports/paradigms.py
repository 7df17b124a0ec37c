"""The battery's report (docs/paradigms.md): results.csv, effects.csv, paradigms.md and
paradigms.png of an ``aspjax-paradigms`` folder, from its results.csv and curves.csv
alone (NumPy and matplotlib; the report is rewritten without running anything).

A paradigm's effect is the conditioned response (CR) to its test stimulus in the
experimental group minus the control group's, in % of the unconditioned response, with
its 95 % interval over the trained networks (the independent units; two-stage bootstrap:
networks, then the noise seeds of each, :func:`aspjax.reports.statistics.resample_arms`).
The verdict reads the 99 % interval, as every verdict of the house does
(:data:`~aspjax.reports.statistics.VERDICT_CONFIDENCE`):

- shown: the interval lies on the literature's side of 0 and |effect| >= the margin;
- opposite: it lies on the other side and |effect| >= the margin;
- absent: the interval lies within +-margin;
- unclear: anything else;
- n/a: the paradigm's measure presupposes an earlier phase's effect in the experimental
  group (:class:`~aspjax.paradigms.schedules.Requirement`: A acquired, or A extinguished
  before reacquisition) and that effect is not shown by the same rule (its 99 % interval
  on its side of 0, at least the margin): savings without an extinction is the absence of
  extinction, not savings.

The groups' rows are paired by network and seed (the phases given alike, and the
differing ones whose trials line up, share their draws: common random numbers), so the
effect is resampled as the paired differences: networks, then the seeds of each.
"""

from __future__ import annotations

import csv
import pathlib

import numpy as np

from aspjax.columns import rate_str
from aspjax.figure import subplots
from aspjax.paradigms.schedules import ABSENT, ACQUIRED, OPPOSITE, PARADIGMS, SHOWN, phase_bounds
from aspjax.reports.statistics import (CONFIDENCE, RESAMPLES, VERDICT_CONFIDENCE, percentile_interval,
                                      pooled_statistic, resample_arms, stream)
from aspjax.reports.verdicts import NOT_APPLICABLE, SYMBOL, UNCLEAR, paradigm_verdict, symbol

RESULT_COLUMNS = ("rule", "rate", "paradigm", "group", "network", "seed", "response", "requirement")
CURVE_COLUMNS = ("rule", "rate", "paradigm", "group", "trial", "response")
EFFECT_COLUMNS = ("rule", "rate", "paradigm", "experimental", "control", "effect", "low", "high", "low99", "high99",
                  "requirement", "requirement_low99", "requirement_high99", "verdict")
UNIT = "trained networks (two-stage bootstrap: networks, then seeds)"


def write_csv(path: pathlib.Path, columns: tuple[str, ...], rows) -> None:
    """A CSV file of ``columns`` and ``rows``."""
    with open(path, "w", newline="") as f:
        writer = csv.writer(f, lineterminator="\n")
        writer.writerow(columns)
        writer.writerows(rows)


def read_csv(path: pathlib.Path) -> list[dict]:
    """A CSV file's rows as dicts of strings."""
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def gated_verdict(row: dict, margin: float) -> str:
    """A row of :func:`effect_rows`' verdict at ``margin``: ``n/a (why)`` where its paradigm's
    requirement is not shown (module doc), else :func:`paradigm_verdict`."""
    need = PARADIGMS[row["paradigm"]].requires
    if need is not None:
        side = +1 if need.change == ACQUIRED else -1
        if paradigm_verdict(side, row["requirement"], row["requirement_low99"], row["requirement_high99"], margin) != SHOWN:
            return f"{NOT_APPLICABLE} ({need.missing})"
    return paradigm_verdict(PARADIGMS[row["paradigm"]].expected, row["effect"], row["low99"], row["high99"], margin)


def effect_rows(results: list[dict], base_seed: int, margin: float, n_resamples: int = RESAMPLES) -> list[dict]:
    """One row per (rule, rate, paradigm) of results.csv's rows, in their order: the effect
    (paired by network and seed) and the requirement's measure (experimental group), each
    with its intervals over the networks, and the verdict (:func:`gated_verdict`)."""
    groups: dict[tuple, dict[str, dict[tuple[int, int], dict]]] = {}
    for r in results:
        arms = groups.setdefault((r["rule"], float(r["rate"]), r["paradigm"]), {"experimental": {}, "control": {}})
        arms[r["group"]][int(r["network"]), int(r["seed"])] = r
    rows = []
    for (rule, rate, paradigm), arms in groups.items():
        cells = sorted(arms["experimental"])
        networks = sorted({n for n, _ in cells})
        per_network = lambda value: [np.array([value(n, s) for m, s in cells if m == n], np.float64) for n in networks]
        response = lambda g: lambda n, s: float(arms[g][n, s]["response"])
        means = [float(pooled_statistic([per_network(response(g))])[0]) for g in ("experimental", "control")]
        differences = per_network(lambda n, s: response("experimental")(n, s) - response("control")(n, s))
        effect = resample_arms([differences], stream(base_seed, "paradigms", rule, rate, paradigm), n_resamples)[:, 0]
        (low, high), (low99, high99) = percentile_interval(effect, CONFIDENCE), percentile_interval(effect, VERDICT_CONFIDENCE)
        row = {"rule": rule, "rate": rate, "paradigm": paradigm, "experimental": means[0], "control": means[1],
               "effect": float(pooled_statistic([differences])[0]), "low": low, "high": high, "low99": low99, "high99": high99,
               "requirement": np.nan, "requirement_low99": np.nan, "requirement_high99": np.nan}
        if PARADIGMS[paradigm].requires is not None:
            measure = per_network(lambda n, s: float(arms["experimental"][n, s]["requirement"]))
            replicates = resample_arms([measure], stream(base_seed, "paradigms requirement", rule, rate, paradigm), n_resamples)[:, 0]
            row["requirement"] = float(pooled_statistic([measure])[0])
            row["requirement_low99"], row["requirement_high99"] = percentile_interval(replicates, VERDICT_CONFIDENCE)
        rows.append({**row, "verdict": gated_verdict(row, margin)})
    return rows


SENSITIVITY_COLUMNS = ("changes", "rule", "rate", "paradigm", "effect", "low99", "high99", "verdict")


def sensitivity_lines(rows: list[dict], varied: list[dict]) -> list[str]:
    """paradigms.md's section on the details: per sensitivity run (sensitivity.csv's rows),
    how many verdicts differ from the battery's, and which."""
    base = {(r["rule"], float(r["rate"]), r["paradigm"]): r["verdict"] for r in rows}
    runs: dict[str, list[dict]] = {}
    for r in varied:
        runs.setdefault(r["changes"], []).append(r)
    out = ["## How the verdicts move with the details", "",
           "Each detail the literature leaves open, changed one at a time (the config's `sensitivity:` runs; sensitivity.csv): "
           "how many of the verdicts (every rule, rate and paradigm) differ from the table's, and which.", "",
           "| changed | verdicts that differ | which (rule @ rate, paradigm: from -> to) |", "|---|---|---|"]
    for changes, these in runs.items():
        moved = [f"{r['rule']} @ {rate_str(r['rate'])}, {r['paradigm'].replace('_', ' ')}: {base[r['rule'], float(r['rate']), r['paradigm']]} -> {r['verdict']}"
                 for r in these if base.get((r["rule"], float(r["rate"]), r["paradigm"])) != r["verdict"]]
        out.append(f"| {changes} | {len(moved)} of {len(these)} | {'; '.join(moved) or '-'} |")
    return out + [""]


def _reported(rows: list[dict], report_rate: int) -> dict[tuple[str, str], dict]:
    """(rule, paradigm) -> the row at the rule's ``report_rate``-th rate (clipped)."""
    rates: dict[str, set[float]] = {}
    for r in rows:
        rates.setdefault(r["rule"], set()).add(r["rate"])
    chosen = {rule: sorted(rs)[min(report_rate, len(rs) - 1)] for rule, rs in rates.items()}
    return {(r["rule"], r["paradigm"]): r for r in rows if r["rate"] == chosen[r["rule"]]}


def _cell(r: dict) -> str:
    mark = symbol(r["verdict"])
    if r["verdict"].startswith(NOT_APPLICABLE):  # with the requirement's measure and its 99 % interval
        mark = (f"{r['verdict'][:-1]}: {r['requirement']:+.0f}, 99 % [{r['requirement_low99']:+.0f}, "
                f"{r['requirement_high99']:+.0f}])")
    return f"{mark} {r['effect']:+.0f} [{r['low']:+.0f}, {r['high']:+.0f}]"


def glance_table(rows: list[dict], report_rate: int) -> list[str]:
    """A rule x paradigm table of verdict symbols (the README's), at each rule's reported rate."""
    reported = _reported(rows, report_rate)
    rules = list(dict.fromkeys(r["rule"] for r in rows))
    paradigms = [p for p in dict.fromkeys(r["paradigm"] for r in rows)]
    lines = ["| rule (rate) | " + " | ".join(p.replace("_", " ") for p in paradigms) + " |", "|---|" + "---|" * len(paradigms)]
    expected = lambda p: {1: "↑", -1: "↓", 0: "none"}[PARADIGMS[p].expected]
    lines.append("| *animals* | " + " | ".join(expected(p) for p in paradigms) + " |")
    lines.append("| *Rescorla-Wagner (literature)* | " + " | ".join(SYMBOL[PARADIGMS[p].rescorla_wagner] for p in paradigms) + " |")
    for rule in rules:
        rate = reported[rule, paradigms[0]]["rate"]
        lines.append(f"| {rule} ({rate_str(rate)}) | " + " | ".join(symbol(reported[rule, p]["verdict"]) for p in paradigms) + " |")
    return lines


def _phases(phases) -> str:
    return " → ".join(" / ".join(f"{n} {token}" for n, token in phase) for phase in phases)


def _requirement(name: str) -> str:
    need = PARADIGMS[name].requires
    if need is None:
        return "-"
    return (f"{need.stimulus} acquired by the end of phase {need.phase + 1}" if need.change == ACQUIRED
            else f"{need.stimulus} lowered over phase {need.phase + 1}")


def definition_lines(paradigms: list[str]) -> list[str]:
    """The paradigms as run (aspjax/paradigms/schedules.py), with their sources (docs/paradigms.md)."""
    out = ["## The paradigms", "", "Phases in order (→), the trial types of a phase intermixed (/); each trial one presentation step "
           "(`B>A-`: B, then A at the next step; `_` a step with nothing; the US on the last step) and one blank step. \"Presupposes\": "
           "what must have happened in the experimental group for the measure to mean what its name says (else n/a).", "",
           "| paradigm | experimental | control | test | animals | Rescorla-Wagner | presupposes | source |", "|---|---|---|---|---|---|---|---|"]
    for name in paradigms:
        d = PARADIGMS[name]
        extra = "".join([f"; salience {', '.join(f'{k} {v:g}' for k, v in d.salience)}" if d.salience else "",
                         f"; {d.context} on every trial (the context)" if d.context else ""])
        animals = {1: "CR up", -1: "CR down", 0: "none"}[d.expected]
        out.append(f"| {d.title} | {_phases(d.experimental)} | {_phases(d.control)} | {d.test}{extra} | {animals} | {d.rescorla_wagner} | "
                   f"{_requirement(name)} | {d.source} |")
    return out + [""]


def report_lines(rows: list[dict], margin: float, report_rate: int, networks: int, seeds: int, robot: list[dict] | None = None,
                 robot_folder: str = "", varied: list[dict] | None = None, reversal_folder: str = "") -> list[str]:
    """paradigms.md."""
    reported = _reported(rows, report_rate)
    rules = list(dict.fromkeys(r["rule"] for r in rows))
    paradigms = list(dict.fromkeys(r["paradigm"] for r in rows))
    out = ["# The conditioning phenomena battery", "",
           f"Every rule through every paradigm (docs/paradigms.md), {networks} trained networks x {seeds} noise seeds per group. "
           "A cell is the verdict, then the effect: the conditioned response (CR) to the test stimulus, experimental group minus "
           f"control, in % of the unconditioned response, with its 95 % interval over the {UNIT}. "
           f"{SYMBOL[SHOWN]} shown (the 99 % interval on the animals' side of 0, |effect| >= {margin:g}), {SYMBOL[OPPOSITE]} opposite, "
           f"{SYMBOL[ABSENT]} absent (the 99 % interval within +-{margin:g}), {SYMBOL[UNCLEAR]} unclear, n/a where the measure "
           "presupposes an earlier phase's effect that the rule did not show (the effect is kept). "
           "Each rule at its reported rate (the middle of its grid); every rate: effects.csv and the last table.", "",
           "## At a glance", "", *glance_table(rows, report_rate), "", *definition_lines(paradigms)]
    in_table = [r for r in robot or [] if r["paradigm"] in paradigms and r["metric"] == "degree_of_association"]
    robot_rules = list(dict.fromkeys(r["rule"] for r in in_table))
    in_robot = {(r["rule"], r["paradigm"]): r for r in in_table}
    robot_cell = lambda rule, p: (f"{SYMBOL.get(in_robot[rule, p]['verdict'], '')} {in_robot[rule, p]['effect']:+.0f} % "
                                  f"[{in_robot[rule, p]['low']:+.0f}, {in_robot[rule, p]['high']:+.0f}]") if (rule, p) in in_robot else "—"
    head = rules + [f"robot: {rule}" for rule in robot_rules]
    out += ["## Effects", "", "| paradigm | test | animals | RW (literature) | " + " | ".join(head) + " |", "|---|---|---|---|" + "---|" * len(head)]
    for p in paradigms:
        d = PARADIGMS[p]
        animals = {1: "CR up", -1: "CR down", 0: "none"}[d.expected]
        out.append(f"| {d.title} | {d.test} | {animals} | {d.rescorla_wagner} | " + " | ".join(
            [_cell(reported[r, p]) for r in rules] + [robot_cell(rule, p) for rule in robot_rules]) + " |")
    if robot:
        out += ["", "The robot columns: the change of the test sonars' degree of association in the arena, in % (section \"The robot analogues\")."]
    placebo = [r for r in rows if r["paradigm"] == "placebo"]
    if placebo:
        alarms = sum(r["verdict"] in (SHOWN, OPPOSITE) for r in placebo)
        out += ["", f"**False alarms.** The placebo's two groups are given the same schedule (only their noise differs): "
                f"{alarms} of its {len(placebo)} verdicts (every rule at every rate) say a change, a false-alarm rate of "
                f"{100 * alarms / len(placebo):.1f} %. Without the margin (a 99 % interval clear of 0 alone): "
                f"{sum(r['low99'] > 0 or r['high99'] < 0 for r in placebo)} of {len(placebo)}."]
    na = [r for r in rows if r["verdict"].startswith(NOT_APPLICABLE)]
    out += ["", f"**n/a.** {len(na)} of the {len(rows)} verdicts are n/a: the paradigm's measure presupposes an earlier phase's effect "
            "in the experimental group that the rule did not show (the paradigm table's \"presupposes\" column); the cell keeps the "
            "effect as measured."]
    out += ["", f"**The margin.** How many of the {len(rows)} verdicts (every rule, rate and paradigm) change when the margin changes:"]
    for other in (margin / 2, margin * 2):
        changed = sum(gated_verdict(r, other) != r["verdict"] for r in rows)
        out.append(f"- margin {other:g} instead of {margin:g}: {changed} change.")
    if varied:
        out += ["", *sensitivity_lines(rows, varied)]
    if robot:
        from aspjax.reports.robot_paradigms import reversal_lines, robot_lines

        out += ["", *robot_lines(robot, robot_folder)]
        if any(r["paradigm"] == "reversal" for r in robot):
            out += ["", *reversal_lines(robot, reversal_folder)]
    out += ["", "## Every rate", "", "| rule | rate | " + " | ".join(p.replace("_", " ") for p in paradigms) + " |", "|---|---|" + "---|" * len(paradigms)]
    by_key = {(r["rule"], r["rate"], r["paradigm"]): r for r in rows}
    for rule in rules:
        for rate in sorted({r["rate"] for r in rows if r["rule"] == rule}):
            out.append(f"| {rule} | {rate_str(rate)} | " + " | ".join(f"{symbol(by_key[rule, rate, p]['verdict'])} {by_key[rule, rate, p]['effect']:+.0f}" for p in paradigms) + " |")
    return out + [""]


def plot_curves(curves: list[dict], path: pathlib.Path) -> None:
    """paradigms.png: the mean CR to the test stimulus after each trial, one panel per
    paradigm, the experimental group solid and the control dashed, a colour per rule."""
    paradigms = list(dict.fromkeys(r["paradigm"] for r in curves))
    rules = list(dict.fromkeys(r["rule"] for r in curves))
    cols = 4
    fig, axes = subplots(-(-len(paradigms) // cols), cols, figsize=(4 * cols, 3 * -(-len(paradigms) // cols)), squeeze=False)
    series: dict[tuple, list[tuple[int, float]]] = {}
    for r in curves:
        series.setdefault((r["rule"], r["paradigm"], r["group"]), []).append((int(r["trial"]), float(r["response"])))
    for ax, p in zip(axes.flat, paradigms):
        for i, rule in enumerate(rules):
            for group, style in (("experimental", "-"), ("control", "--")):
                points = sorted(series.get((rule, p, group), []))
                if points:
                    t, y = zip(*points)
                    ax.plot(t, y, style, color=f"C{i}", lw=1.2, label=f"{rule}, {group}" if ax is axes.flat[0] else None)
        for bound in phase_bounds(PARADIGMS[p].experimental):
            ax.axvline(bound + 0.5, color="grey", lw=0.6, ls=":")
        ax.set_title(f"{PARADIGMS[p].title}\ntest: {PARADIGMS[p].test}", fontsize=8)
        ax.set_xlabel("trial", fontsize=8)
        ax.set_ylabel("CR (% of the UR)", fontsize=8)
        ax.tick_params(labelsize=7)
    for ax in list(axes.flat)[len(paradigms):]:
        ax.axis("off")
    fig.legend(loc="lower center", fontsize=8, ncol=min(len(rules), 5))
    fig.tight_layout(rect=(0, 0.03 + 0.025 * -(-len(rules) // 5), 1, 1))
    fig.savefig(path, dpi=110)


def write_report(folder: str | pathlib.Path, base_seed: int, margin: float, report_rate: int, networks: int, seeds: int,
                 robot_folder: str = "", reversal_folder: str = "") -> list[dict]:
    """effects.csv, paradigms.md and paradigms.png of ``folder`` from its results.csv,
    curves.csv and (where present) sensitivity.csv, and robot.csv from the arena studies'
    trials.csv in ``robot_folder`` and ``reversal_folder`` (where given and present);
    returns the effect rows."""
    folder = pathlib.Path(folder)
    rows = effect_rows(read_csv(folder / "results.csv"), base_seed, margin)
    write_csv(folder / "effects.csv", EFFECT_COLUMNS, ([r[c] if isinstance(r[c], str) else f"{r[c]:.4g}" for c in EFFECT_COLUMNS] for r in rows))
    studies = [pathlib.Path(f) / "trials.csv" for f in (robot_folder, reversal_folder) if f and (pathlib.Path(f) / "trials.csv").is_file()]
    robot = None
    if studies:
        from aspjax.reports.robot_paradigms import ROBOT_COLUMNS, robot_rows

        robot = [row for path in studies for row in robot_rows(read_csv(path), base_seed)]
        cell = lambda v: v if isinstance(v, (str, int)) else "" if v is None else f"{v:.4g}"
        write_csv(folder / "robot.csv", ROBOT_COLUMNS, ([cell(r.get(c)) for c in ROBOT_COLUMNS] for r in robot))
    varied = read_csv(folder / "sensitivity.csv") if (folder / "sensitivity.csv").is_file() else None
    (folder / "paradigms.md").write_text("\n".join(report_lines(rows, margin, report_rate, networks, seeds, robot, robot_folder, varied,
                                                                reversal_folder)))
    plot_curves(read_csv(folder / "curves.csv"), folder / "paradigms.png")
    return rows
