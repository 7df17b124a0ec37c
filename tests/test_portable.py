"""Portable math (aspjax.numerics): a config gives the same bits whether this machine's
XLA may use AVX-512 or only the AVX2 of the project's other kind of processor.

XLA reads its instruction-set cap (``--xla_cpu_max_isa``) once per process, so each case
runs in its own process: the engine's portable mode (the cap at AVX2, set when aspjax.sim
is imported), the same with a user's ``XLA_FLAGS`` asking for AVX-512 (the engine's cap
must win), and ``ASPJAX_NATIVE_MATH=1``. The native case shows the difference the portable
mode removes: the touch reflex trained with LLVM's optimisations on (plain ``jax.jit``)
gets other last bits with AVX-512 than with AVX2.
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
from aspjax import numerics
from aspjax.train import TrainConfig, reflex

digest = lambda tree: hashlib.sha256(b"".join(np.asarray(x).tobytes() for x in jax.tree_util.tree_leaves(tree))).hexdigest()
out = {"network": digest(reflex.train_touch_network(TrainConfig())), "math": numerics.math_mode()}
if sys.argv[1] != "-":
    res = run(load_config(sys.argv[1]))
    out["trials"] = digest([res.metrics[k] for k in sorted(res.metrics)] + [res.failed_step])
    out["traces"] = digest([res.traces[k] for k in sorted(res.traces.keys())])
reflex.jit_small = jax.jit  # the training as it was compiled before: LLVM's optimisations on
out["network_optimised"] = digest(reflex.train_touch_network(TrainConfig()))
print("RESULT " + json.dumps(out))
"""


def _run(config, user_flags: str = "", native: bool = False) -> subprocess.Popen:
    env = dict(os.environ, XLA_FLAGS=user_flags, ASPJAX_NATIVE_MATH="1" if native else "")
    return subprocess.Popen([sys.executable, "-c", SCRIPT, str(config)], env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def _result(proc: subprocess.Popen) -> dict:
    stdout, stderr = proc.communicate(timeout=600)
    assert proc.returncode == 0, stderr[-2000:]
    return json.loads(next(line for line in stdout.splitlines() if line.startswith("RESULT "))[len("RESULT "):])


def test_the_trained_reflex_has_the_same_bits_whatever_the_instruction_set():
    """The small programs, and the cap against a user's XLA_FLAGS."""
    portable, asked_avx512 = _run("-"), _run("-", "--xla_cpu_max_isa=AVX512")  # side by side: 2 cores
    a, b = _result(portable), _result(asked_avx512)
    native = _result(_run("-", native=True))
    assert a["math"] == b["math"] == "portable" and native["math"] == "native"
    assert a["network"] == b["network"] == native["network"]  # unoptimised: the same code for AVX-512 and AVX2
    assert a["network_optimised"] == b["network_optimised"]  # the cap wins over the user's flag ...
    assert a["network_optimised"] != native["network_optimised"]  # ... and matters: the check can fail


@pytest.mark.slow
def test_a_dynamic_drive_sweep_has_the_same_bits_whatever_the_user_asks_for(write_config):
    """The whole engine, rollouts included (each process compiles every program)."""
    config = write_config(world={"arena": "corridor", "drive": "dynamic", "slip_noise": 0.1, "sonar_noise": 0.1})
    a, b = _result(_run(config)), _result(_run(config, "--xla_cpu_max_isa=AVX512"))
    assert a["network"] == b["network"]
    assert a["trials"] == b["trials"] and a["traces"] == b["traces"]
