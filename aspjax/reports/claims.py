"""The paper's claims (Section 4.2) beside ours: each claim's effect with its 99 % interval
over the independent units (the start poses, or networks x starts), its verdict
(:func:`aspjax.reports.statistics.verdict`), the per-start evidence over seeds, the likely
reasons, and the same rule's false-alarm rate on placebos (docs/metrics.md, "Verdicts and
their intervals": each effect and band was fixed there before any report used them).
"""

from __future__ import annotations

import dataclasses
from typing import Callable, NamedTuple

import numpy as np
import scipy.stats

from aspjax.columns import pose_label, rate_str
from aspjax.reports import statistics as st
from aspjax.reports.coverage import design_coverage, enough_units, too_few_units
from aspjax.reports.coverage import reduction as _reduction
from aspjax.reports.tables import crossing, find_row, group_stats, start_values, unit_values

#: The paper's reported reductions in collisions against AR 0 (Section 4.2).
PAPER_REDUCTION = {0.01: 70.0, 1.0: 96.0}
AGREE_POINTS = 15.0  # a reduction's band: the paper's value +- this many percentage points
DOUBLED = (60.0, 150.0)  # explored area "about doubled": x1.6 to x2.5, as a % increase
CLOSE_BOUND = 25.0  # "about the same from every start, low std": coefficients of variation at most this (%)
VERDICTS = st.VERDICTS
#: Verdicts under which a claim "holds" in a variant (claims.md counts them).
HOLDS = (st.AGREES,)
#: The unit of a pooled interval, as the tables name it.
UNIT = st.UNIT


class Claim(NamedTuple):
    key: str  # short identifier (claims.csv)
    paper: str  # the paper's claim
    ours: str  # our numbers, with their intervals
    verdict: str  # one of VERDICTS, or TOO_FEW_UNITS where the design's coverage is off (``rule_verdict`` then the rule's)
    reason: str  # likely reasons
    effect: float = np.nan  # the effect (docs/metrics.md), its 99 % interval over the units (VERDICT_CONFIDENCE)
    low: float = np.nan
    high: float = np.nan
    coverage: float = np.nan  # the design's measured coverage of that interval, in % (NaN: not measured)
    rule_verdict: str = ""  # the rule's verdict, before the coverage's gate (the placebos read it); "" where the same

    @property
    def shown(self) -> str:
        """The verdict as a table prints it: ``too few units (coverage N %)`` where gated."""
        return too_few_units(self.coverage) if self.verdict == st.TOO_FEW_UNITS else self.verdict

    @property
    def judged(self) -> str:
        """The rule's verdict on the interval, gated or not."""
        return self.rule_verdict or self.verdict


@dataclasses.dataclass(frozen=True)
class Comparison:
    """A claim that compares rates: ``effect`` maps the arms' statistics (..., arms), one arm
    per rate of ``rates``, to the effect, positive in the paper's direction; ``band`` is the
    paper's value (None: a direction alone)."""

    key: str
    paper: str
    metric: str
    rates: tuple[float, ...]
    effect: Callable[[np.ndarray], np.ndarray]
    band: tuple[float, float] | None
    unit: str = "%"  # of the effect: % or points
    #: ``effect`` gives several contrasts (..., m) and the claim is that all of them hold: its
    #: effect is their minimum, its interval [min of the lows, min of the highs] of the m
    #: contrasts' intervals at the Bonferroni level 1 - (1 - level) / m, a simultaneous
    #: interval. (A bootstrap of the minimum itself is biased below 0 when nothing differs:
    #: docs/metrics.md.)
    simultaneous: bool = False


def is_paper_setup(cfg) -> bool:
    """The paper's Section-4 experiment: its stimulus (the sonars, never blinded), Eq. 8 as published."""
    return cfg.stimulus.is_paper_setup and cfg.rule.is_eq8


#: The other definitions of a "detected collision" (docs/metrics.md), computed in every run:
#: metric -> (claim key suffix, words).
OTHER_COLLISION_DEFINITIONS = {
    "collisions_refractory": ("refractory", "collisions = onsets at least 1 s after the last contact"),
    "contact_time_s": ("contact", "collisions = time in contact"),
}


def _worse(a):
    """(..., others): AR 0.001 against each other positive AR, in % more collisions; the
    claim is their minimum (:attr:`Comparison.simultaneous`)."""
    return 100.0 * (a[..., :1] / a[..., 1:] - 1.0)


def _more_trapped(a):
    return 100.0 * (a[..., 0] - np.mean(a[..., 1:], axis=-1))


def _area_ratio(a):
    return 100.0 * (np.mean(a[..., 1:], axis=-1) / a[..., 0] - 1.0)


