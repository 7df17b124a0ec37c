"""The plug-in rule interface (:class:`Synapses`, :class:`WeightState`,
:class:`PlasticityRule`) and the shape checks its functions make when traced."""

from __future__ import annotations

from typing import Any, Callable, NamedTuple

import jax

from aspjax.plasticity.checks import check_arguments

Array = jax.Array


class Synapses(NamedTuple):
    """What a rule may read of the trained network, fixed during a trial (H hidden units, p US, q CS)."""

    w_us: Array  # (H, p) first-layer weights of the unconditioned inputs (trained)
    w_init: Array  # (H, q) w': the conditioned weights right after training
    w_target: Array  # (H, q) w'' of Eq. 5 (target_weights(w_us, S))
    sensitivity: Array  # (q, p) S of Eq. 5


class WeightState(NamedTuple):
    """The state of a rule that keeps nothing but the conditioned weights."""

    w: Array  # (H, q)


class _Rule(NamedTuple):
    init: Callable[[Synapses], Any]
    update: Callable[..., Any]


class PlasticityRule(_Rule):
    """``init(synapses) -> state``; ``update(state, u, c, h, synapses) -> state``. The
    state has a field ``w``, the (H, q) conditioned weights; ``u`` (p,), ``c`` (q,) and
    ``h`` (H,) are one step's US, CS and hidden activity (tanh of Eq. 1's net input). Both
    check their arguments' shapes when traced (:func:`checked_synapses`): one ValueError."""

    def __new__(cls, init: Callable[[Synapses], Any], update: Callable[..., Any]):
        if getattr(init, "_checked", False):
            return super().__new__(cls, init, update)

        def checked_init(synapses: Synapses):
            checked_synapses("init", synapses)
            return init(synapses)

        def checked_update(state, u, c, h, synapses: Synapses):
            sizes = checked_synapses("update", synapses)
            check_arguments("update", [("state.w", state.w, [("H", "q")], "float"), ("u", u, [("p",)], "real"), ("c", c, [("q",)], "real"),
                                       ("h", h, [("H",)], "real")], sizes)
            return update(state, u, c, h, synapses)

        checked_init._checked = True
        return super().__new__(cls, checked_init, checked_update)


def checked_synapses(where: str, synapses: Synapses) -> dict:
    """The sizes H, p, q of ``synapses``, its four arrays checked against each other."""
    return check_arguments(where, [("synapses.w_us", synapses.w_us, [("H", "p")], "float"), ("synapses.w_init", synapses.w_init, [("H", "q")], "float"),
                                   ("synapses.w_target", synapses.w_target, [("H", "q")], "float"),
                                   ("synapses.sensitivity", synapses.sensitivity, [("q", "p")], "real")])


