"""Reductions with a fixed summation order.

XLA's CPU backend vectorises a ``sum`` (and a small ``dot``, which it rewrites into one)
differently for different batch sizes, so the same trial can round differently alone
and inside a batch; in a chaotic closed loop those last-bit differences grow into
different trajectories. Written as an explicit chain of additions, each trial's
arithmetic is the same whatever shares its batch (tests/test_sweep.py checks it).
Use these on the small axes of the per-step code.
"""

from __future__ import annotations

import jax
import jax.numpy as jnp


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
