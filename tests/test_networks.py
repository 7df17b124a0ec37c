"""The reflex network as a unit of replication (``networks:``): training several at once,
identities and keys (one network keeps today's; network i alone is the same bits as beside
others), the crossed layout of trials.csv, bad input, and the pigeonhole bootstrap's
coverage on synthetic crossed data (docs/metrics.md, "Networks and starts")."""

import csv
import dataclasses
import pathlib

import numpy as np
import pytest

from aspjax.commands.sweep import main as sweep_main
from aspjax.reports import statistics as st
from aspjax.sweep import run
from aspjax.sweep.config import MAX_NETWORKS, from_dict
from aspjax.sweep.identity import trial_identities, trial_key
from aspjax.train.reflex import TrainConfig, train_touch_network, train_touch_networks
from aspjax.reports.tables import unit_values
from shapes import short

import jax


def test_networks_trained_together_are_the_bits_of_each_trained_alone():
    config = TrainConfig(steps=300)
    together = train_touch_networks(config, [0, 3, 7])
    for i, seed in enumerate((0, 3, 7)):
        alone = train_touch_network(dataclasses.replace(config, seed=seed))
        for a, b in zip(jax.tree_util.tree_leaves(alone), jax.tree_util.tree_leaves(together)):
            np.testing.assert_array_equal(np.asarray(a), np.asarray(b)[i])
    assert not np.array_equal(np.asarray(together.w1[0]), np.asarray(together.w1[1]))


def test_one_network_keeps_todays_identities_and_keys():
    plain = from_dict(short())
    ids = trial_identities(plain)
    assert ids.network is None and plain.network_seeds is None and plain.n_trials == 15
    assert "networks" not in plain._content()  # the fingerprint, and so every committed interval's seed, is today's
    expected = np.stack([np.asarray(jax.random.key_data(trial_key(plain.base_seed, int(p), int(round(float(r) * 1e9)), int(s))))
                         for p, r, s in zip(ids.pose_number, ids.rate, ids.seed)])
    np.testing.assert_array_equal(ids.key_data(plain.base_seed), expected)


def test_networks_are_crossed_with_the_starts_and_folded_into_the_keys():
    config = from_dict(short(networks=3, train={"hidden": 10, "seed": 5, "steps": 4000}))
    assert config.network_seeds == (5, 6, 7) and config.n_trials == 45
    ids = trial_identities(config)
    cells = {(int(n), int(p)) for n, p in zip(ids.network, ids.pose_number)}
    assert cells == {(n, p) for n in (5, 6, 7) for p in config.pose_numbers}  # every network from every start
    assert all(np.sum((ids.network == n) & (ids.pose_number == p)) == len(config.rates) * config.seeds for n, p in cells)
    keys = ids.key_data(config.base_seed)
    assert len({k.tobytes() for k in keys}) == len(keys)
    # the key is the identity's: network 6's trials draw the same keys in a run of network 6 alone
    alone = trial_identities(from_dict(short(networks=[6])))
    np.testing.assert_array_equal(alone.key_data(config.base_seed), keys[ids.network == 6])


@pytest.mark.xdist_group("short")  # tests/shapes.py
def test_a_network_computes_the_same_alone_and_beside_others(tmp_path):
    """Network 1's trials in a run of networks 0, 1, 2 are bit for bit those of a run of
    network 1 alone (the short shape; the three networks in waves of that shape's block)."""
    alone = run(from_dict(short(networks=[1], duration=3.2)))
    both = run(from_dict(short(networks=[0, 1, 2], duration=3.2, block_trials=15)), wave_trials=15)
    mine = both.ids.network == 1
    assert mine.sum() == len(alone.ids) == 15
    for name, values in alone.metrics.items():
        np.testing.assert_array_equal(values, both.metrics[name][mine], err_msg=name)
    paths = [both.metrics["path_length_m"][both.ids.network == n] for n in (0, 1, 2)]
    assert not np.array_equal(paths[0], paths[1]) and not np.array_equal(paths[1], paths[2])  # the network matters


