"""``python -m aspjax.commands.contrast FOLDER BASE@RATE OTHER@RATE [...]``: paired contrasts
between the variants of a study (rules, say, each at its calibrated rate), with their 95 %
intervals over the shared start poses.

Every variant of a study runs the same starts and seeds, with the same keys (common random
numbers), so two variants are compared start by start: the change of each metric's mean,
``100 (mean_other / mean_base - 1)`` %, and its two-stage percentile interval, drawing the
same starts for both arms (:func:`aspjax.reports.statistics.cluster_bootstrap`). Prints a
markdown table; ``--out FILE`` writes it too. Exit 2 for a missing folder, variant or rate.
"""

from __future__ import annotations

import pathlib
import sys

from aspjax.commands.common import CliParser, command_error

#: The metrics contrasted by default: those of the rules comparison (docs/rules.md).
METRICS = ("contact_time_s", "collisions", "path_length_m", "rest_time_s")


def parse_arm(text: str) -> tuple[str, float]:
    """``"ico@1"`` -> ("ico", 1.0)."""
    name, sep, rate = text.rpartition("@")
    if not sep or not name:
        raise ValueError(f"{text!r} is not VARIANT@RATE (e.g. asp@1)")
    return name, float(rate)


def contrast_lines(res, base: tuple[str, float], others: list[tuple[str, float]], metrics=METRICS) -> list[str]:
    """The markdown table of ``others`` against ``base`` (each (variant name, rate)) in the
    study's Results ``res``."""
    from aspjax.reports import statistics as st
    from aspjax.reports.tables import crossing, unit_values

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

    change = lambda a: 100.0 * (a[..., 1] / a[..., 0] - 1.0)
    label = lambda name, rate: f"{name} @ {rate:g}"
    units = f"the {len(res.config.pose_numbers)} start poses (the same starts drawn for both arms; two-stage bootstrap)" if res.config.network_seeds is None else \
        f"the {res.config.n_networks} networks x {len(res.config.pose_numbers)} start poses (the same networks and starts drawn for both arms; pigeonhole bootstrap)"
    lines = [f"Against {label(*base)}: the change of the mean, with its 95 % interval over {units}.", "",
             "| " + " | ".join(["variant"] + list(metrics)) + " |", "|---" * (len(metrics) + 1) + "|"]
    for other in others:
        cells = []
        for metric in metrics:
            rng = st.stream(res.config.base_seed, "contrast", *base, *other, metric)
            point, lo, hi = st.cluster_bootstrap([arm(*base, metric), arm(*other, metric)], change, rng, crossed=crossing(views[base[0]]))
            cells.append(st.format_interval(point, lo, hi, "{:+.0f}", "%"))
        lines.append(f"| {label(*other)} | " + " | ".join(cells) + " |")
    return lines


def main(argv: list[str] | None = None) -> int:
    """The command (the module's doc): its exit code."""
    parser = CliParser(prog="aspjax-contrast", description="Paired contrasts between a study's variants, over the shared start poses.")
    parser.add_argument("folder", help="a study's result folder, e.g. sweeps/rules")
    parser.add_argument("base", help="VARIANT@RATE the others are compared with, e.g. asp@1")
    parser.add_argument("others", nargs="+", help="VARIANT@RATE, e.g. ico@1 three_factor@0.3")
    parser.add_argument("--metrics", nargs="+", default=list(METRICS), help="trials.csv columns (default: %(default)s)")
    parser.add_argument("--out", help="also write the table to this file")
    args = parser.parse_args(argv)
    from aspjax.commands.report import FolderError, load_results

    try:
        res = load_results(pathlib.Path(args.folder)).design()  # the placebo's fresh rate-0 runs left out
        lines = contrast_lines(res, parse_arm(args.base), [parse_arm(o) for o in args.others], args.metrics)
    except (FolderError, ValueError, KeyError) as err:
        return command_error("aspjax-contrast", err)
    text = "\n".join(lines) + "\n"
    print(text, end="")
    if args.out:
        pathlib.Path(args.out).write_text(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
