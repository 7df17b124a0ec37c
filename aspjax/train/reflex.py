"""The touch reflex as a data set, and backprop training of the network on it."""

from __future__ import annotations

import dataclasses
import itertools

import jax
import jax.numpy as jnp
import numpy as np

from aspjax.decoding import data_field, require
from aspjax.numerics import jit_small
from aspjax.sim.robot import reflex_wheel_speeds
from aspjax.train.network import N_TOUCH, Params, apply, extend_inputs, init_params


@dataclasses.dataclass(frozen=True)
class TrainConfig:
    """Training settings (the sweep config's ``train:`` section; ``aspjax-train`` reads them
    from YAML or flags). Every field is per-trial data in a study: networks of any size are
    padded to a common width (:func:`aspjax.trial.padded_hidden`)."""

    hidden: int = data_field(10)  # tanh units; MATLAB feedforwardnet's default (FACTS)
    seed: int = data_field(0)
    steps: int = data_field(4000)  # full-batch Adam steps
    learning_rate: float = data_field(0.01)
    tolerance: float = data_field(0.05)  # rad/s, every pattern must be within this of its target

    def __post_init__(self):
        require(1 <= self.hidden <= 1024, "hidden", f"must be in 1..1024 (every trial carries hidden x 16 conditioned weights), got {self.hidden!r}")
        require(-2**63 <= self.seed < 2**63, "seed", f"must be a 64-bit integer (jax.random.key), got {self.seed!r}")
        require(1 <= self.steps <= 10**7, "steps", f"must be in 1..10000000 Adam steps, got {self.steps!r}")
        require(0 < self.learning_rate <= 1, "learning_rate", f"must be in (0, 1], got {self.learning_rate!r}")
        require(0 < self.tolerance <= 10, "tolerance", f"must be in (0, 10] rad/s, got {self.tolerance!r}")


def reflex_dataset() -> tuple[np.ndarray, np.ndarray]:
    """All 32 bumper patterns (u1...u5) and their target wheel speeds (left, right) in rad/s."""
    patterns = np.array(list(itertools.product([0.0, 1.0], repeat=N_TOUCH)))
    return patterns, reflex_wheel_speeds(patterns)


def train_touch_network(config: TrainConfig = TrainConfig()) -> Params:
    """Backprop (Adam, MSE, full batch) on the 32 touch patterns with the 5 touch inputs
    only, then extended with 16 zero-weight distance inputs (w' = 0). Deterministic, and the
    same bits on AVX-512 and AVX2 processors (:func:`aspjax.numerics.jit_small`)."""
    # each step one small program (eager ops would compile one program apiece: ~1 s of a first run)
    params = jit_small(lambda key: init_params(key, config.hidden, N_TOUCH))(jax.random.key(config.seed))
    return jit_small(lambda p: extend_inputs(_train(p, config)))(params)


def train_touch_networks(config: TrainConfig, seeds) -> Params:
    """The networks of :func:`train_touch_network` for each training seed in ``seeds`` (in
    place of ``config.seed``), trained together: one ``vmap``-ped jit, stacked on a leading
    axis. Network i is the same bits as trained alone (tests/test_networks.py)."""
    keys = jax.vmap(jax.random.key)(jnp.asarray(list(seeds), jnp.uint32))
    params = jax.vmap(lambda key: init_params(key, config.hidden, N_TOUCH))(keys)
    return jax.vmap(extend_inputs)(jit_small(jax.vmap(lambda p: _train(p, config)))(params))


def _train(params: Params, config: TrainConfig) -> Params:
    """``config.steps`` full-batch Adam steps from ``params`` on the reflex data set."""
    import optax  # here, not with the module: a run whose networks are cached never trains (0.17 s of imports)

    x, y = (jnp.asarray(a, jnp.float32) for a in reflex_dataset())
    schedule = optax.cosine_decay_schedule(config.learning_rate, config.steps, alpha=0.01)
    opt = optax.adam(schedule)

    def loss(p):
        return jnp.mean((jax.vmap(apply, (None, 0))(p, x) - y) ** 2)

    def step(carry, _):
        p, state = carry
        grads = jax.grad(loss)(p)
        updates, state = opt.update(grads, state, p)
        return (optax.apply_updates(p, updates), state), None

    (params, _), _ = jax.lax.scan(step, (params, opt.init(params)), None, length=config.steps)
    return params


def pattern_table(params: Params) -> list[tuple[tuple[int, ...], np.ndarray, np.ndarray, float]]:
    """(pattern, target, output, max abs error) for each of the 32 touch patterns,
    with the distance inputs at 0."""
    x, y = reflex_dataset()
    full = np.concatenate([x, np.zeros((len(x), params.w1.shape[1] - N_TOUCH))], axis=1)
    out = np.asarray(jax.vmap(apply, (None, 0))(params, jnp.asarray(full, jnp.float32)))
    return [(tuple(int(v) for v in p), t, o, float(np.abs(o - t).max())) for p, t, o in zip(x, y, out)]
