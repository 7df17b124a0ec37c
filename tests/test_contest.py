"""The contest of rules (docs/rules.md): each rule's admissible rates, divergence and the flat
set in the calibration, the contest's grid from it, and the family of contrasts read with
simultaneous intervals, equivalence verdicts and the joint reading of contact and
exploration."""

import csv

import numpy as np
import pytest
import yaml

from aspjax.plasticity.rules import RULES, STEP_BOUND, Synapses, WeightState, asp, rescorla_wagner
from aspjax.reports import family as fw
from aspjax.tune.calibration import (ABLATION_PARENTS, DIVERGED_WEIGHT, SEPARATOR, calibration_rows, chosen_rates, contest_rates, flat_sets,
                                     optimum_place)


def test_a_rate_above_a_rules_admissible_range_is_one_config_line(write_config, tmp_path):
    from aspjax.decoding import ConfigError
    from aspjax.sweep.config import load_config

    assert load_config(write_config(rates=[0.0, 1.5, STEP_BOUND])).rates[-1] == STEP_BOUND  # above 1: overshooting, still bounded
    with pytest.raises(ConfigError) as err:
        load_config(write_config(rates=[0.0, 3.0]))
    assert len(str(err.value).splitlines()) == 1 and "admissible [0, 2]" in str(err.value) and "'asp'" in str(err.value)
    ico = RULES["ico"].max_rate
    assert load_config(write_config(rates=[0.0, ico], rule={"kind": "ico"})).rates[-1] == ico
    with pytest.raises(ConfigError, match="admissible"):
        load_config(write_config(rates=[0.0, ico * 2], rule={"kind": "ico"}))
    with pytest.raises(ConfigError, match="admissible \\[0, 1\\]"):
        load_config(write_config(rates=[0.0, 1.5], rule={"kind": "oracle"}))  # a degree


def test_the_step_bound_is_where_the_bounded_rules_stop_diverging():
    """At rate 2 (STEP_BOUND) Eq. 8 and the normalised delta rule keep |target - w| from
    growing at any gain; just above it, they diverge: the declared range is the equations'."""
    rng = np.random.default_rng(0)
    w_us = rng.normal(0, 1, (3, 5))
    s = np.zeros((16, 5))
    s[:, 0] = 1.0  # every sonar learns from bumper 1
    syn = Synapses(w_us, np.zeros((3, 16)), w_us @ s.T, s)
    u, c = np.eye(5)[0], np.ones(16)  # gain 1: the largest
    for build, target in ((asp, np.asarray(syn.w_target)), (rescorla_wagner, None)):
        for rate, grows in ((STEP_BOUND, False), (STEP_BOUND * 1.1, True)):
            rule, w = build(rate), WeightState(np.full((3, 16), 0.3))
            gap = lambda w: np.abs(target - w).max() if target is not None else np.abs(w_us @ u - w @ c).max()  # the delta rule's error
            first = gap(np.asarray(w.w))
            for _ in range(60):
                w = rule.update(w, u, c, np.zeros(3), syn)  # h: neither rule reads it
            assert (gap(np.asarray(w.w)) > 10 * first) == grows, (build.__name__, rate)


def _trials(rates=(0.0, 0.01, 0.1, 1.0), diverge_at=1.0, flat=False):
    """Two rules x two layouts x 3 starts x 3 networks; rule b best at 0.1, and its weights
    diverge at ``diverge_at`` (where its cost is the lowest of all)."""
    rng = np.random.default_rng(1)
    rows = []
    for rule in ("a", "b"):
        for layout in ("corridor w=0.55 d=0.3", "horseshoe w=0.9 d=0.1"):
            for network in range(3):
                for start in ("r1", "r2", "r3"):
                    for rate in rates:
                        cost = 10.0 if rate == 0 else 8.0 if (flat or rule == "a") else {0.1: 3.0, diverge_at: 1.0}.get(rate, 8.0)
                        weight = 1e6 if (rule == "b" and rate == diverge_at) else 0.1
                        rows.append({"variant": f"{rule}{SEPARATOR}{layout}", "network": str(network), "start_pose": start, "rate": f"{rate:g}",
                                     "seed": "0", "collisions": f"{cost + rng.uniform(0, 1):.3f}", "contact_time_s": f"{rng.uniform(0, 2):.3f}",
                                     "path_length_m": f"{rng.uniform(4, 6):.3f}", "explored_area_m2": f"{0.5 if rate == 0.01 else rng.uniform(1, 1.2):.3f}",
                                     "degree_of_association": "0.5", "mean_conditioned_weight": f"{weight:g}"})
    return rows


