"""The plasticity rules (aspjax.plasticity.rules) against plain NumPy loops of their
equations, under jit / vmap / scan, with per-trial hyperparameters, and their properties."""

import subprocess
import sys

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from aspjax.plasticity import (
    RULES,
    TABLE_1_SENSITIVITY,
    PlasticityRule,
    Synapses,
    WeightState,
    asp,
    asp_update,
    hebbian,
    no_plasticity,
    oracle,
    register_rule,
    rescorla_wagner,
)
from reference import ref_asp_update, ref_oja, ref_oracle, ref_rescorla_wagner, ref_target_weights


@pytest.fixture
def x64():
    with jax.enable_x64(True):
        yield


def case(rng, H=10, p=5, q=16):
    s = np.asarray(TABLE_1_SENSITIVITY, np.float64)
    w_us = rng.normal(0, 2, (H, p))
    w1 = rng.normal(0, 0.3, (H, q))
    w2 = ref_target_weights(w_us, s)
    syn = Synapses(w_us, w1, w2, s)
    steps = [(rng.uniform(0, 1, p) * (rng.uniform(0, 1, p) < 0.5), rng.uniform(0, 1, q), np.tanh(rng.normal(0, 1, H))) for _ in range(6)]
    return syn, steps


def run_rule(rule: PlasticityRule, syn, steps):
    """The rule over ``steps`` with lax.scan, under jit."""
    def go(syn, u, c, h):
        def body(state, x):
            state = rule.update(state, *x, syn)
            return state, state.w
        return jax.lax.scan(body, rule.init(syn), (u, c, h))[1]

    u, c, h = (np.stack(x) for x in zip(*steps))
    return np.asarray(jax.jit(go)(syn, u, c, h))


def ref_run(ref_step, w, steps):
    out = []
    for u, c, h in steps:
        w = ref_step(w, u, c, h)
        out.append(w)
    return np.stack(out)


@pytest.mark.parametrize("seed", range(5))
def test_every_rule_matches_its_numpy_loop(x64, seed):
    rng = np.random.default_rng(seed)
    syn, steps = case(rng)
    w_us, w1, w2, s = syn
    alpha, eta = 0.3, 0.4
    expected = {
        "asp": ref_run(lambda w, u, c, h: ref_asp_update(w, w1, w2, u, c, s, alpha), w1, steps),
        "none": np.stack([w1] * len(steps)),
        "oracle": np.stack([ref_oracle(w1, w2, 0.7)] * len(steps)),
        "hebbian": ref_run(lambda w, u, c, h: ref_oja(w, h, c, eta), w1, steps),
        "rescorla_wagner": ref_run(lambda w, u, c, h: ref_rescorla_wagner(w, w_us, u, c, eta), w1, steps),
    }
    rules = {"asp": asp(alpha), "none": no_plasticity(), "oracle": oracle(0.7), "hebbian": hebbian(eta), "rescorla_wagner": rescorla_wagner(eta)}
    assert set(rules) == set(RULES)  # every built-in is checked here
    for kind, rule in rules.items():
        np.testing.assert_allclose(run_rule(rule, syn, steps), expected[kind], rtol=1e-10, atol=1e-12, err_msg=kind)


def test_asp_with_dissociation_matches_its_loop(x64):
    """ASP with beta: Eq. 8 (the NumPy loop of Eqs. 2-7) plus the CS-without-US term, written out."""
    rng = np.random.default_rng(7)
    syn, steps = case(rng)
    w_us, w1, w2, s = syn
    alpha, beta = 0.3, 0.2
    s_norm = np.where(s.sum(1, keepdims=True) > 0, s / np.where(s.sum(1, keepdims=True) > 0, s.sum(1, keepdims=True), 1), 0)

    def step(w, u, c, h):
        new = ref_asp_update(w, w1, w2, u, c, s, alpha)
        for j in range(w.shape[1]):
            drive = sum(s_norm[j, k] * u[k] for k in range(s.shape[1]))
            new[:, j] -= beta * c[j] * (1 - drive) * (w[:, j] - w1[:, j])
        return new

    np.testing.assert_allclose(run_rule(asp(alpha, beta), syn, steps), ref_run(step, w1, steps), rtol=1e-10, atol=1e-12)


