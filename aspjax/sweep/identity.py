"""Who each trial is: its (variant, network, start pose, rate, seed) identity, in one fixed
order, and its PRNG key, derived from that identity alone (:func:`trial_key`), so a trial
draws the same numbers whatever else shares its batch, its device or its run. The network
is part of the identity only in a run that replicates over networks (``networks:``): a run
of one network keeps the identities and keys it had before networks were a factor."""

from __future__ import annotations

import dataclasses
import functools

import jax
import jax.numpy as jnp
import numpy as np

from aspjax.numerics import jit_small
from aspjax.sweep.config import SweepConfig


def rate_code(rate: float) -> int:
    """A rate's integer identity for key derivation (exact for rates given to 1e-9); a rate
    of 2**32 / 1e9 (about 4.29) or more has a code past 32 bits, folded in as two words
    (:func:`trial_key`'s ``rate_high``)."""
    return int(round(float(rate) * 1e9))


def trial_key(base_seed: int, pose_number, rate_id, seed, network=None, rate_high=None) -> jax.Array:
    """The key of trial (start pose, rate, seed[, network]), independent of everything else.

    ``rate_id`` is :func:`rate_code` of the rate (its low 32 bits; ``rate_high``, the rest,
    is folded in after it for a rate whose code needs more, None below: every other key is
    as before); ``network`` the training seed of the trial's reflex network, folded in last
    (None: a run of one network); the parts may be traced (vmap over trials).
    """
    key = jax.random.key(base_seed)
    for part in (pose_number, rate_id) + (() if rate_high is None else (rate_high,)) + (seed,) + (() if network is None else (network,)):
        key = jax.random.fold_in(key, part)
    return key


@dataclasses.dataclass(frozen=True)
class Identities:
    pose_number: np.ndarray  # (n,) start pose: 1-based named pose, or RANDOM_POSE_BASE + i for random pose i
    rate: np.ndarray  # (n,) association rate
    seed: np.ndarray  # (n,) run index 0..seeds-1 (at rate 0 up to seeds + placebo_seeds - 1: the placebo's own runs)
    variant: np.ndarray  # (n,) index of the trial's variant in the run (0 for a plain sweep)
    network: np.ndarray | None = None  # (n,) training seed of the trial's reflex network; None: a run of one network (``networks:`` unset)

    FIELDS = ("pose_number", "rate", "seed", "variant", "network")

    def __len__(self) -> int:
        return len(self.rate)

    def take(self, rows) -> "Identities":
        return Identities(*(None if getattr(self, f) is None else getattr(self, f)[rows] for f in self.FIELDS))

    def key_data(self, base_seed: int) -> np.ndarray:
        """(n, key words) raw data of every trial's :func:`trial_key`. The variant is not part
        of it: the same (network, start, rate, seed) draws the same noise in every variant
        (common random numbers, so variants are compared trial by trial)."""
        codes = np.array([rate_code(r) for r in self.rate], np.uint64)
        parts = (jnp.asarray(self.pose_number, jnp.uint32), jnp.asarray(codes & 0xFFFFFFFF, jnp.uint32), jnp.asarray(self.seed, jnp.uint32),
                 None if self.network is None else jnp.asarray(self.network, jnp.uint32))
        data = np.array(_key_data(base_seed, *parts))
        high = codes >> 32
        if high.any():  # rates of 4.29 and more: one more word
            rows = np.flatnonzero(high)
            wide = _key_data(base_seed, *(None if p is None else p[rows] for p in parts), jnp.asarray(high[rows], jnp.uint32))
            data[rows] = np.asarray(wide)
        return data


@functools.partial(jit_small, static_argnums=0)  # one program: eager, the fold-ins cost ~0.5 s a run
def _key_data(base_seed: int, pose_number, rate_id, seed, network=None, rate_high=None) -> jax.Array:
    return jax.random.key_data(jax.vmap(functools.partial(trial_key, base_seed))(pose_number, rate_id, seed, network, rate_high))


def concatenate(parts: list["Identities"], order: np.ndarray | None = None) -> Identities:
    """The identities of ``parts`` one after another (then taken in ``order``)."""
    def field(f):
        if getattr(parts[0], f) is None:
            return None
        values = np.concatenate([getattr(p, f) for p in parts])
        return values if order is None else values[order]
    return Identities(*(field(f) for f in Identities.FIELDS))


def trial_identities(config: SweepConfig, variants=(0,), configs: list[SweepConfig] | None = None) -> Identities:
    """The trials of ``variants`` (indices into the run's variants) in a fixed order:
    variant, then network (its training seed, in ``config.network_seeds`` order), then start
    pose, then rate, then seed: networks and starts crossed, every network from every
    start. Each variant's rates and networks its own config's (``configs``, one per
    variant listed; default ``config``'s for all): as many networks in every variant (the
    run's ``networks:``), seeded from the variant's own ``train.seed``. Rate 0 runs
    ``placebo_seeds`` seeds more than the others: the placebo's fresh trials, after the
    design's own (:meth:`aspjax.sweep.results.Results.design`)."""
    own_configs = configs if configs is not None else [config] * len(variants)
    grid = [(v, n, p, r, s) for v, c in zip(variants, own_configs) for n in (c.network_seeds or (-1,))
            for p in config.pose_numbers for r in c.rates for s in range(config.seeds + (c.placebo_seeds if r == 0.0 else 0))]
    v, n, p, r, s = zip(*grid)
    return Identities(np.array(p, np.int32), np.array(r, np.float32), np.array(s, np.int32), np.array(v, np.int32),
                      None if config.network_seeds is None else np.array(n, np.int32))
