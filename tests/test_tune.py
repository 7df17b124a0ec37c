"""aspjax-tune: the search of the sensitivity matrix (evosax), its checkpoint and bitwise
resume, the held-out study and its tables, the superstition measures, and bad input."""

import csv
import math
import subprocess
import sys

import numpy as np
import pytest
import yaml

from aspjax.commands.tune import main as tune_main
from aspjax.tune.config import load_tune_config
from conftest import ROOT

SMOKE = ROOT / "configs" / "tune_smoke.yaml"


def _rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def _write(tmp_path, change):
    raw = yaml.safe_load(SMOKE.read_text())
    change(raw)
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(raw))
    return path


BAD = {
    "population": (lambda r: r["search"].update(population=2), "search.population"),
    "generations": (lambda r: r["search"].update(generations=0), "search.generations"),
    "sigma": (lambda r: r["search"].update(sigma=math.inf), "search.sigma"),
    "strategy": (lambda r: r["search"].update(strategy="de"), "search.strategy"),
    "no geometries": (lambda r: r["training"].update(geometries=[]), "training.geometries"),
    "unknown layout": (lambda r: r["training"].update(geometries=[{"arena": "maze"}]), "training.geometries.arena"),
    "overlap": (lambda r: r["heldout"].update(geometries=r["training"]["geometries"]), "heldout.geometries"),
    "rate 0": (lambda r: r["training"].update(rate=0.0), "training.rate"),
    "unknown key": (lambda r: r.update(populaton=3), "populaton"),
    "experiment sensitivity": (lambda r: r["experiment"].update(sensitivity="uniform"), "experiment.sensitivity"),
    "experiment arena": (lambda r: r["experiment"]["world"].update(arena="bay"), "experiment.world.arena"),
    "bell": (lambda r: r["experiment"].update(conditioned="bell", distractors={"count": 0}), "experiment.conditioned"),
    "rule without S": (lambda r: r["experiment"].update(rule={"kind": "hebbian"}), "experiment.rule.kind"),
    "experiment seeds": (lambda r: r["experiment"].update(seeds=0), "experiment.seeds"),
    "experiment not a mapping": (lambda r: r.update(experiment=[1, 2]), "experiment"),
    "geometry range": (lambda r: r["training"].update(geometries=[{"arena": "bay", "corridor_width": 5.0}]), "training.geometries"),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_tune_config_is_one_line_exit_2_nothing_written(case, tmp_path, capsys):
    change, key = BAD[case]
    out = tmp_path / "out"
    assert tune_main([str(_write(tmp_path, change)), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and err.startswith("aspjax-tune: error:") and f"'{key}'" in err, err
    assert not out.exists()


@pytest.fixture(scope="session")
def smoke_tune(tmp_path_factory):
    """configs/tune_smoke.yaml run once per test session, whole (3 generations and the
    held-out study): the folder the tune's tests read."""
    out = tmp_path_factory.mktemp("tune") / "tune"
    assert tune_main([str(SMOKE), "--out", str(out), "--quiet"]) == 0
    return out


@pytest.mark.xdist_group("tune")  # one search program: compiled once (tests/shapes.py)
def test_search_resumes_bitwise_and_extends(smoke_tune, tmp_path, capsys):
    """One generation of the smoke tune's two searches, then both extended to three (a
    resume), write the learned.csv and fitness.csv of the three generations run in one go,
    byte for byte."""
    parts = tmp_path / "parts"
    assert tune_main([str(SMOKE), "--generations", "1", "--out", str(parts), "--skip-heldout", "--quiet"]) == 0
    assert [(r["search"], r["generation"]) for r in _rows(parts / "fitness.csv")] == [("0", "0"), ("1", "0")]
    assert tune_main([str(SMOKE), "--generations", "3", "--out", str(parts), "--skip-heldout", "--quiet"]) == 0
    for name in ("learned.csv", "fitness.csv"):
        assert (smoke_tune / name).read_bytes() == (parts / name).read_bytes(), name
    assert (parts / "checkpoint.npz").exists()
    # a folder holding more generations than asked for is refused, not silently reported
    assert tune_main([str(SMOKE), "--generations", "1", "--out", str(parts), "--skip-heldout", "--quiet"]) == 2
    assert "generations" in capsys.readouterr().err


@pytest.mark.xdist_group("tune")  # one search program: compiled once (tests/shapes.py)
def test_tune_end_to_end(smoke_tune):
    """The smoke tune (2 searches): each search's learned matrix in [0, 1] and history; the
    held-out study of learned, zeroed, Table 1, uniform and AR 0 over networks x starts;
    the verdicts over searches; zero distractor rows never associate the distractors, the
    uniform matrix does; aspjax-report rewrites the summary to the same bytes."""
    out = smoke_tune
    for name in ("resolved.yaml", "learned.csv", "fitness.csv", "training.csv", "stability.csv", "fitness.png", "matrices.png", "searches.csv",
                 "heldout.md", "heldout/trials.csv", "heldout/distractors.csv", "heldout/config.yaml"):
        assert (out / name).exists(), name
    learned = _rows(out / "learned.csv")
    assert sorted({r["search"] for r in learned}) == ["0", "1"] and len(learned) == 2 * 18
    values = np.array([[float(v) for k, v in r.items() if k.startswith("u")] for r in learned])
    assert values.min() >= 0 and values.max() <= 1
    history = _rows(out / "fitness.csv")
    assert [(int(r["search"]), int(r["generation"])) for r in history] == [(k, g) for k in (0, 1) for g in range(3)]
    assert all(float(r["best"]) <= float(r["mean"]) <= float(r["worst"]) for r in history)
    trials = _rows(out / "heldout" / "trials.csv")
    matrices = {t["variant"].split(" ", 1)[0] for t in trials}
    assert matrices == {"learned0", "learned1", "zeroed0", "zeroed1", "table1", "uniform", "ar0"}
    assert {t["network"] for t in trials} == {"0", "1"}
    assert {t["rate"] for t in trials if t["variant"].startswith("ar0")} == {"0"}
    weights = {}
    for r in _rows(out / "heldout" / "distractors.csv"):
        weights.setdefault(r["variant"].split(" ", 1)[0], []).append(float(r["distractor_weight"]))
    assert all(w == 0.0 for m in ("zeroed0", "zeroed1", "table1", "ar0") for w in weights[m])
    assert max(weights["uniform"]) > 0.0
    text = (out / "heldout.md").read_text()
    for what in ("learned against Table 1", "superstition: learned minus zeroed, contact", "Rank stability"):
        assert what in text, what
    assert len(_rows(out / "searches.csv")) == 2
    before = {n: (out / n).read_bytes() for n in ("searches.csv", "heldout.md")}
    from aspjax.commands.report import rewrite_tune_folder

    rewrite_tune_folder(out)
    assert {n: (out / n).read_bytes() for n in before} == before
    assert load_tune_config(out / "resolved.yaml").fingerprint() == load_tune_config(SMOKE).fingerprint()


@pytest.mark.xdist_group("tune")  # one search program: compiled once (tests/shapes.py)
def test_a_search_alone_is_bitwise_the_same_search_among_others(smoke_tune):
    """Search 1 run alone (a batch of its candidates only) has the history and final mean it
    has beside search 0 in the smoke tune (one batch of both): a search is a function of
    (config, index) alone."""
    from aspjax.tune.search import run_search

    tune = load_tune_config(SMOKE)
    alone = run_search(tune, None, only=(1,))
    both = _rows(smoke_tune / "fitness.csv")
    assert [f"{v:.9g}" for v in alone.histories[0]["mean"]] == [r["mean"] for r in both if r["search"] == "1"]
    learned = [r for r in _rows(smoke_tune / "learned.csv") if r["search"] == "1"]
    from aspjax.tune.search import learned_matrices

    matrix = learned_matrices(tune, alone.means)[0][0]
    assert [[f"{v:.6f}" for v in row] for row in matrix] == [[r[f"u{k + 1}"] for k in range(5)] for r in learned]
    together = run_search(tune, None, only=(0, 1), stop_after=1)
    again = run_search(tune, None, only=(1, 0), stop_after=1)  # the order of the searches in the batch does not matter
    assert np.array_equal(together.means[1], again.means[0])


def test_tune_configs_round_trip_through_resolved_yaml(tmp_path):
    for path in sorted((ROOT / "configs").glob("tune_*.yaml")):
        tune = load_tune_config(path)
        (tmp_path / "r.yaml").write_text(yaml.safe_dump(tune.to_mapping()))  # what resolved.yaml holds
        again = load_tune_config(tmp_path / "r.yaml")
        assert again == tune and again.fingerprint() == tune.fingerprint(), path.name
        assert tune.n_genes == tune.sweep().stimulus.n_inputs * 5 + tune.search.search_rate


def test_importing_the_tune_config_does_not_load_evosax():
    # evosax (and flax) load with the search only: a config is read and checked without them
    code = ("import sys, aspjax.tune, aspjax.commands.tune; heavy = [m for m in ('evosax', 'flax') if m in sys.modules];"
            "print(heavy); sys.exit(1 if heavy else 0)")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stdout + res.stderr
