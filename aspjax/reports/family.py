"""A family of paired contrasts read together (docs/rules.md, "How a contrast is read"):
simultaneous 95 % intervals from the bootstrap's max statistic, an equivalence verdict
against a smallest effect of interest, and the joint reading of contact and exploration.

**Simultaneous intervals** (Westfall & Young 1993, *Resampling-based multiple testing*,
ch. 2; the max-|t| bootstrap): every member of the family (a contrast and a metric) is
estimated on the same bootstrap draws of the units (:func:`~aspjax.reports.statistics.drawn_units`:
the pigeonhole bootstrap over networks x starts), on the log scale for a change of the
mean (``log(mean other / mean base)``) and as the difference of the means for a share
(``confined``); where a resample's mean is 0 (no trial in a dead end), the change on the
linear scale, ``(mean other - mean base) / base's mean``. With ``sd_j`` each member's bootstrap standard error and ``c`` the
``level`` quantile of ``max_j |theta*_j - theta_j| / sd_j`` over the replicates, each
interval is ``theta_j +- c sd_j``: all of them hold their true values together in
``level`` of repeated designs, the family-wise error at most 1 - level. The units are
resampled, the seeds within a unit averaged (the contest has one seed a unit).

**The verdict of one member** against its smallest effect of interest ``bound`` (in %,
or in percentage points for a share): *equivalent* when the whole interval lies within
+-bound (two one-sided tests at the family's level, conservative: a 95 % interval where
TOST needs 90 %); else *better* / *worse* when it excludes 0 on the metric's good / bad
side (*lower* / *higher* for a metric with no good side); else *not distinguishable*.

**The joint reading** of time in contact and explored area, stated before the contest ran:
a Pareto view. A rule *avoids better* than the base when neither is worse and one is
better, *avoids worse* when neither is better and one is worse; *trades* when one is
better and the other worse; *equivalent* when both are; else *not distinguishable*.
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

from aspjax.reports.statistics import CONFIDENCE, RESAMPLES, drawn_units

EQUIVALENT, BETTER, WORSE, LOWER, HIGHER, UNCLEAR = "equivalent", "better", "worse", "lower", "higher", "not distinguishable"
AVOIDS_BETTER, AVOIDS_WORSE, TRADES = "avoids better", "avoids worse", "a trade-off"
#: Metrics reported as a difference of shares (percentage points), not a change of the mean.
SHARES = ("confined", "trapped")
#: Which side of each metric is good for a robot that should explore without touching (None:
#: neither; path length and time in dead ends are read as lower / higher).
GOOD_SIDE = {"contact_time_s": LOWER, "collisions": LOWER, "collisions_refractory": LOWER, "explored_area_m2": HIGHER,
             "confined": LOWER, "trapped": LOWER}


def _unit_sums(units: Sequence[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    values = [np.asarray(u, np.float64) for u in units]
    return np.array([v.sum() for v in values]), np.array([float(len(v)) for v in values])


def simultaneous_intervals(members: Sequence[tuple[Sequence[np.ndarray], Sequence[np.ndarray], bool]], rng: np.random.Generator,
                           crossed: tuple[int, int] | None = None, n_resamples: int = RESAMPLES,
                           level: float = CONFIDENCE) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    """(points, lows, highs, c): each member's change and its simultaneous interval (the
    module's doc). A member is ``(base, other, share)``: the base arm's and the other arm's
    values per unit (the units aligned, the same in every member) and whether the metric is a
    share (the difference in percentage points) or not (the change of the mean in %). A
    member whose change is undefined (a base mean of 0) is NaN and left out of the max."""
    k = len(members[0][0])
    draws = drawn_units(rng, n_resamples, k, crossed)  # (B, k)
    weights = np.zeros((n_resamples, k))
    np.add.at(weights, (np.arange(n_resamples)[:, None], draws), 1.0)  # how often each unit is drawn
    theta, reps, linear = [], [], []
    with np.errstate(all="ignore"):
        for base, other, share in members:
            if len(base) != k or len(other) != k:
                raise ValueError(f"every member of a family has the same {k} units")
            (sb, nb), (so, no) = _unit_sums(base), _unit_sums(other)
            mean_b, mean_o = (weights @ sb) / (weights @ nb), (weights @ so) / (weights @ no)
            point_b, point_o = sb.sum() / nb.sum(), so.sum() / no.sum()
            if share:
                theta.append(point_o - point_b)
                reps.append(mean_o - mean_b)
            elif np.isfinite(np.log(mean_o / mean_b)).all() or not point_b > 0:
                theta.append(np.log(point_o / point_b))
                reps.append(np.log(mean_o / mean_b))
            else:  # a resample with a mean of 0 (no trial in a dead end, say): the change on the linear scale
                linear.append(len(theta))
                theta.append(point_o / point_b - 1.0)
                reps.append((mean_o - mean_b) / point_b)
        theta, reps = np.array(theta), np.array(reps)  # (J,), (J, B)
        sd = np.nanstd(np.where(np.isfinite(reps), reps, np.nan), axis=1)
        ok = np.isfinite(theta) & np.isfinite(sd) & (sd > 0) & np.isfinite(reps).all(axis=1)
        if not ok.any():
            nan = np.full(len(members), np.nan)
            return nan, nan, nan, float("nan")
        c = float(np.quantile(np.max(np.abs(reps[ok] - theta[ok, None]) / sd[ok, None], axis=0), level))
        low, high = theta - c * sd, theta + c * sd
        shares = np.array([m[2] for m in members])
        logs = ~shares & ~np.isin(np.arange(len(members)), linear)
        to_change = lambda x: np.where(logs, 100.0 * np.expm1(x), 100.0 * x)
        exact = np.isfinite(theta) & (sd == 0)  # no variation at all: the interval is the point
        points = np.where(ok | exact, to_change(theta), np.nan)
        lows, highs = np.where(ok, to_change(low), np.nan), np.where(ok, to_change(high), np.nan)
        lows = np.where(shares, lows, np.maximum(lows, -100.0))  # a mean cannot fall below 0
        lows, highs = np.where(exact, points, lows), np.where(exact, points, highs)
    return points, lows, highs, c


def member_verdict(low: float, high: float, bound: float, better: str | None) -> str:
    """The verdict of one member (the module's doc): ``better`` is ``"lower"``, ``"higher"``
    (which side is good) or None (no good side)."""
    if not (np.isfinite(low) and np.isfinite(high)):
        return UNCLEAR
    if -bound <= low and high <= bound:
        return EQUIVALENT
    if high < 0 or low > 0:
        side = LOWER if high < 0 else HIGHER
        return side if better is None else BETTER if side == better else WORSE
    return UNCLEAR


def joint_verdict(contact: str, exploration: str) -> str:
    """The Pareto reading of time in contact and explored area (the module's doc); where it
    is not distinguishable, what each of the two says."""
    pair = {contact, exploration}
    if UNCLEAR in pair and pair != {UNCLEAR}:
        return f"{UNCLEAR} (contact {contact}, exploration {exploration})"
    if pair == {EQUIVALENT}:
        return EQUIVALENT
    if BETTER in pair and WORSE in pair:
        return TRADES
    if pair <= {BETTER, EQUIVALENT}:
        return AVOIDS_BETTER
    if pair <= {WORSE, EQUIVALENT}:
        return AVOIDS_WORSE
    return UNCLEAR


__all__ = ["joint_verdict", "member_verdict", "simultaneous_intervals"]
