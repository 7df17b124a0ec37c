"""The tune's per-metre fitness, which the rules' calibration builds on (its exploration
term, divergence and flat set: tests/test_contest.py), and paired contrasts between a
study's variants."""

import csv

import numpy as np

from aspjax.tune.fitness import per_metre_fitness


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
