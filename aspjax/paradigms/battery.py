"""The battery: every rule x paradigm x rate x network x seed as one jitted program.

The network is of the engine's own kind (:mod:`aspjax.train.network`): one US input, a
tanh hidden layer, one linear output (the response), trained by backprop on the US alone
(US 0 -> 0, US 1 -> 1); the conditioned inputs A, B, X are then appended at w' = 0, their
sensitivity to the US is 1 (S = ones(3, 1): each CS may take the US's drive, Eq. 5), and
the net input is clamped to its trained range (Eq. 9). The conditioned response (CR) to a
stimulus is the output with that stimulus alone minus the output with nothing, in % of the
unconditioned response (the output to the US alone minus the output to nothing).

Each rule runs every row (paradigm, group, rate, network, seed) under ``jax.vmap`` with a
``lax.scan`` over the steps; the rules are traced one after the other inside one
``jax.jit``, so the battery is one compiled program and one call.
"""

from __future__ import annotations

import dataclasses
import functools
import pathlib
from typing import Any

import jax
import jax.numpy as jnp
import numpy as np
import optax

from aspjax.decoding import ConfigError, decode, read_yaml, require, to_plain
from aspjax.numerics import jit_small, matvec
from aspjax.paradigms.schedules import ACQUIRED, PARADIGMS, STIMULI, schedule, stimulus_vector
from aspjax.plasticity import RULES, Synapses, clamp_net, net_bounds, target_weights
from aspjax.plasticity.rules import resolve_parameters
from aspjax.train.network import Params, extend_inputs, hidden_activity, init_params, output

DEFAULT_RATES = (0.03, 0.1, 0.3)


@dataclasses.dataclass(frozen=True)
class RuleEntry:
    """One rule of the battery (``rules:`` list): its kind, rate grid and parameters."""

    kind: str
    rates: tuple[float, ...] = DEFAULT_RATES
    parameters: Any = None  # name -> value: the kind's parameters besides its rate
    label: str = ""  # the name in the tables (default: the kind)

    def __post_init__(self):
        require(self.kind in RULES, "kind", f"has unknown rule {self.kind!r}; known: {', '.join(RULES)} (register_rule adds one)")
        require(len(self.rates) > 0 and all(0.0 <= r <= 1.0 for r in self.rates), "rates", f"must be a non-empty list in [0, 1], got {list(self.rates)}")
        try:
            resolve_parameters(self.kind, self.parameters)
        except (ValueError, TypeError) as err:
            raise ConfigError(f"rule {self.kind!r}: {err}") from None

    @property
    def name(self) -> str:
        """The rule's name in the tables: its label, else its kind."""
        return self.label or self.kind


