"""The rules' calibration (aspjax.tune.calibration): the tune's per-metre fitness per
rule and rate, its interval over the units, and the chosen rate, the grid's best."""

import csv

import numpy as np

from aspjax.commands.calibrate import main as calibrate_main
from aspjax.tune.calibration import SEPARATOR, calibration_rows, chosen_rates
from aspjax.tune.fitness import per_metre_fitness


def _trials(rng):
    """Two rules on two layouts x 3 starts x 2 seeds at 4 rates; rule b best at rate 0.01."""
    rows = []
    for rule in ("a", "b"):
        for layout in ("corridor w=0.55 d=0.3", "horseshoe w=0.9 d=0.1"):
            for start in ("r1", "r2", "r3"):
                for rate in (0.0, 0.001, 0.01, 0.1):
                    for seed in range(2):
                        cost = 10.0 if rate == 0 else (5.0 if (rule == "b" and rate == 0.01) else 8.0)
                        rows.append({"variant": f"{rule}{SEPARATOR}{layout}", "start_pose": start, "rate": f"{rate:g}", "seed": str(seed),
                                     "collisions": f"{cost + rng.uniform(0, 1):.3f}", "contact_time_s": f"{rng.uniform(0, 2):.3f}",
                                     "path_length_m": f"{rng.uniform(4, 6):.3f}"})
    return rows


def test_the_chosen_rate_is_the_grids_best_by_the_stated_fitness(tmp_path):
    rng = np.random.default_rng(0)
    trials = _trials(rng)
    rows = calibration_rows(trials, n_resamples=500)
    for rule in ("a", "b"):
        mine = [r for r in rows if r["rule"] == rule]
        for r in mine:  # the fitness, written out: sums of (collisions + contact s) over sums of metres
            at = [t for t in trials if t["variant"].startswith(rule + SEPARATOR) and float(t["rate"]) == r["rate"]]
            cost = sum(float(t["collisions"]) + float(t["contact_time_s"]) for t in at)
            assert np.isclose(r["fitness"], cost / sum(float(t["path_length_m"]) for t in at), rtol=1e-12)
            assert r["low"] <= r["fitness"] <= r["high"] and r["units"] == 6  # 2 layouts x 3 starts
        best = min((r for r in mine if r["rate"] > 0), key=lambda r: r["fitness"])
        assert [r["rate"] for r in mine if r["chosen"]] == [best["rate"]]
    chosen = chosen_rates(rows)
    assert chosen["b"] == 0.01 and chosen["a"] > 0
    # the command writes the three files from a folder's trials.csv
    with open(tmp_path / "trials.csv", "w", newline="") as f:
        writer = csv.DictWriter(f, list(trials[0]))
        writer.writeheader()
        writer.writerows(trials)
    assert calibrate_main([str(tmp_path)]) == 0
    with open(tmp_path / "calibration.csv") as f:
        written = list(csv.DictReader(f))
    assert [(r["rule"], float(r["rate"])) for r in written if r["chosen"] == "1"] == [("a", chosen["a"]), ("b", 0.01)]
    assert (tmp_path / "calibration.png").stat().st_size > 10_000 and "| b |" in (tmp_path / "calibration.md").read_text()
    assert calibrate_main([str(tmp_path / "none")]) == 2


def test_the_per_metre_fitness_is_the_tunes():
    from aspjax.tune.search import fitness_of

    columns = {"collisions": np.array([1.0, 2.0, 3.0]), "contact_time_s": np.array([0.5, 0.0, 1.0]), "path_length_m": np.array([2.0, 1.0, 0.0])}
    group = np.array([0, 0, 1])
    np.testing.assert_array_equal(per_metre_fitness(columns, group, 2, 2.0), fitness_of(columns, group, 2, 2.0))
    np.testing.assert_allclose(per_metre_fitness(columns, group, 2, 2.0), [(1 + 1 + 2) / 3.0, (3 + 2) / 1e-3])


def test_paired_contrasts_between_a_studys_variants(root, capsys, tmp_path):
    """python -m aspjax.commands.contrast on the committed rules study: the change of the mean
    of one variant at its rate against another's (the point as trials.csv gives it), with an
    interval around it; a variant or rate the study lacks is one line and exit 2."""
    from aspjax.commands.contrast import main as contrast_main

    folder = root / "sweeps" / "rules"
    out = tmp_path / "c.md"
    assert contrast_main([str(folder), "asp@1", "ico@1", "--metrics", "contact_time_s", "--out", str(out)]) == 0
    row = [line for line in capsys.readouterr().out.splitlines() if line.startswith("| ico @ 1 |")][0]
    with open(folder / "trials.csv") as f:
        trials = list(csv.DictReader(f))
    mean = lambda v: np.mean([float(r["contact_time_s"]) for r in trials if r["variant"] == v and float(r["rate"]) == 1.0])
    point = 100 * (mean("ico") / mean("asp") - 1)
    shown, low, high = (float(x) for x in row.split("|")[2].replace("%", "").replace("[", "").replace("]", "").replace(",", "").split())
    assert shown == round(point) and low <= shown <= high and out.read_text().count("| ico @ 1 |") == 1
    assert contrast_main([str(folder), "asp@0.5", "ico@1"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "no rate 0.5" in err
