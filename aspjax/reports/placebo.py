"""The false-alarm rate of the verdict rule, measured (docs/metrics.md, "The false-alarm
rate"): every comparison claim judged again on placebos, the rate-0 trials of each unit
dealt into the claim's arms, where nothing differs but chance. The placebos read the
rule's verdict itself (:attr:`aspjax.reports.claims.Claim.judged`), before the design's
coverage gates what a table prints."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from aspjax.reports import statistics as st
from aspjax.reports.claims import VERDICTS, comparisons, judge
from aspjax.reports.tables import crossing, unit_values

PLACEBO_SPLITS = 50  # placebo splits of a sweep's rate-0 trials per claim (a study: PLACEBO_SPLITS_STUDY per variant)
PLACEBO_SPLITS_STUDY = 10


def placebo_verdicts(res, splits: int = PLACEBO_SPLITS) -> dict[str, list["Placebo"]]:
    """Claim key -> its verdicts (and interval widths) on ``splits`` placebo comparisons: the rate-0 trials of
    each start dealt into the claim's arms, in seed order (by seed parity for two arms),
    then after random permutations within each start (docs/metrics.md)."""
    cfg = res.config
    name = cfg.statistics_key()
    if 0.0 not in cfg.rates:
        return {}
    rate0 = {}
    out = {}
    for spec in comparisons(cfg):
        units = rate0.setdefault(spec.metric, unit_values(res, spec.metric, 0.0))
        got = []
        for i in range(splits):
            perm = None if i == 0 else st.stream(cfg.base_seed, name, spec.key, "placebo split", i)
            arms = st.placebo_arms(units, len(spec.rates), perm)
            if any(len(u) == 0 for arm in arms for u in arm):
                break
            _, lo, hi, verdict = judge(spec, arms, st.stream(cfg.base_seed, name, spec.key, "placebo", i), st.PLACEBO_RESAMPLES, crossed=crossing(res))
            got.append(Placebo(verdict, hi - lo))
        out[spec.key] = got
    return out


class Placebo(NamedTuple):
    verdict: str
    width: float  # of its 99 % interval (what the rule's power is limited by)


def _wilson(hits: int, n: int) -> str:
    """`` [low, high]`` in %, the Wilson 95 % interval of ``hits`` of ``n`` ('' for none)."""
    from aspjax.reports.coverage import binomial_interval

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
    lines = ["", f"**False alarms, measured**: each comparison claim judged again on placebos where nothing differs (rate-0 trials of each start "
                 f"dealt into the claim's arms by seed, in seed order and after random permutations within each start{extra}); "
                 f"any verdict that says something changed ('agrees', 'other size, same direction', 'opposite') is a false alarm. All claims: {alarms} of {total} "
                 f"({f'{100 * alarms / total:.1f}%' if total else 'none measurable'}{_wilson(alarms, total)}; "
                 f"target: at most 5%). The splits re-deal the same rate-0 trials, so they are not independent checks: the binomial interval "
                 "(Wilson, 95 %), which counts them as if they were, is narrower than the rate's true uncertainty. The median width of the placebos' intervals is what the rule's power is limited by: a true effect "
                 "smaller than about half of it reads 'no effect' or 'inconclusive'.", "",
             "| claim | placebos | " + " | ".join(VERDICTS) + " | false alarms | median interval width |", "|---|---|" + "---|" * len(VERDICTS) + "---|---|"]
    for key, got in placebo.items():
        n = len(got)
        share = lambda v: f"{100 * sum(p.verdict == v for p in got) / n:.0f}%" if n else "-"
        fa = sum(p.verdict in st.FALSE_ALARMS for p in got)
        widths = [p.width for p in got if np.isfinite(p.width)]
        rate = f"**{100 * fa / n:.1f}%**{_wilson(fa, n)}" if n else "n/a (fewer seeds per start than the claim has arms)"
        lines.append(f"| {papers.get(key, key)} | {n} | " + " | ".join(share(v) for v in VERDICTS) + f" | {rate} | " + (f"{np.median(widths):.0f} |" if widths else "- |"))
    return lines


def placebo_summary(placebo: dict[str, list[Placebo]]) -> dict[str, float]:
    """Claim key -> its false-alarm rate (the fraction of its placebos with a verdict of change)."""
    return {k: (sum(p.verdict in st.FALSE_ALARMS for p in got) / len(got) if got else np.nan) for k, got in placebo.items()}
