"""The intervals and the verdict rule (aspjax/reports/statistics.py): scipy's bootstrap over
seeds, the two-stage bootstrap's coverage against a naive one, the rule on synthetic
intervals, the false-alarm rate and aspjax-report on a committed sweep."""

import shutil

import numpy as np
import pytest
import scipy.stats

from aspjax.reports import statistics as st
from aspjax.reports.placebo import placebo_summary, placebo_verdicts
from aspjax.commands.report import load_results
from aspjax.commands.sweep import main as sweep_main
from aspjax.commands.report import main as report_main


def test_per_start_interval_is_scipys():
    rng = np.random.default_rng(1)
    rows = [rng.gamma(2.0, 10.0, 30), rng.normal(5.0, 1.0, 30), np.full(30, 7.0), rng.normal(0.0, 1.0, 12)]
    got = st.seed_intervals(rows, 123)
    for row, (lo, hi) in zip(rows, got):
        if np.all(row == row[0]):
            assert lo == hi == row[0]  # BCa is undefined on a constant sample: its value twice
            continue
        want = scipy.stats.bootstrap((row,), np.mean, n_resamples=st.RESAMPLES, confidence_level=st.CONFIDENCE, method="BCa",
                                     rng=np.random.default_rng(123)).confidence_interval
        assert (lo, hi) == pytest.approx((want.low, want.high), rel=1e-12)
    a, b = rng.normal(10, 1, 30), rng.normal(20, 2, 30)
    effect = lambda x, y: 100 * (1 - x / y)
    want = scipy.stats.bootstrap((a, b), lambda x, y, axis: effect(x.mean(axis), y.mean(axis)), n_resamples=st.RESAMPLES,
                                 confidence_level=st.CONFIDENCE, rng=np.random.default_rng(9)).confidence_interval
    assert st.seed_contrast_interval(effect, [a, b], 9) == pytest.approx((want.low, want.high), rel=1e-12)



