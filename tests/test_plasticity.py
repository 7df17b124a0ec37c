"""ASP library (Eqs. 5, 8, 9) against a NumPy reference, under transforms, and its properties."""

import math

import jax
import jax.numpy as jnp
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from aspjax.plasticity import (
    PAPER_TABLE_1,
    TABLE_1_SENSITIVITY,
    asp_update,
    clamp_net,
    net_bounds,
    target_weights,
)
from reference import ref_asp_update, ref_net_bounds, ref_target_weights


@pytest.fixture(autouse=True)
def x64():
    # The 1e-6 agreement is a statement about the equations, not float32 rounding.
    with jax.enable_x64(True):
        yield


def random_case(rng, H=10, p=5, q=16, sensitivity=None):
    if sensitivity is None:
        sensitivity = rng.uniform(0, 1, (q, p)) * (rng.uniform(0, 1, (q, p)) < 0.5)
        sensitivity[rng.integers(q)] = 0.0  # always include a zero row
    w_us = rng.normal(0, 2, (H, p))
    w1 = rng.normal(0, 0.5, (H, q))
    w2 = ref_target_weights(w_us, sensitivity)
    lam = rng.uniform(0, 1, (H, q))
    w = w1 + lam * (w2 - w1)
    u = rng.uniform(0, 1, p) * (rng.uniform(0, 1, p) < 0.7)
    c = rng.uniform(0, 1, q)
    return w_us, w, w1, w2, u, c, sensitivity


def test_table_1_layout():
    assert PAPER_TABLE_1.shape == (5, 16)
    assert TABLE_1_SENSITIVITY.shape == (16, 5)
    np.testing.assert_array_equal(TABLE_1_SENSITIVITY, PAPER_TABLE_1.T)
    # c6 and c11 have no sensitivity (paper, Section 4.1); c3 and c14 are split.
    np.testing.assert_array_equal(TABLE_1_SENSITIVITY[5], 0)
    np.testing.assert_array_equal(TABLE_1_SENSITIVITY[10], 0)
    assert TABLE_1_SENSITIVITY[2, 0] == pytest.approx(0.4) and TABLE_1_SENSITIVITY[2, 1] == pytest.approx(0.4)
    assert TABLE_1_SENSITIVITY[13, 3] == pytest.approx(0.4) and TABLE_1_SENSITIVITY[13, 4] == pytest.approx(0.4)
    np.testing.assert_allclose(PAPER_TABLE_1.sum(axis=1), 1.0, rtol=1e-6)


@pytest.mark.parametrize("seed", range(20))
@pytest.mark.parametrize("table1", [False, True])
def test_matches_numpy_reference(seed, table1):
    rng = np.random.default_rng(seed)
    s = np.asarray(TABLE_1_SENSITIVITY, np.float64) if table1 else None
    w_us, w, w1, w2, u, c, s = random_case(rng, sensitivity=s)
    rate = rng.uniform(0, 1) if seed % 2 else rng.uniform(0, 1, 16)

    np.testing.assert_allclose(target_weights(w_us, s), w2, atol=1e-6)
    got = asp_update(w, w1, w2, u, c, s, rate)
    np.testing.assert_allclose(got, ref_asp_update(w, w1, w2, u, c, s, rate), atol=1e-6)
    assert np.all(np.isfinite(got))

    w_all = np.concatenate([w_us, w1], axis=1)
    b = rng.normal(0, 1, 10)
    x_min = rng.uniform(-1, 0, 21) if seed % 3 == 0 else 0.0
    x_max = rng.uniform(0.5, 1, 21) if seed % 3 == 0 else 1.0
    lo, hi = net_bounds(w_all, b, x_min, x_max)
    rlo, rhi = ref_net_bounds(w_all, b, x_min, x_max)
    np.testing.assert_allclose(lo, rlo, atol=1e-6)
    np.testing.assert_allclose(hi, rhi, atol=1e-6)
    net = rng.normal(0, 10, 10)
    np.testing.assert_allclose(clamp_net(net, lo, hi), np.minimum(np.maximum(net, rlo), rhi), atol=1e-12)


def test_zero_sensitivity_row_gives_no_change_and_no_nan():
    rng = np.random.default_rng(1)
    s = np.asarray(TABLE_1_SENSITIVITY, np.float64)
    w_us, w, w1, w2, u, c, _ = random_case(rng, sensitivity=s)
    got = np.asarray(asp_update(w, w1, w2, np.ones(5), c, s, 1.0))
    assert np.all(np.isfinite(got))
    np.testing.assert_array_equal(got[:, [5, 10]], w[:, [5, 10]])


