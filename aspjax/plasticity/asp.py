"""Artificial synaptic plasticity (ASP), Section 3 of Rizzi et al.

Pure functions on arrays: no ``jax.jit`` inside, no global state, no Python
branching on array values. Callers jit, vmap, scan and differentiate them.

Shapes (unbatched; add leading axes with ``jax.vmap``):
    H  hidden units (second-layer neurons i)
    p  unconditioned inputs u_k (AUS)
    q  conditioned inputs c_j (ACS)
"""

from __future__ import annotations

import jax
import jax.numpy as jnp

from aspjax.numerics import matvec
from aspjax.plasticity.checks import check_arguments

Array = jax.Array


def target_weights(w_us: Array, sensitivity: Array) -> Array:
    """Desired conditioned weights w'' (Eq. 5): ``w''_ij = sum_k s_jk w_ik``.

    Args:
      w_us: (H, p) first-layer weights of the unconditioned inputs.
      sensitivity: (q, p) sensitivity matrix S, row j = c_j, column k = u_k.

    Returns:
      (H, q) target weights w''.
    """
    return jnp.asarray(w_us) @ jnp.asarray(sensitivity).T


def normalized_sensitivity(sensitivity: Array) -> Array:
    """Row-normalised sensitivity s'_jk = s_jk / sum_k s_jk (below Eq. 6).

    A row of zeros (c6 and c11 in Table 1) stays zero instead of becoming NaN.
    """
    s = jnp.asarray(sensitivity)
    row_sum = s.sum(axis=-1, keepdims=True)
    safe = jnp.where(row_sum > 0, row_sum, 1.0)
    return jnp.where(row_sum > 0, s / safe, 0.0)


def association_drive(u: Array, sensitivity: Array) -> Array:
    """The sensitivity-weighted mean touch ``sum_k s'_jk u_k`` of Eqs. 6-8, shape (q,).

    Summed in a fixed order over k (aspjax.numerics), so a trial's result does not depend
    on the batch it is vmapped in.
    """
    return matvec(normalized_sensitivity(sensitivity), u)


def asp_update(
    w: Array,
    w_init: Array,
    w_target: Array,
    u: Array,
    c: Array,
    sensitivity: Array,
    rate: Array | float,
    dissociation_rate: Array | float = 0.0,
) -> Array:
    """One ASP step on the conditioned weights (Eq. 8, i.e. Eqs. 2-4, 6, 7).

    ``dw_ij = alpha_j [c_j (w''_ij - w_ij) - (w_ij - w'_ij)(1 - c_j)] sum_k s'_jk u_k``

    Association (Eqs. 3, 6) pulls w toward w'' while c_j and the touches it is
    sensitive to are both high; dissociation (Eqs. 4, 7) pulls it back toward
    w' while those touches are high and c_j is low. With alpha, u, c in [0, 1]
    the step never overshoots, so w stays between w' and w''.

    ``dissociation_rate`` (beta, default 0) adds the term Section 3 describes and leaves
    out ("the higher the ACS and the smaller the AUS, the higher the dissociation"):

    ``dw_ij -= beta_j c_j (1 - sum_k s'_jk u_k) (w_ij - w'_ij)``

    a CS presented without its US decays toward w' (docs/modelling.md). With beta = 0 the
    result is Eq. 8 bit for bit; with beta in [0, 1] w still stays in [w', w''].

    Args:
      w: (H, q) current conditioned weights w_ij(t).
      w_init: (H, q) initial conditioned weights w' (0 in the paper's robot).
      w_target: (H, q) target weights w'' from :func:`target_weights` (Eq. 5).
      u: (p,) unconditioned inputs in [0, 1].
      c: (q,) conditioned inputs in [0, 1].
      sensitivity: (q, p) sensitivity matrix S.
      rate: association rate alpha (Eq. 2), bounded in [0, 2] (above 1 a step overshoots w''); a scalar or (q,).
      dissociation_rate: beta in [0, 1] for the CS-without-US term; a scalar or (q,).

    Returns:
      (H, q) updated weights w(t + 1) = w(t) + dw(t).

    Raises:
      ValueError: an argument of another shape or a non-real dtype (checked when traced).
    """
    check_arguments("asp_update", [("w", w, [("H", "q")], "float"), ("w_init", w_init, [("H", "q")], "float"),
                                   ("w_target", w_target, [("H", "q")], "float"), ("u", u, [("p",)], "real"), ("c", c, [("q",)], "real"),
                                   ("sensitivity", sensitivity, [("q", "p")], "real"), ("rate", rate, [(), ("q",)], "real"),
                                   ("dissociation_rate", dissociation_rate, [(), ("q",)], "real")])
    c = jnp.asarray(c)
    drive = association_drive(u, sensitivity)  # (q,)
    delta = c * (w_target - w) - (w - w_init) * (1.0 - c)  # (H, q), columns j
    new = w + jnp.asarray(rate) * drive * delta
    unpaired = jnp.asarray(dissociation_rate) * c * (1.0 - drive)  # (q,)
    return new - unpaired * (w - w_init)


def net_bounds(
    w_init: Array, b: Array, x_min: Array | float = 0.0, x_max: Array | float = 1.0
) -> tuple[Array, Array]:
    """Net-input bounds of Eq. 9 from the weights right after training.

    ``lo_i = b_i + sum_j min(x_min_j w'_ij, x_max_j w'_ij)``, ``hi_i`` likewise
    with max, over every first-layer input j (unconditioned and conditioned).

    Args:
      w_init: (H, n) all first-layer weights as they were right after training.
      b: (H,) first-layer biases.
      x_min, x_max: lowest and highest value of each input, scalars or (n,).

    Returns:
      ``(lo, hi)``, each (H,).
    """
    w_init = jnp.asarray(w_init)
    low_term = jnp.asarray(x_min) * w_init
    high_term = jnp.asarray(x_max) * w_init
    b = jnp.asarray(b)
    lo = b + jnp.minimum(low_term, high_term).sum(axis=-1)
    hi = b + jnp.maximum(low_term, high_term).sum(axis=-1)
    return lo, hi


def clamp_net(net: Array, lo: Array, hi: Array) -> Array:
    """Restrict the net input to the trained range (Eq. 9).

    The paper writes strict inequalities; we clip to the closed interval
    ``[lo, hi]``, which the trained network itself can reach.
    """
    return jnp.clip(net, lo, hi)
