"""The battery's paradigms in the arena (docs/paradigms.md): their effects from a study's
trials.csv whose variants are named "<rule> <paradigm> <group>" (configs/paradigms_robot.yaml,
configs/reversal_robot.yaml), for paradigms.md and robot.csv (:mod:`aspjax.reports.paradigms`).
NumPy only.

Each effect is the change of a metric's mean, experimental group against control, in % of
the control's, with its intervals over the units: the (network, start) cells, networks and
starts crossed (the pigeonhole bootstrap), or the start poses of one network (two-stage);
both groups have the same units and seeds, so the bootstrap draws the same units for both.
The verdict reads the 99 % interval with the house's margin for a change in %
(:data:`~aspjax.reports.statistics.NO_EFFECT_MARGIN`); it is printed only where that
interval's coverage, measured for the design (:func:`aspjax.reports.coverage.grid_coverage`
on the rows' own cells over two or more networks, else on the reference study), is within
2 points of 99 %. Where the two groups' trials are equal in every column, bit for bit, the
verdict is ``identical by construction``: the rule cannot tell the groups apart (a
touch-gated rule given no touch learns nothing), so the paradigm is no test of it.
"""

from __future__ import annotations

import os
from typing import NamedTuple

import numpy as np

from aspjax.reports.verdicts import SYMBOL, paradigm_verdict
from aspjax.reports.statistics import (CONFIDENCE, NO_EFFECT_MARGIN, RESAMPLES, VERDICT_CONFIDENCE, percentile_interval,
                                      pooled_statistic, resample_arms, stream)

IDENTICAL = "identical by construction"
#: the columns compared for :data:`IDENTICAL` (every trial pair equal in all of them)
SAME_TRIAL = ("collisions", "contact_time_s", "path_length_m", "explored_area_m2", "degree_of_association", "mean_conditioned_weight")
ROBOT_COLUMNS = ("rule", "paradigm", "metric", "experimental", "control", "effect", "low", "high", "units", "coverage_pct",
                 "contact_first_experimental", "contact_first_control", "contact_second_experimental", "contact_second_control",
                 "rule_verdict", "verdict")


class RobotParadigm(NamedTuple):
    """A paradigm's arena analogue: its title, the metrics it compares, the sign of the
    change the paradigm names (blocking: the test sonars' association down; reversal: more
    contact after the swap, the learned association misleading), and whose control group
    it shares."""

    title: str
    metrics: tuple[str, ...]
    expected: int
    control_of: str = ""  # "": its own control group


ROBOT_PARADIGMS = {
    "blocking": RobotParadigm("Blocking (even sonars first, test the odd)", ("degree_of_association",), -1),
    "blocking_matched": RobotParadigm("Blocking, the first phase's exposure matched (the network blind to the sonars in it)",
                                      ("degree_of_association",), -1, control_of="blocking"),
    "latent_inhibition": RobotParadigm("Latent inhibition (sonars without touch first)", ("degree_of_association",), -1),
    "reversal": RobotParadigm("Reversal (the sonars' wiring swapped left/right at 150 s)", ("contact_time_second_phase_s", "collisions_second_phase"), +1),
}
REVERSAL_WORDS = {"shown": "more (the learned association misleads)", "opposite": "less", "absent": "no change", "unclear": "unclear"}


def _change(e, c):
    """Experimental against control, in % of the control's (inf where only the control is 0)."""
    return np.where(c > 0, 100.0 * (e / np.where(c > 0, c, 1.0) - 1.0), np.where(e > 0, np.inf, 0.0))


