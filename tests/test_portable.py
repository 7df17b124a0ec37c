"""Portable numerics (aspjax.numerics): a config gives the same bits whether XLA compiles
for this machine's AVX-512 or for the AVX2 of the project's other kind of processor.

XLA reads its instruction-set cap (``--xla_cpu_max_isa``) once per process, so each
instruction set runs in its own subprocess. The test also shows the difference that the
portable options remove: the touch reflex trained with LLVM's optimisations on (plain
``jax.jit``) gets other last bits on the two instruction sets.
"""

import json
import os
import pathlib
import subprocess
import sys

import pytest

FLAGS = pathlib.Path("/proc/cpuinfo").read_text().split() if pathlib.Path("/proc/cpuinfo").exists() else []
pytestmark = pytest.mark.skipif("avx512f" not in FLAGS, reason="needs an AVX-512 processor to compile for two instruction sets")

SCRIPT = """
import hashlib, json, sys
import jax, numpy as np
from aspjax.sweep import load_config, run
from aspjax.train import TrainConfig, reflex

digest = lambda tree: hashlib.sha256(b"".join(np.asarray(x).tobytes() for x in jax.tree_util.tree_leaves(tree))).hexdigest()
out = {"network": digest(reflex.train_touch_network(TrainConfig()))}
if sys.argv[1] != "-":
    res = run(load_config(sys.argv[1]))
    out["trials"] = digest([res.metrics[k] for k in sorted(res.metrics)] + [res.failed_step])
    out["traces"] = digest([res.traces[k] for k in sorted(res.traces.keys())])
reflex.jit_small = jax.jit  # the training as it was compiled before: LLVM's optimisations on
out["network_optimised"] = digest(reflex.train_touch_network(TrainConfig()))
print("RESULT " + json.dumps(out))
"""


def _run(isa: str | None, config) -> subprocess.Popen:
    env = dict(os.environ)
    env["XLA_FLAGS"] = (env.get("XLA_FLAGS", "") + (f" --xla_cpu_max_isa={isa}" if isa else "")).strip()
    return subprocess.Popen([sys.executable, "-c", SCRIPT, str(config)], env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def _result(proc: subprocess.Popen) -> dict:
    stdout, stderr = proc.communicate(timeout=600)
    assert proc.returncode == 0, stderr[-2000:]
    return json.loads(next(line for line in stdout.splitlines() if line.startswith("RESULT "))[len("RESULT "):])


def test_the_trained_reflex_has_the_same_bits_for_avx512_and_avx2():
    """The small programs: the part that differed between the instruction sets."""
    native, avx2 = _run(None, "-"), _run("AVX2", "-")  # side by side: 2 cores
    a, b = _result(native), _result(avx2)
    assert a["network"] == b["network"]
    # the check can fail: with LLVM's optimisations the trained network differs
    assert a["network_optimised"] != b["network_optimised"]


@pytest.mark.slow
def test_a_sweep_has_the_same_bits_for_avx512_and_avx2(smoke):
    """The whole engine, rollouts included (each instruction set compiles every program)."""
    a, b = _result(_run(None, smoke)), _result(_run("AVX2", smoke))
    assert a["network"] == b["network"]
    assert a["trials"] == b["trials"] and a["traces"] == b["traces"]
