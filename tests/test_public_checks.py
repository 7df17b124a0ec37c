"""The public functions check their arguments' shapes and dtypes when traced (nothing per
step) and fail with one ValueError that names the function, the argument, the shape it
must have and the one given: asp_update, every built-in rule's init and update, make_trial
and aspjax.sweep.run."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from aspjax.plasticity import RULES, TABLE_1_SENSITIVITY, Synapses, asp_update, target_weights

H, Q, P = 10, 16, 5


def _arrays():
    rng = np.random.default_rng(0)
    w_us = jnp.asarray(rng.normal(size=(H, P)), jnp.float32)
    s = jnp.asarray(TABLE_1_SENSITIVITY, jnp.float32)
    w_init = jnp.zeros((H, Q), jnp.float32)
    return w_us, w_init, target_weights(w_us, s), s, jnp.asarray(rng.uniform(size=P), jnp.float32), jnp.asarray(rng.uniform(size=Q), jnp.float32)


def _message(excinfo) -> str:
    text = str(excinfo.value)
    assert "\n" not in text
    return text


def test_asp_update_names_the_transposed_sensitivity():
    w_us, w_init, w_target, s, u, c = _arrays()
    with pytest.raises(ValueError) as excinfo:
        asp_update(w_init, w_init, w_target, u, c, s.T, 0.1)
    assert _message(excinfo) == "asp_update: argument 'sensitivity' must have shape (q, p) = (16, 5), got (5, 16)"
    with pytest.raises(ValueError, match=r"asp_update: argument 'c' must have shape \(q,\) = \(16,\), got \(5,\)"):
        jax.jit(asp_update)(w_init, w_init, w_target, u, u, s, 0.1)  # traced: the same message
    with pytest.raises(ValueError, match=r"argument 'rate' must have shape a scalar or \(q,\) = \(16,\), got \(5,\)"):
        asp_update(w_init, w_init, w_target, u, c, s, jnp.ones(5))
    with pytest.raises(ValueError, match=r"argument 'w' must be a floating-point array, got dtype int32"):
        asp_update(jnp.zeros((H, Q), jnp.int32), w_init, w_target, u, c, s, 0.1)
    # the right shapes pass, under vmap too (the checks see one trial's shapes)
    batched = jax.vmap(lambda w, u, c: asp_update(w, w_init, w_target, u, c, s, 0.1))
    assert batched(jnp.stack([w_init] * 3), jnp.stack([u] * 3), jnp.stack([c] * 3)).shape == (3, H, Q)


@pytest.mark.parametrize("kind", sorted(RULES))
def test_every_built_in_rule_checks_init_and_update(kind):
    w_us, w_init, w_target, s, u, c = _arrays()
    rule = RULES[kind].build(0.1)
    good = Synapses(w_us, w_init, w_target, s)
    state = rule.init(good)
    h = jnp.zeros(H, jnp.float32)
    assert rule.update(state, u, c, h, good).w.shape == (H, Q)
    with pytest.raises(ValueError) as excinfo:
        rule.init(Synapses(w_us, w_init, w_target, s.T))
    assert _message(excinfo) == "init: argument 'synapses.sensitivity' must have shape (q, p) = (16, 5), got (5, 16)"
    with pytest.raises(ValueError, match=r"update: argument 'h' must have shape \(H,\) = \(10,\), got \(16,\)"):
        rule.update(state, u, c, c, good)
    with pytest.raises(ValueError, match=r"update: argument 'u' must have shape \(p,\) = \(5,\), got \(16,\)"):
        jax.jit(rule.update)(state, c, c, h, good)


def test_make_trial_names_its_argument():
    from aspjax.sim import EnvConfig, make_env
    from aspjax.train.network import init_params
    from aspjax.trial import make_trial

    env = make_env(EnvConfig())
    net = init_params(jax.random.key(0), 10)
    with pytest.raises(ValueError) as excinfo:
        make_trial(env, net, np.asarray(TABLE_1_SENSITIVITY).T)
    assert _message(excinfo) == "make_trial: argument 'sensitivity' must have shape (16, 5), got (5, 16)"
    with pytest.raises(ValueError, match=r"make_trial: argument 'net.b1' must have shape \(H,\) = \(10,\), got \(3,\)"):
        make_trial(env, net._replace(b1=jnp.zeros(3)), TABLE_1_SENSITIVITY)


@pytest.mark.parametrize("argument, value", [("config", {"rates": [0.1]}), ("wave_trials", 0), ("stop_after_chunks", -1), ("devices", 1.5)])
def test_sweep_run_names_its_argument(argument, value, root):
    from aspjax.sweep import load_config, run

    config = load_config(root / "configs" / "smoke.yaml")
    kwargs = {"config": config, argument: value}
    with pytest.raises(ValueError, match=rf"^run: argument '{argument}' must be"):
        run(**kwargs)
