"""The paper's claims judged on made-up trials: every verdict of every claim is reachable,
and each follows the numbers (aspjax/sweep/claims.py)."""

import types

import numpy as np
import pytest

from aspjax.metrics import METRIC_COLUMNS
from aspjax.sweep.claims import VERDICTS, claims, reduction_verdict
from aspjax.sweep.config import SweepConfig
from aspjax.sweep.tables import group_stats

CFG = SweepConfig(seeds=2)
RATES, POSES = CFG.rates, CFG.start_poses

# A made-up sweep in which every claim agrees: AR 0 bumps 100 times from every start, AR
# 0.001 is worst among the positive rates and trapped from start 3, AR 0.01 and 1 cut
# collisions by 70 % and 96 %, ASP doubles the area, turning grows with the rate.
AGREEING = {
    "collisions": lambda rate, pose: {0.0: 100.0, 0.001: 50.0, 0.01: 30.0, 0.1: 10.0, 1.0: 4.0}[rate],
    "trapped": lambda rate, pose: float(rate == 0.001 and pose == 3),
    "explored_area_m2": lambda rate, pose: 0.5 if rate < 0.01 else 1.0,
    "dead_end_turning_time_s": lambda rate, pose: {0.0: 1.0, 0.001: 2.0, 0.01: 3.0, 0.1: 4.0, 1.0: 5.0}[rate],
}


def verdicts(**changes):
    """Claim -> verdict for the AGREEING sweep with some metrics replaced by ``changes``."""
    values = dict(AGREEING, **changes)
    grid = [(p, r, s) for p in POSES for r in RATES for s in range(CFG.seeds)]
    pose, rate, _ = (np.array(v) for v in zip(*grid))
    metrics = {m: np.array([values[m](r, p) if m in values else 1.0 for p, r, _ in grid]) for m in METRIC_COLUMNS}
    ids = types.SimpleNamespace(pose_number=pose, rate=rate.astype(np.float32))
    res = types.SimpleNamespace(config=CFG, ids=ids, metrics=metrics, failed=np.zeros(len(grid), bool))
    found = {c.paper: c.verdict for c in claims(CFG, group_stats(res))}
    assert len(found) == 6 and set(found.values()) <= set(VERDICTS)
    return found


def verdict_of(found, words):
    (match,) = [v for claim, v in found.items() if words in claim]
    return match


def test_a_sweep_that_agrees_gets_agrees_everywhere():
    assert set(verdicts().values()) == {"agrees"}


@pytest.mark.parametrize("at_001, want", [
    ({1: 30.0, 2: 30.0, 3: 30.0}, "agrees"),  # 70 % from every start
    ({1: 90.0, 2: 0.0, 3: 0.0}, "agrees pooled, not per start"),  # pooled 70 %; per start 10 %, 100 %, 100 %
    ({1: 80.0, 2: 80.0, 3: 80.0}, "same direction, different size"),  # 20 %
    ({1: 120.0, 2: 120.0, 3: 120.0}, "disagrees"),  # more collisions than AR 0
])
def test_reduction_verdicts(at_001, want):
    base = AGREEING["collisions"]
    found = verdicts(collisions=lambda rate, pose: at_001[pose] if rate == 0.01 else base(rate, pose))
    assert verdict_of(found, "AR 0.01: about 70%") == want
    assert verdict_of(found, "AR 1: about 96%") == "agrees"


def test_reduction_verdict_thresholds():
    assert reduction_verdict(70.0 + 15.0, 70.0, [85.0]) == "agrees"
    assert reduction_verdict(70.0 + 15.1, 70.0, [85.1]) == "same direction, different size"
    assert reduction_verdict(0.0, 70.0, [0.0]) == "disagrees"


@pytest.mark.parametrize("collisions_001, trapped, want", [
    (50.0, lambda rate, pose: float(rate == 0.001 and pose == 3), "agrees"),
    (50.0, lambda rate, pose: 0.0, "partly"),  # worse, but not from trapping at start 3
    (1.0, lambda rate, pose: 0.0, "disagrees"),  # better than AR 0.01 and 0.1, no trapping
])
def test_slow_rate_verdicts(collisions_001, trapped, want):
    base = AGREEING["collisions"]
    found = verdicts(collisions=lambda rate, pose: collisions_001 if rate == 0.001 else base(rate, pose), trapped=trapped)
    assert verdict_of(found, "AR 0.001 worse") == want


@pytest.mark.parametrize("area_with_asp, want", [(1.0, "agrees"), (2.0, "same direction, different size"), (0.4, "disagrees")])
def test_explored_area_verdicts(area_with_asp, want):
    found = verdicts(explored_area_m2=lambda rate, pose: 0.5 if rate < 0.01 else area_with_asp)
    assert verdict_of(found, "Explored area") == want


@pytest.mark.parametrize("turning, want", [
    ([1, 2, 3, 4, 5], "agrees"),
    ([1, 3, 2, 4, 5], "partly"),  # not monotonic, but more at AR 1 than at AR 0
    ([5, 4, 3, 2, 1], "disagrees"),
])
def test_dead_end_turning_verdicts(turning, want):
    found = verdicts(dead_end_turning_time_s=lambda rate, pose: float(turning[RATES.index(rate)]))
    assert verdict_of(found, "turning carefully") == want


@pytest.mark.parametrize("spread_at, want", [((), "agrees"), ((0.01, 0.1), "partly"), ((0.01, 0.1, 1.0), "disagrees")])
def test_start_position_verdicts(spread_at, want):
    base = AGREEING["collisions"]
    found = verdicts(collisions=lambda rate, pose: base(rate, pose) * (1 + 3 * (pose == 3)) if rate in spread_at else base(rate, pose))
    assert verdict_of(found, "from every start position") == want
