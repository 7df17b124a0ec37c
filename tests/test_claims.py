"""The paper's claims judged on made-up trials: each verdict follows the interval of the
claim's effect over the start poses (aspjax/reports/claims.py, docs/metrics.md)."""

import dataclasses

import numpy as np
import pytest

from aspjax.columns import METRIC_COLUMNS
from aspjax.reports import statistics as st
from aspjax.reports.claims import VERDICTS, claims
from aspjax.reports.placebo import placebo_verdicts
from aspjax.sweep.config import SweepConfig
from aspjax.sweep.identity import Identities
from aspjax.sweep.results import Results

CFG = SweepConfig(seeds=8)
RATES, POSES = CFG.rates, CFG.pose_numbers

# A made-up sweep in which every claim of the paper agrees: AR 0 bumps 100 times from every
# start, AR 0.001 is worst among the positive rates and always trapped, AR 0.01 and 1 cut
# collisions by 70 % and 96 %, ASP doubles the area, turning grows with the rate. Each seed
# adds 1 % noise, so the intervals are narrow; the other collision definitions do not change.
AGREEING = {
    "collisions": lambda rate, pose: {0.0: 100.0, 0.001: 50.0, 0.01: 30.0, 0.1: 10.0, 1.0: 4.0}[rate],
    "trapped": lambda rate, pose: float(rate == 0.001),
    "explored_area_m2": lambda rate, pose: 0.5 if rate < 0.01 else 1.0,
    "dead_end_turning_time_s": lambda rate, pose: {0.0: 1.0, 0.001: 2.0, 0.01: 3.0, 0.1: 4.0, 1.0: 5.0}[rate],
}


def made_up(noise=0.01, cfg=CFG, **changes) -> Results:
    """The AGREEING sweep with some metrics replaced by ``changes``, as a run's Results (with
    ``cfg.placebo_seeds`` fresh rate-0 trials after the design's own)."""
    values = dict(AGREEING, **changes)
    grid = [(p, r, s) for p in cfg.pose_numbers for r in cfg.rates for s in range(cfg.seeds)]
    fresh = [(p, 0.0, s) for p in cfg.pose_numbers for s in range(cfg.seeds, cfg.seeds + cfg.placebo_seeds)]
    jitter = 1.0 + noise * np.concatenate([np.random.default_rng(0).standard_normal(len(grid)), np.random.default_rng(1).standard_normal(len(fresh))])
    grid += fresh
    pose, rate, seed = (np.array(v) for v in zip(*grid))
    metrics = {m: np.array([values[m](r, p) if m in values else 1.0 for p, r, _ in grid]) * (jitter if m in values and m != "trapped" else 1.0)
               for m in METRIC_COLUMNS}
    ids = Identities(pose.astype(np.int32), rate.astype(np.float32), seed.astype(np.int32), np.zeros(len(grid), np.int32))
    return Results(cfg, [cfg.name], [cfg], ids, metrics, {}, np.zeros(len(grid), bool), -np.ones(len(grid), np.int64), {}, [None], None)


def verdicts(res) -> dict[str, str]:
    """The verdict rule's verdicts (before the design's coverage gates them: a 3-start design's
    are all reported as too few units, test_three_starts_report_too_few_units)."""
    found = {c.key: c.judged for c in claims(res)}
    assert set(found.values()) <= set(VERDICTS)
    return found


def test_three_starts_report_too_few_units_with_the_measured_coverage():
    found = claims(made_up())
    gated = [c for c in found if c.key != "starts_close"]
    assert gated and all(c.verdict == "too few units" and c.rule_verdict in VERDICTS for c in gated)
    assert all(c.coverage < 97 and c.shown == f"too few units (coverage {c.coverage:.0f} %)" for c in gated)
    close = next(c for c in found if c.key == "starts_close")  # about these starts' own seeds: not gated
    assert close.verdict in VERDICTS and np.isnan(close.coverage)


def test_a_sweep_that_agrees_gets_agrees_everywhere():
    found = verdicts(made_up())
    paper = {k: v for k, v in found.items() if not k.endswith(("_refractory", "_contact"))}
    assert len(paper) == 7 and set(paper.values()) == {"agrees"}
    # the other collision definitions do not move here: no effect, not agreement
    assert {v for k, v in found.items() if k.endswith(("_refractory", "_contact"))} == {"no effect"}


