"""Plasticity rules as plug-ins, in optax's style: a rule is a pair of pure functions,
``init(synapses) -> state`` and ``update(state, u, c, h, synapses) -> state``.

A rule's state is any pytree with a field ``w``: the (H, q) conditioned weights the
network reads next step (Eq. 1). ``synapses`` (:class:`Synapses`) is what a rule may read
of the trained network, fixed for a trial; ``u``, ``c``, ``h`` are the step's
unconditioned inputs, conditioned inputs and hidden activity. A rule's hyperparameters
are the arguments of the function that builds it (``asp(rate=0.1)``); they may be traced
arrays, so a caller that builds the rule inside its ``vmap`` gives every trial its own
(as ``optax.inject_hyperparams`` does for learning rates), and one compiled program serves
all of them. Nothing here calls ``jax.jit``: jit, vmap, scan and grad are the caller's.

The rules (equations and sources: docs/rules.md):

* :func:`asp`: artificial synaptic plasticity, Eq. 8 with the optional dissociation term;
* :func:`no_plasticity`: the conditioned weights stay at w' (the paper's AR 0);
* :func:`oracle`: the conditioned weights at w' + a (w'' - w') from the first step;
* :func:`hebbian`: Oja's rule between the CS and the hidden activity (no w'', no S);
* :func:`rescorla_wagner`: the CS learns to predict each hidden unit's US drive
  (Rescorla & Wagner 1972, the delta rule), normalised so that it never overshoots.

Each builder takes the engine's per-trial rate as its first argument (the sweep's
``rates``): what it means is the rule's own (:data:`RULES`).
"""

from __future__ import annotations

from typing import Any, Callable, NamedTuple

import jax
import jax.numpy as jnp

from aspjax.numerics import matvec
from aspjax.plasticity.asp import asp_update

Array = jax.Array


class Synapses(NamedTuple):
    """What a rule may read of the trained network; fixed during a trial.

    Shapes: H hidden units, p unconditioned inputs, q conditioned inputs."""

    w_us: Array  # (H, p) first-layer weights of the unconditioned inputs (trained)
    w_init: Array  # (H, q) w': the conditioned weights right after training
    w_target: Array  # (H, q) w'' of Eq. 5 (target_weights(w_us, S))
    sensitivity: Array  # (q, p) S of Eq. 5


class WeightState(NamedTuple):
    """The state of a rule that keeps nothing but the conditioned weights."""

    w: Array  # (H, q)


class PlasticityRule(NamedTuple):
    """``init(synapses) -> state``; ``update(state, u, c, h, synapses) -> state``. The
    state has a field ``w``, the (H, q) conditioned weights; ``u`` (p,), ``c`` (q,) and
    ``h`` (H,) are one step's US, CS and hidden activity (tanh of Eq. 1's net input)."""

    init: Callable[[Synapses], Any]
    update: Callable[..., Any]


def _start_at_w_init(synapses: Synapses) -> WeightState:
    return WeightState(jnp.asarray(synapses.w_init))


def _unchanged(state, u, c, h, synapses):
    return state


def asp(rate: Array | float, dissociation_rate: Array | float = 0.0) -> PlasticityRule:
    """Artificial synaptic plasticity (Eq. 8, i.e. Eqs. 2-4, 6, 7), as a rule:
    :func:`aspjax.plasticity.asp_update` with association rate alpha = ``rate`` and the
    CS-without-US term beta = ``dissociation_rate`` (0: Eq. 8 as published). Starts at w'."""

    def update(state, u, c, h, synapses: Synapses):
        return WeightState(asp_update(state.w, synapses.w_init, synapses.w_target, u, c, synapses.sensitivity, rate, dissociation_rate))

    return PlasticityRule(_start_at_w_init, update)


def no_plasticity(rate: Array | float = 0.0) -> PlasticityRule:
    """No plasticity: the conditioned weights stay at w' (``rate`` is ignored). The same
    network as ASP at AR 0 (Eq. 8 with alpha = 0 changes no weight)."""
    return PlasticityRule(_start_at_w_init, _unchanged)


def oracle(degree: Array | float = 1.0) -> PlasticityRule:
    """Association without a learning phase: the conditioned weights are
    ``w' + degree (w'' - w')`` from the first step and never change; ``degree`` 1 puts
    them at Eq. 5's w'', where ASP's association ends."""

    def init(synapses: Synapses) -> WeightState:
        w_init = jnp.asarray(synapses.w_init)
        return WeightState(w_init + jnp.asarray(degree) * (jnp.asarray(synapses.w_target) - w_init))

    return PlasticityRule(init, _unchanged)


def hebbian(learning_rate: Array | float) -> PlasticityRule:
    """Oja's rule (Oja 1982) between the CS and the hidden activity, each hidden unit i a
    neuron with the CS as its inputs:

    ``dw_ij = eta h_i (c_j - h_i w_ij)``

    Plain Hebbian growth ``h_i c_j`` with the decay ``h_i^2 w_ij`` that keeps the weights
    bounded; no w'', no sensitivity matrix. With eta, c in [0, 1] and h in [-1, 1] the
    weights stay bounded (``w <- (1 - eta h^2) w + eta h c``). Starts at w'."""

    def update(state, u, c, h, synapses: Synapses):
        h = jnp.asarray(h)[:, None]
        return WeightState(state.w + jnp.asarray(learning_rate) * h * (jnp.asarray(c)[None, :] - h * state.w))

    return PlasticityRule(_start_at_w_init, update)


