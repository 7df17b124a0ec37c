"""``python -m aspjax.commands.contrast FOLDER BASE@RATE OTHER@RATE [...]``: paired contrasts
between the variants of a study (rules, say, each at its calibrated rate), with their 95 %
intervals over the shared units; ``python -m aspjax.commands.contrast FOLDER --family
FILE.yaml``: a family of contrasts read together, with simultaneous intervals, an
equivalence verdict per metric and the joint reading of contact and exploration
(:mod:`aspjax.reports.family`).

Every variant of a study runs the same starts and seeds, with the same keys (common random
numbers), so two variants are compared unit by unit: the change of each metric's mean,
``100 (mean_other / mean_base - 1)`` % (a share such as ``confined``: the difference in
percentage points, in a family), drawing the same units for both arms. Prints a markdown
table; ``--out FILE`` writes it too (a family: beside it FILE's .csv, and its .png, the
contact-exploration plane). Exit 2 for a missing folder, variant or rate, or a bad family.
"""

from __future__ import annotations

import pathlib
import sys

from aspjax.commands.common import CliParser, command_error

#: The metrics contrasted by default: those of the rules comparison (docs/rules.md).
METRICS = ("contact_time_s", "explored_area_m2", "confined", "dead_end_time_s", "collisions", "path_length_m", "rest_time_s")


def parse_arm(text: str) -> tuple[str, float]:
    """``"ico@1"`` -> ("ico", 1.0)."""
    name, sep, rate = text.rpartition("@")
    if not sep or not name:
        raise ValueError(f"{text!r} is not VARIANT@RATE (e.g. asp@1)")
    return name, float(rate)


def _arm_reader(res):
    """``arm(name, rate, metric)``: a variant's values at a rate, one array per unit, and its view."""
    from aspjax.reports.tables import unit_values

    views = {}

    def arm(name, rate, metric):
        if name not in res.names:
            raise ValueError(f"no variant {name!r}; the study's: {', '.join(res.names)}")
        if name not in views:  # one view (and its unit rows) per variant
            views[name] = res.variant(res.names.index(name))
        view = views[name]
        if not any(abs(r - rate) < 1e-12 for r in view.config.rates):
            raise ValueError(f"variant {name!r} has no rate {rate:g}; its rates: {', '.join(f'{r:g}' for r in view.config.rates)}")
        rate = min(view.config.rates, key=lambda r: abs(r - rate))
        return unit_values(view, metric, rate)

    return arm, views


def _units_words(res) -> str:
    return f"the {len(res.config.pose_numbers)} start poses (the same starts drawn for both arms; two-stage bootstrap)" if res.config.network_seeds is None else \
        f"the {res.config.n_networks} networks x {len(res.config.pose_numbers)} start poses (the same networks and starts drawn for both arms; pigeonhole bootstrap)"


def contrast_lines(res, base: tuple[str, float], others: list[tuple[str, float]], metrics=METRICS) -> list[str]:
    """The markdown table of ``others`` against ``base`` (each (variant name, rate)) in the
    study's Results ``res``: each contrast's own 95 % percentile interval."""
    from aspjax.reports import statistics as st
    from aspjax.reports.tables import crossing

    arm, views = _arm_reader(res)
    change = lambda a: 100.0 * (a[..., 1] / a[..., 0] - 1.0)
    label = lambda name, rate: f"{name} @ {rate:g}"
    lines = [f"Against {label(*base)}: the change of the mean, with its 95 % interval over {_units_words(res)}.", "",
             "| " + " | ".join(["variant"] + list(metrics)) + " |", "|---" * (len(metrics) + 1) + "|"]
    for other in others:
        cells = []
        for metric in metrics:
            rng = st.stream(res.config.base_seed, "contrast", *base, *other, metric)
            point, lo, hi = st.cluster_bootstrap([arm(*base, metric), arm(*other, metric)], change, rng, crossed=crossing(views[base[0]]))
            cells.append(st.format_interval(point, lo, hi, "{:+.0f}", "%"))
        lines.append(f"| {label(*other)} | " + " | ".join(cells) + " |")
    return lines