@dataclasses.dataclass(frozen=True)
class BatteryConfig:
    """``aspjax-paradigms`` config (configs/paradigms.yaml)."""

    name: str = "paradigms"
    rules: tuple[RuleEntry, ...] = ()  # empty: every registered rule at DEFAULT_RATES (``none``: 0, ``oracle``: 1)
    paradigms: tuple[str, ...] = tuple(PARADIGMS)
    networks: int = 8  # trained networks: the independent units of the intervals
    seeds: int = 4  # noise seeds per network (trial order and intensities)
    hidden: int = 6  # tanh units
    train_steps: int = 1500  # full-batch Adam steps on the US alone
    jitter: float = 0.2  # intensities vary in [1 - jitter, 1] x salience
    phase_length: float = 1.0  # every phase's trial counts x this (aspjax/paradigms/schedules.py: 30 and 5)
    blank_steps: bool = True  # each trial's presentation step followed by a blank one (the inter-trial interval)
    margin: float = 5.0  # % of the unconditioned response: a smaller effect is "absent"
    report_rate: int = 1  # which of each rule's rates the main table shows (0-based; clipped to the grid)
    figure_rules: tuple[str, ...] = ("asp", "rescorla_wagner", "ico")
    robot: str = ""  # the robot analogues' study folder (configs/paradigms_robot.yaml), reported beside the battery
    reversal: str = ""  # the arena's reversal study folder (configs/reversal_robot.yaml), reported beside the battery
    sensitivity: Any = None  # a list of mappings of changes (e.g. {jitter: 0.0}): each a battery of its own, its verdicts compared
    base_seed: int = 0

    def __post_init__(self):
        for p in self.paradigms:
            require(p in PARADIGMS, "paradigms", f"has unknown paradigm {p!r}; known: {', '.join(PARADIGMS)}")
        require(len(set(self.paradigms)) == len(self.paradigms) > 0, "paradigms", "must be a non-empty list without repeats")
        require(2 <= self.networks <= 1000, "networks", f"must be in 2..1000 (the intervals' units), got {self.networks!r}")
        require(1 <= self.seeds <= 1000, "seeds", f"must be in 1..1000, got {self.seeds!r}")
        require(1 <= self.hidden <= 256, "hidden", f"must be in 1..256, got {self.hidden!r}")
        require(1 <= self.train_steps <= 10**6, "train_steps", f"must be in 1..1000000, got {self.train_steps!r}")
        require(0.0 <= self.jitter < 1.0, "jitter", f"must be in [0, 1), got {self.jitter!r}")
        require(0.0 <= self.margin <= 100.0, "margin", f"must be in [0, 100] %, got {self.margin!r}")
        require(self.report_rate >= 0, "report_rate", f"must be >= 0, got {self.report_rate!r}")
        require(0.1 <= self.phase_length <= 10.0, "phase_length", f"must be in [0.1, 10], got {self.phase_length!r}")
        require(self.sensitivity is None or (isinstance(self.sensitivity, list) and all(isinstance(c, dict) and c for c in self.sensitivity)),
                "sensitivity", "must be a list of mappings of keys to change, e.g. [{jitter: 0.0}]")
        names = [r.name for r in self.entries]
        require(len(set(names)) == len(names), "rules", f"names a rule twice: {names} (give one a label)")

    @property
    def entries(self) -> tuple[RuleEntry, ...]:
        """The rules run: the config's, or every registered rule."""
        if self.rules:
            return self.rules
        special = {"none": (0.0,), "oracle": (1.0,)}
        return tuple(RuleEntry(kind, special.get(kind, DEFAULT_RATES)) for kind in RULES)


def load_battery_config(path: str | pathlib.Path) -> BatteryConfig:
    """configs/paradigms.yaml -> :class:`BatteryConfig`; :class:`ConfigError` in one line
    (a sensitivity run's changes are checked too)."""
    config = decode(BatteryConfig, read_yaml(path), where=str(path))
    for changes in config.sensitivity or []:
        varied(config, changes, where=str(path))
    return config


#: What a sensitivity run may change: the details of the battery, not what it compares.
SENSITIVITY_KEYS = ("phase_length", "blank_steps", "jitter", "hidden", "train_steps")


def varied(config: BatteryConfig, changes: dict, where: str = "config") -> BatteryConfig:
    """``config`` with one sensitivity run's ``changes`` (keys of :data:`SENSITIVITY_KEYS`)."""
    bad = set(changes) - set(SENSITIVITY_KEYS)
    if bad:
        raise ConfigError(f"{where}: key 'sensitivity' may change {', '.join(SENSITIVITY_KEYS)}, not {sorted(bad)}")
    raw = {k: v for k, v in to_plain(config).items() if k != "sensitivity"}
    return decode(BatteryConfig, {**raw, **changes}, where=f"{where} (sensitivity {changes})")


def change_label(changes: dict) -> str:
    """``{jitter: 0.0}`` -> ``jitter 0``."""
    return ", ".join(f"{k} {v:g}" if isinstance(v, float) else f"{k} {str(v).lower()}" for k, v in changes.items())


