"""Reductions with a fixed summation order.

XLA's CPU backend vectorises a ``sum`` (and a small ``dot``, which it rewrites into one)
differently for different batch sizes, so the same trial can round differently alone
and inside a batch; in a chaotic closed loop those last-bit differences grow into
different trajectories. Written as an explicit chain of additions, each trial's
arithmetic is the same whatever shares its batch (tests/test_sweep.py checks it).
Use these on the small axes of the per-step code.

:data:`COMPILER_OPTIONS` are the XLA options every rollout is compiled with (:func:`jit`),
:data:`SMALL_PROGRAM_OPTIONS` those of the engine's small programs (:func:`jit_small`:
training the touch reflex, the association columns of trials.csv). Together they make a
config give the same bytes on AVX-512 and AVX2 processors (docs/metrics.md,
Reproducibility): a small program compiled with LLVM's optimizations gets different
machine code from the same IR on the two instruction sets (XLA always lets LLVM contract
``a * b + c`` into one FMA, and the vectorised code differs), which changed the trained
network's last bits; unoptimised, the two agree, and these programs are too small for
the optimisations to matter. The rollouts are elementwise over the trial batch with
ordered sums on the small axes (below), and compiled for AVX-512 or for AVX2 they give
the same trials bit for bit.
"""

from __future__ import annotations

import jax
import jax.numpy as jnp

#: XLA options for the per-step rollouts (``jax.jit(..., compiler_options=...)``). XLA's
#: CPU backend hands small dots and reductions to YNNPACK by default; for this model's
#: batched 3x3 rotations and 16 x 25 ray tests those library calls cost more than XLA's
#: own loops (benchmarks/profile_step.py: ~20 % of an env-step), and switching them off
#: changes no result bit (docs/metrics.md, Speed). Per computation, not in XLA_FLAGS,
#: so the engine compiles the same way whatever the user's environment or importing code.
#: Fast math is pinned off so that a user's ``XLA_FLAGS`` (which per-computation options
#: override) cannot change a result.
COMPILER_OPTIONS = {"xla_cpu_experimental_ynn_fusion_type": "", "xla_cpu_enable_fast_math": False, "xla_cpu_enable_fast_min_max": False}

#: :data:`COMPILER_OPTIONS`, and LLVM's optimisations off (``xla_backend_optimization_level``
#: 0: no vectoriser, no FMA contraction by the instruction selector), for the small
#: programs whose optimised code rounds differently on AVX-512 and on AVX2 (measured on
#: the reflex training: module docstring). Costs nothing measurable: training compiles
#: faster (1.0-1.3 s against 1.6-3.8 s) and runs its 4,000 steps in well under a second.
SMALL_PROGRAM_OPTIONS = {**COMPILER_OPTIONS, "xla_backend_optimization_level": 0}

#: What the outputs record as the numerics a run was made with (resolved.yaml, summary.md).
MATH_MODE = "portable"


def jit(fn, **jit_kwargs):
    """``jax.jit(fn, **jit_kwargs)`` with :data:`COMPILER_OPTIONS` (for the top-level rollouts)."""
    return jax.jit(fn, compiler_options=COMPILER_OPTIONS, **jit_kwargs)


def jit_small(fn, **jit_kwargs):
    """``jax.jit(fn, **jit_kwargs)`` with :data:`SMALL_PROGRAM_OPTIONS` (training, post-processing)."""
    return jax.jit(fn, compiler_options=SMALL_PROGRAM_OPTIONS, **jit_kwargs)


def processor() -> str:
    """This machine's processor, as the outputs record it: model name and vector
    instruction set, e.g. ``Intel(R) Xeon(R) Processor (AVX-512)``."""
    import pathlib
    import platform

    model, flags = platform.processor() or platform.machine(), set()
    try:
        for line in pathlib.Path("/proc/cpuinfo").read_text().splitlines():
            key, _, value = line.partition(":")
            if key.strip() == "model name" and model in ("", platform.processor(), platform.machine()):
                model = value.strip()
            elif key.strip() == "flags" and not flags:
                flags = set(value.split())
    except OSError:
        pass
    isa = "AVX-512" if "avx512f" in flags else "AVX2" if "avx2" in flags else platform.machine()
    return f"{model} ({isa})"


def provenance() -> str:
    """One line for the outputs: the processor and the math mode a run was made with."""
    return f"made on {processor()}, math: {MATH_MODE} (aspjax.numerics)"


def ordered_sum(x: jax.Array, axis: int = -1) -> jax.Array:
    """``x.sum(axis)`` as ``((x0 + x1) + x2) + ...`` (for small, static axis lengths)."""
    x = jnp.moveaxis(jnp.asarray(x), axis, 0)
    total = x[0]
    for i in range(1, x.shape[0]):
        total = total + x[i]
    return total


def matvec(w: jax.Array, x: jax.Array) -> jax.Array:
    """``w @ x`` for w (m, n), x (n,) with a fixed order over n."""
    w, x = jnp.asarray(w), jnp.asarray(x)
    total = w[:, 0] * x[0]
    for j in range(1, w.shape[1]):
        total = total + w[:, j] * x[j]
    return total
