"""The committed sweeps, checked on whatever processor runs the suite.

With the kinematic drive a trial's result does not depend on what else shares its batch
(one key per trial, from its identity, and one compiled block: aspjax.sweep.program), so
the first seeds of ``configs/paper.yaml`` are rows of the committed ``sweeps/paper``: rerun
here, they must be the same bytes (trials.csv's cells) on every processor the project runs
on. A processor that cannot agree is listed in ``EXPECTED_DIFFERENCES`` with the operation
found to differ (benchmarks/isa_stages.py), never skipped in silence.

The dynamic drive's trials depend on the program's layout (measured on an AMD EPYC, family
25 model 1, 2026-12-17: ``--seeds 1`` moved 13 of 15 rows, ``--seeds 3 --block-trials 45``
10 of 45, the whole config on one CPU device 56 of 450; the whole config as the CLI runs it
here, two CPU devices, reproduced all 450 rows and every file byte for byte). So
``paper_dynamic`` is checked whole, in its committed layout, by the slow case below
(docs/reproducibility.md).
"""

import csv
import os
import pathlib
import subprocess
import sys

import pytest

from aspjax.processor import model_number, processor_model_and_flags

ROOT = pathlib.Path(__file__).resolve().parents[1]

#: (model name, model number) -> {config: the rows known to differ and why}. Empty: every
#: processor seen so far reproduces the committed bytes (docs/reproducibility.md).
EXPECTED_DIFFERENCES: dict[tuple[str, str], dict[str, str]] = {}



def _processor() -> tuple[str, str]:
    """lscpu's "Model name" and "Model"."""
    return processor_model_and_flags()[0], model_number()


def _rows(path) -> dict[tuple, dict]:
    with open(path) as f:
        return {(r["start_pose"], r["rate"], r["seed"]): {k: v for k, v in r.items() if k != "trial"} for r in csv.DictReader(f)}


def _check(name: str, fresh: dict, committed: dict) -> None:
    """Every fresh row equals the committed row of its identity, or the processor's listed difference holds."""
    differing = [(key, row, committed.get(key)) for key, row in sorted(fresh.items()) if committed.get(key) != row]
    processor = _processor()
    expected = EXPECTED_DIFFERENCES.get(processor, {}).get(name)
    if expected:
        assert differing, f"{processor} was listed as differing on {name} ({expected}) but now agrees: remove the entry"
        pytest.xfail(f"known difference on {processor}: {expected}")
    report = "\n".join(f"  {key}: ours {row}\n  {' ' * len(str(key))}  committed {old}" for key, row, old in differing[:6])
    assert not differing, (f"{len(differing)} of {len(fresh)} rows of sweeps/{name}/trials.csv differ on this processor "
                           f"(model name {processor[0]!r}, model {processor[1]}):\n{report}")


#: sha256 of w'' = w_us S^T (Eq. 5) for :func:`_dense_cases`, as the engine computes it in
#: portable math (oneDNN capped at AVX2: aspjax.processor); uncapped, an AVX-512 processor
#: gets 6cfc3b53... (AMD EPYC family 26 model 2, 2026-12-20).
DENSE_TARGET_WEIGHTS_SHA256 = "9d8fa0b0f60ea7964c8dfe4ee2eafe01ad3913405a762f6e3f81905f29333635"


def _dense_cases():
    """20 pairs of (32 hidden x 5 touch) weights and dense (16 x 5) sensitivities: the
    padded size of a network of 17-32 units, where the library dot's summation order shows
    (at 16, the paper network's padded size, it does not)."""
    import numpy as np

    rng = np.random.default_rng(0)
    return [(rng.normal(size=(32, 5)).astype(np.float32), rng.uniform(0.01, 1.0, size=(16, 5)).astype(np.float32)) for _ in range(20)]


def test_a_dense_matrix_has_the_committed_target_weights_on_this_processor():
    """The dot that parted the AVX-512 from the AVX2 processors on the tune's dense matrices
    (XLA hands it to oneDNN, which chose its kernel by the processor past XLA's cap): under
    portable math every processor computes the same bytes."""
    import hashlib

    import numpy as np

    from aspjax import numerics
    from aspjax.plasticity import target_weights

    assert numerics.math_mode() == "portable" and os.environ.get("ONEDNN_MAX_CPU_ISA") == "AVX2"
    program = numerics.jit_small(target_weights)  # as trial._network_arrays compiles it
    digest = hashlib.sha256(b"".join(np.asarray(program(w, s)).tobytes() for w, s in _dense_cases())).hexdigest()
    processor = _processor()
    assert digest == DENSE_TARGET_WEIGHTS_SHA256, (f"w'' of a dense matrix differs on this processor (model name {processor[0]!r}, "
                                                   f"model {processor[1]}): {digest}")


def test_native_math_lifts_the_onednn_cap_it_set(monkeypatch):
    from aspjax import processor

    monkeypatch.delenv("ONEDNN_MAX_CPU_ISA", raising=False)
    monkeypatch.setenv("XLA_FLAGS", os.environ.get("XLA_FLAGS", ""))  # restored after the test
    monkeypatch.setattr(processor, "_backend_started", lambda: False)  # as before JAX starts
    processor.configure_process(native=False)
    assert os.environ["ONEDNN_MAX_CPU_ISA"] == "AVX2" and os.environ["XLA_FLAGS"].endswith("--xla_cpu_max_isa=AVX")
    processor.configure_process(native=True)
    assert "ONEDNN_MAX_CPU_ISA" not in os.environ and "--xla_cpu_max_isa=AVX" not in os.environ["XLA_FLAGS"].split()


def test_the_paper_sweeps_first_seeds_are_the_committed_rows_on_this_processor(tmp_path):
    from aspjax.sweep import load_config, run
    from aspjax.reports.tables import write_trials_csv

    config = load_config(ROOT / "configs" / "paper.yaml", {"seeds": 2})
    write_trials_csv(tmp_path / "trials.csv", run(config))
    fresh = _rows(tmp_path / "trials.csv")
    assert len(fresh) == 30
    _check("paper", fresh, _rows(ROOT / "sweeps" / "paper" / "trials.csv"))


@pytest.mark.slow
def test_the_dynamic_sweep_whole_is_the_committed_folder_on_this_processor(tmp_path):
    """``aspjax-sweep configs/paper_dynamic.yaml`` as a user runs it on two cores (two CPU
    devices): trials.csv, summary.* and resolved.yaml the committed bytes (~65 s here)."""
    out = tmp_path / "paper_dynamic"
    subprocess.run([sys.executable, "-m", "aspjax.commands.sweep", str(ROOT / "configs" / "paper_dynamic.yaml"), "--out", str(out),
                    "--cpu-devices", "2", "--quiet"], check=True, capture_output=True, text=True)
    _check("paper_dynamic", _rows(out / "trials.csv"), _rows(ROOT / "sweeps" / "paper_dynamic" / "trials.csv"))
    for name in ("summary.csv", "summary.md", "resolved.yaml"):
        assert (out / name).read_bytes() == (ROOT / "sweeps" / "paper_dynamic" / name).read_bytes(), name
