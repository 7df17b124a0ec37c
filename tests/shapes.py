"""The menu of run shapes the tests share.

A sweep's compiled programs depend on its shape (trials per block, blocks, steps per chunk,
record interval, drive, stimulus, rule), not on its durations, starts, rates' values or
noise: a test that runs one of these shapes finds its programs in the session's JAX
compilation cache (shared by the pytest workers and the CLIs they start), where a new
shape costs every test run about 20 s of compiling on a 2-core machine. Pick a shape here
before inventing one; ``ASPJAX_TEST_COMPILE_LOG=DIR`` (tests/conftest.py) lists which
tests compile which programs.

- ``SMOKE``: configs/smoke.yaml as it is: 30 trials in one block, 50-step chunks.
- ``short(**changes)``: 15 trials in one block (smoke's 3 starts x 5 rates, one seed),
  10-step chunks: any ``duration`` that is a multiple of 0.32 s runs the same program, and
  so does any choice of starts or rates that keeps 15 trials (``random_starts=3``, say).
"""

import pathlib

import yaml

ROOT = pathlib.Path(__file__).resolve().parents[1]
SMOKE = ROOT / "configs" / "smoke.yaml"

#: the short shape's keys over smoke.yaml
SHORT = {"seeds": 1, "duration": 0.32, "chunk_seconds": 0.32}


def short(**changes) -> dict:
    """smoke.yaml in the short shape (:data:`SHORT`), with ``changes``, as a raw config."""
    return {**yaml.safe_load(SMOKE.read_text()), **SHORT, **changes}