@pytest.mark.xdist_group("short")
def test_trials_csv_names_each_trials_network(tmp_path, capsys):
    out = tmp_path / "nets"
    config = tmp_path / "nets.yaml"
    import yaml

    config.write_text(yaml.safe_dump(short(networks=[1])))
    assert sweep_main([str(config), "--out", str(out), "--quiet"]) == 0
    with open(out / "trials.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert list(rows[0])[:3] == ["trial", "network", "start_pose"] and {r["network"] for r in rows} == {"1"}
    from aspjax.commands.report import load_results

    back = load_results(out)
    np.testing.assert_array_equal(back.ids.network, np.ones(15))
    assert "1 reflex network (training seed 1) crossed with the 3 start poses" in (out / "summary.md").read_text()
    assert "networks x start poses (pigeonhole" in (out / "summary.csv").read_text()


@pytest.mark.parametrize("networks, words", [
    ([], "non-empty list"), ([1, 1], "repeats a training seed"), (0, "must be in 1.."), (MAX_NETWORKS + 1, "must be in 1.."),
    (list(range(MAX_NETWORKS + 1)), f"at most {MAX_NETWORKS}"), ([-1], "must lie in"), ("five", "networks"),
])
def test_bad_networks_are_one_line_errors_and_write_nothing(tmp_path, capsys, networks, words):
    import yaml

    config = tmp_path / "bad.yaml"
    config.write_text(yaml.safe_dump(short(networks=networks)))
    out = tmp_path / "out"
    assert sweep_main([str(config), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "networks" in err and words in err, err
    assert not out.exists()


def test_networks_and_a_network_file_are_refused_together(tmp_path):
    from aspjax.decoding import ConfigError

    with pytest.raises(ConfigError, match="use one or the other"):
        from_dict(short(networks=2, network="x.npz"), base_dir=tmp_path)


# -- the interval of a crossed design -----------------------------------------------------


def _crossed_experiment(rng, networks, starts, seeds, network_sd, start_sd=1.0, cell_sd=0.5, seed_sd=2.0):
    """Two arms of synthetic crossed data: a level shared by the arms (network and start
    effects), and a contrast of true mean 2 whose size varies by network (``network_sd``),
    by start and by cell, the seeds' noise on top. Returns (cells, starts-only units)."""
    level = rng.normal(0, 3, (networks, 1)) + rng.normal(0, 3, (1, starts))
    effect = 2 + rng.normal(0, network_sd, (networks, 1)) + rng.normal(0, start_sd, (1, starts)) + rng.normal(0, cell_sd, (networks, starts))
    arm0 = level[..., None] + rng.normal(0, seed_sd, (networks, starts, seeds))
    arm1 = (level + effect)[..., None] + rng.normal(0, seed_sd, (networks, starts, seeds))
    cells = [[a[n, s] for n in range(networks) for s in range(starts)] for a in (arm0, arm1)]
    by_start = [[a[:, s].ravel() for s in range(starts)] for a in (arm0, arm1)]
    return cells, by_start


def _coverage(experiments, networks, starts, seeds, network_sd, crossed, resamples=1000, seed=0):
    rng = np.random.default_rng(seed)
    hits = np.zeros(2)
    for _ in range(experiments):
        cells, by_start = _crossed_experiment(rng, networks, starts, seeds, network_sd)
        reps = st.resample_arms(cells, rng, resamples, crossed=(networks, starts)) if crossed else st.resample_arms(by_start, rng, resamples)
        diff = reps[:, 1] - reps[:, 0]
        hits += [lo <= 2 <= hi for lo, hi in (st.percentile_interval(diff, level) for level in (0.95, 0.99))]
    return hits / experiments


def test_the_pigeonhole_draw_takes_every_cell_of_the_drawn_networks_and_starts():
    units = st.drawn_units(np.random.default_rng(0), 50, 12, crossed=(3, 4))
    for row in units:
        nets, starts = set(row // 4), set(row % 4)
        assert len(row) == 12 and {(n, s) for n in nets for s in starts} == {(u // 4, u % 4) for u in row}
    one = st.drawn_units(np.random.default_rng(1), 50, 4, crossed=(1, 4))  # one network: the starts' draw, the same numbers
    np.testing.assert_array_equal(one, np.random.default_rng(1).integers(0, 4, (50, 4)))


def test_the_starts_alone_under_cover_when_networks_vary_and_the_crossed_draw_does_not():
    """300 synthetic experiments of 10 networks x 30 starts x 4 seeds: where the contrast
    varies by network, an interval over the starts alone (networks pooled in each start)
    misses its true value far more often than stated; the pigeonhole bootstrap's is near
    its level (the full check, 2,000 experiments within 2 points: the slow test below)."""
    alone = _coverage(300, 10, 30, 4, network_sd=1.0, crossed=False)
    crossed = _coverage(300, 10, 30, 4, network_sd=1.0, crossed=True)
    assert alone[0] < 0.88 and alone[1] < 0.96, alone  # 0.81 and 0.93 here
    assert crossed[0] > 0.91 and crossed[1] > 0.97, crossed


@pytest.mark.slow
@pytest.mark.parametrize("networks, starts, seeds", [
    (10, 30, 4),  # the committed study's design (configs/paper_starts.yaml)
    pytest.param(10, 30, 8, marks=pytest.mark.xfail(strict=True, reason=(
        "measured 92.4 % / 98.0 %: with 8 seeds a cell the seeds' share shrinks and the 10 networks' few-cluster "
        "under-coverage shows (docs/metrics.md); the gate measures each design's coverage instead of assuming it"))),
])
def test_the_crossed_interval_covers_within_two_points_of_its_level(networks, starts, seeds):
    """2,000 synthetic experiments at the networks x starts study's sizes: the 95 % and 99 %
    pigeonhole intervals cover the true contrast within 2 points of their levels."""
    coverage = _coverage(2000, networks, starts, seeds, network_sd=1.0, crossed=True)
    assert abs(coverage[0] - 0.95) <= 0.02 and abs(coverage[1] - 0.99) <= 0.02, coverage


def test_variance_shares_recover_the_components_of_a_crossed_design():
    rng = np.random.default_rng(3)
    n_net, n_start, seeds = 40, 60, 6
    parts = [rng.normal(0, 2.0, (n_net, 1, 1)), rng.normal(0, 1.0, (1, n_start, 1)), rng.normal(0, 1.0, (n_net, n_start, 1)),
             rng.normal(0, 1.0, (n_net, n_start, seeds))]  # variances 4 : 1 : 1 : 1
    values = sum(parts)
    shares = st.variance_shares([values[n, s] for n in range(n_net) for s in range(n_start)], (n_net, n_start))
    drawn = np.array([p.var(ddof=1) for p in parts])  # the components as drawn (40 networks' variance is itself noisy)
    np.testing.assert_allclose([shares[k] for k in ("networks", "starts", "network x start", "seeds")], drawn / drawn.sum(), atol=0.03)
    flat = st.variance_shares([rng.normal(0, 1, seeds) for _ in range(n_net * n_start)], (n_net, n_start))
    assert flat["networks"] < 0.02 and flat["starts"] < 0.02 and flat["seeds"] > 0.9


def test_the_per_cell_view_counts_the_cells_a_rule_makes_worse():
    base = [np.array([100.0, 100.0]), np.array([10.0, 10.0]), np.array([4.0, 6.0]), np.array([0.0, 0.0])]
    treated = [np.array([10.0, 10.0]), np.array([20.0, 20.0]), np.array([5.0, 5.0]), np.array([3.0, 3.0])]
    view = st.cell_reductions(base, treated, (2, 2), np.random.default_rng(0), n_resamples=200)
    assert view["raised"] == 2 and view["cells"] == 4  # the 10 -> 20 cell and the 0 -> 3 cell
    assert view["median"] == pytest.approx(0.0)  # of 90, -100, 0 (the empty-base cell has no reduction)
    assert view["low"] <= view["median"] <= view["high"]


# -- coverage, measured for a design ------------------------------------------------------

PILOT = pathlib.Path(__file__).resolve().parents[1] / "sweeps" / "paper_starts_pilot"


@pytest.fixture(scope="module")
def pilot():
    from aspjax.commands.report import load_results

    return load_results(PILOT)


@pytest.fixture(scope="module")
def pilot_cells():
    from aspjax.reports.coverage import read_reference

    return read_reference(PILOT)


def test_the_reference_read_from_csv_is_the_reference_of_the_loaded_run(pilot, pilot_cells):
    from aspjax.reports.coverage import reference_cells

    loaded = reference_cells(pilot)
    for rate in (0.0, 0.01, 1.0):
        assert loaded[rate].shape == pilot_cells[rate].shape == (10, 10)
        for a, b in zip(loaded[rate].ravel(), pilot_cells[rate].ravel()):
            np.testing.assert_array_equal(a, b)


def test_coverage_by_subsampling_agrees_with_a_brute_force_loop(pilot, pilot_cells):
    """One network x all 10 starts x all 4 seeds, subsampled from the 10 x 10 pilot, has 10
    possible experiments (one per network): the loop judges each, the function draws them."""
    from aspjax.reports.coverage import Design, measured_coverage
    from aspjax.reports.claims import _reduction

    cells = {rate: unit_values(pilot, "collisions", rate) for rate in (0.0, 1.0)}
    truth = _reduction(np.array([np.concatenate(cells[0.0]).mean(), np.concatenate(cells[1.0]).mean()]))
    covered = []
    for n in range(10):
        arms = [cells[rate][n * 10:(n + 1) * 10] for rate in (0.0, 1.0)]
        _, lo, hi = st.cluster_bootstrap(arms, _reduction, np.random.default_rng(n), n_resamples=1000, level=0.99)
        covered.append(lo <= truth <= hi)
    measured = measured_coverage(pilot_cells, Design(1, 10, 4), rate=1.0, method="subsampling", experiments=200)
    assert abs(measured.covered - np.mean(covered)) <= 0.1, (measured.covered, covered)


def test_a_design_of_three_starts_gets_too_few_units(pilot_cells):
    from aspjax.reports.coverage import Design, enough_units, measured_coverage, too_few_units

    three = measured_coverage(pilot_cells, Design(1, 3, 4), rate=1.0, experiments=150)
    assert not enough_units(three) and three.covered < 0.9, three
    assert too_few_units(100 * three.covered) == f"too few units (coverage {100 * three.covered:.0f} %)"
    low, high = three.interval()
    assert low < three.covered < high


def test_report_coverage_prints_a_table_and_rejects_a_one_network_reference(capsys):
    from aspjax.commands.report import main as report_main

    root = PILOT.parents[1]
    assert report_main([str(root / "sweeps" / "paper"), "--coverage", "--reference", str(PILOT), "--experiments", "20"]) == 0
    out = capsys.readouterr().out
    assert "| " + str(root / "sweeps" / "paper") + " | 1 network x 3 starts x 30 seeds |" in out and "too few units" in out
    assert report_main([str(root / "sweeps" / "paper"), "--coverage", "--reference", str(root / "sweeps" / "paper")]) == 2
    assert "must replicate over networks" in capsys.readouterr().err
    with pytest.raises(SystemExit) as stop:
        report_main([str(root / "sweeps" / "paper"), "--coverage", "--experiments", "0"])
    assert stop.value.code == 2 and "--experiments must be at least 1" in capsys.readouterr().err


def test_the_synthetic_model_recovers_its_components_and_keeps_the_reference_truth(pilot_cells):
    """Data drawn from a crossed model with known network, start and interaction covariances
    (on the normal scores) are fitted back to them; the model's truth is the reduction of the
    reference's cell means, and its draws have the design's shape."""
    from aspjax.reports.coverage import CrossedModel, Design, fit_crossed

    fitted = fit_crossed(pilot_cells[0.0], pilot_cells[1.0])
    means = [np.array([c.mean() for c in pilot_cells[r].ravel()]) for r in (0.0, 1.0)]
    assert fitted.truth() == pytest.approx(100 * (1 - means[1].mean() / means[0].mean()))
    known = CrossedModel(np.array([[0.4, 0.2], [0.2, 0.3]]), np.array([[0.4, 0.1], [0.1, 0.5]]), np.array([[0.2, 0.0], [0.0, 0.2]]),
                         fitted.quantiles, [[np.zeros(2)] * len(q) for q in fitted.quantiles])
    arms = known.draw(Design(60, 60, 2), np.random.default_rng(0))
    assert len(arms) == 2 and len(arms[0]) == 3600 and all(len(c) == 2 for c in arms[0])
    grids = []
    for arm in arms:
        grid = np.empty((60, 60), object)
        grid.ravel()[:] = arm
        grids.append(grid)
    back = fit_crossed(*grids)
    for got, want in zip((back.networks, back.starts, back.cells), (known.networks, known.starts, known.cells)):
        np.testing.assert_allclose(got, want, atol=0.12)  # a total of 1 per arm: the scores' scale


def test_synthetic_coverage_tells_three_starts_from_the_committed_design(pilot_cells):
    from aspjax.reports.coverage import Design, enough_units, synthetic_coverage

    three = synthetic_coverage(pilot_cells, Design(1, 3, 4), rate=1.0, experiments=100)
    assert three.method == "synthetic" and not enough_units(three) and three.covered < 0.9, three


def test_a_report_prepared_ahead_leaves_the_claims_coverage_measured(monkeypatch, root):
    """report.prepare (the CLI runs it while XLA compiles) measures the coverage that the
    paper setup's claims read from the reference folder; the claims then measure nothing
    and read the same numbers. A setup without claims has nothing measured ahead."""
    import types

    from aspjax.reports import coverage, report
    from aspjax.sweep import load_config

    calls = []
    measure = coverage.measured_coverage
    # fewer draws (the test is of what is measured when, not of the numbers)
    monkeypatch.setattr(coverage, "measured_coverage", lambda *a, **k: calls.append(a[1]) or measure(*a, **{**k, "experiments": 20}))
    monkeypatch.setattr(coverage, "_MEASURED", {})
    monkeypatch.setattr(coverage, "RESAMPLES", 100)
    paper = load_config(root / "configs" / "paper.yaml")
    report.prepare([load_config(root / "configs" / "bell.yaml")])  # not the paper's setup: no claims
    assert calls == []
    report.prepare([paper])
    assert calls and set(calls) == {coverage.Design(1, 3, 30)}
    ahead = len(calls)
    found = coverage.design_coverage(types.SimpleNamespace(config=paper))
    assert len(calls) == ahead and found.design == coverage.Design(1, 3, 30)