def read_family(path: pathlib.Path) -> dict:
    """A family file (configs/rules_contrasts.yaml): ``bounds`` (metric -> its smallest
    effect of interest, % or points for a share) and ``contrasts`` (each ``{other:
    VARIANT@RATE, base: VARIANT@RATE, reads: words}``). ValueError, one line, if malformed."""
    import yaml

    try:
        data = yaml.safe_load(pathlib.Path(path).read_text())
    except (OSError, yaml.YAMLError) as err:
        raise ValueError(f"cannot read the family {path}: {str(err).splitlines()[0]}") from None
    bounds, contrasts = (data or {}).get("bounds"), (data or {}).get("contrasts")
    if not isinstance(bounds, dict) or not bounds or not all(isinstance(v, (int, float)) and v > 0 for v in bounds.values()):
        raise ValueError(f"{path}: 'bounds' must map each metric to its smallest effect of interest (a number > 0)")
    if not isinstance(contrasts, list) or not contrasts or not all(isinstance(c, dict) and {"other", "base"} <= set(c) for c in contrasts):
        raise ValueError(f"{path}: 'contrasts' must be a list of {{other: VARIANT@RATE, base: VARIANT@RATE, reads: ...}}")
    return {"bounds": {str(k): float(v) for k, v in bounds.items()},
            "contrasts": [{"other": parse_arm(str(c["other"])), "base": parse_arm(str(c["base"])), "reads": str(c.get("reads", ""))} for c in contrasts]}


def family_rows(res, family: dict) -> tuple[list[dict], float]:
    """One row per (contrast, metric) of a family (:func:`read_family`) in the study's
    Results ``res``: the change, its simultaneous interval, the bound, the verdict and the
    contrast's joint reading of contact and exploration; and the critical value c."""
    from aspjax.reports import family as fw
    from aspjax.reports import statistics as st
    from aspjax.reports.tables import crossing

    arm, views = _arm_reader(res)
    label = lambda name, rate: f"{name} @ {rate:g}"
    members, index = [], []
    for con in family["contrasts"]:
        for metric in family["bounds"]:
            members.append((arm(*con["base"], metric), arm(*con["other"], metric), metric in fw.SHARES))
            index.append((con, metric))
    names = [f"{label(*con['other'])} / {label(*con['base'])}" for con in family["contrasts"]]
    rng = st.stream(res.config.base_seed, "family", *names, *family["bounds"])
    points, lows, highs, c = fw.simultaneous_intervals(members, rng, crossing(next(iter(views.values()))))
    rows = []
    for (con, metric), point, low, high in zip(index, points, lows, highs):
        bound = family["bounds"][metric]
        rows.append({"contrast": f"{label(*con['other'])} against {label(*con['base'])}", "reads": con["reads"], "metric": metric,
                     "point": point, "low": low, "high": high, "bound": bound,
                     "verdict": fw.member_verdict(low, high, bound, fw.GOOD_SIDE.get(metric))})
    for con_rows in _by_contrast(rows):
        verdict = {r["metric"]: r["verdict"] for r in con_rows}
        joint = fw.joint_verdict(verdict["contact_time_s"], verdict["explored_area_m2"]) if {"contact_time_s", "explored_area_m2"} <= set(verdict) else ""
        for r in con_rows:
            r["joint"] = joint
    return rows, c


def _by_contrast(rows: list[dict]) -> list[list[dict]]:
    groups = {}
    for r in rows:
        groups.setdefault((r["contrast"], r["reads"]), []).append(r)
    return list(groups.values())


def family_lines(res, rows: list[dict], c: float) -> list[str]:
    """The family's markdown table."""
    from aspjax.reports import family as fw
    from aspjax.reports import statistics as st

    metrics = list(dict.fromkeys(r["metric"] for r in rows))
    unit = lambda m: " points" if m in fw.SHARES else "%"
    bounds = ", ".join(f"{m} +-{rows[metrics.index(m)]['bound']:g}{unit(m)}" for m in metrics)
    lines = [f"One family of {len(rows) // len(metrics)} contrasts x {len(metrics)} metrics ({len(rows)} intervals): the change of the mean "
             f"(a share: the difference in percentage points), with its simultaneous 95 % interval over {_units_words(res)}, from the bootstrap's "
             f"max statistic (c = {c:.2f} standard errors; aspjax/reports/family.py): all {len(rows)} intervals hold their true values together "
             "in 95 % of repeated designs. Each verdict reads its interval against the smallest effect of interest stated before the run "
             f"({bounds}): equivalent (inside the bounds), better / worse (clear of 0 on the metric's good / bad side; lower / higher "
             "where neither side is good), else not distinguishable. The last column reads contact and exploration together (Pareto): "
             "avoids better / worse, a trade-off, equivalent, or not distinguishable.", "",
             "| contrast | " + " | ".join(metrics) + " | contact and exploration |", "|---" * (len(metrics) + 2) + "|"]
    for con_rows in _by_contrast(rows):
        head = con_rows[0]["contrast"] + (f" ({con_rows[0]['reads']})" if con_rows[0]["reads"] else "")
        cells = [st.format_interval(r["point"], r["low"], r["high"], "{:+.0f}", unit(r["metric"]))
                 + f" {r['verdict']}" for r in con_rows]
        lines.append(f"| {head} | " + " | ".join(cells) + f" | {con_rows[0]['joint']} |")
    return lines