def _effect(data: list[list[np.ndarray]], n_net: int, n_start: int, names: tuple, expected: int, base_seed: int, n_resamples: int,
            identical: bool = False) -> dict:
    """One metric's change with its intervals, verdict and measured coverage (the module's
    doc); ``identical`` groups get :data:`IDENTICAL` and no coverage."""
    from aspjax.reports import coverage as cov

    means = [float(m) for m in pooled_statistic(data)]
    point = float(_change(np.float64(means[0]), np.float64(means[1])))
    replicates = resample_arms(data, stream(base_seed, *names), n_resamples, crossed=(n_net, n_start) if n_net > 1 else None)
    effect = _change(replicates[:, 0], replicates[:, 1])
    (low, high), (low99, high99) = percentile_interval(effect, CONFIDENCE), percentile_interval(effect, VERDICT_CONFIDENCE)
    verdict = paradigm_verdict(expected, point, low99, high99, NO_EFFECT_MARGIN)
    design = cov.Design(n_net, n_start, min(len(v) for v in data[0]))
    if identical:
        return {"experimental": means[0], "control": means[1], "effect": point, "low": low, "high": high, "units": str(design),
                "coverage_pct": np.nan, "rule_verdict": IDENTICAL, "verdict": IDENTICAL}
    if n_net > 1:
        grids = [np.empty((n_net, n_start), object) for _ in data]
        for grid, arm in zip(grids, data):
            grid.ravel()[:] = arm
        measured = cov.grid_coverage(grids, lambda a: _change(a[..., 0], a[..., 1]), design, seed=(base_seed,))
    else:
        measured = cov.reference_coverage(design)
    pct = np.nan if measured is None else 100.0 * measured.covered
    shown = verdict if measured is None or cov.enough_units(measured) else cov.too_few_units(pct)
    return {"experimental": means[0], "control": means[1], "effect": point, "low": low, "high": high, "units": str(design),
            "coverage_pct": pct, "rule_verdict": verdict, "verdict": shown}


def robot_rows(trials: list[dict], base_seed: int, n_resamples: int = RESAMPLES, workers: int | None = None) -> list[dict]:
    """Per rule, paradigm and metric of :data:`ROBOT_PARADIGMS`: the change, experimental
    against control (the module's doc), with each group's contact time in the first phase
    and in the second (the touch exposure). The (rule, paradigm) pairs are measured in
    ``workers`` processes (default: one per core; 1: in this one): the same numbers, each
    pair from its own stream."""
    groups: dict[tuple[str, str, str], dict[tuple[int, str], list[dict]]] = {}
    for r in trials:
        rule, paradigm, group = r["variant"].rsplit(" ", 2)
        groups.setdefault((rule, paradigm, group), {}).setdefault((int(r.get("network") or 0), r["start_pose"]), []).append(r)
    jobs = [(rule, paradigm, experimental, groups[rule, ROBOT_PARADIGMS[paradigm].control_of or paradigm, "control"], base_seed, n_resamples)
            for (rule, paradigm, group), experimental in groups.items() if group == "experimental" and paradigm in ROBOT_PARADIGMS]
    workers = min(len(jobs), workers or os.cpu_count() or 1)
    if workers <= 1:
        return [row for job in jobs for row in _pair_rows(job)]
    import concurrent.futures
    import multiprocessing

    # spawned, not forked: the calling process may hold JAX's threads (aspjax-paradigms)
    with concurrent.futures.ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("spawn")) as pool:
        return [row for rows in pool.map(_pair_rows, jobs) for row in rows]


def _pair_rows(job: tuple) -> list[dict]:
    """:func:`robot_rows`' rows of one (rule, paradigm): its groups' trials by (network, start) cell."""
    rule, paradigm, experimental, control, base_seed, n_resamples = job
    analogue = ROBOT_PARADIGMS[paradigm]
    cells = sorted(experimental)  # network-major
    n_net, n_start = len({n for n, _ in cells}), len({p for _, p in cells})
    arms = [[arm[u] for u in cells] for arm in (experimental, control)]
    values = lambda metric: [[np.array([float(t[metric]) for t in unit]) for unit in arm] for arm in arms]
    same = all(float(a[m]) == float(b[m]) for ua, ub in zip(*arms) for a, b in zip(ua, ub) for m in SAME_TRIAL)
    exposure = {}
    if "contact_time_second_phase_s" in experimental[cells[0]][0]:
        whole = [float(pooled_statistic([arm])[0]) for arm in values("contact_time_s")]
        later = [float(pooled_statistic([arm])[0]) for arm in values("contact_time_second_phase_s")]
        exposure = {"contact_first_experimental": whole[0] - later[0], "contact_first_control": whole[1] - later[1],
                    "contact_second_experimental": later[0], "contact_second_control": later[1]}
    return [{"rule": rule, "paradigm": paradigm, "metric": metric,
             **_effect(values(metric), n_net, n_start, ("paradigms robot", rule, paradigm, metric), analogue.expected, base_seed, n_resamples,
                       identical=same), **exposure} for metric in analogue.metrics]


