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
  (Rescorla & Wagner 1972, the delta rule), normalised so that it never overshoots;
* :func:`ico`: input-correlation learning (Porr & Woergoetter 2006), the touch-gated
  differential Hebbian rule of robot obstacle-avoidance conditioning;
* :func:`three_factor`: a Hebbian rule modulated by the unconditioned drive (a
  three-factor rule), with hard bounds;
* the ablations of ASP (docs/rules.md): :func:`rescorla_wagner_touch` (the delta rule
  learning only while a bumper is pressed), :func:`rescorla_wagner_s` (... only from the
  touches S makes a CS sensitive to) and :func:`asp_touch_target` (Eq. 8 with the touch of
  the moment as its target instead of Eq. 5's w'').

Each builder takes the engine's per-trial rate (the sweep's ``rates``) first: what it means, and where it is admissible, is the rule's own (:data:`RULES`).
"""

from __future__ import annotations

from typing import Callable, NamedTuple

import jax
import jax.numpy as jnp

from aspjax.numerics import matvec, ordered_sum
from aspjax.plasticity.asp import association_drive, asp_update
from aspjax.plasticity.interface import PlasticityRule, Synapses, WeightState

Array = jax.Array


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

    Plain Hebbian growth ``h_i c_j`` with the decay ``h_i^2 w_ij``; no w'', no sensitivity
    matrix. h is tanh of the unit's whole net input, bias included, so the unit's tonic
    activity drives the rule too, touch or not. With eta, c in [0, 1] and h in [-1, 1],
    ``w <- (1 - eta h^2) w + eta h c`` moves w toward c / h without passing it: w stays
    between its start and the largest c / h met, which a weakly active unit makes large
    (w -> 10 for a constant h = 0.1, c = 1): no bound independent of h. Starts at w'."""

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
        return _delta_rule(state, u, c, synapses, learning_rate, None)

    return PlasticityRule(_start_at_w_init, update)


def _delta_rule(state, u, c, synapses: Synapses, learning_rate, gate):
    """The normalised delta rule's step, each CS's learning scaled by ``gate`` (q,) in
    [0, 1] (``None``: the plain rule, no scaling)."""
    c = jnp.asarray(c)
    error = matvec(synapses.w_us, u) - matvec(state.w, c)  # (H,)
    # a fixed order: XLA vectorises a plain sum differently in each program, so two programs
    # of the same inputs (a paradigm's groups) would round it otherwise (docs/paradigms.md)
    power = jnp.maximum(1.0, ordered_sum(c * c))
    return WeightState(state.w + (jnp.asarray(learning_rate) / power) * error[:, None] * (c if gate is None else gate * c)[None, :])


def rescorla_wagner_touch(learning_rate: Array | float) -> PlasticityRule:
    """An ablation of ASP: :func:`rescorla_wagner` that learns only while a bumper is
    pressed (ASP's touch gating, without its S mask or w''):

    ``dw_ij = eta [max_k u_k > 0] c_j (y_i - sum_l w_il c_l) / max(1, sum_l c_l^2)``

    Starts at w'."""

    def update(state, u, c, h, synapses: Synapses):
        touched = (jnp.max(jnp.asarray(u)) > 0).astype(jnp.asarray(c).dtype)
        return _delta_rule(state, u, c, synapses, learning_rate, touched)

    return PlasticityRule(_start_at_w_init, update)


def rescorla_wagner_s(learning_rate: Array | float) -> PlasticityRule:
    """An ablation of ASP: :func:`rescorla_wagner` whose CS j learns only from the touches
    S makes it sensitive to, weighted as ASP weights them (Eq. 8's ``sum_k s'_jk u_k``;
    ASP's touch gating and S mask, without its w''):

    ``dw_ij = eta (sum_k s'_jk u_k) c_j (y_i - sum_l w_il c_l) / max(1, sum_l c_l^2)``

    Starts at w'."""

    def update(state, u, c, h, synapses: Synapses):
        return _delta_rule(state, u, c, synapses, learning_rate, association_drive(u, synapses.sensitivity))

    return PlasticityRule(_start_at_w_init, update)


