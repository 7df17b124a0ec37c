"""The examples run as a user runs them: a rule of one's own through aspjax.sweep.run, and
the tutorial notebook executed cell by cell (nbclient), so neither can rot."""

import runpy
import sys

import numpy as np
import pytest

from conftest import ROOT


def test_a_rule_of_ones_own_runs_through_the_engine(capsys, tmp_path, monkeypatch, read_csv):
    """examples/own_rule.py: ICO learning with the signed derivative, written in under 30
    lines, registered and run as a sweep; rate 0 leaves the weights at w' = 0, the positive
    rates move them, the more the higher the rate."""
    from aspjax.plasticity import RULES

    source = (ROOT / "examples" / "own_rule.py").read_text().splitlines()
    start, end = (next(i for i, line in enumerate(source) if marker in line) for marker in ("# --- the rule", "# --- end of the rule"))
    assert end - start - 1 < 30, f"the rule takes {end - start - 1} lines"
    monkeypatch.setattr(sys, "argv", ["own_rule.py", "--seeds", "1", "--duration", "1.6", "--out", str(tmp_path)])
    try:
        runpy.run_path(str(ROOT / "examples" / "own_rule.py"), run_name="__main__")
    finally:
        RULES.pop("ico_signed", None)
    out = capsys.readouterr().out
    assert "rule ico_signed, 15 trials" in out
    rows = read_csv(tmp_path / "trials.csv")
    weight = {float(r["rate"]): [] for r in rows}
    for r in rows:
        weight[float(r["rate"])].append(float(r["mean_conditioned_weight"]))
    assert all(w == 0.0 for w in weight[0.0])
    moved = [np.mean(np.abs(weight[r])) for r in sorted(weight) if r > 0]
    assert moved == sorted(moved) and moved[-1] > 0, moved
    assert "learning rate of ICO learning (signed derivative)" in (tmp_path / "summary.md").read_text()


#: The tutorial's small study: the smoke config with one seed, ASP with and without its
#: dissociation term and Oja's rule. The engine test runs it first, so the notebook finds
#: every program it runs in the compilation cache.
RULE_GRID = {"grid": {"rule": [{"kind": "asp"}, {"kind": "asp", "dissociation_rate": 0.5}, {"kind": "hebbian"}]}}
ONE_SEED = {"seeds": 1}


@pytest.fixture(scope="module")
def rule_study(smoke):
    """The tutorial's small study, run once for the tests of this module."""
    from aspjax.sweep import load_config, run

    config = load_config(smoke, {**ONE_SEED, "variants": RULE_GRID})
    return config, run(config)