def _spearman_with_rate(a):
    """100 x Spearman's rho between the arms' order (the rates, ascending) and their values."""
    ranks = scipy.stats.rankdata(a, axis=-1)
    x = np.arange(a.shape[-1], dtype=np.float64)
    x = x - x.mean()
    r = ranks - ranks.mean(axis=-1, keepdims=True)
    with np.errstate(invalid="ignore", divide="ignore"):
        return 100.0 * (r * x).sum(-1) / np.sqrt((r * r).sum(-1) * (x * x).sum())


def comparisons(cfg) -> list[Comparison]:
    """The comparison claims ``cfg``'s rates allow, in the report's order."""
    rates = list(cfg.rates)
    out = []
    for metric in ("collisions", *OTHER_COLLISION_DEFINITIONS):
        suffix, words = ("", "") if metric == "collisions" else OTHER_COLLISION_DEFINITIONS[metric]
        for rate, paper in PAPER_REDUCTION.items():
            if rate in rates and 0.0 in rates:
                out.append(Comparison(f"reduction_ar{rate:g}" + (f"_{suffix}" if suffix else ""),
                                      f"AR {rate:g}: about {paper:.0f}% fewer collisions than AR 0" + (f" ({words})" if words else ""),
                                      metric, (0.0, rate), _reduction, (paper - AGREE_POINTS, paper + AGREE_POINTS)))
    positive = tuple(x for x in rates if x > 0.001)
    if 0.001 in rates and positive:
        out.append(Comparison("ar0.001_worse", "AR 0.001 worse than the other positive ARs", "collisions", (0.001, *positive), _worse, None,
                              simultaneous=True))
        out.append(Comparison("ar0.001_trapped", "... because the robot gets trapped in a corner (AR 0.001 trapped more often than the other positive ARs)",
                              "trapped", (0.001, *positive), _more_trapped, None, "points"))
    with_asp = tuple(x for x in rates if x >= 0.01)
    if 0.0 in rates and with_asp:
        out.append(Comparison("area_doubled", "Explored area about doubled with ASP", "explored_area_m2", (0.0, *with_asp), _area_ratio, DOUBLED))
    if len(rates) >= 3:
        out.append(Comparison("dead_end_turning", "The higher the AR, the more time spent turning carefully in the dead ends",
                              "dead_end_turning_time_s", tuple(rates), _spearman_with_rate, None, "rho x 100"))
    return out


def judge(spec: Comparison, arms: list[list[np.ndarray]], rng: np.random.Generator, n_resamples: int = st.RESAMPLES,
          statistic: str = "mean", crossed: tuple[int, int] | None = None) -> tuple[float, float, float, str]:
    """(effect, low, high, verdict) of ``spec`` on ``arms`` (one per rate, units aligned; ``crossed``:
    :func:`~aspjax.reports.tables.crossing`): the interval at the verdicts' level (:data:`~aspjax.reports.statistics.VERDICT_CONFIDENCE`),
    simultaneous over the contrasts of a :attr:`Comparison.simultaneous` claim."""
    if not spec.simultaneous:
        point, lo, hi = st.cluster_bootstrap(arms, spec.effect, rng, statistic, n_resamples, st.VERDICT_CONFIDENCE, crossed)
        return point, lo, hi, st.verdict(lo, hi, spec.band)
    pooled = st.pooled_statistic(arms, statistic)
    with np.errstate(all="ignore"):
        points = spec.effect(pooled)
        reps = spec.effect(st.resample_arms(arms, rng, n_resamples, statistic, crossed=crossed))
    level = 1.0 - (1.0 - st.VERDICT_CONFIDENCE) / points.shape[-1]
    intervals = np.array([st.percentile_interval(reps[:, j], level) for j in range(points.shape[-1])])
    lo, hi = float(np.min(intervals[:, 0])), float(np.min(intervals[:, 1]))
    return float(np.min(points)), lo, hi, st.verdict(lo, hi, spec.band)


def _fmt(point, lo, hi, unit):
    u = "%" if unit == "%" else ""
    return st.format_interval(point, lo, hi, unit=u)


def _per_start(res, spec: Comparison, base_seed: int, key: str) -> list[tuple[int, float, float, float, str]]:
    """Per start: (pose, effect, low, high, verdict), the interval over that start's seeds (BCa; over networks: its trials pooled)."""
    out = []
    for u, pose in enumerate(res.config.pose_numbers):
        samples = [start_values(res, spec.metric, r)[u] for r in spec.rates]
        if any(len(s) == 0 for s in samples):
            continue
        with np.errstate(all="ignore"):
            point = float(np.min(spec.effect(np.array([s.mean() for s in samples]))))
        rng = st.stream(base_seed, key, spec.key, "start", pose)
        if spec.simultaneous:  # each contrast at the Bonferroni level, as in judge()
            m = len(samples) - 1
            ends = [st.seed_contrast_interval(lambda *x, j=j: spec.effect(np.stack(x, axis=-1))[..., j], samples, rng,
                                              1.0 - (1.0 - st.VERDICT_CONFIDENCE) / m) for j in range(m)]
            lo, hi = min(e[0] for e in ends), min(e[1] for e in ends)
        else:
            lo, hi = st.seed_contrast_interval(lambda *x: spec.effect(np.stack(x, axis=-1)), samples, rng, st.VERDICT_CONFIDENCE)
        out.append((pose, point, lo, hi, st.verdict(lo, hi, spec.band)))
    return out


