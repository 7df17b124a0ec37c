"""The false-alarm rate of the verdict rule, measured (docs/metrics.md, "The false-alarm
rate"): every comparison claim judged again on placebos, the rate-0 trials of each unit
dealt into the claim's arms, where nothing differs but chance, each replication from
trials of its own. The placebos read the
rule's verdict itself (:attr:`aspjax.reports.claims.Claim.judged`), before the design's
coverage gates what a table prints."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from aspjax.reports import statistics as st
from aspjax.reports.claims import VERDICTS, comparisons, judge
from aspjax.reports.coverage import binomial_interval
from aspjax.reports.tables import crossing, unit_values

PLACEBO_SPLITS = 50  # at most this many placebo replications per claim of a sweep (a study: PLACEBO_SPLITS_STUDY per variant)
PLACEBO_SPLITS_STUDY = 10
#: Seeds per unit in each placebo arm: at least 2, so that the seeds drawn within a unit are
#: not one trial repeated (with 1, a 99 % interval excluded 0 in 2-3.5 % of splits, issue 52).
PLACEBO_ARM_SEEDS = 2


def placebo_verdicts(res, splits: int = PLACEBO_SPLITS) -> dict[str, list["Placebo"]]:
    """Claim key -> its verdicts (and interval widths) on independent placebo replications.
    A replication of a claim with A arms takes its own block of 2A rate-0 seeds of every unit
    (seeds 2Ar .. 2A(r + 1) - 1; the design's own rate-0 trials, then the fresh ones of
    ``placebo_seeds``), dealt into the arms by seed parity, :data:`PLACEBO_ARM_SEEDS` each, so
    no trial serves two replications of a claim: as many replications as every unit's rate-0
    seeds fill, at most ``splits`` (docs/metrics.md, "The false-alarm rate")."""
    cfg = res.config
    name = cfg.statistics_key()
    if 0.0 not in cfg.rates:
        return {}
    pool = res.rate_zero if res.rate_zero is not None else res
    rate0 = {}
    out = {}
    for spec in comparisons(cfg):
        units = rate0.setdefault(spec.metric, unit_values(pool, spec.metric, 0.0))
        block = PLACEBO_ARM_SEEDS * len(spec.rates)
        got = []
        for i in range(min(splits, min(len(u) for u in units) // block)):
            arms = st.placebo_arms([u[i * block:(i + 1) * block] for u in units], len(spec.rates))
            _, lo, hi, verdict = judge(spec, arms, st.stream(cfg.base_seed, name, spec.key, "placebo", i), st.PLACEBO_RESAMPLES, crossed=crossing(res))
            got.append(Placebo(verdict, hi - lo))
        out[spec.key] = got
    return out


class Placebo(NamedTuple):
    verdict: str
    width: float  # of its 99 % interval (what the rule's power is limited by)


def _wilson(hits: int, n: int) -> str:
    """`` [low, high]`` in %, the Wilson 95 % interval of ``hits`` of ``n`` ('' for none)."""
    if not n:
        return ""
    low, high = binomial_interval(hits, n)
    return f" [{100 * low:.1f}, {100 * high:.1f}]"


def false_alarm_lines(placebo: dict[str, list[Placebo]], papers: dict[str, str], extra: str = "") -> list[str]:
    """The placebo table printed under a claims table: per claim, how often each verdict came
    out by chance, the false-alarm rate, and the placebos' median interval width (the power
    the rule has: an effect below about half of it is not told from none)."""
    if not placebo:
        return []
    total = sum(len(v) for v in placebo.values())
    alarms = sum(p.verdict in st.FALSE_ALARMS for got in placebo.values() for p in got)
    lines = ["", f"**False alarms, measured**: each comparison claim judged again on placebos where nothing differs: independent replications, "
                 f"each from rate-0 trials of its own ({PLACEBO_ARM_SEEDS} seeds of every unit per arm, dealt by seed parity; the design's own rate-0 "
                 f"trials, then the fresh ones of `placebo_seeds`{extra}); any verdict that says something changed ('agrees', 'other size, same "
                 f"direction', 'opposite') is a false alarm. All claims: {alarms} of {total} "
                 f"({f'{100 * alarms / total:.1f}%' if total else 'none measurable'}{_wilson(alarms, total)}; target: at most 5%). "
                 "A claim's replications share no trial, only the units (networks and starts), so its rate's binomial interval (Wilson, 95 %) "
                 "is its own; the claims of one replication share trials, so the interval of the count over all claims is narrower than its "
                 "true uncertainty. The median width of the placebos' intervals is what the rule's power is limited by: a true effect "
                 "smaller than about half of it reads 'no effect' or 'inconclusive'.", "",
             "| claim | placebos | " + " | ".join(VERDICTS) + " | false alarms | median interval width |", "|---|---|" + "---|" * len(VERDICTS) + "---|---|"]
    for key, got in placebo.items():
        n = len(got)
        share = lambda v: f"{100 * sum(p.verdict == v for p in got) / n:.0f}%" if n else "-"
        fa = sum(p.verdict in st.FALSE_ALARMS for p in got)
        widths = [p.width for p in got if np.isfinite(p.width)]
        rate = f"**{100 * fa / n:.1f}%**{_wilson(fa, n)}" if n else f"n/a (fewer than {PLACEBO_ARM_SEEDS} rate-0 seeds per unit and arm)"
        lines.append(f"| {papers.get(key, key)} | {n} | " + " | ".join(share(v) for v in VERDICTS) + f" | {rate} | " + (f"{np.median(widths):.0f} |" if widths else "- |"))
    return lines


def placebo_summary(placebo: dict[str, list[Placebo]]) -> dict[str, float]:
    """Claim key -> its false-alarm rate (the fraction of its placebos with a verdict of change)."""
    return {k: (sum(p.verdict in st.FALSE_ALARMS for p in got) / len(got) if got else np.nan) for k, got in placebo.items()}


def study_placebo(res, views, verdicts, rule_study: bool) -> dict[str, list[Placebo]]:
    """Claim key -> its verdicts on the study's placebos: every variant's independent
    replications (at most ``PLACEBO_SPLITS_STUDY``; :func:`placebo_verdicts`) and, in a
    study of rules, the ``none`` rule's own verdicts (other trial keys, the same network)."""
    out: dict[str, list[Placebo]] = {}
    for view in views:
        for key, got in placebo_verdicts(view, PLACEBO_SPLITS_STUDY).items():
            out.setdefault(key, []).extend(got)
    if rule_study:
        for cfg, vc in zip(res.configs, verdicts):
            if cfg.rule.kind == "none":
                for c in vc:
                    if c.key in out:
                        out[c.key].append(Placebo(c.judged, c.high - c.low))
    return out