def test_the_fitness_counts_exploration_and_a_diverging_rate_is_reported_not_chosen(tmp_path):
    from aspjax.commands.calibrate import main as calibrate_main

    trials = _trials()
    rows = calibration_rows(trials, n_resamples=400)
    at = lambda rule, rate: [t for t in trials if t["variant"].startswith(rule + SEPARATOR) and float(t["rate"]) == rate]
    area = lambda ts: np.mean([float(t["explored_area_m2"]) for t in ts])
    for r in rows:  # the stated fitness, written out
        ts = at(r["rule"], r["rate"])
        per_metre = sum(float(t["collisions"]) + float(t["contact_time_s"]) for t in ts) / sum(float(t["path_length_m"]) for t in ts)
        assert np.isclose(r["fitness"], per_metre * area(at(r["rule"], 0.0)) / area(ts), rtol=1e-9) and r["units"] == 18
        assert r["low"] <= r["fitness"] <= r["high"]
    b1 = next(r for r in rows if r["rule"] == "b" and r["rate"] == 1.0)
    assert b1["diverged"] == 18 and b1["max_abs_weight"] > DIVERGED_WEIGHT and not b1["chosen"] and not b1["flat"]
    assert b1["fitness"] < min(r["fitness"] for r in rows if r["rule"] == "b" and r["rate"] < 1.0)  # the best number, never chosen
    assert chosen_rates(rows)["b"] == 0.1 and optimum_place(rows, "b") == "top, the next rate diverges"
    with open(tmp_path / "trials.csv", "w", newline="") as f:
        writer = csv.DictWriter(f, list(trials[0]))
        writer.writeheader()
        writer.writerows(trials)
    assert calibrate_main([str(tmp_path)]) == 0
    assert "1 (18 trials)" in (tmp_path / "calibration.md").read_text()
    with open(tmp_path / "calibration.csv") as f:
        assert [r["diverged"] for r in csv.DictReader(f) if r["rule"] == "b" and r["rate"] == "1"] == ["18"]


def test_a_flat_curve_gives_its_overlapping_set_and_the_contest_runs_both_ends():
    rows = calibration_rows(_trials(rates=(0.0, 0.001, 0.003, 0.01, 0.03, 0.1, 0.3), diverge_at=-1.0, flat=True), n_resamples=400)
    flat = flat_sets(rows)["b"]
    best = chosen_rates(rows)["b"]
    chosen_row = next(r for r in rows if r["chosen"] and r["rule"] == "b")
    for r in rows:
        if r["rule"] == "b" and r["rate"] > 0:  # the set: every rate whose interval overlaps the best one's
            assert (r["rate"] in flat) == (r["low"] <= chosen_row["high"] and chosen_row["low"] <= r["high"])
    assert len(flat) >= 3 and best in flat
    grid = contest_rates(rows)["b"]
    assert grid[0] == 0.0 and len(grid) == 5 and {best, flat[0], flat[-1]} <= set(grid) and len(set(grid)) == 5


def test_an_ablation_runs_at_its_parents_rate_in_the_contest():
    rows = calibration_rows(_trials(), n_resamples=200)
    for r in rows:
        r["rule"] = {"a": "rescorla_wagner", "b": "rescorla_wagner_touch"}[r["rule"]]
    grids, chosen = contest_rates(rows), chosen_rates(rows)
    assert ABLATION_PARENTS["rescorla_wagner_touch"] == "rescorla_wagner"
    assert chosen["rescorla_wagner"] in grids["rescorla_wagner_touch"] and chosen["rescorla_wagner_touch"] in grids["rescorla_wagner_touch"]


def test_the_committed_contest_runs_the_grids_the_calibration_gives(root):
    """configs/rules.yaml's grids are contest_rates of the committed calibration.csv, and
    every contrast of the family file reads rates the contest ran."""
    with open(root / "sweeps" / "rules_calibration" / "calibration.csv") as f:
        rows = [{**r, "rate": float(r["rate"]), "chosen": r["chosen"] == "1", "flat": r["flat"] == "1", "diverged": int(r["diverged"])}
                for r in csv.DictReader(f)]
    grids = contest_rates(rows)
    config = yaml.safe_load((root / "configs" / "rules.yaml").read_text())
    ran = {}
    for v in config["variants"]["named"]:
        ran[v["name"]] = [float(r) for r in v.get("rates", config["rates"])]
        if v["name"] in grids:
            assert ran[v["name"]] == grids[v["name"]], v["name"]
    assert set(grids) <= set(ran)
    contrasts = [c for f in ("rules_contrasts.yaml", "rules_contrasts_ends.yaml") for c in yaml.safe_load((root / "configs" / f).read_text())["contrasts"]]
    for con in contrasts:
        for arm in (con["other"], con["base"]):
            name, _, rate = arm.rpartition("@")
            assert float(rate) in ran[name], arm


