"""The examples run as a user runs them: a rule of one's own through aspjax.sweep.run, and
the tutorial notebook executed cell by cell (nbclient), so neither can rot."""

import os
import runpy
import sys

import numpy as np
import pytest

from conftest import ROOT


def test_a_rule_of_ones_own_runs_through_the_engine(capsys, tmp_path, monkeypatch, read_csv):
    """examples/own_rule.py: ICO learning, written in under 30 lines, registered and run as a
    sweep; its weights grow with the rate and rate 0 leaves them at w' = 0."""
    from aspjax.plasticity import RULES

    source = (ROOT / "examples" / "own_rule.py").read_text().splitlines()
    start, end = (next(i for i, line in enumerate(source) if marker in line) for marker in ("# --- the rule", "# --- end of the rule"))
    assert end - start - 1 < 30, f"the rule takes {end - start - 1} lines"
    monkeypatch.setattr(sys, "argv", ["own_rule.py", "--seeds", "1", "--duration", "1.6", "--out", str(tmp_path)])
    try:
        runpy.run_path(str(ROOT / "examples" / "own_rule.py"), run_name="__main__")
    finally:
        RULES.pop("ico", None)
    out = capsys.readouterr().out
    assert "rule ico, 15 trials" in out
    rows = read_csv(tmp_path / "trials.csv")
    weight = {float(r["rate"]): [] for r in rows}
    for r in rows:
        weight[float(r["rate"])].append(float(r["mean_conditioned_weight"]))
    assert all(w == 0.0 for w in weight[0.0])
    means = [np.mean(weight[r]) for r in sorted(weight) if r > 0]
    assert means == sorted(means) and means[-1] > 0, means
    assert "learning rate of ICO learning" in (tmp_path / "summary.md").read_text()


def test_the_tutorial_notebook_runs(tmp_path):
    nbformat = pytest.importorskip("nbformat")
    from nbclient import NotebookClient

    notebook = nbformat.read(ROOT / "examples" / "tutorial.ipynb", as_version=4)
    env = {"JAX_PLATFORMS": "cpu"}  # the kernel inherits the test's compilation cache folder
    os.environ.update(env)
    NotebookClient(notebook, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(ROOT / "examples")}}).execute()
    outputs = [o for cell in notebook.cells if cell.cell_type == "code" for o in cell.get("outputs", [])]
    assert not [o for o in outputs if o.get("output_type") == "error"]
    text = "".join(o.get("text", "") for o in outputs)
    assert "collisions" in text and "['asp', 'asp beta=0.5', 'hebbian'] 45 trials" in text, text
    assert sum("image/png" in o.get("data", {}) for o in outputs) >= 2  # the trial's path and the sweep's figure
