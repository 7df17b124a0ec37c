"""The robot analogues of the battery's paradigms (docs/paradigms.md): their effects from
a study's trials.csv (configs/paradigms_robot.yaml), for paradigms.md and robot.csv
(:mod:`aspjax.reports.paradigms`). NumPy only."""

from __future__ import annotations

import numpy as np

from aspjax.paradigms.schedules import PARADIGMS
from aspjax.reports.paradigms import SYMBOL, paradigm_verdict
from aspjax.reports.statistics import (CONFIDENCE, NO_EFFECT_MARGIN, RESAMPLES, VERDICT_CONFIDENCE, percentile_interval,
                                      pooled_statistic, resample_arms, stream)


def _change(e, c):
    """Experimental against control, in % of the control's (inf where only the control is 0)."""
    return np.where(c > 0, 100.0 * (e / np.where(c > 0, c, 1.0) - 1.0), np.where(e > 0, np.inf, 0.0))


def robot_rows(trials: list[dict], base_seed: int, n_resamples: int = RESAMPLES) -> list[dict]:
    """The robot analogues (a study whose variants are named "<rule> <paradigm> <group>",
    configs/paradigms_robot.yaml): per rule and paradigm, the change of the test sonars'
    mean degree of association, experimental against control, in % of the control's, with
    its intervals over the units: the (network, start) cells, networks and starts crossed
    (pigeonhole bootstrap), or the start poses of one network (two-stage); both groups have
    the same units and seeds, so the bootstrap draws the same units for both. The verdict's
    margin is the house's for a change in % (:data:`~aspjax.reports.statistics.NO_EFFECT_MARGIN`);
    it is printed only where the 99 % interval's coverage, measured for the design
    (:func:`aspjax.reports.coverage.grid_coverage` on the rows' own cells over two or more
    networks, else on the reference study), is within 2 points of 99 %."""
    from aspjax.reports import coverage as cov

    values: dict[tuple[str, str], dict[str, dict[tuple[int, str], list[float]]]] = {}
    for r in trials:
        rule, paradigm, group = r["variant"].rsplit(" ", 2)
        arms = values.setdefault((rule, paradigm), {"experimental": {}, "control": {}})
        arms[group].setdefault((int(r.get("network") or 0), r["start_pose"]), []).append(float(r["degree_of_association"]))
    rows = []
    for (rule, paradigm), arms in values.items():
        cells = sorted(arms["experimental"])  # network-major
        n_net, n_start = len({n for n, _ in cells}), len({p for _, p in cells})
        crossed = (n_net, n_start) if n_net > 1 else None
        data = [[np.asarray(arms[g][u]) for u in cells] for g in ("experimental", "control")]
        means = [float(m) for m in pooled_statistic(data)]
        point = float(_change(np.float64(means[0]), np.float64(means[1])))
        replicates = resample_arms(data, stream(base_seed, "paradigms robot", rule, paradigm), n_resamples, crossed=crossed)
        effect = _change(replicates[:, 0], replicates[:, 1])
        (low, high), (low99, high99) = percentile_interval(effect, CONFIDENCE), percentile_interval(effect, VERDICT_CONFIDENCE)
        verdict = paradigm_verdict(PARADIGMS[paradigm].expected, point, low99, high99, NO_EFFECT_MARGIN)
        design = cov.Design(n_net, n_start, min(len(v) for v in data[0]))
        if n_net > 1:
            grids = [np.empty((n_net, n_start), object) for _ in data]
            for grid, arm in zip(grids, data):
                grid.ravel()[:] = arm
            measured = cov.grid_coverage(grids, lambda a: _change(a[..., 0], a[..., 1]), design, seed=(base_seed,))
        else:
            measured = cov.reference_coverage(design)
        pct = np.nan if measured is None else 100.0 * measured.covered
        shown = verdict if measured is None or cov.enough_units(measured) else cov.too_few_units(pct)
        rows.append({"rule": rule, "paradigm": paradigm, "experimental": means[0], "control": means[1], "effect": point, "low": low,
                     "high": high, "units": str(design), "coverage_pct": pct, "rule_verdict": verdict, "verdict": shown})
    return rows


def robot_lines(rows: list[dict], folder: str) -> list[str]:
    """paradigms.md's section on the robot analogues."""
    out = ["## The robot analogues", "",
           f"Two paradigms in the arena, through aspjax.sweep ({folder}, configs/paradigms_robot.yaml; docs/paradigms.md): each rule at its "
           "calibrated rate, the change of the test sonars' mean degree of association at the end of the trial, experimental group "
           f"against control, in % of the control's, with its 95 % interval over the units ({rows[0]['units'] if rows else '-'}; networks and "
           f"starts crossed, the pigeonhole bootstrap; one network: starts, then seeds); the verdict reads the 99 % interval with the margin "
           f"{NO_EFFECT_MARGIN:g} %, printed where that interval's coverage, measured for the design (on the rows' own cells: a double "
           f"bootstrap), is within 2 points of 99 % (docs/metrics.md, \"Coverage, measured\").", "",
           "| paradigm | rule | experimental | control | change [95 %] | coverage of the 99 % interval | verdict |", "|---|---|---|---|---|---|---|"]
    for r in rows:
        out.append(f"| {PARADIGMS[r['paradigm']].title} | {r['rule']} | {r['experimental']:.3g} | {r['control']:.3g} | "
                   f"{r['effect']:+.0f} % [{r['low']:+.0f}, {r['high']:+.0f}] | {r['coverage_pct']:.1f} % | {SYMBOL.get(r['verdict'], '')} {r['verdict']} |")
    return out
