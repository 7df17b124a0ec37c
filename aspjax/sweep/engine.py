"""The sweep engine: every trial of a config as ONE batched rollout.

``jit(shard_map(lax.map(vmap(scan(trial.step)))))`` over all (start pose, rate, seed)
trials: the trial axis sharded over the devices, each device's share in fixed-size blocks
(:func:`blockwise`), run in chunks of simulated time with a checkpoint after each. Keys come
from each trial's identity (:func:`trial_key`), and the blocks make the arithmetic
independent of the device layout, so results do not depend on the number of devices or
processes, the chunking or resumes.
"""

from __future__ import annotations

import dataclasses
import functools
import json
import os
import pathlib
import sys
import time
from typing import Callable

import jax
import jax.numpy as jnp
import numpy as np

from aspjax.sim import make_env
from aspjax.sweep.config import SweepConfig
from aspjax.train.io import load_params
from aspjax.train.network import Params
from aspjax.train.reflex import TrainConfig, train_touch_network
from aspjax.trial import TrialState, degree_of_association, explored_area, make_trial

CHECKPOINT = "checkpoint.npz"
#: What each trace record holds, every ``record_every`` steps.
RECORDS = ("xy", "collisions", "association", "speed_sum", "conditioned", "touching")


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
    pose_number: np.ndarray  # (n,) 1-based start pose
    rate: np.ndarray  # (n,) association rate
    seed: np.ndarray  # (n,) run index 0..seeds-1

    def __len__(self) -> int:
        return len(self.rate)


def trial_identities(config: SweepConfig) -> Identities:
    """All trials in a fixed order: start pose, then rate, then seed."""
    grid = [(p, r, s) for p in config.start_poses for r in config.rates for s in range(config.seeds)]
    p, r, s = zip(*grid)
    return Identities(np.array(p, np.int32), np.array(r, np.float32), np.array(s, np.int32))


