"""The controller network of the paper's Fig. 1a: 21 inputs -> tanh hidden layer -> 2 linear outputs.

Inputs, all in [0, 1]: u1...u5 (bumpers, Table 1's rows) then c1...c16 (distance sensors
ds0...ds15, raw / 1024). Outputs: left and right wheel speeds in rad/s.
"""

from __future__ import annotations

from typing import NamedTuple

import jax
import jax.numpy as jnp

from aspjax.numerics import matvec
from aspjax.plasticity import net_bounds

N_TOUCH = 5
N_SONAR = 16
N_INPUTS = N_TOUCH + N_SONAR


class Params(NamedTuple):
    """Network parameters (a pytree). First layer ``w1`` is (H, n_inputs): Eq. 1's w_ij."""

    w1: jax.Array  # (H, n_in)
    b1: jax.Array  # (H,)
    w2: jax.Array  # (2, H)
    b2: jax.Array  # (2,)


def init_params(key: jax.Array, hidden: int, n_inputs: int = N_TOUCH, n_outputs: int = 2) -> Params:
    """Glorot-uniform weights, zero biases (deterministic from ``key``); ``n_outputs`` 2:
    the wheels (aspjax.paradigms' networks have one output, the response)."""
    k1, k2 = jax.random.split(key)
    lim1 = jnp.sqrt(6.0 / (n_inputs + hidden))
    lim2 = jnp.sqrt(6.0 / (hidden + n_outputs))
    return Params(
        w1=jax.random.uniform(k1, (hidden, n_inputs), minval=-lim1, maxval=lim1),
        b1=jnp.zeros(hidden),
        w2=jax.random.uniform(k2, (n_outputs, hidden), minval=-lim2, maxval=lim2),
        b2=jnp.zeros(n_outputs),
    )


def net_input(params: Params, x: jax.Array) -> jax.Array:
    """First-layer net input (Eq. 1): ``b_i + sum_j x_j w_ij``."""
    return matvec(params.w1, x) + params.b1


def hidden_activity(net: jax.Array) -> jax.Array:
    """The hidden layer's activity from its net input: tanh (MATLAB's tansig, FACTS)."""
    return jnp.tanh(net)


def output(params: Params, hidden: jax.Array) -> jax.Array:
    """The linear outputs (wheel speeds, rad/s) from the hidden activity."""
    return matvec(params.w2, hidden) + params.b2


def readout(params: Params, net: jax.Array) -> jax.Array:
    """Hidden tanh layer and linear outputs from the net input."""
    return output(params, hidden_activity(net))


def apply(params: Params, x: jax.Array) -> jax.Array:
    """Wheel speeds (2,) in rad/s for inputs ``x`` (n_in,)."""
    return readout(params, net_input(params, x))


def trained_bounds(params: Params) -> tuple[jax.Array, jax.Array]:
    """Eq. 9 bounds of a network as it is right after training (inputs in [0, 1])."""
    return net_bounds(params.w1, params.b1, 0.0, 1.0)


def pad_hidden(params: Params, hidden: int) -> Params:
    """``params`` with zero hidden units appended up to ``hidden``: each adds an exact zero to
    the outputs (zero first-layer row and bias, zero output column), and ASP keeps its
    conditioned weights at zero (their w'' is zero, Eq. 5), so the network computes the same."""
    extra = hidden - params.w1.shape[0]
    if extra < 0:
        raise ValueError(f"cannot pad a network of {params.w1.shape[0]} hidden units to {hidden}")
    pad = lambda x, axis: jnp.concatenate([x, jnp.zeros(x.shape[:axis] + (extra,) + x.shape[axis + 1:], x.dtype)], axis=axis)
    return Params(w1=pad(params.w1, 0), b1=pad(params.b1, 0), w2=pad(params.w2, 1), b2=params.b2) if extra else params


def extend_inputs(params: Params, n_new: int = N_SONAR) -> Params:
    """Append ``n_new`` inputs with zero first-layer weights (the authors' w' = 0)."""
    hidden = params.w1.shape[0]
    return params._replace(w1=jnp.concatenate([params.w1, jnp.zeros((hidden, n_new), params.w1.dtype)], axis=1))
