"""A paradigm's verdict from its effect and 99 % interval, and the tables' symbols
(:mod:`aspjax.reports.paradigms`, :mod:`aspjax.reports.robot_paradigms`). NumPy only."""

from __future__ import annotations

import numpy as np

from aspjax.paradigms.schedules import ABSENT, NOT_MODELLED, OPPOSITE, SHOWN

UNCLEAR, NOT_APPLICABLE = "unclear", "n/a"
SYMBOL = {SHOWN: "✓", ABSENT: "·", OPPOSITE: "✗", UNCLEAR: "?", NOT_MODELLED: "–", NOT_APPLICABLE: "n/a"}


def paradigm_verdict(expected: int, point: float, low: float, high: float, margin: float) -> str:
    """The verdict from the effect and its 99 % interval (:mod:`aspjax.reports.paradigms`' rule); ``expected``
    0 (the placebo) counts a change of either sign as shown."""
    if not (np.isfinite(low) and np.isfinite(high)):
        return UNCLEAR
    side = expected or (1 if point >= 0 else -1)
    if abs(point) >= margin and (low > 0 if side > 0 else high < 0):
        return SHOWN
    if abs(point) >= margin and (high < 0 if side > 0 else low > 0):
        return OPPOSITE
    return ABSENT if -margin <= low and high <= margin else UNCLEAR


def symbol(verdict: str) -> str:
    """A verdict's symbol in the tables (``n/a (why)`` -> ``n/a``)."""
    return SYMBOL.get(verdict.split(" (")[0], "")