def test_net_bounds_are_the_trained_range():
    # Exhaustive check on a small net: every input vector in {0,1}^n stays within [lo, hi],
    # and the bounds are attained.
    rng = np.random.default_rng(3)
    w, b = rng.normal(0, 1, (4, 6)), rng.normal(0, 1, 4)
    lo, hi = map(np.asarray, net_bounds(w, b))
    xs = np.array(np.meshgrid(*[[0, 1]] * 6)).reshape(6, -1).T
    nets = xs @ w.T + b
    np.testing.assert_allclose(nets.min(axis=0), lo, atol=1e-12)
    np.testing.assert_allclose(nets.max(axis=0), hi, atol=1e-12)


# --- transforms -------------------------------------------------------------------


def test_jit_vmap_scan_grad():
    rng = np.random.default_rng(7)
    s = jnp.asarray(TABLE_1_SENSITIVITY, jnp.float64)
    w_us, w, w1, w2, u, c, _ = random_case(rng, sensitivity=np.asarray(s))

    jitted = jax.jit(asp_update)
    np.testing.assert_allclose(jitted(w, w1, w2, u, c, s, 0.3), asp_update(w, w1, w2, u, c, s, 0.3), atol=1e-12)

    # vmap over 450 weight sets with per-trial u, c and rate
    n = 450
    ws = jnp.asarray(w1 + rng.uniform(0, 1, (n, 10, 16)) * (w2 - w1))
    us = jnp.asarray(rng.uniform(0, 1, (n, 5)) > 0.5, jnp.float64)
    cs = jnp.asarray(rng.uniform(0, 1, (n, 16)))
    rates = jnp.asarray(rng.uniform(0, 1, n))
    batched = jax.jit(jax.vmap(asp_update, in_axes=(0, None, None, 0, 0, None, 0)))(ws, w1, w2, us, cs, s, rates)
    assert batched.shape == (n, 10, 16)
    for t in (0, 17, 449):
        np.testing.assert_allclose(
            batched[t], ref_asp_update(np.asarray(ws[t]), w1, w2, np.asarray(us[t]), np.asarray(cs[t]), np.asarray(s), float(rates[t])), atol=1e-6
        )

    # scan over 1000 steps, checked against the NumPy reference stepped in a loop
    steps = 1000
    u_seq = jnp.asarray(rng.uniform(0, 1, (steps, 5)) > 0.7, jnp.float64)
    c_seq = jnp.asarray(rng.uniform(0, 1, (steps, 16)))

    def rollout(rate):
        def body(w_t, uc):
            return asp_update(w_t, w1, w2, uc[0], uc[1], s, rate), None

        return jax.lax.scan(body, jnp.asarray(w1), (u_seq, c_seq))[0]

    final = jax.jit(rollout)(0.05)
    ref = np.asarray(w1)
    for t in range(steps):
        ref = ref_asp_update(ref, w1, w2, np.asarray(u_seq[t]), np.asarray(c_seq[t]), np.asarray(s), 0.05)
    np.testing.assert_allclose(final, ref, atol=1e-6)

    # gradient of a loss through the whole scanned rule w.r.t. the rate
    grad = jax.grad(lambda r: jnp.sum((rollout(r) - w2) ** 2))(0.05)
    assert np.isfinite(grad) and grad != 0.0


# --- properties --------------------------------------------------------------------

unit = st.floats(0.0, 1.0, allow_nan=False)


def fraction_between(w, w1, w2):
    """Where w lies on the segment w' -> w'' (0 = w', 1 = w''), entry by entry."""
    span = w2 - w1
    return np.where(np.abs(span) > 1e-12, (w - w1) / np.where(np.abs(span) > 1e-12, span, 1.0), 0.0)


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 2**31 - 1), rate=unit, steps=st.integers(1, 60))
def test_weights_stay_between_anchors(seed, rate, steps):
    rng = np.random.default_rng(seed)
    w_us, w, w1, w2, _, _, s = random_case(rng)
    for _ in range(steps):
        u = rng.uniform(0, 1, 5) * (rng.uniform(0, 1, 5) < 0.5)
        c = rng.uniform(0, 1, 16) * (rng.uniform(0, 1, 16) < 0.5)
        w = np.asarray(asp_update(w, w1, w2, u, c, s, rate))
        lam = fraction_between(w, w1, w2)
        assert np.all(lam >= -1e-9) and np.all(lam <= 1 + 1e-9)


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**31 - 1), rate=unit)
def test_rate_zero_or_no_touch_leaves_w_unchanged(seed, rate):
    rng = np.random.default_rng(seed)
    _, w, w1, w2, u, c, s = random_case(rng)
    np.testing.assert_array_equal(asp_update(w, w1, w2, u, c, s, 0.0), w)
    np.testing.assert_array_equal(asp_update(w, w1, w2, np.zeros(5), c, s, rate), w)


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**31 - 1), rate=st.floats(0.01, 1.0))
def test_full_cs_moves_toward_target_and_no_cs_toward_init(seed, rate):
    rng = np.random.default_rng(seed)
    _, w, w1, w2, _, _, s = random_case(rng)
    u = np.ones(5)
    active = s.sum(axis=1) > 0
    lam = fraction_between(w, w1, w2)

    up = fraction_between(np.asarray(asp_update(w, w1, w2, u, np.ones(16), s, rate)), w1, w2)
    assert np.all(up[:, active] >= lam[:, active] - 1e-12)  # toward w''
    assert np.all(up <= 1 + 1e-9)  # never past it

    down = fraction_between(np.asarray(asp_update(w, w1, w2, u, np.zeros(16), s, rate)), w1, w2)
    assert np.all(down[:, active] <= lam[:, active] + 1e-12)  # toward w'
    assert np.all(down >= -1e-9)  # never past it