def write_family(out: pathlib.Path, text: str, res, rows: list[dict]) -> None:
    """``out`` (``text``, the table of :func:`family_lines`), its .csv and, with contact and
    explored area in the family, its .png: each contrast in the contact-exploration plane
    with both simultaneous intervals."""
    import csv

    out.write_text(text)
    with open(out.with_suffix(".csv"), "w", newline="") as f:
        writer = csv.DictWriter(f, ["contrast", "reads", "metric", "point", "low", "high", "bound", "verdict", "joint"], lineterminator="\n")
        writer.writeheader()
        writer.writerows({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()} for r in rows)
    pairs = [(next((r for r in g if r["metric"] == "contact_time_s"), None), next((r for r in g if r["metric"] == "explored_area_m2"), None))
             for g in _by_contrast(rows)]
    if not all(a and b for a, b in pairs):
        return
    import numpy as np

    from aspjax.figure import subplots

    fig, ax = subplots(figsize=(11.5, 10.5))
    ratio = lambda change: 1.0 + np.asarray(change, np.float64) / 100.0  # a change of the mean as the ratio of the means
    bx, by = pairs[0][0]["bound"], pairs[0][1]["bound"]
    ax.fill_between(ratio([-bx, bx]), ratio(-by), ratio(by), color="0.85", label="equivalence bounds")
    ax.axhline(1, color="k", lw=0.8)
    ax.axvline(1, color="k", lw=0.8)
    for k, (contact, area) in enumerate(pairs):
        err = lambda r: [[ratio(r["point"]) - ratio(max(r["low"], -99.0))], [ratio(r["high"]) - ratio(r["point"])]]
        bar = ax.errorbar([ratio(contact["point"])], [ratio(area["point"])], xerr=err(contact), yerr=err(area), marker="o", ms=5, capsize=3, lw=1.2,
                          label=f"{k + 1}: {contact['contrast']}" + (f" ({contact['reads']})" if contact["reads"] else ""))
        ax.annotate(str(k + 1), (ratio(contact["point"]), ratio(area["point"])), textcoords="offset points", xytext=(5, 5), fontsize=9,
                    color=bar[0].get_color())
    ax.set_xscale("log")
    ax.set_xlabel("time in contact: ratio of the means (other / base)  <- less contact")
    ax.set_ylabel("explored area: ratio of the means (other / base)  more exploration ->")
    ax.set_title(f"The contrasts in the contact-exploration plane: simultaneous 95 % intervals\nover {_units_words(res).split(' (')[0]}", fontsize=10)
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.08), ncol=2)
    ax.grid(alpha=0.3, which="both")
    fig.tight_layout()
    fig.savefig(out.with_suffix(".png"), dpi=110)


def main(argv: list[str] | None = None) -> int:
    """The command (the module's doc): its exit code."""
    parser = CliParser(prog="aspjax-contrast", description="Paired contrasts between a study's variants, over the shared start poses.")
    parser.add_argument("folder", help="a study's result folder, e.g. sweeps/rules")
    parser.add_argument("base", nargs="?", help="VARIANT@RATE the others are compared with, e.g. asp@1")
    parser.add_argument("others", nargs="*", help="VARIANT@RATE, e.g. ico@1 three_factor@0.3")
    parser.add_argument("--family", help="a family file (configs/rules_contrasts.yaml) in place of BASE and OTHERS")
    parser.add_argument("--metrics", nargs="+", default=list(METRICS), help="trials.csv columns (default: %(default)s)")
    parser.add_argument("--out", help="also write the table to this file")
    args = parser.parse_args(argv)
    if bool(args.family) == bool(args.base) or (args.base and not args.others):
        return command_error("aspjax-contrast", "give BASE@RATE and one or more OTHER@RATE, or --family FILE, not both")
    from aspjax.commands.report import FolderError, load_results

    try:
        family = read_family(pathlib.Path(args.family)) if args.family else None
        res = load_results(pathlib.Path(args.folder)).design()  # the placebo's fresh rate-0 runs left out
        if family:
            rows, c = family_rows(res, family)
            lines = family_lines(res, rows, c)
        else:
            lines = contrast_lines(res, parse_arm(args.base), [parse_arm(o) for o in args.others], args.metrics)
    except (FolderError, ValueError, KeyError) as err:
        return command_error("aspjax-contrast", err)
    text = "\n".join(lines) + "\n"
    print(text, end="")
    if args.out and family:
        write_family(pathlib.Path(args.out), text, res, rows)
    elif args.out:
        pathlib.Path(args.out).write_text(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