def _per_start_text(per_start, unit) -> str:
    if len(per_start) <= 5:
        return "; ".join(f"start {pose_label(p)}: {_fmt(v, lo, hi, unit)} {verdict}" for p, v, lo, hi, verdict in per_start)
    counts = {v: sum(s[4] == v for s in per_start) for v in VERDICTS}
    return f"{len(per_start)} starts: " + ", ".join(f"{n} {v}" for v, n in counts.items() if n)


def _comparison_claim(res, spec: Comparison, reason: str) -> Claim:
    cfg = res.config
    name = cfg.statistics_key()
    arms = [unit_values(res, spec.metric, r) for r in spec.rates]
    cross = crossing(res)
    point, lo, hi, verdict = judge(spec, arms, st.stream(cfg.base_seed, name, spec.key, "pooled"), crossed=cross)
    means = ", ".join(f"{np.concatenate(a).mean():.3g}" for a in arms)
    text = f"{_fmt(point, lo, hi, spec.unit)} over {f'1 network x {len(cfg.pose_numbers)} starts' if cross is None else f'{cross[0]} networks x {cross[1]} starts'} " \
           f"(means {means} at AR {', '.join(rate_str(r) for r in spec.rates)})"
    if spec.effect is _reduction:
        ip, il, ih, _ = judge(spec, arms, st.stream(cfg.base_seed, name, spec.key, "pooled iqm"), statistic="iqm", crossed=cross)
        text += f"; IQM: {_fmt(ip, il, ih, spec.unit)}"
    text += "; per start, over seeds: " + _per_start_text(_per_start(res, spec, cfg.base_seed, name), spec.unit)
    return Claim(spec.key, spec.paper, text, verdict, reason, point, lo, hi)


def _starts_close(res, rates) -> Claim | None:
    """"For AR 0.01-1 the counts are about the same from every start, with low std": the
    between-start and within-start coefficients of variation (%), the larger of them at the
    worst AR, with its interval over the seeds of these starts (units fixed); the intraclass
    correlation (share of the variance between starts) per AR beside it."""
    cfg = res.config
    if len(cfg.pose_numbers) < 2 or not rates:
        return None
    arms = [start_values(res, "collisions", r) for r in rates]
    if any(len(u) < 2 for arm in arms for u in arm):
        return None
    name = cfg.statistics_key()
    rng = st.stream(cfg.base_seed, name, "starts_close")

    def cv(means, stds):  # (..., arms, units) -> (...,): the worst arm's larger CV, in %
        with np.errstate(all="ignore"):
            level = means.mean(-1)
            between = means.std(-1, ddof=1) / level
            within = np.sqrt((stds ** 2).mean(-1)) / level
        return 100.0 * np.max(np.maximum(between, within), axis=-1)

    # two generators in the same state: the stds are of the same resamples as the means
    means = st.resample_arms(arms, rng, st.RESAMPLES, "mean", resample_units=False, per_unit=True)
    stds = st.resample_arms(arms, st.stream(cfg.base_seed, name, "starts_close"), st.RESAMPLES, "std", resample_units=False, per_unit=True)
    point = float(cv(np.array([[u.mean() for u in arm] for arm in arms]), np.array([[u.std(ddof=1) for u in arm] for arm in arms])))
    lo, hi = st.percentile_interval(cv(means, stds), st.VERDICT_CONFIDENCE)
    icc = []
    for arm in arms:
        start_means = np.array([u.mean() for u in arm])
        within = np.mean([u.var(ddof=1) for u in arm])
        between = start_means.var(ddof=1)
        icc.append(between / (between + within) if between + within > 0 else np.nan)
    spread = [float(np.ptp([u.mean() for u in arm])) for arm in arms]
    return Claim("starts_close", "For AR 0.01-1 the collision counts are about the same from every start position, with low standard deviation",
                 f"largest coefficient of variation {_fmt(point, lo, hi, '%')} (between or within starts, over the seeds of these {len(cfg.pose_numbers)} starts; "
                 f"agrees at most {CLOSE_BOUND:.0f}%); spread of the start means: " + ", ".join(f"{s:.1f}" for s in spread)
                 + "; share of variance between starts: " + ", ".join(f"{v:.2f}" for v in icc) + f" for AR {', '.join(rate_str(x) for x in rates)}",
                 st.bound_verdict(lo, hi, CLOSE_BOUND),
                 "The start poses are our own choice (no world file is public). Large spreads and standard deviations come from a few "
                 "trials that bump repeatedly in a dead-end corner before the association is strong enough (see trials.csv).", point, lo, hi)