# --- acquisition and extinction -----------------------------------------------------


@pytest.mark.parametrize("rate", [0.01, 0.1, 0.5])
def test_acquisition_then_extinction_follow_closed_form(rate):
    """One CS (c_1, sensitive to u_1 only) paired with u_1 every step.

    Eq. 8 with c = 1, sum_k s'_jk u_k = 1 gives (w - w'') <- (1 - alpha)(w - w''), so
    w reaches 95 % of w'' after n = ceil(log 0.05 / log(1 - alpha)) steps; with c = 0
    extinction shrinks (w - w') by (1 - alpha) per step, reaching 5 % after as many.
    """
    s = np.array([[1.0, 0.0]])  # q = 1, p = 2
    w_us = np.array([[1.5, -0.3], [-2.0, 0.7], [0.4, 0.1]])
    w1 = np.zeros((3, 1))
    w2 = np.asarray(target_weights(w_us, s))
    n_expected = math.ceil(math.log(0.05) / math.log(1.0 - rate))

    w, n = w1, 0
    while np.min(fraction_between(w, w1, w2)) < 0.95:
        w = np.asarray(asp_update(w, w1, w2, np.array([1.0, 0.0]), np.array([1.0]), s, rate))
        n += 1
        assert n <= 10 * n_expected
    assert n == n_expected
    np.testing.assert_allclose(w, w2 + (1 - rate) ** n * (w1 - w2), atol=1e-9)

    m = 0
    while np.max(np.abs(fraction_between(w, w1, w2))) > 0.05:
        w = np.asarray(asp_update(w, w1, w2, np.array([1.0, 0.0]), np.array([0.0]), s, rate))
        m += 1
        assert m <= 10 * n_expected
    lam_after = 1 - (1 - rate) ** n
    assert m == math.ceil(math.log(0.05 / lam_after) / math.log(1.0 - rate))


# --- the opt-in CS-without-US term -------------------------------------------------


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**31 - 1), rate=unit)
def test_dissociation_term_at_zero_is_eq8_bit_for_bit(seed, rate):
    with jax.enable_x64(False):  # float32, as the engine runs
        rng = np.random.default_rng(seed)
        _, w, w1, w2, u, c, s = (np.asarray(a, np.float32) for a in random_case(rng))
        f = jax.jit(asp_update)
        plain = f(w, w1, w2, u, c, s, rate)
        with_term = jax.jit(lambda *a: asp_update(*a, dissociation_rate=0.0))(w, w1, w2, u, c, s, rate)
        np.testing.assert_array_equal(plain, with_term)


def test_dissociation_term_decays_unpaired_cs_and_stays_in_range():
    rng = np.random.default_rng(5)
    w_us, _, w1, w2, _, _, s = random_case(rng)
    w = w1 + 0.8 * (w2 - w1)
    c = np.ones(16)
    u = np.zeros(5)  # CS without US
    unchanged = np.asarray(asp_update(w, w1, w2, u, c, s, 0.5))
    np.testing.assert_array_equal(unchanged, w)  # Eq. 8: no US, no change
    decayed = w
    step = jax.jit(lambda w: asp_update(w, w1, w2, u, c, s, 0.5, dissociation_rate=0.05))  # one program, not 200 eager dispatches of each op
    for _ in range(200):
        decayed = np.asarray(step(decayed))
        lam = fraction_between(decayed, w1, w2)
        assert np.all(lam >= -1e-9) and np.all(lam <= 1 + 1e-9)
    assert np.max(np.abs(fraction_between(decayed, w1, w2))) < 0.05  # back within 5 % of w'
    # with the US fully present the term vanishes: Eq. 8 again
    full = np.ones(5)
    np.testing.assert_allclose(asp_update(w, w1, w2, full, c, s, 0.3, 0.7)[:, s.sum(1) > 0], asp_update(w, w1, w2, full, c, s, 0.3)[:, s.sum(1) > 0], atol=1e-12)
