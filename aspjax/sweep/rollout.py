"""The sweep engine: every trial of a config as ONE batched rollout.

``jit(shard_map(lax.map(vmap(scan(step + accumulate)))))`` over all (start pose, rate,
seed) trials: the trial axis sharded over the devices (:mod:`aspjax.sweep.processes`),
each device's share in fixed-size blocks (:func:`blockwise`), run in chunks of simulated
time with a checkpoint after each (:mod:`aspjax.sweep.checkpoints`). Keys come from each
trial's identity (:func:`trial_key`), and the blocks make the arithmetic independent of
the device layout, so results do not depend on the number of devices or processes, the
chunking or resumes.
"""

from __future__ import annotations

import dataclasses
import functools
import os
import pathlib
import time
from typing import Callable, NamedTuple

import jax
import jax.numpy as jnp
import numpy as np

from aspjax import numerics
from aspjax.metrics import Metrics, degree_of_association, trial_columns
from aspjax.sim import Env, make_env
from aspjax.sweep import checkpoints
from aspjax.sweep.config import SweepConfig
from aspjax.sweep.processes import TrialLayout, trial_sharding
from aspjax.train.io import load_params
from aspjax.train.network import Params
from aspjax.train.reflex import train_touch_network
from aspjax.trial import StepRecord, Trial, make_trial, measured_step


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

    def key_data(self, base_seed: int) -> np.ndarray:
        """(n, key words) raw data of every trial's :func:`trial_key`."""
        keys = jax.vmap(functools.partial(trial_key, base_seed))(
            jnp.asarray(self.pose_number, jnp.uint32), jnp.asarray([rate_code(r) for r in self.rate], jnp.uint32),
            jnp.asarray(self.seed, jnp.uint32))
        return np.asarray(jax.random.key_data(keys))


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


def trace_sample(trial: Trial, record: StepRecord, metrics: Metrics) -> dict[str, jax.Array]:
    """What a sweep keeps of every ``record_every``-th step (``Results.traces``), by name."""
    return {
        "xy": record.pose[:2],  # axle position
        "collisions": metrics.collisions,  # so far
        "association": degree_of_association(record.weights, trial.w_init, trial.w_target),
        "speed_sum": record.speeds[0] + record.speeds[1],  # left + right commanded (rad/s)
        "conditioned": record.conditioned.mean(),  # the bell, or mean sonar / 1024
        "touching": jnp.any(record.touch > 0),
    }


@dataclasses.dataclass
class Results:
    """What a sweep produced. Arrays are per trial (n,) unless noted."""

    config: SweepConfig
    ids: Identities
    metrics: dict[str, np.ndarray]  # trials.csv column -> (n,)
    traces: dict[str, np.ndarray]  # trace_sample name -> (n, records, ...)
    failed: np.ndarray  # (n,) bool
    failed_step: np.ndarray  # (n,) int, -1 if not failed
    timing: dict[str, float]
    network: Params


def differing_results(a: Results, b: Results) -> list[str]:
    """The traces and metrics in which two sweeps' results are not bit-identical (NaN equal)."""
    bad = [f"trace {k}" for k in a.traces if not np.array_equal(a.traces[k], b.traces[k])]
    return bad + [k for k in a.metrics if not np.array_equal(a.metrics[k], b.metrics[k], equal_nan=True)]


class Progress(NamedTuple):
    """Reported after compiling and after every chunk (``run``'s ``on_progress``)."""

    steps_done: int  # control steps of every trial done, resumed ones included
    total_steps: int
    steps_this_run: int
    compute_s: float  # wall seconds spent simulating in this run
    n_trials: int


def load_network(config: SweepConfig) -> Params:
    """The config's network file, or the touch reflex trained with ``config.train``."""
    return load_params(config.network)[0] if config.network is not None else train_touch_network(config.train)


def build_trial(config: SweepConfig) -> tuple[Env, Params, Trial]:
    """The world, the network and the bound trial that ``config`` describes."""
    env = make_env(config.arena, config.world)
    net = load_network(config)
    trial = make_trial(env, net, config.sensitivity_matrix(), clamp=config.clamp, conditioned=config.conditioned,
                       bell=config.bell, blind_after=config.blind_after, dissociation_rate=config.dissociation_rate)
    return env, net, trial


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


def make_chunk_fn(trial: Trial, record_every: int, block: int, sharding) -> Callable:
    """``chunk(carry, rates, raw_keys, records, tail) -> (carry, traces)``: every trial runs
    ``records * record_every + tail`` steps; ``carry`` is (TrialState, Metrics) per trial."""
    def run_one(carry, rate, key, records: int, tail: int):
        def one_step(c, _):
            return measured_step(trial, c, rate, key)

        def sample(c, _):
            c, recs = jax.lax.scan(one_step, c, None, length=record_every)
            last = jax.tree_util.tree_map(lambda x: x[-1], recs)  # unused fields are pruned
            return c, trace_sample(trial, last, c[1])

        carry, traces = jax.lax.scan(sample, carry, None, length=records)
        if tail:
            carry = jax.lax.scan(lambda c, _: (one_step(c, None)[0], None), carry, None, length=tail)[0]
        return carry, traces

    # every leaf (zero-size ones too) keeps the trial axis sharded, so chunk i's output
    # is exactly the input chunk i + 1 was compiled for
    @functools.partial(numerics.jit, static_argnames=("records", "tail"), out_shardings=sharding)
    def chunk(carry, rates, raw_keys, records: int, tail: int):
        def run_block(c, r, k):
            return jax.vmap(lambda c, r, k: run_one(c, r, jax.random.wrap_key_data(k), records, tail))(c, r, k)

        return blockwise(run_block, block, sharding)(carry, rates, raw_keys)

    return chunk