def rescorla_wagner(learning_rate: Array | float) -> PlasticityRule:
    """The Rescorla-Wagner rule (Rescorla & Wagner 1972; as a network, the delta rule of
    Widrow & Hoff, Sutton & Barto 1981): the CS learns to predict each hidden unit's
    drive from the US, ``y_i = sum_k w_ik u_k``, from how often they co-occur, with no
    designer's sensitivity matrix and no w'':

    ``dw_ij = eta c_j (y_i - sum_l w_il c_l) / max(1, sum_l c_l^2)``

    The error is the US drive not yet predicted by the CS: it associates while the US
    comes with the CS and extinguishes while the CS comes alone. Dividing by the CS's power
    (normalised LMS) makes eta in [0, 1] shrink the error without overshooting it, as ASP's
    step never overshoots w''. Starts at w'."""

    def update(state, u, c, h, synapses: Synapses):
        c = jnp.asarray(c)
        error = matvec(synapses.w_us, u) - matvec(state.w, c)  # (H,)
        power = jnp.maximum(1.0, jnp.sum(c * c))
        return WeightState(state.w + (jnp.asarray(learning_rate) / power) * error[:, None] * c[None, :])

    return PlasticityRule(_start_at_w_init, update)


class RuleKind(NamedTuple):
    """A named rule the engine can build: ``build(rate, **parameters) -> PlasticityRule``,
    what the sweep's per-trial rate means for it, and its parameters' defaults and ranges."""

    build: Callable[..., PlasticityRule]
    rate_means: str  # the sweep's per-trial rate, in the rule's words
    parameters: dict[str, tuple[float, float, float]]  # name -> (default, low, high), closed ranges


#: The built-in rules by config name (``rule: {kind: ...}``); :func:`register_rule` adds one.
RULES: dict[str, RuleKind] = {
    "asp": RuleKind(asp, "association rate alpha (Eq. 2)", {"dissociation_rate": (0.0, 0.0, 1.0)}),
    "none": RuleKind(no_plasticity, "ignored", {}),
    "oracle": RuleKind(oracle, "degree a of the fixed association w' + a (w'' - w')", {}),
    "hebbian": RuleKind(hebbian, "learning rate eta of Oja's rule", {}),
    "rescorla_wagner": RuleKind(rescorla_wagner, "learning rate eta of the normalised delta rule", {}),
}
BUILT_IN_RULES = tuple(RULES)


def resolve_parameters(kind: str, given: dict | None = None) -> dict[str, float]:
    """Rule ``kind``'s parameters besides its rate: ``given`` over the kind's defaults
    (:attr:`RuleKind.parameters`). ValueError for an unknown kind or a parameter the kind
    does not have."""
    if kind not in RULES:
        raise ValueError(f"unknown plasticity rule {kind!r}; known: {', '.join(RULES)} (register_rule adds one)")
    defaults = {name: default for name, (default, _, _) in RULES[kind].parameters.items()}
    unknown = set(given or {}) - set(defaults)
    if unknown:
        raise ValueError(f"rule {kind!r} has no parameter(s) {sorted(unknown)}; its parameters: {sorted(defaults) or 'none'}")
    return {name: float(value) for name, value in {**defaults, **(given or {})}.items()}


def register_rule(kind: str, build: Callable[..., PlasticityRule], rate_means: str = "the rule's rate") -> None:
    """Make ``build(rate) -> PlasticityRule`` available to configs as ``rule: {kind: <kind>}``
    (other hyperparameters: bind them with ``functools.partial`` before registering).
    A built-in kind cannot be replaced; registering a kind of one's own again replaces it
    (a notebook cell run twice)."""
    if not isinstance(kind, str) or not kind.isidentifier():
        raise ValueError(f"a rule's kind is a Python identifier, got {kind!r}")
    if kind in BUILT_IN_RULES:
        raise ValueError(f"rule kind {kind!r} is built in; register yours under another name")
    if not callable(build):
        raise TypeError(f"build must be a function rate -> PlasticityRule, got {build!r}")
    RULES[kind] = RuleKind(build, rate_means, {})


def rule_code(kind: str) -> str:
    """What identifies a registered rule's code, for stored traces and checkpoints: empty
    for a built-in (the package's source identifies it); for one's own, a sha256 over the
    source (or, where there is none, the bytecode) of its builder and the values a
    ``functools.partial`` binds. Values the rule reads from global variables are not part
    of it."""
    import functools
    import hashlib
    import inspect
    import marshal

    if kind in BUILT_IN_RULES:
        return ""
    build, parts = RULES[kind].build, []
    while isinstance(build, functools.partial):
        parts.append(repr((build.args, sorted(build.keywords.items()))))
        build = build.func
    code = getattr(build, "__code__", None)
    try:
        parts.append(inspect.getsource(build))
    except (OSError, TypeError):
        parts.append(marshal.dumps(code).hex() if code is not None else repr(build))
    parts.append(f"{getattr(build, '__module__', '')}.{getattr(build, '__qualname__', '')}")
    return hashlib.sha256("\n".join(parts).encode()).hexdigest()
