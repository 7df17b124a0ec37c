"""Where each trial lives: the trial mesh over devices and processes, the padded trial
order, and moving rows between this host and the global arrays.

Gathers use ``jax.experimental.multihost_utils.process_allgather`` on arrays over the
trial mesh. Its host-local forms (``process_allgather`` of a NumPy value,
``sync_global_devices``) are not used: they lay ``jax.devices()`` out as
``(process_count, local_device_count)``, which fails when the processes expose different
numbers of devices, a layout the sweep supports (each process then uses as many as the
one with the fewest). The minimum and the barrier below gather over the trial mesh instead.
"""

from __future__ import annotations

import dataclasses
import functools

import jax
import numpy as np


def trial_sharding(devices: int | None) -> jax.sharding.NamedSharding:
    """A 1-D mesh with the trial axis split over it: ``devices`` local devices of every
    process (default: as many as the process with the fewest has), ordered by process, so
    each process owns one contiguous block of trials."""
    per_process = [sorted((d for d in jax.devices() if d.process_index == p), key=lambda d: d.id) for p in range(jax.process_count())]
    fewest = min(len(mine) for mine in per_process)
    n = fewest if devices is None else devices
    if not 1 <= n <= fewest:
        raise ValueError(f"--devices must be between 1 and {fewest} (the local devices), got {n}")
    mesh = jax.sharding.Mesh(np.array([d for mine in per_process for d in mine[:n]]), ("trials",))
    return jax.sharding.NamedSharding(mesh, jax.sharding.PartitionSpec("trials"))


def padded_trials(n_trials: int, n_devices: int, block: int) -> int:
    """The batch size after padding: a whole number of blocks on every device."""
    per = n_devices * block
    return -(-n_trials // per) * per


def to_global(x: np.ndarray, sharding) -> jax.Array:
    """A host array holding (at least) this process's rows -> a global array over the mesh."""
    x = np.asarray(x)
    return jax.make_array_from_callback(x.shape, sharding, lambda idx: x[idx])


def to_host(x: jax.Array) -> np.ndarray:
    """A global array -> the whole array on this host (an all-gather across processes)."""
    if jax.process_count() == 1:
        return np.asarray(x)
    from jax.experimental import multihost_utils

    return np.asarray(multihost_utils.process_allgather(x, tiled=True))


def process_min(value: int, sharding) -> int:
    """The smallest of every process's ``value`` (a gather over the trial mesh, so also a
    barrier); ``value`` itself for one process."""
    if jax.process_count() == 1:
        return value
    return int(to_host(to_global(np.full(sharding.mesh.size, value, np.int64), sharding)).min())


def sync_processes(sharding) -> None:
    """A barrier across processes: no process goes on before all have come here."""
    process_min(0, sharding)


@dataclasses.dataclass(frozen=True)
class TrialLayout:
    """The trials of a sweep on the trial mesh: ``n_trials`` real ones in their fixed order,
    then copies of trial 0 up to a whole number of blocks of ``block`` on every device."""

    sharding: jax.sharding.NamedSharding
    n_trials: int
    block: int

    @property
    def n_devices(self) -> int:
        return self.sharding.mesh.size

    @functools.cached_property
    def order(self) -> np.ndarray:
        """Row -> trial index (padding rows repeat trial 0)."""
        pad = padded_trials(self.n_trials, self.n_devices, self.block) - self.n_trials
        return np.concatenate([np.arange(self.n_trials), np.zeros(pad, np.int64)])

    @property
    def n_padded(self) -> int:
        return len(self.order)

    @property
    def single(self) -> bool:
        return jax.process_count() == 1

    @functools.cached_property
    def own(self) -> slice:
        """The contiguous block of (padded) rows this process's devices hold."""
        rows = [idx[0].indices(self.n_padded) for idx in self.sharding.addressable_devices_indices_map((self.n_padded,)).values()]
        return slice(min(r[0] for r in rows), max(r[1] for r in rows))

    @property
    def checkpoint_rows(self) -> list[int]:
        """The rows a checkpoint holds: one process keeps the unpadded trials (any device
        count resumes it); several keep their own rows."""
        return [0, self.n_trials] if self.single else [self.own.start, self.own.stop]

    def put(self, per_trial: np.ndarray) -> jax.Array:
        """A host array of every trial (n_trials, ...) -> the padded global array."""
        return to_global(np.asarray(per_trial)[self.order], self.sharding)

    def gather(self, tree):
        """Global arrays -> host arrays of the real trials (n_trials, ...), on every process."""
        return jax.tree_util.tree_map(lambda x: to_host(x)[: self.n_trials], tree)

    def local_rows(self, tree):
        """This process's checkpoint rows of every leaf, on the host."""
        def rows(x):
            shards = sorted(x.addressable_shards, key=lambda sh: sh.index[0].start or 0)
            block = np.concatenate([np.asarray(sh.data) for sh in shards])
            return block[: self.n_trials] if self.single else block

        return jax.tree_util.tree_map(rows, tree)

    def from_local_rows(self, tree):
        """The inverse of :meth:`local_rows`: checkpoint rows -> global arrays."""
        def full(x):
            x = np.asarray(x)
            out = np.zeros((self.n_padded,) + x.shape[1:], x.dtype)
            if self.single:
                out[:] = x[self.order]
            else:
                out[self.own] = x
            return to_global(out, self.sharding)

        return jax.tree_util.tree_map(full, tree)
