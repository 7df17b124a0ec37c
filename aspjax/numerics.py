"""Numerics the engine controls: reductions with a fixed summation order, and how XLA compiles.

XLA's CPU backend vectorises a ``sum`` (and a small ``dot``, which it rewrites into one)
differently for different batch sizes, so the same trial can round differently alone
and inside a batch; in a chaotic closed loop those last-bit differences grow into
different trajectories. Written as an explicit chain of additions, each trial's
arithmetic is the same whatever shares its batch (tests/test_sweep.py checks it).
Use these on the small axes of the per-step code.

:data:`COMPILER_OPTIONS` are the XLA options every rollout is compiled with (:func:`jit`),
:data:`SMALL_PROGRAM_OPTIONS` those of the engine's small programs (:func:`jit_small`:
training the touch reflex, trial params and keys, the association columns of trials.csv).

**Portable math** (docs/reproducibility.md): the same config gives the same bytes
on the project's AVX-512 (Intel Xeons, an AMD EPYC) and AVX2 (an AMD EPYC) processors.
Three things differed, the first two measured by compiling for each instruction set on
one AVX-512 machine, the third by capping oneDNN on one:

- the optimised machine code of the small programs (XLA always lets LLVM contract
  ``a * b + c`` into one FMA, and vectorises differently per instruction set), which
  changed the trained network's last bits: they are compiled unoptimised;
- the dynamic drive's rollout (38 of 450 paper_dynamic rows; the kinematic drive's
  rollouts agreed): XLA is capped at one instruction set for the whole process
  (:func:`configure_process`, ``--xla_cpu_max_isa``, which XLA reads once, when its CPU
  backend starts; passed per computation it is accepted and ignored). Since 2026-12-22
  the cap is AVX, without FMA (:data:`aspjax.processor.PORTABLE_ISA`): with FMA, a
  program holding a world as constants (aspjax.rollout.shared_params) rounded
  differently from one reading it as data; before, it was AVX2;
- the target weights w'' of dense sensitivity matrices (the tune's; 449 of its 2,700
  held-out trials): XLA hands that dot to oneDNN, which picks its kernel by the
  processor past XLA's cap, so oneDNN is capped at AVX2 (``ONEDNN_MAX_CPU_ISA``, set
  by :func:`configure_process` with XLA's cap).

``ASPJAX_NATIVE_MATH=1`` in the environment (or ``aspjax-sweep --native-math``) leaves
the instruction set to XLA: a faster or slower program per processor, and outputs that say
``math: native``.
"""

from __future__ import annotations

import jax
import jax.numpy as jnp

from aspjax.processor import PORTABLE_ISA, configure_process, math_line, math_mode  # noqa: F401 (the math mode's one place; imported from here too)

#: XLA options for the per-step rollouts (``jax.jit(..., compiler_options=...)``). XLA's
#: CPU backend hands small dots and reductions to YNNPACK by default; for this model's
#: batched 3x3 rotations and 16 x 25 ray tests those library calls cost more than XLA's
#: own loops (benchmarks/profile_step.py: ~20 % of an env-step), and switching them off
#: changes no result bit (docs/speed.md). Per computation, not in XLA_FLAGS,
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


def rollout_options(sharding) -> dict:
    """:data:`COMPILER_OPTIONS` for a rollout over ``sharding``'s mesh, with XLA's intra-op
    split (the ``cpu-parallel-task-assigner`` pass, which cuts a large kernel into tasks for
    the process's thread pool) off where the mesh has several devices: there each device
    already keeps a core busy, and the split's tasks only queue behind the other devices'
    kernels (docs/speed.md). On one device the split is what uses the other cores.
    The split does not change what an element computes, so the bits are the same."""
    if sharding.mesh.size > 1:
        return {**COMPILER_OPTIONS, "xla_disable_hlo_passes": "cpu-parallel-task-assigner"}
    return COMPILER_OPTIONS


def jit(fn, **jit_kwargs):
    """``jax.jit(fn, **jit_kwargs)`` with :data:`COMPILER_OPTIONS` (for the top-level rollouts)."""
    return jax.jit(fn, compiler_options=COMPILER_OPTIONS, **jit_kwargs)


def jit_small(fn, **jit_kwargs):
    """``jax.jit(fn, **jit_kwargs)`` with :data:`SMALL_PROGRAM_OPTIONS` (training, post-processing)."""
    return jax.jit(fn, compiler_options=SMALL_PROGRAM_OPTIONS, **jit_kwargs)


def provenance() -> str:
    """The processor and the math mode of this process, for a run's ``run.txt`` (not committed)."""
    from aspjax.processor import processor

    return f"made on {processor()}, {math_line()}"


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
