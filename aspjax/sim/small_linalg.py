"""Cholesky factorisations and solves of small matrices as unrolled arithmetic, for MJX on the CPU.

MJX factorises the robot's 3x3 mass matrix and its Newton solver's 3x3 Hessian with
``jax.scipy.linalg.cho_factor`` / ``cho_solve``. On the CPU each of these lowers to a LAPACK
custom call that XLA runs matrix by matrix over the batch: ~0.3 us per factorisation and
~0.45 us per triangular solve per trial (timed alone over 450 matrices; docs/speed.md),
six such calls per kinematic step (nine with the dynamic drive), about a quarter of
a whole env-step. Written out as scalar arithmetic (3 square roots and 3 divisions for n = 3),
the same factorisation fuses with the code around it and costs next to nothing.

:func:`unrolled_cholesky` is a context manager under which ``jax.scipy.linalg.cho_factor``
and ``cho_solve`` are these unrolled versions for matrices of up to
:data:`MAX_UNROLLED_SIZE` rows; :class:`aspjax.sim.Env` traces ``mjx.step`` inside it. It
changes the functions only while tracing is inside the context (restored on exit, also on
an error), serialises that tracing between threads, and hands every call it does not
handle (bigger or batched matrices) to JAX's own functions. Code traced meanwhile in
another thread may get the unrolled versions too; they equal LAPACK's results to float32
rounding (the same algorithm, a different order of the last additions;
tests/test_small_linalg.py).
"""

from __future__ import annotations

import contextlib
import threading

import jax
import jax.numpy as jnp
import jax.scipy.linalg

#: Largest matrix the unrolled code handles (its trace grows as n^3); bigger ones go to LAPACK.
MAX_UNROLLED_SIZE = 8

_LAPACK_CHO_FACTOR = jax.scipy.linalg.cho_factor
_LAPACK_CHO_SOLVE = jax.scipy.linalg.cho_solve
_SWAP_LOCK = threading.RLock()


def _handled(matrix: jax.Array) -> bool:
    return matrix.ndim == 2 and matrix.shape[0] == matrix.shape[1] <= MAX_UNROLLED_SIZE


def cholesky_lower(a: jax.Array) -> jax.Array:
    """Lower Cholesky factor ``L`` (``L @ L.T == (a + a.T) / 2``) of a small symmetric positive
    definite matrix, by the Cholesky-Banachiewicz recurrence written out entry by entry.
    Symmetrises its input first, as ``jax.lax.linalg.cholesky`` does; a matrix that is not
    positive definite gives NaN entries (LAPACK's path gives an all-NaN factor)."""
    n = a.shape[-1]
    a = (a + a.T) * 0.5
    zero = jnp.zeros((), a.dtype)
    low = [[None] * n for _ in range(n)]
    for j in range(n):
        low[j][j] = jnp.sqrt(a[j, j] - sum((low[j][k] * low[j][k] for k in range(j)), zero))
        for i in range(j + 1, n):
            low[i][j] = (a[i, j] - sum((low[i][k] * low[j][k] for k in range(j)), zero)) / low[j][j]
    return jnp.stack([jnp.stack([low[i][j] if j <= i else zero for j in range(n)]) for i in range(n)])


def cho_factor(a, lower: bool = False, overwrite_a: bool = False, check_finite: bool = True):
    """``jax.scipy.linalg.cho_factor`` for matrices of up to :data:`MAX_UNROLLED_SIZE` rows,
    unrolled; anything else goes to JAX's own. Returns ``(factor, lower)`` as JAX does (the
    other triangle zero)."""
    a = jnp.asarray(a)
    if not _handled(a):
        return _LAPACK_CHO_FACTOR(a, lower=lower, overwrite_a=overwrite_a, check_finite=check_finite)
    low = cholesky_lower(a)
    return (low if lower else low.T), lower


def cho_solve(c_and_lower, b, overwrite_b: bool = False, check_finite: bool = True):
    """``jax.scipy.linalg.cho_solve``: ``x`` with ``a @ x == b`` from ``cho_factor(a)``, by one
    forward and one backward substitution written out; ``b`` of shape (n,) or (n, k).
    Anything else goes to JAX's own."""
    factor, lower = c_and_lower
    factor, b = jnp.asarray(factor), jnp.asarray(b)
    if not (_handled(factor) and b.ndim in (1, 2) and b.shape[0] == factor.shape[0]):
        return _LAPACK_CHO_SOLVE(c_and_lower, b, overwrite_b=overwrite_b, check_finite=check_finite)
    low = factor if lower else factor.T
    n = factor.shape[0]
    zero = jnp.zeros_like(b[0])
    y = [None] * n
    for i in range(n):  # L y = b
        y[i] = (b[i] - sum((low[i, k] * y[k] for k in range(i)), zero)) / low[i, i]
    x = [None] * n
    for i in reversed(range(n)):  # L^T x = y
        x[i] = (y[i] - sum((low[k, i] * x[k] for k in range(i + 1, n)), zero)) / low[i, i]
    return jnp.stack(x)


@contextlib.contextmanager
def unrolled_cholesky():
    """Within this context, ``jax.scipy.linalg.cho_factor`` / ``cho_solve`` are :func:`cho_factor`
    / :func:`cho_solve` (trace the code that calls them, e.g. ``mjx.step``, inside it). Other
    threads entering the context wait; the originals are back on exit."""
    with _SWAP_LOCK:
        saved = jax.scipy.linalg.cho_factor, jax.scipy.linalg.cho_solve
        jax.scipy.linalg.cho_factor, jax.scipy.linalg.cho_solve = cho_factor, cho_solve
        try:
            yield
        finally:
            jax.scipy.linalg.cho_factor, jax.scipy.linalg.cho_solve = saved


__all__ = ["MAX_UNROLLED_SIZE", "cho_factor", "cho_solve", "cholesky_lower", "unrolled_cholesky"]