def train_response_network(key: jax.Array, hidden: int, steps: int) -> Params:
    """The reflex: backprop (Adam, MSE) on US 0 -> 0 and US 1 -> 1, then the conditioned
    inputs appended at w' = 0 (:func:`aspjax.train.network.extend_inputs`)."""
    us, response = jnp.array([[0.0], [1.0]]), jnp.array([[0.0], [1.0]])
    opt = optax.adam(optax.cosine_decay_schedule(0.05, steps, alpha=0.01))

    def loss(p):
        return jnp.mean((jax.vmap(lambda u: output(p, hidden_activity(matvec(p.w1, u) + p.b1)))(us) - response) ** 2)

    def step(carry, _):
        p, state = carry
        updates, state = opt.update(jax.grad(loss)(p), state, p)
        return (optax.apply_updates(p, updates), state), None

    params = init_params(key, hidden, n_inputs=1, n_outputs=1)
    (params, _), _ = jax.lax.scan(step, (params, opt.init(params)), None, length=steps)
    return extend_inputs(params, len(STIMULI))


def trained_networks(config: BatteryConfig) -> Params:
    """The config's networks, stacked (leading axis: network); trained once per process for
    each (base seed, count, hidden units, steps): the sensitivity runs that change nothing
    of the networks share them."""
    return _trained(config.base_seed, config.networks, config.hidden, config.train_steps)


@functools.lru_cache(maxsize=4)
def _trained(base_seed: int, networks: int, hidden: int, steps: int) -> Params:
    keys = jax.vmap(lambda n: jax.random.fold_in(jax.random.key(base_seed), n))(jnp.arange(networks))
    return jit_small(jax.vmap(lambda k: train_response_network(k, hidden, steps)))(keys)


def hidden_response(net: Params, w: jax.Array, c: jax.Array, u: jax.Array, lo: jax.Array, hi: jax.Array) -> jax.Array:
    """The hidden activity (H,) to US ``u`` (1,) and CS ``c`` (q,) with conditioned weights
    ``w``: Eq. 1's net input clamped (Eq. 9), through tanh."""
    return hidden_activity(clamp_net(matvec(net.w1[:, :1], u) + matvec(w, c) + net.b1, lo, hi))


def response(net: Params, w: jax.Array, c: jax.Array, u: jax.Array, lo: jax.Array, hi: jax.Array) -> jax.Array:
    """The output (a scalar) to ``u`` and ``c`` with conditioned weights ``w`` (:func:`hidden_response`)."""
    return output(net, hidden_response(net, w, c, u, lo, hi))[0]


def run_row(kind: str, parameters: dict, net: Params, rate, cs, us, active, probes):
    """One row: the rule ``kind`` at ``rate`` through one group's steps (``cs`` (T, q),
    ``us`` (T,), ``active`` (T,): False for the padding after its last step). Returns the
    CR to each of ``probes`` (P, q) after each step (T, P), in % of the unconditioned response."""
    q = len(STIMULI)
    sensitivity = jnp.ones((q, 1))
    w_us, w_init = net.w1[:, :1], net.w1[:, 1:]
    synapses = Synapses(w_us=w_us, w_init=w_init, w_target=target_weights(w_us, sensitivity), sensitivity=sensitivity)  # Eq. 5
    lo, hi = net_bounds(net.w1, net.b1)  # Eq. 9, from the weights as trained
    nothing, food = jnp.zeros(q), jnp.ones(1)
    baseline = response(net, w_init, nothing, jnp.zeros(1), lo, hi)
    unconditioned = response(net, w_init, nothing, food, lo, hi) - baseline
    rule = RULES[kind].build(rate, **parameters)
    probed = jax.vmap(lambda w, probe: response(net, w, probe, jnp.zeros(1), lo, hi), in_axes=(None, 0))

    def step(state, inputs):
        c, u, on = inputs
        u = u[None]
        new = rule.update(state, u, c, hidden_response(net, state.w, c, u, lo, hi), synapses)
        state = jax.tree_util.tree_map(lambda a, b: jnp.where(on, a, b), new, state)
        return state, 100.0 * (probed(state.w, probes) - baseline) / unconditioned

    _, curve = jax.lax.scan(step, rule.init(synapses), (cs, us, active))
    return curve