def test_the_asp_rule_is_asp_update_bit_for_bit():
    rng = np.random.default_rng(1)
    syn, steps = case(rng)
    syn = Synapses(*(jnp.asarray(x, jnp.float32) for x in syn))
    u, c, h = (jnp.asarray(x, jnp.float32) for x in steps[0])
    direct = jax.jit(asp_update)(syn.w_init, syn.w_init, syn.w_target, u, c, syn.sensitivity, 0.1, 0.05)
    via_rule = jax.jit(lambda: asp(0.1, 0.05).update(asp(0.1).init(syn), u, c, h, syn).w)()
    np.testing.assert_array_equal(np.asarray(direct), np.asarray(via_rule))


@pytest.mark.parametrize("build", [asp, hebbian, rescorla_wagner, oracle])
def test_hyperparameters_are_per_trial_data_under_vmap(build):
    """A rule built inside vmap from each trial's rate: one program, each trial as if alone."""
    rng = np.random.default_rng(2)
    syn, steps = case(rng)
    syn = Synapses(*(jnp.asarray(x, jnp.float32) for x in syn))
    u, c, h = (jnp.asarray(x, jnp.float32) for x in steps[0])
    rates = jnp.asarray([0.0, 0.01, 0.5, 1.0], jnp.float32)

    def one(rate):
        rule = build(rate)
        return rule.update(rule.init(syn), u, c, h, syn).w

    batched = jax.jit(jax.vmap(one))(rates)
    for i, rate in enumerate(rates):
        np.testing.assert_allclose(np.asarray(batched[i]), np.asarray(jax.jit(one)(rate)), rtol=1e-6, atol=1e-7)
    # rate 0 changes no weight: every rule's AR 0 is the network as trained
    np.testing.assert_array_equal(np.asarray(batched[0]), np.asarray(syn.w_init))


def test_the_rules_bounds():
    """Oja's rule stays bounded and the normalised delta rule never overshoots, at rate 1."""
    rng = np.random.default_rng(3)
    syn, _ = case(rng)
    w_us, w1, _, _ = syn
    w = np.zeros_like(w1)
    heb = hebbian(1.0)
    for _ in range(500):
        w = np.asarray(heb.update(WeightState(w), None, rng.uniform(0, 1, 16), np.tanh(rng.normal(0, 2, 10)), syn).w)
    assert np.abs(w).max() <= 1.25
    rw = rescorla_wagner(1.0)
    u, c = (rng.uniform(0, 1, 5) > 0.5).astype(float), rng.uniform(0, 1, 16)
    state = WeightState(np.zeros_like(w1))
    error = lambda w: np.abs(w_us @ u - w @ c)
    before = error(state.w)
    for _ in range(3):
        state = rw.update(state, u, c, None, syn)
        after = error(np.asarray(state.w))
        assert np.all(after <= before + 1e-6)  # shrinks, never past zero with the opposite sign
        before = after


def test_a_rule_of_ones_own_registers_and_built_ins_stay():
    def scaled(rate):
        return hebbian(0.5 * rate)

    register_rule("half_hebbian", scaled)
    assert RULES["half_hebbian"].build is scaled
    with pytest.raises(ValueError, match="built in"):
        register_rule("asp", scaled)
    with pytest.raises(ValueError, match="identifier"):
        register_rule("not a name", scaled)
    del RULES["half_hebbian"]


def test_importing_plasticity_loads_neither_mujoco_nor_matplotlib():
    code = ("import sys, aspjax.plasticity; heavy = [m for m in ('mujoco', 'mujoco.mjx', 'matplotlib', 'evosax') if m in sys.modules];"
            "print(heavy); sys.exit(1 if heavy else 0)")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stdout + res.stderr
