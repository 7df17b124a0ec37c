"""The paper's claims (Section 4.2) beside ours: each verdict computed from the group rows
of :func:`aspjax.sweep.tables.group_stats`, with the likely reasons in words.

The thresholds are fixed here, before looking at any outcome: a reduction "agrees" within
``AGREE_POINTS`` percentage points of the paper's; the explored area "agrees" at 1.6x-2.5x
("about doubled"); the per-start lines are "close" when their spread is at most
max(5 collisions, half their mean).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from aspjax.metrics import rate_str
from aspjax.sweep.config import pose_label
from aspjax.sweep.tables import find_row, mean_std

#: The paper's reported reductions in collisions against AR 0 (Section 4.2).
PAPER_REDUCTION = {0.01: 70.0, 1.0: 96.0}
AGREE_POINTS = 15.0  # a reduction within this many percentage points of the paper's "agrees"
DOUBLED = (1.6, 2.5)  # explored-area ratio that counts as "about doubled"
VERDICTS = ("agrees", "agrees pooled, not per start", "same direction, different size", "partly", "disagrees")
#: Verdicts under which a claim "holds" in a variant (claims.md counts them).
HOLDS = ("agrees", "agrees pooled, not per start")


class Claim(NamedTuple):
    key: str  # short identifier (claims.csv)
    paper: str  # the paper's claim
    ours: str  # our numbers
    verdict: str  # one of VERDICTS
    reason: str  # likely reasons


def is_paper_setup(cfg) -> bool:
    """The paper's Section-4 experiment: its stimulus (the sonars, never blinded), Eq. 8 as published."""
    return cfg.stimulus.is_paper_setup and cfg.rule.is_eq8


def reduction_verdict(ours: float, paper: float, per_start: list[float]) -> str:
    """Our pooled reduction (%) against the paper's, and whether every start agrees too."""
    if abs(ours - paper) <= AGREE_POINTS:
        return "agrees pooled, not per start" if any(abs(p - paper) > AGREE_POINTS for p in per_start) else "agrees"
    return "same direction, different size" if ours > 0 else "disagrees"


#: The other definitions of a "detected collision" (docs/metrics.md), computed in every run:
#: metric -> (claim key suffix, words).
OTHER_COLLISION_DEFINITIONS = {
    "collisions_refractory": ("refractory", "collisions = onsets at least 1 s after the last contact"),
    "contact_time_s": ("contact", "collisions = time in contact"),
}


def reduction_claims(cfg, rows: list[dict], metric: str = "collisions", note: str = "", motion_note=lambda rate: "") -> list[Claim]:
    """The paper's two reductions (AR 0.01: -70 %, AR 1: -96 % against AR 0) measured with
    ``metric`` (``collisions``, or one of :data:`OTHER_COLLISION_DEFINITIONS`)."""
    get = lambda rate, pose="all": find_row(rows, rate, pose)
    suffix, words = ("", "") if metric == "collisions" else OTHER_COLLISION_DEFINITIONS[metric]
    change = lambda r, b: 100.0 * (r[f"{metric}_mean"] - b[f"{metric}_mean"]) / b[f"{metric}_mean"] if b[f"{metric}_mean"] else np.nan
    out = []
    for rate, paper in PAPER_REDUCTION.items():
        r, base = get(rate), get(0.0)
        if r is None or base is None:
            continue
        ours = -change(r, base)
        per_start = [-change(get(rate, p), get(0.0, p)) for p in cfg.pose_numbers]
        starts = ", ".join(f"start {pose_label(p)}: {v:.0f}%" for p, v in zip(cfg.pose_numbers, per_start))
        fmt = "{:.1f}"
        out.append(Claim(f"reduction_ar{rate:g}" + (f"_{suffix}" if suffix else ""),
                         f"AR {rate:g}: about {paper:.0f}% fewer collisions than AR 0" + (f" ({words})" if words else ""),
                         f"{ours:.0f}% fewer pooled ({mean_std(r, metric, fmt)} vs {mean_std(base, metric, fmt)}); {starts} fewer",
                         reduction_verdict(ours, paper, per_start),
                         (note + motion_note(rate) + " A start that traps the AR-0 robot dominates the pooled mean.") if note else
                         f"The same reduction with {words}: docs/metrics.md."))
    return out


