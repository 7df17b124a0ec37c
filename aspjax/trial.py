"""One conditioning trial as pure functions: sense -> network (Eq. 9 clamp) -> wheels ->
physics -> plasticity rule (ASP: Eq. 8), every control step, returning one :class:`StepRecord`.

``make_trial`` binds the static parts (world, trained network, sensitivity, the kind of
plasticity rule: :data:`aspjax.plasticity.RULES`); the returned ``init`` and ``step`` take
the per-trial values (start pose, the rule's rate, key, and :class:`TrialParams`: world,
network, the rule's parameters) as arguments, so a sweep is ``jit(vmap(scan(step)))``.
What is measured is added up outside the step, by ``Trial.accumulate``
(:func:`aspjax.metrics.accumulate`) from the step's record. Each step's randomness is
``fold_in(trial_key, step)``: a trial's result depends only on its own key, never on what
shares its batch, and a resumed run draws the same numbers. Batches of trials, one trial
alone included, run through the one program factory, :mod:`aspjax.rollout`.
"""

from __future__ import annotations

import dataclasses
import functools
from typing import Callable, NamedTuple

import jax
import jax.numpy as jnp

from aspjax.metrics import Metrics, accumulate, distance, init_metrics
from aspjax.numerics import jit_small, matvec
from aspjax.plasticity import RULES, Synapses, clamp_net, target_weights
from aspjax.plasticity.checks import check_arguments
from aspjax.plasticity.rules import resolve_parameters
from aspjax.sim.env import Env, State, World, slip_uniforms, sonar_normals
from aspjax.stimulus import Sonar, Stimulus
from aspjax.train.network import N_TOUCH, Params, hidden_activity, output, pad_hidden, trained_bounds


@jax.tree_util.register_dataclass
@dataclasses.dataclass(frozen=True)
class TrialState:
    """What the closed loop carries from one control step to the next."""

    sim: State
    plasticity: object  # the rule's state (aspjax.plasticity.rules); its ``w`` is the (H, q) conditioned weights
    step: jax.Array  # int32 control steps done

    @property
    def w(self) -> jax.Array:
        """(H, q) conditioned weights the network reads next step."""
        return self.plasticity.w


@jax.tree_util.register_dataclass
@dataclasses.dataclass(frozen=True)
class TrialParams:
    """Everything a trial's step reads that may differ between the trials of one compiled
    program, as arrays: its world (walls, noise) and its trained network, padded to a common
    hidden size with zero units (they add exact zeros and ASP keeps them at zero), with the
    network's conditioned weights w' and targets w'' (Eq. 5) with the sensitivity matrix S
    they come from, its Eq. 9 bounds, and the parameters of its plasticity rule (name ->
    float32 scalar, e.g. ASP's dissociation rate). S is data: one compiled program runs a
    population of matrices (aspjax-tune)."""

    world: World
    net: Params  # (H_pad, ...) padded
    w_init: jax.Array  # (H_pad, q) w'
    w_target: jax.Array  # (H_pad, q) w'' (Eq. 5)
    sensitivity: jax.Array  # (q, 5) S of Eq. 5
    lo: jax.Array  # (H_pad,) Eq. 9 bounds
    hi: jax.Array
    hidden: jax.Array  # int32: the network's own hidden units (the rest is padding)
    rule: dict  # name -> float32: the rule's parameters besides its rate (RuleKind.parameters)


#: Networks are padded to a multiple of this many hidden units, alone or in a study: XLA
#: vectorises a 10-wide and a 20-wide layer differently (last-bit differences), so a network
#: computes bit for bit the same whatever it shares a program with only at a common width.
#: 16 holds the paper's 10 units (and every network of up to 16) at 0.8x the step's cost of
#: 32 (docs/speed.md); a 16-wide and a 32-wide layer round differently too, so a
#: study runs each padded width as a program of its own (``builder.programs_of``).
HIDDEN_PAD = 16


