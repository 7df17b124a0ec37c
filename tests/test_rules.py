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
    asp_touch_target,
    asp_update,
    hebbian,
    ico,
    no_plasticity,
    oracle,
    register_rule,
    rescorla_wagner,
    rescorla_wagner_s,
    rescorla_wagner_touch,
    table1_mirrored,
    table1_shuffled,
    three_factor,
)
from reference import (
    ref_asp_touch_target,
    ref_asp_update,
    ref_ico,
    ref_oja,
    ref_oracle,
    ref_rescorla_wagner,
    ref_rescorla_wagner_s,
    ref_rescorla_wagner_touch,
    ref_target_weights,
    ref_three_factor,
)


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


def ref_run_ico(w_us, w, steps, mu):
    out, previous = [], np.zeros(w_us.shape[1])
    for u, c, h in steps:
        w = ref_ico(w, previous, w_us, u, c, mu)
        previous = u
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
        "rescorla_wagner_touch": ref_run(lambda w, u, c, h: ref_rescorla_wagner_touch(w, w_us, u, c, eta), w1, steps),
        "rescorla_wagner_s": ref_run(lambda w, u, c, h: ref_rescorla_wagner_s(w, w_us, u, c, s, eta), w1, steps),
        "asp_touch_target": ref_run(lambda w, u, c, h: ref_asp_touch_target(w, w1, w_us, u, c, s, alpha), w1, steps),
        "ico": ref_run_ico(w_us, w1, steps, eta),
        "three_factor": ref_run(lambda w, u, c, h: ref_three_factor(w, w1, w_us, u, c, eta), w1, steps),
    }
    rules = {"asp": asp(alpha), "none": no_plasticity(), "oracle": oracle(0.7), "hebbian": hebbian(eta), "rescorla_wagner": rescorla_wagner(eta),
             "rescorla_wagner_touch": rescorla_wagner_touch(eta), "rescorla_wagner_s": rescorla_wagner_s(eta),
             "asp_touch_target": asp_touch_target(alpha), "ico": ico(eta), "three_factor": three_factor(eta)}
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


@pytest.mark.parametrize("build", [asp, hebbian, rescorla_wagner, oracle, ico, three_factor, rescorla_wagner_touch, rescorla_wagner_s, asp_touch_target])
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
    """Oja's rule goes to c / h (no bound independent of h), the three-factor rule stays in
    its hard bounds, and the normalised delta rule never overshoots, at rate 1."""
    rng = np.random.default_rng(3)
    syn, _ = case(rng)
    w_us, w1, _, _ = syn
    oja, w = hebbian(0.5), np.zeros((1, 1))
    one = Synapses(np.zeros((1, 5)), np.zeros((1, 1)), np.zeros((1, 1)), np.ones((1, 5)))  # one unit, one CS
    for _ in range(3000):  # a weakly active unit: w -> c / h = 10
        w = np.asarray(oja.update(WeightState(w), np.zeros(5), np.ones(1), np.full(1, 0.1), one).w)
    np.testing.assert_allclose(w, 10.0, rtol=1e-3)
    bound = np.abs(w_us).max(axis=1, keepdims=True)
    state, rule = WeightState(np.asarray(w1)), three_factor(1.0)
    for _ in range(50):
        state = rule.update(state, (rng.uniform(0, 1, 5) > 0.5).astype(float), rng.uniform(0, 1, 16), np.zeros(len(syn.w_us)), syn)
    learned = np.abs(np.asarray(state.w) - np.asarray(w1))
    assert np.all(learned <= bound + 1e-6) and np.any(np.isclose(learned, bound))
    rw = rescorla_wagner(1.0)
    u, c = (rng.uniform(0, 1, 5) > 0.5).astype(float), rng.uniform(0, 1, 16)
    state = WeightState(np.zeros_like(w1))
    error = lambda w: np.abs(w_us @ u - w @ c)
    before = error(state.w)
    for _ in range(3):
        state = rw.update(state, u, c, np.zeros(len(syn.w_us)), syn)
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


def test_the_ablated_tables_are_table1s_rows_on_other_sonars():
    """Mirrored and shuffled, Table 1 keeps its rows (so its row sums) and moves them."""
    from aspjax.stimulus import Sonar

    table = np.asarray(TABLE_1_SENSITIVITY)
    for name, matrix in (("table1_mirrored", table1_mirrored()), ("table1_shuffled", table1_shuffled())):
        assert sorted(map(tuple, matrix)) == sorted(map(tuple, table)), name
        moved = [j for j in range(16) if not np.array_equal(matrix[j], table[j])]
        # mirrored: the ten side sonars now face the other side's bumpers (the back four and
        # the two zero rows are their own mirror images); shuffled: most rows moved
        assert len(moved) == 10 if name == "table1_mirrored" else len(moved) >= 12, (name, moved)
        np.testing.assert_array_equal(Sonar().named_matrix(name), matrix, err_msg=name)  # the config's name
    np.testing.assert_array_equal(table1_mirrored()[0], table[15])  # ds0 takes ds15's row
    np.testing.assert_array_equal(table1_shuffled(), table1_shuffled())  # seeded