def run(
    config: SweepConfig,
    out_dir: str | os.PathLike | None = None,
    on_progress: Callable[[Progress], None] | None = None,
    stop_after_chunks: int | None = None,
    devices: int | None = None,
    on_note: Callable[[str], None] = lambda message: None,
) -> Results:
    """Run every trial of ``config`` as one batched rollout.

    The trial axis is sharded over ``devices`` local devices per process (all when None;
    see :func:`aspjax.sweep.processes.trial_sharding`), each device running its share in
    blocks of ``config.trials_per_block`` trials (:func:`blockwise`), so the results are
    the same whatever the device or process count; padding trials are dropped. With
    ``out_dir`` a checkpoint is written there after each chunk and an existing one of the
    same config fingerprint is resumed (one process: whatever the device count; several:
    with the same layout; an unreadable one is moved aside and ``on_note`` told). ``on_progress``
    is called after compiling and after each chunk.
    ``stop_after_chunks`` stops early (for tests of resuming); the returned Results then
    cover only the steps done.
    """
    t_start = time.perf_counter()
    env, net, trial = build_trial(config)
    ids = trial_identities(config)
    layout = TrialLayout(trial_sharding(devices), len(ids), config.trials_per_block)
    rates, keys = layout.put(ids.rate), layout.put(ids.key_data(config.base_seed))
    poses = layout.put(env.start_poses[ids.pose_number - 1].astype(np.float32))
    init = jax.vmap(lambda pose: (trial.init(pose), trial.init_metrics(pose)))
    carry = numerics.jit(blockwise(init, layout.block, layout.sharding), out_shardings=layout.sharding)(poses)

    ckpt = None
    if out_dir is not None:
        pathlib.Path(out_dir).mkdir(parents=True, exist_ok=True)
        ckpt = pathlib.Path(out_dir) / checkpoints.checkpoint_name()
    chunks_done, resume_from = checkpoints.resume_point(ckpt, config.fingerprint(), layout, on_note)
    traces = {}  # name -> (n, records so far, ...)
    if resume_from is not None:
        _, saved, traces = checkpoints.load_checkpoint(resume_from, layout.checkpoint_rows, layout.local_rows(carry))
        carry = layout.from_local_rows(saved)

    # trace and compile each distinct chunk shape ahead of time, so both are reported apart
    # (a warm persistent compilation cache skips the compiling, never the tracing)
    plan, every = chunk_plan(config), config.record_every
    chunk = make_chunk_fn(trial, every, layout.block, layout.sharding)
    t0 = time.perf_counter()
    lowered = {shape: chunk.lower(carry, rates, keys, records=shape[0], tail=shape[1]) for shape in sorted(set(plan[chunks_done:]))}
    t1 = time.perf_counter()
    compiled = {shape: low.compile() for shape, low in lowered.items()}
    trace_s, compile_s = t1 - t0, time.perf_counter() - t1

    steps_done = sum(r * every + t for r, t in plan[:chunks_done])
    compute_s, steps_this_run = 0.0, 0
    report = on_progress or (lambda progress: None)
    report(Progress(steps_done, config.total_steps, 0, 0.0, len(ids)))
    for i in range(chunks_done, len(plan) if stop_after_chunks is None else min(len(plan), stop_after_chunks)):
        t0 = time.perf_counter()
        carry, chunk_traces = compiled[plan[i]](carry, rates, keys)
        new = layout.gather(chunk_traces)
        compute_s += time.perf_counter() - t0
        traces = {k: np.concatenate([traces[k], v], axis=1) if k in traces else v for k, v in new.items()}
        n = plan[i][0] * every + plan[i][1]
        steps_done, steps_this_run = steps_done + n, steps_this_run + n
        if ckpt is not None:
            checkpoints.save_checkpoint(ckpt, i + 1, config.fingerprint(), layout.checkpoint_rows, layout.local_rows(carry), traces,
                                        keep_previous=not layout.single)
        report(Progress(steps_done, config.total_steps, steps_this_run, compute_s, len(ids)))

    state, metrics = layout.gather(carry)
    failed_step = np.asarray(metrics.failed_step).astype(np.int64)
    timing = {"devices": layout.n_devices, "block_trials": layout.block, "padded_trials": layout.n_padded, "trace_s": trace_s, "compile_s": compile_s,
              "compute_s": compute_s, "wall_s": time.perf_counter() - t_start, "steps_this_run": steps_this_run, "steps_done": steps_done,
              "env_steps_per_s": steps_this_run * len(ids) / compute_s if compute_s else 0.0}
    return Results(config, ids, trial_columns(metrics, state.w, trial.w_init, trial.w_target, config.control_dt), traces,
                   failed_step >= 0, failed_step, timing, net)
