"""The per-metre fitness, which the rules' calibration builds on (its exploration
term, divergence and flat set: tests/test_contest.py), and paired contrasts between a
study's variants."""

import csv

import numpy as np

from aspjax.tune.fitness import per_metre_fitness


def test_the_per_metre_fitness_sums_over_a_groups_trials():
    columns = {"collisions": np.array([1.0, 2.0, 3.0]), "contact_time_s": np.array([0.5, 0.0, 1.0]), "path_length_m": np.array([2.0, 1.0, 0.0])}
    group = np.array([0, 0, 1])
    np.testing.assert_allclose(per_metre_fitness(columns, group, 2, 2.0), [(1 + 1 + 2) / 3.0, (3 + 2) / 1e-3])


def test_paired_contrasts_between_a_studys_variants(root, capsys, tmp_path):
    """python -m aspjax.commands.contrast on the committed rules study: the change of the mean
    of one variant at its rate against another's (the point as trials.csv gives it), with an
    interval around it; a variant or rate the study lacks is one line and exit 2."""
    from aspjax.commands.contrast import main as contrast_main

    folder = root / "sweeps" / "rules"
    out = tmp_path / "c.md"
    assert contrast_main([str(folder), "asp@2", "ico@10", "--metrics", "contact_time_s", "--out", str(out)]) == 0
    row = [line for line in capsys.readouterr().out.splitlines() if line.startswith("| ico @ 10 |")][0]
    with open(folder / "trials.csv") as f:
        trials = list(csv.DictReader(f))
    mean = lambda v, rate: np.mean([float(r["contact_time_s"]) for r in trials if r["variant"] == v and float(r["rate"]) == rate and int(r["seed"]) < 1])
    point = 100 * (mean("ico", 10.0) / mean("asp", 2.0) - 1)
    shown, low, high = (float(x) for x in row.split("|")[2].replace("%", "").replace("[", "").replace("]", "").replace(",", "").split())
    assert shown == round(point) and low <= shown <= high and out.read_text().count("| ico @ 10 |") == 1
    assert contrast_main([str(folder), "asp@0.5", "ico@10"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "no rate 0.5" in err


def test_a_family_of_contrasts_from_its_file(root, capsys, tmp_path):
    """aspjax-contrast --family on the committed contest: its table, .csv and .png; every cell's
    verdict follows from its interval and bound; a bad family file is one line and exit 2."""
    from aspjax.commands.contrast import main as contrast_main
    from aspjax.reports.family import GOOD_SIDE, member_verdict

    out = tmp_path / "family.md"
    assert contrast_main([str(root / "sweeps" / "rules"), "--family", str(root / "configs" / "rules_contrasts.yaml"), "--out", str(out)]) == 0
    assert out.read_text() == (root / "sweeps" / "rules" / "contrasts.md").read_text()  # the committed table, as the command makes it
    with open(out.with_suffix(".csv")) as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        assert r["verdict"] == member_verdict(float(r["low"]), float(r["high"]), float(r["bound"]), GOOD_SIDE.get(r["metric"]))
    assert out.with_suffix(".png").stat().st_size > 20_000
    bad = tmp_path / "bad.yaml"
    bad.write_text("bounds: {contact_time_s: -1}\ncontrasts: []\n")
    capsys.readouterr()
    assert contrast_main([str(root / "sweeps" / "rules"), "--family", str(bad)]) == 2
    assert len(capsys.readouterr().err.strip().splitlines()) == 1
    assert contrast_main([str(root / "sweeps" / "rules"), "asp@2", "--family", str(bad)]) == 2
