"""Who each trial is: its (variant, start pose, rate, seed) identity, in one fixed order,
and its PRNG key, derived from that identity alone (:func:`trial_key`), so a trial draws
the same numbers whatever else shares its batch, its device or its run."""

from __future__ import annotations

import dataclasses
import functools

import jax
import jax.numpy as jnp
import numpy as np

from aspjax.numerics import jit_small
from aspjax.sweep.config import SweepConfig


def rate_code(rate: float) -> int:
    """A rate's integer identity for key derivation (exact for rates given to 1e-9)."""
    return int(round(float(rate) * 1e9))


def trial_key(base_seed: int, pose_number, rate_id, seed) -> jax.Array:
    """The key of trial (start pose, rate, seed), independent of everything else.

    ``rate_id`` is :func:`rate_code` of the rate; the parts may be traced (vmap over trials).
    """
    key = jax.random.key(base_seed)
    for part in (pose_number, rate_id, seed):
        key = jax.random.fold_in(key, part)
    return key


@dataclasses.dataclass(frozen=True)
class Identities:
    pose_number: np.ndarray  # (n,) start pose: 1-based named pose, or RANDOM_POSE_BASE + i for random pose i
    rate: np.ndarray  # (n,) association rate
    seed: np.ndarray  # (n,) run index 0..seeds-1
    variant: np.ndarray  # (n,) index of the trial's variant in the run (0 for a plain sweep)

    def __len__(self) -> int:
        return len(self.rate)

    def take(self, rows) -> "Identities":
        return Identities(self.pose_number[rows], self.rate[rows], self.seed[rows], self.variant[rows])

    def key_data(self, base_seed: int) -> np.ndarray:
        """(n, key words) raw data of every trial's :func:`trial_key`. The variant is not part
        of it: the same (start, rate, seed) draws the same noise in every variant (common
        random numbers, so variants are compared trial by trial)."""
        return np.asarray(_key_data(base_seed, jnp.asarray(self.pose_number, jnp.uint32),
                                    jnp.asarray([rate_code(r) for r in self.rate], jnp.uint32), jnp.asarray(self.seed, jnp.uint32)))


@functools.partial(jit_small, static_argnums=0)  # one program: eager, the fold-ins cost ~0.5 s a run
def _key_data(base_seed: int, pose_number, rate_id, seed) -> jax.Array:
    return jax.random.key_data(jax.vmap(functools.partial(trial_key, base_seed))(pose_number, rate_id, seed))


def trial_identities(config: SweepConfig, variants=(0,), configs: list[SweepConfig] | None = None) -> Identities:
    """The trials of ``variants`` (indices into the run's variants) in a fixed order:
    variant, then start pose, then rate, then seed; each variant's rates its own config's
    (``configs``, one per variant listed; default ``config``'s for all)."""
    rates = [c.rates for c in configs] if configs is not None else [config.rates] * len(variants)
    grid = [(v, p, r, s) for v, own in zip(variants, rates) for p in config.pose_numbers for r in own for s in range(config.seeds)]
    v, p, r, s = zip(*grid)
    return Identities(np.array(p, np.int32), np.array(r, np.float32), np.array(s, np.int32), np.array(v, np.int32))