def _family(rng, effects, noise, units=(5, 30)):
    """Members of a synthetic family: per unit one value a arm, the other arm the base times
    exp(effect + noise) (the noise centred so that the ratio of the means is exp(effect))."""
    rows, cols = units
    base = np.exp(2 + rng.normal(0, 0.4, (rows, 1)) + rng.normal(0, 0.6, (1, cols)) + rng.normal(0, 0.3, (rows, cols)))
    members = []
    for effect, sd in zip(effects, noise):
        other = base * np.exp(effect + rng.normal(-sd * sd / 2, sd, (rows, cols)))
        members.append(([np.array([v]) for v in base.ravel()], [np.array([v]) for v in other.ravel()], False))
    return members


def test_the_family_wise_intervals_hold_every_truth_together_in_95_percent_of_families():
    """500 synthetic families of 12 contrasts (nulls and effects of +35 % and -39 %) on 5
    networks x 30 starts: in at least 95 % of them no interval misses its true value, so no
    verdict is a false claim; each interval alone is wider than the per-contrast 95 % one."""
    effects = [0.0, 0.3, -0.5] * 4
    noise = [0.3 + 0.1 * (j % 4) for j in range(12)]
    truth = 100 * np.expm1(effects)
    held, cs = 0, []
    for f in range(500):
        rng = np.random.default_rng(f)
        points, lows, highs, c = fw.simultaneous_intervals(_family(rng, effects, noise), rng, crossed=(5, 30), n_resamples=600)
        held += bool(np.all((lows <= truth) & (truth <= highs)))
        cs.append(c)
    assert held >= 475, held
    assert np.median(cs) > 1.96  # wider than one interval's


def test_the_equivalence_verdict_on_synthetic_cases():
    rng = np.random.default_rng(7)
    members = _family(rng, [0.02, 0.0, -0.7], [0.02, 1.5, 0.05])
    points, lows, highs, _ = fw.simultaneous_intervals(members, rng, crossed=(5, 30), n_resamples=2000)
    verdicts = [fw.member_verdict(lo, hi, 20.0, fw.LOWER) for lo, hi in zip(lows, highs)]
    assert verdicts == [fw.EQUIVALENT, fw.UNCLEAR, fw.BETTER], (verdicts, lows, highs)
    assert fw.member_verdict(5.0, 30.0, 20.0, fw.LOWER) == fw.WORSE and fw.member_verdict(-30, -25, 20.0, None) == fw.LOWER
    assert fw.joint_verdict(fw.BETTER, fw.WORSE) == fw.TRADES and fw.joint_verdict(fw.BETTER, fw.EQUIVALENT) == fw.AVOIDS_BETTER
    assert fw.joint_verdict(fw.EQUIVALENT, fw.WORSE) == fw.AVOIDS_WORSE and fw.joint_verdict(fw.EQUIVALENT, fw.EQUIVALENT) == fw.EQUIVALENT
    assert fw.joint_verdict(fw.BETTER, fw.UNCLEAR).startswith(fw.UNCLEAR)


def test_a_rate_past_32_bits_of_code_has_its_own_key_and_no_other_key_moves():
    """Rates of 4.29 and more (ICO's and the three-factor rule's search reaches 100) fold in
    one more word; below, every key is trial_key's of before."""
    import jax

    from aspjax.sweep.identity import Identities, rate_code, trial_key

    rates = np.array([0.0, 1.0, 2.0, 4.294967296, 30.0, 100.0])
    n = len(rates)
    data = Identities(np.full(n, 101), rates, np.zeros(n, int), np.zeros(n, int), np.zeros(n, int)).key_data(0)
    for r, row in zip(rates[:3], data[:3]):
        np.testing.assert_array_equal(row, jax.random.key_data(trial_key(0, 101, rate_code(r), 0, 0)))
    assert len({tuple(row) for row in data}) == n  # 4.294967296's low word is rate 0's code: still its own key
    assert rate_code(4.294967296) & 0xFFFFFFFF == rate_code(0.0)