def padded_hidden(hidden: int) -> int:
    """``hidden`` rounded up to a multiple of :data:`HIDDEN_PAD`."""
    return -(-hidden // HIDDEN_PAD) * HIDDEN_PAD


def trial_params(env: Env, net: Params, sensitivity, stimulus: Stimulus = Sonar(), hidden: int | None = None,
                 rule_parameters: dict | None = None) -> TrialParams:
    """The :class:`TrialParams` of ``net`` in ``env``'s world, the network padded with zero
    units to ``padded_hidden(hidden)`` (default: its own size); w' is the ``stimulus``'s
    (:mod:`aspjax.stimulus`), w'' follows Eq. 5 from the sensitivity S (q, 5), and
    ``rule_parameters`` are the rule's (name -> value; default none)."""
    own = net.w1.shape[0]
    sensitivity = jnp.asarray(sensitivity, jnp.float32)
    q = jax.eval_shape(stimulus.initial_weights, net).shape[1]
    if sensitivity.shape != (q, N_TOUCH):
        raise ValueError(f"sensitivity must be ({q}, {N_TOUCH}) for {stimulus.kind}, got {sensitivity.shape}")
    net, w_init, w_target, lo, hi = _network_arrays(net, sensitivity, stimulus, padded_hidden(own if hidden is None else hidden))
    rule = {name: jnp.float32(value) for name, value in sorted((rule_parameters or {}).items())}
    return TrialParams(world=env.world, net=net, w_init=w_init, w_target=w_target, sensitivity=sensitivity, lo=lo, hi=hi,
                       hidden=jnp.int32(own), rule=rule)


@functools.partial(jit_small, static_argnames=("stimulus", "size"))
def _network_arrays(net: Params, sensitivity: jax.Array, stimulus: Stimulus, size: int):
    """``net`` padded to ``size`` hidden units, its w', w'' (Eq. 5) and Eq. 9 bounds (from the
    weights as trained), as one small program: a dozen eager operations cost ~1 s of
    compiling on every run, and eager reductions would go through XLA's default (processor
    dependent) library kernels (aspjax.numerics)."""
    net = pad_hidden(net, size)
    lo, hi = trained_bounds(net)
    return net, stimulus.initial_weights(net), target_weights(net.w1[:, :N_TOUCH], sensitivity), lo, hi


class StepRecord(NamedTuple):
    """Everything one control step records; metrics and traces are taken from it by name."""

    step: jax.Array  # int32: control steps done after this one
    pose: jax.Array  # (3,) after the step
    moved: jax.Array  # m the axle centre moved in this step
    turned: jax.Array  # rad the heading turned in this step (absolute)
    touch: jax.Array  # (5,) bumpers u1..u5 read at the start of the step
    speeds: jax.Array  # (2,) commanded wheel speeds (rad/s)
    conditioned: jax.Array  # (q,) conditioned inputs c of this step
    weights: jax.Array  # (H, q) conditioned weights after this step's update (Eq. 8)


def blank_record(state: TrialState) -> StepRecord:
    """A :class:`StepRecord` of zeros, shaped and typed as ``Trial.step`` records it from
    ``state``: the record's shapes without tracing a step, which costs ~1 s of MJX tracing
    (``aspjax.sweep.rollout.memory_estimate``; tests/test_trial.py checks both agree)."""
    real = lambda *shape: jnp.zeros(shape, state.sim.pose.dtype)
    return StepRecord(step=jnp.zeros_like(state.step), pose=jnp.zeros_like(state.sim.pose), moved=real(), turned=real(),
                      touch=real(N_TOUCH), speeds=real(2), conditioned=real(state.w.shape[-1]), weights=jnp.zeros_like(state.w))


class Trial(NamedTuple):
    """``init(pose, rate, params) -> TrialState``; ``step(state, rate, key, params[, draws]) ->
    (state, StepRecord)``; ``init_metrics(pose) -> Metrics``; ``accumulate(metrics, record,
    params) -> Metrics``; ``draw(key, step, params) -> StepDraws``: a step's random numbers,
    which ``step`` draws itself unless given them; ``params``: the :class:`TrialParams` of
    the env and network it was made with; ``stimulus``: its conditioned stimulus;
    ``description``: what its functions trace to
    (:func:`make_trial`'s arguments, the arrays as a digest), so that :func:`aspjax.rollout.rollout_trial`
    may store and reuse its trace; ``None`` for a trial built otherwise (traced every time)."""

    init: Callable[[jax.Array, jax.Array, TrialParams], TrialState]
    step: Callable[..., tuple[TrialState, StepRecord]]
    init_metrics: Callable[[jax.Array], Metrics]
    accumulate: Callable[[Metrics, StepRecord, TrialParams], Metrics]
    draw: Callable[[jax.Array, jax.Array, TrialParams], StepDraws]
    params: TrialParams
    stimulus: Stimulus
    description: dict | None = None


class StepDraws(NamedTuple):
    """The random numbers of one control step, a function of the trial's key and the step
    alone (:func:`make_trial`'s ``draw``): the sonar noise's standard normals (16,) and the
    wheels' slip (2,). ``Trial.step`` draws them itself unless given; a chunk draws a whole
    chunk's ahead in one batch (:func:`aspjax.rollout.make_chunk_fn`), the same bits."""

    sonar_normals: jax.Array
    slip: jax.Array


def make_trial(env: Env, net: Params, sensitivity, clamp: bool = True, stimulus: Stimulus = Sonar(), rule: str = "asp",
               rule_parameters: dict | None = None, hidden: int | None = None) -> Trial:
    """Bind world, trained network and plasticity rule into a :class:`Trial`, with the
    sensitivity matrix S (q, 5) of its own ``params`` (per-trial data: another
    :class:`TrialParams` may carry another S).

    ``stimulus`` is the conditioned stimulus (:mod:`aspjax.stimulus`): :class:`Sonar` (the
    paper's 16 distance sensors, q = 16) or :class:`Bell` (the authors' experiment 1,
    q = 1); it reads the inputs c every step. ``clamp`` applies Eq. 9. ``rule`` names a
    kind of :data:`aspjax.plasticity.RULES` (default ``asp``: Eq. 8), built every step
    from the trial's rate and its ``TrialParams.rule`` (``rule_parameters`` for
    ``Trial.params``; the kind's defaults fill the rest), so its parameters are per-trial
    data. ``init`` takes the start pose, the rate and the params; ``step`` the state, the
    rate (alpha for ASP, Eq. 2), the trial's key, its :class:`TrialParams`
    (``Trial.params``, or another world's and network's from :func:`trial_params` with the
    same structure: one compiled step serves them all) and optionally the step's
    :class:`StepDraws` (``draw(key, state.step, params)``, drawn ahead). ``hidden`` pads the network of
    ``Trial.params`` to that many hidden units (a program shared with larger networks).
    """
    q = stimulus.n_inputs
    sizes = check_arguments("make_trial", [("net.w1", net.w1, [("H", "n_in")], "float"), ("net.b1", net.b1, [("H",)], "float"),
                                           ("net.w2", net.w2, [(2, "H"), (1, "H")], "float"), ("net.b2", net.b2, [(2,), (1,)], "float"),
                                           ("sensitivity", sensitivity, [(q, N_TOUCH)], "real")])
    if sizes["n_in"] < N_TOUCH:
        raise ValueError(f"make_trial: argument 'net.w1' must have at least {N_TOUCH} input columns (the bumpers), got shape {tuple(net.w1.shape)}")
    parameters = resolve_parameters(rule, rule_parameters)
    kind = RULES[rule]
    params = trial_params(env, net, sensitivity, stimulus, hidden, rule_parameters=parameters)
    dt = env.config.control_dt

    def synapses(p: TrialParams) -> Synapses:
        return Synapses(w_us=p.net.w1[:, :N_TOUCH], w_init=p.w_init, w_target=p.w_target, sensitivity=p.sensitivity)

    def init(pose: jax.Array, rate: jax.Array, p: TrialParams) -> TrialState:
        plasticity = kind.build(rate, **p.rule).init(synapses(p))
        return TrialState(sim=env.reset(jnp.asarray(pose, jnp.float32)), plasticity=plasticity, step=jnp.int32(0))

    def draw(key: jax.Array, step: jax.Array, p: TrialParams) -> StepDraws:
        key_sonar, key_slip = jax.random.split(jax.random.fold_in(key, step))
        return StepDraws(sonar_normals=sonar_normals(key_sonar), slip=slip_uniforms(key_slip, p.world.slip_noise))

    def step(state: TrialState, rate: jax.Array, key: jax.Array, p: TrialParams, draws: StepDraws | None = None) -> tuple[TrialState, StepRecord]:
        net = p.net
        w_us = net.w1[:, :N_TOUCH]
        draws = draw(key, state.step, p) if draws is None else draws
        touch, sonar = env.sense(state.sim, None, p.world, normal=draws.sonar_normals)
        c = stimulus.read(state.step, dt, touch, sonar, key)
        seen = stimulus.network_view(state.step, dt, c)  # c itself, but in a paradigm's first phase the network is blind to
        net_in = matvec(w_us, touch) + matvec(state.w, seen) + net.b1  # Eq. 1 with the current conditioned weights
        if clamp:
            net_in = clamp_net(net_in, p.lo, p.hi)  # Eq. 9
        hidden = hidden_activity(net_in)
        speeds = output(net, hidden)
        sim = env.step(state.sim, speeds, None, p.world, slip=draws.slip)
        taught = stimulus.taught_touch(state.step, dt, touch)  # the touch itself but in a paradigm's pre-exposure
        plasticity = kind.build(rate, **p.rule).update(state.plasticity, taught, c, hidden, synapses(p))  # ASP: Eq. 8
        t = state.step + 1
        record = StepRecord(step=t, pose=sim.pose, moved=distance(sim.pose[:2], state.sim.pose[:2]),
                            turned=jnp.abs(sim.pose[2] - state.sim.pose[2]), touch=touch,
                            speeds=speeds, conditioned=c, weights=plasticity.w)
        return TrialState(sim=sim, plasticity=plasticity, step=t), record

    def meter(metrics: Metrics, record: StepRecord, p: TrialParams) -> Metrics:
        return accumulate(metrics, record, p.world.dead_end_zones, dt, stimulus.boundary_step(dt))

    return Trial(init=init, step=step, init_metrics=init_metrics, accumulate=meter, draw=draw, params=params, stimulus=stimulus,
                 description=_description(env, params, clamp, stimulus, rule))


def _description(env: Env, params: TrialParams, clamp: bool, stimulus: Stimulus, rule: str) -> dict:
    """What a trial of :func:`make_trial` traces to besides the arguments' shapes and the
    package's source: the env's settings, the clamp, the stimulus and the rule (a rule of
    one's own by its code), and a digest of every array its functions close over (the MJX
    model, the arena, the network and weights: ``params``)."""
    import hashlib

    import numpy as np

    from aspjax.plasticity.rules import rule_code

    leaves = jax.tree_util.tree_leaves((env.mjx_model, params))
    digest = hashlib.sha256(b"".join(np.asarray(x).tobytes() + f"{np.asarray(x).dtype}{np.shape(x)}".encode() for x in leaves)).hexdigest()
    return {"env": repr(env.config), "walls": env.n_walls, "zones": env.n_zones, "clamp": bool(clamp), "stimulus": repr(stimulus),
            "rule": rule, "rule_code": rule_code(rule), "constants": digest}


def measured_step(trial: Trial, carry: tuple[TrialState, Metrics], rate: jax.Array, key: jax.Array, params: TrialParams | None = None,
                  draws: StepDraws | None = None):
    """One control step with its metrics added (the wrapper every rollout scans):
    ``((state, metrics), rate, key[, params, draws]) -> ((state, metrics), record)``;
    ``params`` default ``trial.params``; ``draws`` the step's random numbers drawn ahead
    (default: the step draws them)."""
    params = trial.params if params is None else params
    state, metrics = carry
    state, record = trial.step(state, rate, key, params, draws)
    return (state, trial.accumulate(metrics, record, params)), record