def asp_touch_target(rate: Array | float) -> PlasticityRule:
    """An ablation of ASP: Eq. 8 with the designer's target w'' (Eq. 5) replaced by the
    touch of the moment, each hidden unit's US drive ``y_i = sum_k w_ik u_k`` (touch
    gating and the S mask kept, the designed target removed):

    ``dw_ij = alpha [c_j (y_i - w_ij) - (w_ij - w'_ij)(1 - c_j)] sum_k s'_jk u_k``

    With alpha, u, c in [0, 1] each step moves w_ij toward y_i or w'_ij without passing
    them. Starts at w'."""

    def update(state, u, c, h, synapses: Synapses):
        c = jnp.asarray(c)
        drive = association_drive(u, synapses.sensitivity)  # (q,)
        target = matvec(synapses.w_us, u)[:, None]  # (H, 1)
        delta = c * (target - state.w) - (state.w - synapses.w_init) * (1.0 - c)
        return WeightState(state.w + jnp.asarray(rate) * drive * delta)

    return PlasticityRule(_start_at_w_init, update)


class IcoState(NamedTuple):
    """ICO learning's state: the conditioned weights and the last step's touches (for their rise)."""

    w: Array  # (H, q)
    touch: Array  # (p,) u(t - 1)


def ico(rate: Array | float) -> PlasticityRule:
    """Input-correlation (ICO) learning (B. Porr and F. Woergoetter, Neural Computation 18:
    1380-1412, 2006), the differential Hebbian rule of robot obstacle-avoidance
    conditioning: a CS weight grows with the CS times the rise of the reflex input, so a
    distance reading that comes just before a bump takes over the bump's drive of each
    hidden unit:

    ``dw_ij = mu c_j sum_k w_ik max(0, u_k(t) - u_k(t - 1))``

    Porr and Woergoetter's rule is ``drho_j/dt = mu u_j du_0/dt``; the reflex input here
    is the unit's US drive and only its rise counts (our choice, docs/rules.md: the bumpers
    are binary and unfiltered, so the signed derivative would take back at each release
    what the onset gave). No decay: learning stops when the bumps stop. Starts at w'."""

    def init(synapses: Synapses) -> IcoState:
        w_init = jnp.asarray(synapses.w_init)
        return IcoState(w=w_init, touch=jnp.zeros(jnp.shape(synapses.w_us)[1], w_init.dtype))

    def update(state: IcoState, u, c, h, synapses: Synapses) -> IcoState:
        u = jnp.asarray(u)
        rise = matvec(synapses.w_us, jnp.maximum(u - state.touch, 0.0))  # (H,) the reflex's new drive
        return IcoState(w=state.w + jnp.asarray(rate) * rise[:, None] * jnp.asarray(c)[None, :], touch=u)

    return PlasticityRule(init, update)


def three_factor(learning_rate: Array | float) -> PlasticityRule:
    """A three-factor (neuromodulated) Hebbian rule (N. Fremaux and W. Gerstner, Frontiers
    in Neural Circuits 9: 85, 2016): presynaptic activity, the CS, times each hidden unit's
    US drive, which is zero without touch (the modulating factor), with hard bounds as in
    E. M. Izhikevich's dopamine-modulated rule (Cerebral Cortex 17: 2443-2452, 2007):

    ``w_ij <- w'_ij + clip(w_ij - w'_ij + eta y_i c_j, -b_i, b_i)``, ``y_i = sum_k w_ik u_k``,
    ``b_i = max_k |w_ik|``

    The bound (our choice, docs/rules.md) lets a sonar at full reading add to a unit's
    drive at most what its strongest bumper gives, the scale of ASP's w'' (Table 1's rows
    sum to at most 1); around w', so that rate 0 is the trained network. Starts at w'."""

    def update(state, u, c, h, synapses: Synapses):
        w_us, w_init = jnp.asarray(synapses.w_us), jnp.asarray(synapses.w_init)
        drive = matvec(w_us, u)  # (H,)
        bound = jnp.max(jnp.abs(w_us), axis=1, keepdims=True)  # (H, 1)
        learned = state.w - w_init + jnp.asarray(learning_rate) * drive[:, None] * jnp.asarray(c)[None, :]
        return WeightState(w_init + jnp.clip(learned, -bound, bound))

    return PlasticityRule(_start_at_w_init, update)