@dataclasses.dataclass(frozen=True)
class BatteryRows:
    """What the program runs, one row per (rule, rate, paradigm, group, network, seed)."""

    columns: dict[str, np.ndarray]  # rule, rate, paradigm, group, network, seed: (rows,)
    curves: np.ndarray  # (rows, T): the CR to the paradigm's test stimulus after each step
    steps: np.ndarray  # (rows,): each row's own step count (the rest of its curve is padding)
    trial_end: np.ndarray  # (rows, T): True at each trial's last step
    requirement: np.ndarray  # (rows,): the measure of the paradigm's Requirement (NaN: none)

    @property
    def final(self) -> np.ndarray:
        """(rows,) each row's CR to its test stimulus after its last step."""
        return self.curves[np.arange(len(self.steps)), self.steps - 1]

    def results(self) -> list[dict]:
        """results.csv's rows as dicts (what :func:`aspjax.reports.paradigms.effect_rows` reads)."""
        names = list(self.columns)
        return [{**dict(zip(names, values)), "response": float(v), "requirement": float(r)}
                for *values, v, r in zip(*self.columns.values(), self.final, self.requirement)]


def requirement_measure(paradigm: str, curve: np.ndarray, phase_end: np.ndarray) -> float:
    """The measure of ``paradigm``'s :class:`~aspjax.paradigms.schedules.Requirement` from one
    row's CR to its stimulus after each step (``curve``) and its phases' last steps: the CR
    at the end of the phase (``acquired``), or its change over the phase (``lowered``); NaN
    for a paradigm without one."""
    need = PARADIGMS[paradigm].requires
    if need is None:
        return float("nan")
    at_end = float(curve[phase_end[need.phase]])
    return at_end if need.change == ACQUIRED else at_end - float(curve[phase_end[need.phase - 1]])


def battery_rows(config: BatteryConfig) -> tuple[dict[str, np.ndarray], np.ndarray, dict[str, np.ndarray]]:
    """The rows' identity columns (rules in the config's order), each row's index into the
    schedule table, and the table: every (paradigm, group, network, seed)'s steps, padded
    to the longest, once (``cs``, ``us``, ``active``; ``probes``, its test stimulus and its
    Requirement's; on the host ``trial_end`` and ``phase_end``)."""
    groups = ("experimental", "control")
    keys = [(p, g, n, s) for p in config.paradigms for g in groups for n in range(config.networks) for s in range(config.seeds)]
    steps = [schedule(PARADIGMS[p], g, n, s, config.base_seed, config.jitter, config.phase_length, config.blank_steps) for p, g, n, s in keys]
    length = max(len(s.us) for s in steps)
    pad = lambda x: np.pad(x, [(0, length - len(x))] + [(0, 0)] * (x.ndim - 1))
    probe = lambda p: [stimulus_vector(PARADIGMS[p].test, dict(PARADIGMS[p].salience)),
                       stimulus_vector(PARADIGMS[p].requires.stimulus if PARADIGMS[p].requires else "", dict(PARADIGMS[p].salience))]
    phases = max(len(s.phase_end) for s in steps)
    table = {"cs": np.stack([pad(s.cs) for s in steps]), "us": np.stack([pad(s.us) for s in steps]),
             "active": np.stack([np.arange(length) < len(s.us) for s in steps]),
             "probes": np.stack([np.stack(probe(p)) for p, *_ in keys]),
             "trial_end": np.stack([pad(s.trial_end) for s in steps]),
             "phase_end": np.stack([np.pad(s.phase_end, (0, phases - len(s.phase_end))) for s in steps])}
    rows = [(entry.name, rate, k, i) for entry in config.entries for rate in entry.rates for i, k in enumerate(keys)]
    columns = {"rule": np.array([r[0] for r in rows]), "rate": np.array([r[1] for r in rows]),
               **{name: np.array([r[2][j] for r in rows]) for j, name in enumerate(("paradigm", "group", "network", "seed"))},
               "steps": np.array([len(steps[r[3]].us) for r in rows])}
    return columns, np.array([r[3] for r in rows], np.int32), table


