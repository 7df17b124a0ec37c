"""Reductions with a fixed summation order.

XLA's CPU backend vectorises a ``sum`` (and a small ``dot``, which it rewrites into one)
differently for different batch sizes, so the same trial can round differently alone
and inside a batch; in a chaotic closed loop those last-bit differences grow into
different trajectories. Written as an explicit chain of additions, each trial's
arithmetic is the same whatever shares its batch (tests/test_sweep.py checks it).
Use these on the small axes of the per-step code.

:data:`COMPILER_OPTIONS` are the XLA options every rollout is compiled with.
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
COMPILER_OPTIONS = {"xla_cpu_experimental_ynn_fusion_type": ""}


def jit(fn, **jit_kwargs):
    """``jax.jit(fn, **jit_kwargs)`` with :data:`COMPILER_OPTIONS` (for the top-level rollouts)."""
    return jax.jit(fn, compiler_options=COMPILER_OPTIONS, **jit_kwargs)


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