def test_a_contrast_of_many_seeds_is_drawn_in_batches_and_estimates_the_same_interval(monkeypatch):
    """300 seeds a sample: the replicates in batches of SLICE_ELEMENTS values, scipy's
    own batched draw, and within Monte Carlo error of the one-batch interval."""
    rng = np.random.default_rng(3)
    a, b = rng.normal(10, 1, 300), rng.normal(20, 2, 300)
    effect = lambda x, y: 100 * (1 - x / y)
    seen = []
    bootstrap = scipy.stats.bootstrap
    monkeypatch.setattr(st.scipy.stats, "bootstrap", lambda *a, **k: seen.append(k.get("batch")) or bootstrap(*a, **k))
    got = st.seed_contrast_interval(effect, [a, b], 9)
    assert seen == [st.SLICE_ELEMENTS // 600] and seen[0] < st.RESAMPLES
    whole = scipy.stats.bootstrap((a, b), lambda x, y, axis: effect(x.mean(axis), y.mean(axis)), n_resamples=st.RESAMPLES,
                                  confidence_level=st.CONFIDENCE, rng=np.random.default_rng(9)).confidence_interval
    assert got != pytest.approx((whole.low, whole.high), rel=1e-12)  # another draw ...
    width = whole.high - whole.low
    assert abs(got[0] - whole.low) < 0.05 * width and abs(got[1] - whole.high) < 0.05 * width  # ... of the same interval

def _two_level(rng, units=20, seeds=10):
    """Units with effects N(0, 1), seeds nearly repeats within them (N(0, 0.1)): true mean 0."""
    return [rng.normal(0.0, 1.0) + rng.normal(0.0, 0.1, seeds) for _ in range(units)]


def test_cluster_bootstrap_covers_and_the_naive_one_does_not():
    rng = np.random.default_rng(2026)
    cluster = naive = 0
    for i in range(200):
        data = _two_level(rng)
        _, lo, hi = st.cluster_bootstrap([data], lambda a: a[..., 0], st.stream(i, "coverage"), n_resamples=1000)
        cluster += lo <= 0.0 <= hi
        trials = np.concatenate(data)  # every trial as if independent
        means = trials[rng.integers(0, len(trials), (1000, len(trials)))].mean(axis=1)
        naive += np.percentile(means, 2.5) <= 0.0 <= np.percentile(means, 97.5)
    assert cluster >= 180, cluster  # >= 90 % of 200
    assert naive < 160, naive  # the trial-level bootstrap is overconfident here


def test_two_stage_resampling_is_the_loop_it_vectorises():
    """resample_arms against a plain loop over the same draws, on units of unequal size."""
    rng = np.random.default_rng(4)
    arms = [[rng.normal(size=n) for n in (3, 5, 4)], [rng.normal(size=n) for n in (2, 5, 1)]]
    got = st.resample_arms(arms, np.random.default_rng(7), n_resamples=50, statistic="iqm")
    draw = np.random.default_rng(7)
    units = draw.integers(0, 3, (50, 3))
    for a, arm in enumerate(arms):
        u = draw.random((50, 3, max(len(v) for v in arm)))
        for b in range(50):
            pooled = np.concatenate([arm[j][(u[b, s, :len(arm[j])] * len(arm[j])).astype(int)] for s, j in enumerate(units[b])])
            assert got[b, a] == pytest.approx(st.iqm(pooled))


def test_pairing_by_unit_is_kept():
    """A contrast between two rates in the same units: a constant 50 % reduction in every unit,
    however different the units are, has a narrow interval."""
    rng = np.random.default_rng(3)
    base = [rng.lognormal(3, 1.5) * (1 + 0.01 * rng.standard_normal(10)) for _ in range(5)]
    half = [0.5 * b for b in base]
    point, lo, hi = st.cluster_bootstrap([base, half], lambda a: 100 * (1 - a[..., 1] / a[..., 0]), st.stream(0, "pairing"))
    assert point == pytest.approx(50, abs=0.5) and 48 < lo <= hi < 52


@pytest.mark.parametrize("interval, band, want", [
    ((90.0, 99.0), (81.0, 111.0), "agrees"),  # clear agreement
    ((20.0, 40.0), (55.0, 85.0), "other size, same direction"),
    ((-60.0, -20.0), (55.0, 85.0), "opposite"),  # clear opposite
    ((-5.0, 8.0), (55.0, 85.0), "no effect"),  # noise only: never "agrees"
    ((-40.0, 97.0), (81.0, 111.0), "inconclusive"),  # too wide to tell
    ((11.0, 97.0), (81.0, 111.0), "inconclusive"),  # fewer, but of which size?
    ((5.0, 30.0), None, "agrees"),  # a direction-only claim
])
def test_verdict_rule(interval, band, want):
    assert st.verdict(*interval, band) == want


def test_iqm_is_rliables():
    x = np.arange(1.0, 21.0)
    assert st.iqm(x) == pytest.approx(np.mean(np.sort(x)[5:15]))
    rows = np.array([[1.0, 2.0, 3.0, 4.0, 100.0, np.nan, np.nan, np.nan], [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0]])
    from aspjax.reports.statistics import _sorted_rows_stat  # the NaN-aware row statistic: scipy on the valid part
    assert _sorted_rows_stat(rows, "iqm") == pytest.approx([st.iqm(rows[0, :5]), st.iqm(rows[1])])


def _placebo_experiment(rng, units: int, seeds: int, ratio: float = 1.0):
    """Two arms of one synthetic study: heavy-tailed unit means (lognormal, as the starts'
    collision counts are), seeds nearly repeats within a unit, and the second arm ``ratio``
    times the first (1: nothing to find)."""
    level = rng.lognormal(3.0, 1.5, units)
    return [[m * rng.lognormal(0.0, 0.3, seeds) for m in level], [ratio * m * rng.lognormal(0.0, 0.3, seeds) for m in level]]


@pytest.mark.parametrize("units, seeds", [(3, 30), (10, 8), (60, 8)])
def test_the_verdict_rule_rarely_reports_an_effect_where_there_is_none(units, seeds):
    """A property of the method on synthetic data with no effect, not of one committed run
    (whose placebo count is one chance outcome): a reduction claim judged at the verdicts'
    99 % level says something changed ("agrees", "other size, same direction", "opposite")
    in at most 5 % of experiments, at the designs of the committed sweeps (3 starts x 30
    seeds, a study's 10, the 60-start sweep's 60 x 8); and it does find a 70 % cut inside the
    paper's band, so the check can fail both ways."""
    rng = np.random.default_rng(units * 1000 + seeds)
    reduction = lambda a: 100.0 * (1.0 - a[..., 1] / a[..., 0])
    judged = lambda ratio, i: st.verdict(*st.cluster_bootstrap(_placebo_experiment(rng, units, seeds, ratio), reduction,
                                                              st.stream(i, "placebo property"), n_resamples=1000,
                                                              level=st.VERDICT_CONFIDENCE)[1:], (55.0, 85.0))
    verdicts = [judged(1.0, i) for i in range(120)]
    alarms = sum(v in ("agrees", "other size, same direction", "opposite") for v in verdicts)
    assert alarms <= 0.05 * len(verdicts), (alarms, {v: verdicts.count(v) for v in set(verdicts)})
    found = [judged(0.3, i) for i in range(12)]
    assert sum(v == "agrees" for v in found) >= 9, found  # a 70 % cut, inside the 55-85 band


def test_placebo_verdicts_of_a_committed_sweep_have_the_claims_shape(root):
    placebo = placebo_verdicts(load_results(root / "sweeps" / "paper"), splits=10)
    rates = placebo_summary(placebo)
    # 30 rate-0 seeds per start: 7 replications of a two-arm claim, 3 of a four- or five-arm one
    assert len(rates) == 10 and sorted({len(got) for got in placebo.values()}) == [3, 7]
    assert all(0.0 <= r <= 1.0 for r in rates.values())


def test_report_only_reproduces_a_committed_folder(root, tmp_path):
    folder = tmp_path / "paper"
    # the committed files only: a user who ran the README's main command first also has traces/ and run.txt there
    shutil.copytree(root / "sweeps" / "paper", folder, ignore=shutil.ignore_patterns("traces", "run.txt", "checkpoint*", ".aspjax*"))
    before = {p.name: p.read_bytes() for p in folder.iterdir()}
    assert report_main([str(folder)]) == 0
    assert {p.name: p.read_bytes() for p in folder.iterdir()} == before
    assert sweep_main([str(root / "configs" / "paper.yaml"), "--report-only", "--out", str(folder)]) == 0
    assert {p.name: p.read_bytes() for p in folder.iterdir()} == before
    # another config's folder is refused in one line, and nothing is written
    assert sweep_main([str(root / "configs" / "paper_corridor.yaml"), "--report-only", "--out", str(folder)]) == 2
    assert {p.name: p.read_bytes() for p in folder.iterdir()} == before


def test_report_refuses_a_folder_without_trials(tmp_path, capsys):
    assert report_main([str(tmp_path)]) == 2
    assert capsys.readouterr().err.count("\n") == 1


def test_a_folder_read_back_counts_its_programs_as_the_run_did(root):
    """A study rewritten from its trials.csv names the compiled programs the run ran: grouped
    by structure and by padded network width (the robustness study's hidden20 runs alone)."""
    import re

    for name in ("robustness", "rules"):
        said = re.search(r"in (\d+) compiled program\(s\)", (root / "sweeps" / name / "claims.md").read_text()).group(1)
        assert load_results(root / "sweeps" / name).timing.programs == int(said), name


@pytest.mark.parametrize("statistic", ["mean", "median", "iqm", "std"])
def test_the_bootstrap_in_slices_draws_and_gives_the_same_bits(statistic, monkeypatch):
    """resample_arms holds at most SLICE_ELEMENTS values at once (memory flat in the trials):
    slices of any size give the one-batch replicates bit for bit, ragged units (a failed
    trial) and per-unit statistics included."""
    rng = np.random.default_rng(3)
    arms = [[rng.normal(size=(30 - 5 * (u == 1),)) for u in range(6)] for _ in range(3)]
    several = [[rng.normal(size=(30 - 3 * (u == 2), 4)) for u in range(6)] for _ in range(2)]
    whole = lambda **kw: [st.resample_arms(arms, np.random.default_rng(7), 500, statistic=statistic, crossed=(2, 3), **kw) for kw in ({}, {"per_unit": True})]
    both = lambda: whole() + ([st.resample_arms(several, np.random.default_rng(7), 500, crossed=(2, 3))] if statistic == "mean" else [])
    reference = both()
    for size in (1000, 37):
        monkeypatch.setattr(st, "SLICE_ELEMENTS", size)
        assert all(a.tobytes() == b.tobytes() for a, b in zip(reference, both()))


def test_a_rewritten_report_reads_the_measured_coverage_a_run_keeps(root, tmp_path, monkeypatch):
    """aspjax-report and --report-only keep the claims' measured coverage in the CLIs' cache
    folder, as a run does: a second rewrite reads it back instead of bootstrapping it again."""
    from aspjax import compile_cache
    from aspjax.reports import coverage

    folder = tmp_path / "paper"
    shutil.copytree(root / "sweeps" / "paper", folder, ignore=shutil.ignore_patterns("traces", "run.txt", "checkpoint*", ".aspjax*"))
    monkeypatch.setattr(compile_cache, "_ENABLED", {})  # as in a fresh process: no cache switched on yet
    assert report_main([str(folder)]) == 0
    monkeypatch.setattr(coverage, "_kept", lambda *args: pytest.fail("the coverage was measured again"))
    monkeypatch.setattr(compile_cache, "_ENABLED", {})
    assert sweep_main([str(root / "configs" / "paper.yaml"), "--report-only", "--out", str(folder)]) == 0
