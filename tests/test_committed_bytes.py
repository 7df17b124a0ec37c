"""The committed sweeps, checked on whatever processor runs the suite.

A trial's result does not depend on what else shares its batch (one key per trial, from
its identity), so the first seeds of ``configs/paper.yaml`` and ``configs/paper_dynamic.yaml``
are rows of the committed ``sweeps/paper`` and ``sweeps/paper_dynamic``: rerun here, they
must be the same bytes (trials.csv's cells) on every processor the project runs on. A
processor that cannot agree is listed in ``EXPECTED_DIFFERENCES`` with the operation found
to differ (benchmarks/isa_stages.py) and the rows it moves, never skipped in silence.
"""

import csv
import pathlib

import pytest

from aspjax.compile_cache import processor_model_and_flags

ROOT = pathlib.Path(__file__).resolve().parents[1]

#: (model name, model number) -> {config: the rows known to differ and why}. Empty: every
#: processor seen so far reproduces the committed bytes (docs/metrics.md, Reproducibility).
EXPECTED_DIFFERENCES: dict[tuple[str, str], dict[str, str]] = {}

CASES = [("paper", 2), ("paper_dynamic", 1)]  # the dynamic drive's trials are ~10x slower: one seed


def _processor() -> tuple[str, str]:
    """lscpu's "Model name" and "Model" (from /proc/cpuinfo, which lscpu reads)."""
    number = ""
    try:
        number = next((line.partition(":")[2].strip() for line in pathlib.Path("/proc/cpuinfo").read_text().splitlines()
                       if line.partition(":")[0].strip() == "model"), "")
    except OSError:
        pass
    return processor_model_and_flags()[0], number


def _rows(path) -> dict[tuple, dict]:
    with open(path) as f:
        return {(r["start_pose"], r["rate"], r["seed"]): {k: v for k, v in r.items() if k != "trial"} for r in csv.DictReader(f)}


@pytest.mark.xdist_group("committed_bytes")
@pytest.mark.parametrize("name, seeds", CASES)
def test_the_committed_sweep_is_reproduced_on_this_processor(name, seeds, tmp_path):
    from aspjax.sweep import load_config, run
    from aspjax.sweep.tables import write_trials_csv

    config = load_config(ROOT / "configs" / f"{name}.yaml", {"seeds": seeds})
    write_trials_csv(tmp_path / "trials.csv", run(config))
    fresh, committed = _rows(tmp_path / "trials.csv"), _rows(ROOT / "sweeps" / name / "trials.csv")
    assert len(fresh) == len(config.pose_numbers) * len(config.rates) * seeds
    differing = [(key, row, committed.get(key)) for key, row in sorted(fresh.items()) if committed.get(key) != row]
    processor = _processor()
    expected = EXPECTED_DIFFERENCES.get(processor, {}).get(name)
    if expected:
        assert differing, f"{processor} was listed as differing on {name} ({expected}) but now agrees: remove the entry"
        pytest.xfail(f"known difference on {processor}: {expected}")
    report = "\n".join(f"  {key}: ours {row}\n  {' ' * len(str(key))}  committed {old}" for key, row, old in differing[:6])
    assert not differing, (f"{len(differing)} of {len(fresh)} rows of sweeps/{name}/trials.csv differ on this processor "
                           f"(model name {processor[0]!r}, model {processor[1]}):\n{report}")