def claims(cfg, rows: list[dict]) -> list[Claim]:
    """Every claim whose rates ``cfg`` has, point by point, from the numbers in ``rows``."""
    out = []
    get = lambda rate, pose="all": find_row(rows, rate, pose)
    base = get(0.0)
    trapped = lambda rate, pose="all": get(rate, pose)["trapped_mean"] * 100 if get(rate, pose) else np.nan
    contact0 = base["contact_time_s_mean"] / cfg.duration * 100 if base else np.nan
    baseline_note = (
        f"At AR 0, {trapped(0.0):.0f}% of trials end trapped and the robot touches a wall {contact0:.0f}% of the time; "
        "a collision is a bumper onset, so pressing a wall for a long time counts once, and head-on or rear-quarter "
        "contacts are invisible to the bumpers (docs/modelling.md)."
    )
    path0 = base["path_length_m_mean"] if base else np.nan

    def motion_note(rate):
        r = get(rate)
        if r is None or not r["path_length_m_mean"] < 0.5 * path0:
            return ""
        return (f" At AR {rate:g} the robot travels only {r['path_length_m_mean']:.1f} m in {cfg.duration:.0f} s (AR 0: {path0:.1f} m): "
                "the learned sonar response, a graded 'virtual touch', cancels the reflex's forward drive and the robot comes to rest "
                "facing a wall, so part of the drop in collisions is a drop in motion.")

    out += reduction_claims(cfg, rows, "collisions", baseline_note, motion_note)

    # AR 0.001 worse than the larger rates, from trapping, persistent from one start (the paper's start 3)
    positive = [x for x in cfg.rates if x > 0.001]
    r001 = get(0.001)
    if r001 is not None and positive and len(cfg.pose_numbers) > 1:
        others = [get(x)["collisions_mean"] for x in positive]
        worse = r001["collisions_mean"] > max(others)
        per_pose = {p: trapped(0.001, p) for p in cfg.pose_numbers}
        worst = max(per_pose, key=per_pose.get)
        t_worst = per_pose[worst]
        t_other = np.nanmean([v for p, v in per_pose.items() if p != worst])
        persistent = t_worst >= 50.0 and t_worst > t_other
        ours = (f"{mean_std(r001, 'collisions')} vs {', '.join(f'{o:.1f}' for o in others)} at AR {', '.join(f'{x:g}' for x in positive)}; "
                f"trapped {t_worst:.0f}% of runs from start {pose_label(worst)}, {t_other:.0f}% from the others")
        verdict = "agrees" if worse and persistent else ("partly" if worse or persistent else "disagrees")
        reason = (
            "At AR 0.001 the association grows slowly (degree "
            f"{r001['degree_of_association_mean']:.2f} after {cfg.duration:.0f} s), so the robot behaves much as at AR 0; "
            "trapped = 60 s within 0.3 m with at least 3 collisions (docs/metrics.md). A start facing a corner is one the touch reflex "
            "alone cannot leave (it backs straight out and drives straight back)."
        )
        out.append(Claim("ar0.001_worse", "AR 0.001 worse than the other positive ARs, because the robot gets trapped in a corner (persistently from one start)",
                         ours, verdict, reason))

    # explored area about doubled
    pos_rates = [x for x in cfg.rates if x >= 0.01]
    if base is not None and pos_rates:
        areas = [get(x)["explored_area_m2_mean"] for x in pos_rates]
        ratio = np.mean(areas) / base["explored_area_m2_mean"]
        verdict = "agrees" if DOUBLED[0] <= ratio <= DOUBLED[1] else ("same direction, different size" if ratio > 1 else "disagrees")
        why = ("trapped AR-0 robots sweep little, so the ratio is large." if ratio > DOUBLED[1]
               else "the AR-0 robot already travels far in our arena." if ratio < DOUBLED[0] else "—")
        out.append(Claim("area_doubled", "Explored area about doubled with ASP",
                         f"x{ratio:.2f} (AR >= 0.01: {np.mean(areas):.2f} m² vs AR 0: {base['explored_area_m2_mean']:.2f} m²)", verdict,
                         "Explored area is the floor swept by the body on a 5 cm grid; " + why))

    # more time turning carefully in the dead ends as AR grows
    turn = [get(x)["dead_end_turning_time_s_mean"] for x in cfg.rates]
    dead = [get(x)["dead_end_time_s_mean"] for x in cfg.rates]
    increasing = all(b >= a for a, b in zip(turn, turn[1:]))
    out.append(Claim(
        "dead_end_turning", "The higher the AR, the more time spent turning carefully in the dead ends",
        "turning in dead ends (s): " + ", ".join(f"{t:.1f}" for t in turn) + "; in dead ends (s): " + ", ".join(f"{d:.1f}" for d in dead)
        + f" for AR {', '.join(rate_str(x) for x in cfg.rates)}",
        "agrees" if increasing else ("partly" if turn[-1] > turn[0] else "disagrees"),
        "Turning = the commanded wheel speeds turn more than they drive (|wr - wl| > |wr + wl|) with the axle in a dead-end zone. "
        + ("" if increasing else "Trapped AR-0 robots also spend long in the dead ends, which blurs the trend.")))

    # lines close regardless of start position for AR >= 0.01
    spread, close = [], []
    for x in pos_rates:
        means = [get(x, p)["collisions_mean"] for p in cfg.pose_numbers]
        spread.append(np.max(means) - np.min(means))
        close.append(spread[-1] <= max(5.0, 0.5 * np.mean(means)))
    if spread:
        out.append(Claim(
            "starts_close", "For AR 0.01-1 the collision counts are about the same from every start position, with low standard deviation",
            "spread of the per-start means: " + ", ".join(f"{s:.1f}" for s in spread) + f" collisions for AR {', '.join(rate_str(x) for x in pos_rates)}",
            "agrees" if all(close) else ("partly" if any(close) else "disagrees"),
            "The start poses are our own choice (no world file is public). Large spreads and standard deviations come from a few "
            "trials that bump repeatedly in a dead-end corner before the association is strong enough (see trials.csv)."))
    return out