@pytest.mark.xdist_group("rules")  # the rules study's two programs, shared with the next test
def test_rules_run_through_the_one_engine_and_the_tutorial_runs(tmp_path, read_csv, rule_study, monkeypatch):
    """A study over rules: ASP with and without dissociation in one program (its parameter is
    per-trial data), Oja's rule in another; every rule's rate 0 is the trained network, bit
    for bit the same trials; at a positive rate the rules differ. Then
    examples/tutorial.ipynb, which runs the same study, executed cell by cell."""
    from aspjax.sweep import write_outputs
    from aspjax.sweep.program import programs_of
    from aspjax.sweep.config import variant_configs

    config, res = rule_study
    names = [n for n, _ in variant_configs(config)]
    assert names == ["asp", "asp beta=0.5", "hebbian"]
    assert programs_of([c for _, c in variant_configs(config)]) == [[0, 1], [2]]
    at = lambda v, rate: (res.ids.variant == v) & (res.ids.rate == rate)
    for metric, values in res.metrics.items():
        for v in (1, 2):
            np.testing.assert_array_equal(values[at(v, 0.0)], values[at(0, 0.0)], err_msg=f"{metric} of {names[v]} at rate 0")
    weight = res.metrics["mean_conditioned_weight"]
    assert np.all(weight[at(0, 0.0)] == 0.0) and np.all(weight[at(2, 1.0)] != 0.0)  # Oja's rule moves w off w' = 0
    assert weight[at(0, 1.0)].mean() > weight[at(1, 1.0)].mean() > 0  # ASP associates, the dissociation term slows it
    assert not np.array_equal(res.metrics["path_length_m"][at(2, 1.0)], res.metrics["path_length_m"][at(0, 1.0)])
    write_outputs(tmp_path, res)
    assert (tmp_path / "rules.png").stat().st_size > 10_000
    claims_md = (tmp_path / "claims.md").read_text()
    assert "## Per rule and setting" in claims_md and "| hebbian |" in claims_md
    assert {r["variant"] for r in read_csv(tmp_path / "claims.csv")} == set(names)

    import nbformat
    from nbclient import NotebookClient

    notebook = nbformat.read(ROOT / "examples" / "tutorial.ipynb", as_version=4)
    monkeypatch.setenv("JAX_PLATFORMS", "cpu")  # the kernel inherits it and the test's compilation cache folder
    NotebookClient(notebook, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(ROOT / "examples")}}).execute()
    outputs = [o for cell in notebook.cells if cell.cell_type == "code" for o in cell.get("outputs", [])]
    assert not [o for o in outputs if o.get("output_type") == "error"]
    text = "".join(o.get("text", "") for o in outputs)
    assert "collisions" in text and "['asp', 'asp beta=0.5', 'hebbian'] 45 trials" in text, text
    assert sum("image/png" in o.get("data", {}) for o in outputs) >= 2  # the trial's path and the sweep's figure


@pytest.mark.xdist_group("rules")  # the programs of the test above: rates are per-trial data
def test_each_rule_may_have_its_own_rates(tmp_path, smoke, rule_study):
    """A rule study's variant may give its rule its own rate values (as many as the study's):
    the rate column is then that rule's own knob, and a trial's key stays derived from its
    identity, so rate 0 is the same trial under every rule and a (start, rate, seed) draws
    the same trial whatever grid it sits in."""
    from aspjax.decoding import ConfigError
    from aspjax.sweep import load_config, run, write_outputs

    own = [0.0, 1e-5, 1e-4, 0.001, 0.01]
    named = [{"name": "asp", "rule": {"kind": "asp"}}, {"name": "asp beta=0.5", "rule": {"kind": "asp", "dissociation_rate": 0.5}},
             {"name": "hebbian", "rule": {"kind": "hebbian"}, "rates": own}]
    res = run(load_config(smoke, {**ONE_SEED, "variants": {"named": named}}))
    common = rule_study[1]  # every rule at the study's rates
    assert sorted(set(np.round(res.ids.rate[res.ids.variant == 2], 9))) == own
    assert sorted(set(np.round(res.ids.rate[res.ids.variant == 0], 9))) == [0.0, 0.001, 0.01, 0.1, 1.0]
    at = lambda r, v, rate: (r.ids.variant == v) & np.isclose(r.ids.rate, rate)
    for metric, values in res.metrics.items():
        for v in (1, 2):
            np.testing.assert_array_equal(values[at(res, v, 0.0)], values[at(res, 0, 0.0)], err_msg=f"{metric} of {v} at rate 0")
        for rate in (0.001, 0.01):  # in both grids: the same trials, bit for bit
            np.testing.assert_array_equal(values[at(res, 2, rate)], common.metrics[metric][at(common, 2, rate)], err_msg=f"{metric} at {rate}")
    write_outputs(tmp_path, res)
    claims = (tmp_path / "claims.md").read_text()
    assert "hebbian: 1e-05, 0.0001, 0.001, 0.01" in claims and "asp: 0.001, 0.01, 0.1, 1" in claims
    with pytest.raises(ConfigError, match="variant 'hebbian' has 2 rates; each variant of a study runs as many as the study's 'rates' \\(5\\)"):
        load_config(smoke, {**ONE_SEED, "variants": {"named": [*named[:2], {**named[2], "rates": [0.0, 0.1]}]}})
