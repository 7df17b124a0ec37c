"""Portable math (aspjax.processor, aspjax.numerics): a config gives the same bits on every
processor the project runs on, whatever instruction set this machine's XLA could use.

XLA reads its instruction-set cap (``--xla_cpu_max_isa``) once per process, so each case
runs in its own process: the engine's portable mode (the cap at AVX, no FMA, set when
aspjax.sim is imported), the same with a user's ``XLA_FLAGS`` asking for AVX-512 (the
engine's cap must win), and ``ASPJAX_NATIVE_MATH=1``. Every check runs on whatever
processor runs the suite, never skipped: the portable reflex is the committed digest here
as on every other processor, and the native one, trained with LLVM's optimisations on and
FMA (which every processor of the project has), differs from it, so the check can fail.
"""

import json
import os
import subprocess
import sys

import pytest

#: sha256 of the touch reflex trained by TrainConfig() in portable math (its leaves' bytes):
#: the same on every processor (AMD EPYC family 25 model 1, AVX2, 2026-12-23).
PORTABLE_REFLEX_SHA256 = "6af9c71cfe61e49e20372c5556e34c72aa84c72f7dbf0dc9ceb3a3dd03a0597a"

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
    """The small programs, and the cap against a user's XLA_FLAGS, on this processor."""
    portable, asked_avx512 = _run("-"), _run("-", "--xla_cpu_max_isa=AVX512")  # side by side: 2 cores
    a, b = _result(portable), _result(asked_avx512)
    native = _result(_run("-", native=True))
    assert a["math"] == b["math"] == "portable" and native["math"] == "native"
    assert a["network"] == b["network"] == PORTABLE_REFLEX_SHA256, (a["network"], b["network"])  # every processor's bits
    assert a["network_optimised"] == b["network_optimised"]  # the cap wins over the user's flag, optimised too ...
    assert a["network_optimised"] != native["network_optimised"]  # ... and matters: the check can fail


@pytest.mark.slow
def test_a_dynamic_drive_sweep_has_the_same_bits_whatever_the_user_asks_for(write_config):
    """The whole engine, rollouts included (each process compiles every program)."""
    config = write_config(world={"arena": "corridor", "drive": "dynamic", "slip_noise": 0.1, "sonar_noise": 0.1})
    a, b = _result(_run(config)), _result(_run(config, "--xla_cpu_max_isa=AVX512"))
    assert a["network"] == b["network"]
    assert a["trials"] == b["trials"] and a["traces"] == b["traces"]