def battery_program(config: BatteryConfig):
    """``program(networks, table, rates, network_index, schedule_index) -> curves``: every
    rule's rows (the last three arguments are tuples, one entry per rule; a row's network
    and schedule are gathered from ``networks`` and ``table`` by index) as one jitted program,
    one per process for each list of rules (a sensitivity run of the same shapes reuses its
    compiled form)."""
    return _program(tuple((entry.kind, RULES[entry.kind].build, tuple(sorted(resolve_parameters(entry.kind, entry.parameters).items())))
                          for entry in config.entries))


@functools.lru_cache(maxsize=8)
def _program(rules: tuple):
    """:func:`battery_program` of (kind, its build function, its parameters) per rule: a rule
    registered again under its name is another program."""
    kinds = [(kind, dict(parameters)) for kind, _, parameters in rules]

    def program(networks, table, rates, network_index, schedule_index):
        curves = []
        for (kind, parameters), rate, net_index, index in zip(kinds, rates, network_index, schedule_index):
            nets = jax.tree_util.tree_map(lambda x: x[net_index], networks)
            rows = [table[k][index] for k in ("cs", "us", "active", "probes")]
            curves.append(jax.vmap(lambda n, r, *a: run_row(kind, parameters, n, r, *a))(nets, rate, *rows))
        return tuple(curves)

    return jax.jit(program)


def battery_inputs(config: BatteryConfig) -> tuple[dict[str, np.ndarray], tuple, np.ndarray, dict[str, np.ndarray]]:
    """The rows' identity columns, the program's arguments (networks trained), each row's
    index into the schedule table and the table's host part (``trial_end``, ``phase_end``)."""
    columns, schedule_index, table = battery_rows(config)
    host = {k: table.pop(k) for k in ("trial_end", "phase_end")}
    per_rule = lambda x: tuple(jnp.asarray(x[columns["rule"] == entry.name]) for entry in config.entries)
    args = (trained_networks(config), {k: jnp.asarray(v) for k, v in table.items()}, per_rule(columns["rate"].astype(np.float32)),
            per_rule(columns["network"].astype(np.int32)), per_rule(schedule_index))
    return columns, args, schedule_index, host


_COMPILED: dict = {}  # the last battery's executable, by program and argument shapes


def run_battery(config: BatteryConfig, on_stage=lambda stage: None) -> BatteryRows:
    """Train the networks, run every row as one program, return the rows with their curves
    (``on_stage(text)`` after each stage: the progress lines of ``aspjax-paradigms``)."""
    columns, args, schedule_index, host = battery_inputs(config)
    on_stage(f"trained {config.networks} networks")
    program = battery_program(config)
    shapes = tuple((x.shape, str(x.dtype)) for x in jax.tree_util.tree_leaves(args))
    if (program, shapes) not in _COMPILED:  # a sensitivity run of the same shapes (jitter) runs the same executable
        _COMPILED.clear()
        _COMPILED[program, shapes] = program.lower(*args).compile()
    compiled = _COMPILED[program, shapes]
    on_stage("compiled")
    curves = np.concatenate([np.asarray(c) for c in compiled(*args)])  # (rows, T, 2): the test stimulus, the Requirement's
    steps = columns.pop("steps")
    requirement = np.array([requirement_measure(p, curve, host["phase_end"][i])
                            for p, curve, i in zip(columns["paradigm"], curves[:, :, 1], schedule_index)])
    rows = BatteryRows(columns=columns, curves=curves[:, :, 0], steps=steps, trial_end=host["trial_end"][schedule_index],
                       requirement=requirement)
    on_stage(f"ran {len(steps)} rows")
    return rows