def test_ico_learns_at_touch_onsets_only(x64):
    """A held bumper gives one step of learning, at its onset; a release gives none."""
    rng = np.random.default_rng(4)
    syn, _ = case(rng)
    rule, c = ico(0.5), np.full(16, 0.5)
    state = rule.init(syn)
    press, free = np.array([1.0, 0, 0, 0, 0]), np.zeros(5)
    weights = []
    for u in (free, press, press, press, free, free):
        state = rule.update(state, u, c, np.zeros(len(syn.w_us)), syn)
        weights.append(np.asarray(state.w))
    changed = [not np.array_equal(a, b) for a, b in zip([np.asarray(syn.w_init)] + weights, weights)]
    assert changed == [False, True, False, False, False, False]


@pytest.mark.slow  # one compiled program per rule kind (~15 s each here)
def test_every_built_in_rule_runs_in_the_engine_with_the_same_rate_0_trials(root):
    """A study over every built-in rule (and the two ablated tables): each runs as a sweep
    variant, and every variant's rate-0 trials are the trained network's, bit for bit."""
    from aspjax.sweep import load_config, run
    from aspjax.sweep.config import variant_configs

    named = [{"name": kind, "rule": {"kind": kind}} for kind in sorted(RULES) if kind != "oracle"]
    named += [{"name": f"asp {m}", "sensitivity": m} for m in ("table1_mirrored", "table1_shuffled")]
    config = load_config(root / "configs" / "smoke.yaml", {"seeds": 1, "rates": [0.0, 0.1], "variants": {"named": named}})
    names = [n for n, _ in variant_configs(config)]
    res = run(config)
    zero = res.ids.rate == 0.0
    first = zero & (res.ids.variant == 0)
    for v, name in enumerate(names):
        rows = zero & (res.ids.variant == v)
        for metric, values in res.metrics.items():
            np.testing.assert_array_equal(values[rows], values[first], err_msg=f"{metric} of {name} at rate 0")
    moved = res.metrics["mean_conditioned_weight"][(res.ids.rate > 0)]
    assert np.all(np.isfinite(moved))


def test_asp_is_a_moving_average_of_each_cs_reading_taken_at_touch_steps(x64):
    """Eq. 8 (beta = 0) in closed form (docs/rules.md, "ASP in closed form"):
    ``w <- (1 - g) w + g (c w'' + (1 - c) w')`` with ``g = alpha sum_k s'_jk u_k`` per CS j:
    against asp_update on random weights, inputs, matrices and rates to rounding; and at AR
    1 with Table 1 a single-bumper sonar's weight is ``c w'' + (1 - c) w'`` of the last
    touch, whatever it was before (a sample-and-hold)."""
    from aspjax.plasticity.asp import normalized_sensitivity

    rng = np.random.default_rng(11)
    for _ in range(50):
        H, p, q = 4, 5, 16
        s = rng.uniform(0, 1, (q, p)) * (rng.uniform(0, 1, (q, p)) < 0.5)
        w, w_init, w_target = rng.normal(0, 1, (3, H, q))
        u, c, rate = (rng.uniform(0, 1, p) < 0.5) * rng.uniform(0, 1, p), rng.uniform(0, 1, q), rng.uniform(0, 2)
        g = rate * (np.asarray(normalized_sensitivity(s)) @ u)  # (q,)
        closed = (1 - g) * w + g * (c * w_target + (1 - c) * w_init)
        np.testing.assert_allclose(np.asarray(asp_update(w, w_init, w_target, u, c, s, rate)), closed, rtol=1e-12, atol=1e-13)
    s = np.asarray(TABLE_1_SENSITIVITY, np.float64)
    single = np.flatnonzero((s > 0).sum(axis=1) == 1)
    assert len(single) == 12 and ((s > 0).sum(axis=1) > 0).sum() == 14  # 12 of Table 1's 14 sensitised sonars
    w, w_init, w_target = rng.normal(0, 1, (3, 4, 16))
    c = rng.uniform(0, 1, 16)
    for k in range(5):
        mine = [j for j in single if s[j, k] > 0]
        new = np.asarray(asp_update(w, w_init, w_target, np.eye(5)[k], c, s, 1.0))
        np.testing.assert_allclose(new[:, mine], (c * w_target + (1 - c) * w_init)[:, mine], rtol=1e-12, atol=1e-13)