def claims(res, rows: list[dict] | None = None) -> list[Claim]:
    """Every claim whose rates the variant ``res`` has, point by point, with its interval
    over the start poses and its verdict; ``rows``: its :func:`group_stats` (computed when
    not given), for the words. The bootstrap is seeded from the variant's config
    (:meth:`aspjax.sweep.config.SweepConfig.statistics_key`), not its name."""
    cfg = res.config
    rows = rows if rows is not None else group_stats(res, intervals=False)
    get = lambda rate, pose="all": find_row(rows, rate, pose)
    base = get(0.0)
    trapped = lambda rate: get(rate)["trapped"].mean * 100 if get(rate) else np.nan
    contact0 = base["contact_time_s"].mean / cfg.duration * 100 if base else np.nan
    path0 = base["path_length_m"].mean if base else np.nan
    baseline_note = (
        f"At AR 0, {trapped(0.0):.0f}% of trials end trapped and the robot touches a wall {contact0:.0f}% of the time; "
        "a collision is a bumper onset, so pressing a wall for a long time counts once, and head-on or rear-quarter "
        "contacts are invisible to the bumpers (docs/modelling.md). A start that traps the AR-0 robot dominates the pooled mean."
    )

    def motion_note(rate):
        r = get(rate)
        if r is None or not r["path_length_m"].mean < 0.5 * path0:
            return ""
        return (f" At AR {rate:g} the robot travels only {r['path_length_m'].mean:.1f} m in {cfg.duration:.0f} s (AR 0: {path0:.1f} m): "
                "the learned sonar response, a graded 'virtual touch', cancels the reflex's forward drive and the robot comes to rest "
                "facing a wall, so part of the drop in collisions is a drop in motion.")

    specs = comparisons(cfg)
    reasons = {}
    for spec in specs:
        if spec.key.startswith("reduction"):
            reasons[spec.key] = (baseline_note + motion_note(spec.rates[1])) if spec.metric == "collisions" else \
                f"The same reduction with {OTHER_COLLISION_DEFINITIONS[spec.metric][1]}: docs/metrics.md."
    r001 = get(0.001)
    reasons["ar0.001_worse"] = reasons["ar0.001_trapped"] = (
        (f"At AR 0.001 the association grows slowly (degree {r001['degree_of_association'].mean:.2f} after {cfg.duration:.0f} s), so the robot "
         "behaves much as at AR 0; trapped = 60 s within 0.3 m with at least 3 collisions (docs/metrics.md). A start facing a corner is one "
         "the touch reflex alone cannot leave (it backs straight out and drives straight back).") if r001 else "")
    reasons["area_doubled"] = "Explored area is the floor swept by the body on a 5 cm grid; trapped AR-0 robots sweep little, free ones far."
    reasons["dead_end_turning"] = ("Turning = the commanded wheel speeds turn more than they drive (|wr - wl| > |wr + wl|) with the axle in a "
                                   "dead-end zone. Trapped AR-0 robots also spend long in the dead ends, which blurs the trend.")
    order = [s for s in specs if s.metric == "collisions" or not s.key.startswith("reduction")]
    out = [_comparison_claim(res, s, reasons[s.key]) for s in order]
    close = _starts_close(res, [x for x in cfg.rates if x >= 0.01])
    if close is not None:
        out.append(close)
    out += [_comparison_claim(res, s, reasons[s.key]) for s in specs if s not in order]
    return [gated(c, res) for c in out]


def gated(claim: Claim, res) -> Claim:
    """``claim`` with its interval's coverage for the design of ``res`` (the reductions',
    :func:`aspjax.reports.coverage.design_coverage`), its verdict replaced by
    ``too few units`` where that is not within 2 points of the level. "About the same from
    every start" is about the run's own starts (its interval over their seeds): not gated."""
    coverage = design_coverage(res) if claim.key != "starts_close" else None
    if coverage is None:
        return claim
    claim = claim._replace(coverage=100.0 * coverage.covered)
    return claim if enough_units(coverage) else claim._replace(verdict=st.TOO_FEW_UNITS, rule_verdict=claim.verdict)


__all__ = ["Claim", "Comparison", "HOLDS", "VERDICTS", "claims", "comparisons", "gated", "is_paper_setup", "judge", "unit_values"]