@pytest.mark.parametrize("at_001, want", [
    ({1: 30.0, 2: 30.0, 3: 30.0}, "agrees"),  # 70 % from every start
    ({1: 90.0, 2: 0.0, 3: 0.0}, "inconclusive"),  # pooled 70 %, but 10 % from one start: the starts cannot tell
    ({1: 80.0, 2: 80.0, 3: 80.0}, "other size, same direction"),  # 20 %, clear of 55-85
    ({1: 100.0, 2: 100.0, 3: 100.0}, "no effect"),  # the same as AR 0 up to noise
    ({1: 120.0, 2: 120.0, 3: 120.0}, "opposite"),  # more collisions than AR 0
])
def test_reduction_verdicts(at_001, want):
    base = AGREEING["collisions"]
    found = verdicts(made_up(collisions=lambda rate, pose: at_001[pose] if rate == 0.01 else base(rate, pose)))
    assert found["reduction_ar0.01"] == want
    assert found["reduction_ar1"] == "agrees"


def test_noise_alone_never_agrees():
    """Rate 0.01 drawn like rate 0 with heavy noise: the interval holds 0, so no verdict fires."""
    base = AGREEING["collisions"]
    found = verdicts(made_up(noise=0.5, collisions=lambda rate, pose: 100.0 if rate == 0.01 else base(rate, pose)))
    assert found["reduction_ar0.01"] in ("no effect", "inconclusive")


@pytest.mark.parametrize("collisions_001, want", [(50.0, "agrees"), (30.0, "no effect"), (10.0, "opposite")])
def test_slow_rate_verdicts(collisions_001, want):
    base = AGREEING["collisions"]
    found = verdicts(made_up(collisions=lambda rate, pose: collisions_001 if rate == 0.001 else base(rate, pose)))
    assert found["ar0.001_worse"] == want


def test_trapping_from_one_start_is_inconclusive_over_three():
    found = verdicts(made_up(trapped=lambda rate, pose: float(rate == 0.001 and pose == 3)))
    assert found["ar0.001_trapped"] == "inconclusive"


@pytest.mark.parametrize("area_with_asp, want", [(1.0, "agrees"), (2.0, "other size, same direction"), (0.5, "no effect"), (0.3, "opposite")])
def test_explored_area_verdicts(area_with_asp, want):
    found = verdicts(made_up(explored_area_m2=lambda rate, pose: 0.5 if rate < 0.01 else area_with_asp))
    assert found["area_doubled"] == want


@pytest.mark.parametrize("turning, want", [([1, 2, 3, 4, 5], "agrees"), ([5, 4, 3, 2, 1], "opposite")])
def test_dead_end_turning_verdicts(turning, want):
    found = verdicts(made_up(dead_end_turning_time_s=lambda rate, pose: float(turning[RATES.index(rate)])))
    assert found["dead_end_turning"] == want


@pytest.mark.parametrize("spread_at, want", [((), "agrees"), ((0.1,), "opposite")])
def test_start_position_verdicts(spread_at, want):
    base = AGREEING["collisions"]
    found = verdicts(made_up(collisions=lambda rate, pose: base(rate, pose) * (1 + 3 * (pose == 3)) if rate in spread_at else base(rate, pose)))
    assert found["starts_close"] == want


def test_placebo_replications_are_independent_with_two_seeds_per_arm_and_rarely_alarm():
    """Rate-0 trials against rate-0 trials: each replication takes a block of its own, 2 seeds
    of every start per arm, from the design's 8 rate-0 seeds and 152 fresh ones (placebo_seeds),
    so a two-arm claim has 160 // 4 = 40 replications and the five-arm turning claim 16; with
    20 starts at most 5 % of the two reductions' 80 verdicts say that something changed. The
    design's own tables never see the fresh trials."""
    design = SweepConfig(start_poses=(), random_starts=20, seeds=8)
    cfg = dataclasses.replace(design, placebo_seeds=152)
    assert cfg.statistics_key() == design.statistics_key() and cfg.fingerprint() != design.fingerprint()  # the design's intervals stay
    res = made_up(noise=0.2, cfg=cfg).design()
    assert len(res.ids) == len(made_up(noise=0.2, cfg=design).ids) and (res.ids.seed < 8).all() and len(res.rate_zero.ids) == 20 * 160
    assert [c.judged for c in claims(res)] == [c.judged for c in claims(made_up(noise=0.2, cfg=design))]
    placebo = placebo_verdicts(res, splits=50)
    assert len(placebo["reduction_ar1"]) == 40 and len(placebo["dead_end_turning"]) == 16 and len(placebo["ar0.001_worse"]) == 20
    got = placebo["reduction_ar0.01"] + placebo["reduction_ar1"]
    alarms = sum(p.verdict in st.FALSE_ALARMS for p in got)
    assert alarms <= 4, [p.verdict for p in got]
    assert len(placebo_verdicts(made_up(noise=0.2).design())["reduction_ar1"]) == 2  # 8 seeds: two blocks of 2 x 2


def test_placebo_seeds_need_rate_zero():
    with pytest.raises(ValueError, match="placebo_seeds"):
        SweepConfig(rates=(0.5, 1.0), placebo_seeds=4)