class RuleKind(NamedTuple):
    """A named rule the engine can build: ``build(rate, **parameters) -> PlasticityRule``,
    what its rate means, its parameters' (default, low, high), and its admissible rates
    [0, ``max_rate``] (docs/rules.md: where its equations stay bounded, or the range searched;
    a rate inside it that diverges is reported by the calibration, not refused)."""

    build: Callable[..., PlasticityRule]
    rate_means: str  # the sweep's per-trial rate, in the rule's words
    parameters: dict[str, tuple[float, float, float]]
    max_rate: float = 1.0
    max_rate_reason: str = "a rule of one's own: rates in [0, 1] unless registered with its own range"


#: Where ``w <- w + rate g (target - w)``, gain g in [0, 1], stays bounded (|1 - rate g| <= 1;
#: above 1 a step overshoots): Eq. 8, the normalised delta rules (normalised LMS), Oja's rule.
STEP_BOUND = 2.0
_STEP_REASON = "|1 - rate x gain| <= 1 for a gain in [0, 1]: above 2 a step diverges"
SEARCH_BOUND = 100.0  # the range searched where the rate bounds nothing (ICO, the clipped three-factor rule)


#: The built-in rules by config name (``rule: {kind: ...}``); :func:`register_rule` adds one.
RULES: dict[str, RuleKind] = {
    "asp": RuleKind(asp, "association rate alpha (Eq. 2)", {"dissociation_rate": (0.0, 0.0, 1.0)}, STEP_BOUND, _STEP_REASON),
    "none": RuleKind(no_plasticity, "ignored", {}, 1.0, "the rate is ignored"),
    "oracle": RuleKind(oracle, "degree a of the fixed association w' + a (w'' - w')", {}, 1.0, "a degree: 1 is Eq. 5's w''"),
    "hebbian": RuleKind(hebbian, "learning rate eta of Oja's rule (h: the unit's whole activity, bias included)", {}, STEP_BOUND, _STEP_REASON),
    "rescorla_wagner": RuleKind(rescorla_wagner, "learning rate eta of the normalised delta rule", {}, STEP_BOUND, _STEP_REASON),
    "ico": RuleKind(ico, "learning rate mu of ICO learning", {}, SEARCH_BOUND, "no decay bounds the weights at any rate: the range searched"),
    "three_factor": RuleKind(three_factor, "learning rate eta of the touch-modulated Hebbian rule", {}, SEARCH_BOUND,
                             "the clip bounds the weights at any rate: the range searched"),
    "rescorla_wagner_touch": RuleKind(rescorla_wagner_touch, "learning rate eta of the touch-gated delta rule", {}, STEP_BOUND, _STEP_REASON),
    "rescorla_wagner_s": RuleKind(rescorla_wagner_s, "learning rate eta of the S-masked delta rule", {}, STEP_BOUND, _STEP_REASON),
    "asp_touch_target": RuleKind(asp_touch_target, "association rate alpha of Eq. 8 with the touch as target", {}, STEP_BOUND, _STEP_REASON),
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


def register_rule(kind: str, build: Callable[..., PlasticityRule], rate_means: str = "the rule's rate", max_rate: float = 1.0) -> None:
    """Make ``build(rate) -> PlasticityRule`` available to configs as ``rule: {kind: <kind>}``
    (other hyperparameters: bind them with ``functools.partial``), rates admissible in [0,
    ``max_rate``]. A built-in kind cannot be replaced; one's own again replaces it."""
    if not isinstance(kind, str) or not kind.isidentifier():
        raise ValueError(f"a rule's kind is a Python identifier, got {kind!r}")
    if kind in BUILT_IN_RULES:
        raise ValueError(f"rule kind {kind!r} is built in; register yours under another name")
    if not callable(build):
        raise TypeError(f"build must be a function rate -> PlasticityRule, got {build!r}")
    if not (isinstance(max_rate, (int, float)) and 0 < max_rate < float("inf")):
        raise ValueError(f"max_rate must be a positive finite number, got {max_rate!r}")
    RULES[kind] = RuleKind(build, rate_means, {}, float(max_rate), "registered with this range")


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