def chunk_plan(config: SweepConfig) -> list[tuple[int, int]]:
    """Chunks as (records, tail steps): each chunk runs records * record_every + tail steps.

    Prefers a chunk length that divides the trial evenly (one compile); otherwise the last
    chunk is shorter (a second compile).
    """
    total, every = config.total_steps, config.record_every
    target = max(every, int(round(config.chunk_seconds / config.control_dt / every)) * every)
    candidates = [c for c in range(every, total + 1, every) if total % c == 0 and 0.5 * target <= c <= 1.5 * target]
    chunk = min(candidates, key=lambda c: abs(c - target)) if candidates else min(target, total)
    plan, done = [], 0
    while done < total:
        n = min(chunk, total - done)
        plan.append((n // every, n % every))
        done += n
    return plan


@dataclasses.dataclass
class Results:
    """What a sweep produced. Arrays are per trial (n,) unless noted."""

    config: SweepConfig
    ids: Identities
    metrics: dict[str, np.ndarray]  # name -> (n,)
    trace_xy: np.ndarray  # (n, records, 2) axle position every record_every steps
    trace_collisions: np.ndarray  # (n, records) collisions so far
    trace_association: np.ndarray  # (n, records) degree of association
    trace_speed_sum: np.ndarray  # (n, records) left + right wheel speed commanded (rad/s)
    trace_conditioned: np.ndarray  # (n, records) mean conditioned input (the bell, or mean sonar / 1024)
    trace_touching: np.ndarray  # (n, records) any bumper touching
    failed: np.ndarray  # (n,) bool
    failed_step: np.ndarray  # (n,) int, -1 if not failed
    timing: dict[str, float]
    network: Params


def differing_results(a: Results, b: Results) -> list[str]:
    """The traces and metrics in which two sweeps' results are not bit-identical (NaN equal)."""
    bad = [f"trace_{name}" for name in RECORDS if not np.array_equal(getattr(a, f"trace_{name}"), getattr(b, f"trace_{name}"))]
    return bad + [k for k in a.metrics if not np.array_equal(a.metrics[k], b.metrics[k], equal_nan=True)]


def load_network(config: SweepConfig) -> Params:
    if config.network is not None:
        return load_params(config.network)[0]
    t = config.train
    return train_touch_network(TrainConfig(hidden=t.hidden, seed=t.seed, steps=t.steps))


def blockwise(fn: Callable, block: int, sharding: jax.sharding.NamedSharding) -> Callable:
    """``fn`` (a batched function of ``block`` trials) over a trial axis sharded on ``sharding``'s
    mesh: each device runs its share as ``lax.map`` over blocks of ``block`` trials.

    Every device therefore executes the same compiled block, whatever the number of devices
    or processes, and a trial sits at the same place in its block: its arithmetic, rounding
    included, does not depend on the layout. (XLA's CPU backend rounds some vectorised
    operations differently for another batch size.) Each device's share must be a multiple
    of ``block``; every argument and result has the trial axis first.
    """
    spec = jax.sharding.PartitionSpec(sharding.spec[0])

    def local(*args):
        n = jax.tree_util.tree_leaves(args)[0].shape[0]
        split = lambda x: x.reshape((n // block, block) + x.shape[1:])
        out = jax.lax.map(lambda blk: fn(*blk), jax.tree_util.tree_map(split, args))
        return jax.tree_util.tree_map(lambda x: x.reshape((n,) + x.shape[2:]), out)

    # check_vma off: MJX's solver has lax.cond branches the varying-axis check rejects
    return jax.shard_map(local, mesh=sharding.mesh, in_specs=spec, out_specs=spec, check_vma=False)


def _make_chunk_fn(trial, record_every: int, block: int, sharding) -> Callable:
    def run_one(state: TrialState, rate, key, records: int, tail: int):
        def steps(s, n):
            return jax.lax.scan(lambda s, _: (trial.step(s, rate, key)[0], None), s, None, length=n)[0]

        def record(s, _):
            s = steps(s, record_every)
            return s, (
                s.sim.pose[:2], s.metrics.collisions, degree_of_association(s.w, trial.w_init, trial.w_target),
                s.speeds[0] + s.speeds[1], s.conditioned.mean(), s.touching,
            )

        state, rec = jax.lax.scan(record, state, None, length=records)
        if tail:
            state = steps(state, tail)
        return state, rec

    # every leaf (zero-size ones too) keeps the trial axis sharded, so chunk i's output
    # is exactly the input chunk i + 1 was compiled for
    @functools.partial(jax.jit, static_argnames=("records", "tail"), out_shardings=sharding)
    def chunk(states, rates, raw_keys, records: int, tail: int):
        def run_block(s, r, k):
            return jax.vmap(lambda s, r, k: run_one(s, r, jax.random.wrap_key_data(k), records, tail))(s, r, k)

        return blockwise(run_block, block, sharding)(states, rates, raw_keys)

    return chunk


class Progress:
    """A one-line progress bar on stderr (redrawn in place on a terminal)."""

    def __init__(self, total_s: float, n_trials: int, quiet: bool):
        self.total_s, self.n, self.quiet = total_s, n_trials, quiet
        self.tty = sys.stderr.isatty()

    def update(self, sim_s: float, steps_done: int, compute_s: float) -> None:
        if self.quiet:
            return
        frac = sim_s / self.total_s
        rate = steps_done * self.n / compute_s if compute_s > 0 else 0.0
        eta = (self.total_s - sim_s) / sim_s * compute_s if sim_s > 0 else float("nan")
        bar = "#" * int(frac * 30) + "-" * (30 - int(frac * 30))
        line = f"[{bar}] {sim_s:6.1f}/{self.total_s:.0f} s simulated | {self.n} trials | {rate:,.0f} env-steps/s | {eta:4.0f} s left"
        print(("\r" if self.tty else "") + line, end="" if self.tty else "\n", file=sys.stderr, flush=True)

    def done(self) -> None:
        if not self.quiet and self.tty:
            print(file=sys.stderr)


def previous_checkpoint(path: pathlib.Path) -> pathlib.Path:
    """Where a multi-process run keeps each process's checkpoint of the chunk before."""
    return path.with_name(path.stem + ".prev.npz")


def _save_checkpoint(path: pathlib.Path, chunks_done: int, fingerprint: str, rows: list[int], states, records: list,
                     keep_previous: bool = False) -> None:
    leaves = jax.tree_util.tree_leaves(states)
    arrays = {f"state_{i}": np.asarray(leaf) for i, leaf in enumerate(leaves)}
    for idx, name in enumerate(RECORDS):
        arrays[f"rec_{name}"] = np.concatenate([r[idx] for r in records], axis=1) if records else np.zeros((0,))
    meta = {"chunks_done": chunks_done, "fingerprint": fingerprint, "n_leaves": len(leaves), "rows": rows}
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "wb") as f:
        np.savez(f, meta=np.array(json.dumps(meta)), **arrays)
        f.flush()
        os.fsync(f.fileno())
    if keep_previous and path.exists():
        os.replace(path, previous_checkpoint(path))
    os.replace(tmp, path)


def _load_checkpoint(path: pathlib.Path, rows: list[int], template):
    with np.load(path, allow_pickle=False) as data:
        meta = json.loads(str(data["meta"]))
        leaves_t, treedef = jax.tree_util.tree_flatten(template)
        if meta["n_leaves"] != len(leaves_t):
            raise ValueError(f"{path}: checkpoint does not match this engine's state layout")
        if meta.get("rows", rows) != rows:
            raise ValueError(f"{path} holds trial rows {meta['rows'][0]}..{meta['rows'][1] - 1}, but this process now owns rows "
                             f"{rows[0]}..{rows[1] - 1}; restart every process with the devices it had (--cpu-devices, --devices) or pass --fresh")
        leaves = [jnp.asarray(data[f"state_{i}"], dtype=t.dtype) for i, t in enumerate(leaves_t)]
        records = []
        if meta["chunks_done"] > 0:
            records.append(tuple(data[f"rec_{name}"] for name in RECORDS))
    return meta, jax.tree_util.tree_unflatten(treedef, leaves), records


def checkpoint_meta(path: pathlib.Path) -> dict | None:
    """A checkpoint's metadata (chunks done, fingerprint, ...); None if absent or unreadable."""
    try:
        with np.load(path, allow_pickle=False) as data:
            return json.loads(str(data["meta"]))
    except Exception:  # unreadable checkpoint: treat as absent
        return None


def checkpoint_fingerprint(path: pathlib.Path) -> str | None:
    meta = checkpoint_meta(path)
    return None if meta is None else meta["fingerprint"]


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


def _to_global(x: np.ndarray, sharding) -> jax.Array:
    """A host array holding (at least) this process's rows -> a global array over the mesh."""
    x = np.asarray(x)
    return jax.make_array_from_callback(x.shape, sharding, lambda idx: x[idx])


def _to_host(x: jax.Array) -> np.ndarray:
    """A global array -> the whole array on this host (an all-gather across processes)."""
    if jax.process_count() == 1:
        return np.asarray(x)
    from jax.experimental import multihost_utils

    return np.asarray(multihost_utils.process_allgather(x, tiled=True))


def process_min(value: int, sharding) -> int:
    """The smallest of every process's ``value`` (each gathers a tiny array over the trial
    mesh, so it is also a barrier); ``value`` itself for one process."""
    if jax.process_count() == 1:
        return value
    return int(_to_host(_to_global(np.full(sharding.mesh.size, value, np.int64), sharding)).min())


def sync_processes(sharding) -> None:
    """A barrier across processes: no process goes on before all have come here."""
    process_min(0, sharding)


def _own_rows(sharding, n_padded: int) -> slice:
    """The contiguous block of (padded) trial rows this process's devices hold."""
    rows = [idx[0].indices(n_padded) for idx in sharding.addressable_devices_indices_map((n_padded,)).values()]
    return slice(min(r[0] for r in rows), max(r[1] for r in rows))


def checkpoint_name() -> str:
    """``checkpoint.npz`` for one process; one file per process otherwise."""
    if jax.process_count() == 1:
        return CHECKPOINT
    return f"checkpoint-{jax.process_index()}-of-{jax.process_count()}.npz"


def run(
    config: SweepConfig,
    out_dir: str | os.PathLike | None = None,
    quiet: bool = True,
    stop_after_chunks: int | None = None,
    devices: int | None = None,
) -> Results:
    """Run every trial of ``config`` as one batched rollout.

    The trial axis is sharded over ``devices`` local devices per process (all when None;
    see :func:`trial_sharding`) with ``jax.sharding``, and each device runs its share in
    blocks of ``config.trials_per_block`` trials (:func:`blockwise`), so the results are
    the same whatever the device or process count. The batch is padded to a whole number
    of blocks per device with copies of trial 0, dropped from the results. With
    ``out_dir`` a checkpoint is written there after each chunk and an existing one with the
    same config fingerprint is resumed (one process: whatever the device count; several:
    with the same layout). ``stop_after_chunks`` stops early (for tests of resuming); the returned
    Results then cover only the steps done.
    """
    t_start = time.perf_counter()
    env = make_env(config.arena, slip_noise=config.noise.slip, sonar_noise=config.noise.sonar)
    net = load_network(config)
    trial = make_trial(
        env, net, config.sensitivity_matrix(), clamp=config.clamp, conditioned=config.conditioned, bell=config.bell,
        blind_after=config.blind_after, dissociation_rate=config.dissociation_rate,
    )
    ids = trial_identities(config)
    sharding = trial_sharding(devices)
    n_trials, n_dev, block = len(ids), sharding.mesh.size, config.trials_per_block
    order = np.concatenate([np.arange(n_trials), np.zeros(padded_trials(n_trials, n_dev, block) - n_trials, np.int64)])  # pad with trial 0
    n_padded = len(order)
    own = _own_rows(sharding, n_padded)
    # the rows a checkpoint holds: one process keeps the unpadded trials, any layout resumes
    rows = [0, n_trials] if jax.process_count() == 1 else [own.start, own.stop]
    single = jax.process_count() == 1
    raw_keys = np.asarray(jax.random.key_data(jax.vmap(functools.partial(trial_key, config.base_seed))(
        jnp.asarray(ids.pose_number[order], jnp.uint32),
        jnp.asarray([rate_code(r) for r in ids.rate[order]], jnp.uint32),
        jnp.asarray(ids.seed[order], jnp.uint32),
    )))
    poses = _to_global(env.start_poses[ids.pose_number[order] - 1].astype(np.float32), sharding)
    rates = _to_global(ids.rate[order], sharding)
    keys = _to_global(raw_keys, sharding)
    states = jax.jit(blockwise(jax.vmap(trial.init), block, sharding), out_shardings=sharding)(poses)
    plan = chunk_plan(config)
    chunk = _make_chunk_fn(trial, config.record_every, block, sharding)

    def own_block(tree):
        """This process's rows of every state leaf (one process: the unpadded trials)."""
        def rows(x):
            shards = sorted(x.addressable_shards, key=lambda sh: sh.index[0].start or 0)
            block = np.concatenate([np.asarray(sh.data) for sh in shards])
            return block[:n_trials] if single else block
        return jax.tree_util.tree_map(rows, tree)

    def from_block(tree):
        def full(x):
            x = np.asarray(x)
            out = np.zeros((n_padded,) + x.shape[1:], x.dtype)
            if single:
                out[:] = x[order]
            else:
                out[own] = x
            return _to_global(out, sharding)
        return jax.tree_util.tree_map(full, tree)

    ckpt = None
    if out_dir is not None:
        pathlib.Path(out_dir).mkdir(parents=True, exist_ok=True)
        ckpt = pathlib.Path(out_dir) / checkpoint_name()
    chunks_done, records = 0, []
    usable = {}  # chunks done -> this process's checkpoint of this config
    for path in ([] if ckpt is None else [ckpt, previous_checkpoint(ckpt)]):
        meta = checkpoint_meta(path)
        if meta is not None and meta["fingerprint"] == config.fingerprint():
            usable.setdefault(meta["chunks_done"], path)
    # Every chunk ends in a gather across processes, so a kill leaves them at most one chunk
    # apart; each keeps its checkpoint of the chunk before, and all resume where all can.
    agreed = process_min(max(usable, default=0), sharding)
    if agreed > 0:
        if agreed not in usable:
            raise ValueError(f"{ckpt}: the processes' checkpoints have no chunk in common (this one holds {sorted(usable)}, "
                             f"another only {agreed}); pass --fresh")
        meta, saved, records = _load_checkpoint(usable[agreed], rows, own_block(states))
        states = from_block(saved)
        chunks_done = agreed

    # compile each distinct chunk shape ahead of time, so compile time is reported apart
    t0 = time.perf_counter()
    compiled = {shape: chunk.lower(states, rates, keys, records=shape[0], tail=shape[1]).compile() for shape in sorted(set(plan[chunks_done:]))}
    compile_s = time.perf_counter() - t0

    progress = Progress(config.duration, n_trials, quiet)
    every = config.record_every
    steps_done = sum(r * every + t for r, t in plan[:chunks_done])
    compute_s, steps_this_run = 0.0, 0
    for i in range(chunks_done, len(plan)):
        if stop_after_chunks is not None and i >= stop_after_chunks:
            break
        t0 = time.perf_counter()
        states, rec = compiled[plan[i]](states, rates, keys)
        rec = tuple(_to_host(r)[:n_trials] for r in rec)
        compute_s += time.perf_counter() - t0
        records.append(rec)
        n = plan[i][0] * every + plan[i][1]
        steps_done += n
        steps_this_run += n
        if ckpt is not None:
            _save_checkpoint(ckpt, i + 1, config.fingerprint(), rows, own_block(states), records, keep_previous=not single)
        progress.update(steps_done * config.control_dt, steps_this_run, compute_s)
    progress.done()

    states = jax.tree_util.tree_map(lambda x: _to_host(x)[:n_trials], states)
    m = states.metrics
    dt = config.control_dt
    metrics = {
        "collisions": m.collisions.astype(np.int64),
        "contact_time_s": m.contact_steps * dt,
        "explored_area_m2": explored_area(m.visited),
        "path_length_m": m.path_length.astype(np.float64),
        "dead_end_time_s": m.dead_end_steps * dt,
        "dead_end_turning_time_s": m.dead_end_turn_steps * dt,
        "trapped": m.trapped_step >= 0,
        "trapped_at_s": np.where(m.trapped_step >= 0, m.trapped_step * dt, np.nan),
        "mean_conditioned_weight": states.w.astype(np.float64).mean(axis=(1, 2)),
        # on the host's unpadded arrays: the same numbers whatever the device layout
        "degree_of_association": np.asarray(jax.jit(jax.vmap(degree_of_association, (0, None, None)))(states.w, trial.w_init, trial.w_target)).astype(np.float64),
    }
    cat = lambda k: np.concatenate([r[k] for r in records], axis=1) if records else np.zeros((len(ids), 0))
    failed_step = m.failed_step.astype(np.int64)
    timing = {"devices": n_dev, "block_trials": block, "padded_trials": n_padded, "compile_s": compile_s, "compute_s": compute_s, "wall_s": time.perf_counter() - t_start, "steps_this_run": steps_this_run, "steps_done": steps_done, "env_steps_per_s": steps_this_run * len(ids) / compute_s if compute_s else 0.0}
    return Results(config, ids, metrics, cat(0), cat(1), cat(2), cat(3), cat(4), cat(5), failed_step >= 0, failed_step, timing, net)