def _fmt(r: dict, key: str) -> str:
    value = r.get(key, np.nan)
    return "-" if value is None or not np.isfinite(value) else f"{value:.1f}"


def robot_lines(rows: list[dict], folder: str) -> list[str]:
    """paradigms.md's section on the robot analogues of blocking and latent inhibition."""
    rows = [r for r in rows if r["paradigm"] != "reversal"]
    out = ["## The robot analogues", "",
           f"Blocking and latent inhibition in the arena, through aspjax.sweep ({folder}, configs/paradigms_robot.yaml; docs/paradigms.md): "
           "each rule at its calibrated rate, the change of the test sonars' mean degree of association at the end of the trial, "
           f"experimental group against control, in % of the control's, with its 95 % interval over the units ({rows[0]['units'] if rows else '-'}; "
           "networks and starts crossed, the pigeonhole bootstrap); the verdict reads the 99 % interval with the margin "
           f"{NO_EFFECT_MARGIN:g} %, printed where that interval's coverage, measured for the design (on the rows' own cells: a double "
           "bootstrap), is within 2 points of 99 % (docs/metrics.md, \"Coverage, measured\"). \"Identical by construction\": the two groups' "
           "trials are equal bit for bit (a touch-gated rule learns nothing without touch), so the paradigm does not test the rule. "
           "The touch exposure: each group's mean contact time (s) in the first 150 s and in the last 150 s.", "",
           "| paradigm | rule | experimental | control | change [95 %] | contact first / second phase, experimental | "
           "contact first / second phase, control | coverage of the 99 % interval | verdict |", "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        out.append(f"| {ROBOT_PARADIGMS[r['paradigm']].title} | {r['rule']} | {r['experimental']:.3g} | {r['control']:.3g} | "
                   f"{r['effect']:+.0f} % [{r['low']:+.0f}, {r['high']:+.0f}] | {_fmt(r, 'contact_first_experimental')} / "
                   f"{_fmt(r, 'contact_second_experimental')} | {_fmt(r, 'contact_first_control')} / {_fmt(r, 'contact_second_control')} | "
                   f"{_fmt(r, 'coverage_pct')} % | {SYMBOL.get(r['verdict'], '')} {r['verdict']} |".replace("| - % |", "| - |"))
    return out


def reversal_lines(rows: list[dict], folder: str) -> list[str]:
    """paradigms.md's section on reversal in the arena (configs/reversal_robot.yaml)."""
    rows = [r for r in rows if r["paradigm"] == "reversal"]
    out = ["## Reversal in the arena", "",
           f"At 150 s the sonars' wiring is swapped left/right ({folder}, configs/reversal_robot.yaml; docs/paradigms.md), so that an "
           "association learned in the first 150 s now steers the robot toward the walls; the control runs the same trials without the "
           "swap (the first 150 s are the same trials, bit for bit). Each rule at its calibrated rate; contact time and collisions over "
           "150-300 s, experimental against control, in % of the control's, with the 95 % interval over the units "
           f"({rows[0]['units'] if rows else '-'}, networks and starts crossed); the verdict reads the 99 % interval with the margin "
           f"{NO_EFFECT_MARGIN:g} %, where its measured coverage is within 2 points of 99 %: more (the learned association misleads), "
           "less, no change, unclear.", "",
           "| rule | metric over 150-300 s | with the swap | without | change [95 %] | coverage of the 99 % interval | verdict |",
           "|---|---|---|---|---|---|---|"]
    for r in rows:
        metric = "contact time (s)" if r["metric"].startswith("contact") else "collisions"
        verdict = REVERSAL_WORDS.get(r["verdict"], r["verdict"])
        out.append(f"| {r['rule']} | {metric} | {r['experimental']:.3g} | {r['control']:.3g} | {r['effect']:+.0f} % [{r['low']:+.0f}, "
                   f"{r['high']:+.0f}] | {_fmt(r, 'coverage_pct')} % | {verdict} |")
    return out
