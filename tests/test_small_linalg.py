"""The unrolled small Cholesky (aspjax/sim/small_linalg.py) against LAPACK, and its use in Env.step."""

from unittest import mock

import jax
import jax.numpy as jnp
import jax.scipy.linalg
import numpy as np
import pytest

from aspjax.sim import env as env_module, small_linalg
from aspjax.sim.env import mjx
from rollouts import drive_robots, make_rollout, padded_env, rollout, rollout_inputs


def lapack_calls(jitted, *args) -> int:
    """LAPACK custom calls in the compiled program."""
    return jitted.lower(*args).compile().as_text().count('custom_call_target="lapack_')


def spd(n, seed):
    a = np.random.default_rng(seed).normal(size=(n, n))
    return (a @ a.T + n * np.eye(n)).astype(np.float32)


@pytest.mark.parametrize("n", [1, 2, 3, 5, small_linalg.MAX_UNROLLED_SIZE])
@pytest.mark.parametrize("lower", [False, True])
def test_factor_and_solve_equal_lapack_to_float32_rounding(n, lower):
    a = spd(n, n)
    b = np.random.default_rng(1).normal(size=(n,)).astype(np.float32)
    B = np.random.default_rng(2).normal(size=(n, 4)).astype(np.float32)
    want_f, _ = small_linalg._LAPACK_CHO_FACTOR(a, lower=lower)
    got_f, got_lower = jax.jit(lambda a: small_linalg.cho_factor(a, lower=lower))(a)
    assert got_lower == lower
    np.testing.assert_allclose(got_f, want_f, rtol=2e-6, atol=2e-6)
    for rhs in (b, B):
        want = np.linalg.solve(a.astype(np.float64), rhs.astype(np.float64))
        got = jax.jit(lambda f, r: small_linalg.cho_solve((f, lower), r))(got_f, rhs)
        assert got.shape == rhs.shape
        np.testing.assert_allclose(got, want, rtol=1e-5, atol=1e-5)


def test_not_positive_definite_gives_nan():
    factor, _ = small_linalg.cho_factor(jnp.asarray([[1.0, 2.0], [2.0, 1.0]]))
    assert np.isnan(np.asarray(factor)).any()


def test_larger_or_batched_matrices_go_to_lapack():
    big = spd(small_linalg.MAX_UNROLLED_SIZE + 1, 0)
    batch = np.stack([spd(3, 0), spd(3, 1)])
    for a in (big, batch):
        assert lapack_calls(jax.jit(lambda a: small_linalg.cho_factor(a)[0]), a) == 1
        np.testing.assert_array_equal(small_linalg.cho_factor(a)[0], small_linalg._LAPACK_CHO_FACTOR(a)[0])


def test_the_swap_lasts_only_the_context_and_survives_errors():
    original = jax.scipy.linalg.cho_factor, jax.scipy.linalg.cho_solve
    with pytest.raises(RuntimeError, match="inside"):
        with small_linalg.unrolled_cholesky():
            assert jax.scipy.linalg.cho_factor is small_linalg.cho_factor
            with small_linalg.unrolled_cholesky():  # nested: still swapped after the inner exit
                pass
            assert jax.scipy.linalg.cho_solve is small_linalg.cho_solve
            raise RuntimeError("inside")
    assert (jax.scipy.linalg.cho_factor, jax.scipy.linalg.cho_solve) == original


@pytest.mark.xdist_group("sim")  # tests/rollouts.py's programs, compiled once with tests/test_sim.py's
@pytest.mark.parametrize("drive", ["kinematic", "dynamic"])
def test_env_step_has_no_lapack_call_and_follows_plain_mjx_step(drive):
    """The compiled step holds no LAPACK custom call, and 300 steps into and along the
    corridor's walls stay within float32 rounding of plain mjx.step's trajectory."""
    env = padded_env("corridor", drive, slip_noise=0.0)
    speeds = np.repeat(np.asarray([[4.0, 4.0], [5.0, 3.0], [3.0, 6.0]])[:, None], 300, axis=1)
    inputs = rollout_inputs(env, env.start_poses, speeds)
    assert lapack_calls(rollout(drive, False), *inputs) == 0
    # Env.step with plain mjx.step, LAPACK's factorisations and all (the kinematic drive's closed form too)
    with mock.patch.object(env_module, "physics_step", mjx.step), mock.patch.object(env_module, "kinematic_physics_step", mjx.step):
        reference = make_rollout(drive)
        assert lapack_calls(reference, *inputs) >= 6  # 2 factorisations and 4 solves per step at least
        want = drive_robots(env, env.start_poses, speeds, program=reference)[0]  # traced inside the patch too
    got = drive_robots(env, env.start_poses, speeds)[0]
    moved = np.abs(want[:, -1, :2] - want[:, 0, :2]).max()
    assert moved > 0.5  # the robots went somewhere (and into walls: the corridor is 0.6 m wide)
    np.testing.assert_allclose(got, want, atol=1e-4)
