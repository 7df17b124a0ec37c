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
import hashlib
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
from aspjax.sim.arenas import get_arena, random_start_poses
from aspjax.sweep import checkpoints
from aspjax.sweep.config import RANDOM_POSE_BASE, SweepConfig, structure
from aspjax.sweep.processes import TrialLayout, padded_trials, trial_sharding
from aspjax.train.io import load_params
from aspjax.train.network import Params
from aspjax.train.reflex import train_touch_network
from aspjax.trial import StepRecord, Trial, TrialParams, blank_record, make_trial, measured_step, trial_params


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
        keys = jax.vmap(functools.partial(trial_key, base_seed))(
            jnp.asarray(self.pose_number, jnp.uint32), jnp.asarray([rate_code(r) for r in self.rate], jnp.uint32),
            jnp.asarray(self.seed, jnp.uint32))
        return np.asarray(jax.random.key_data(keys))


def trial_identities(config: SweepConfig, n_variants: int = 1) -> Identities:
    """All trials in a fixed order: variant, then start pose, then rate, then seed."""
    grid = [(v, p, r, s) for v in range(n_variants) for p in config.pose_numbers for r in config.rates for s in range(config.seeds)]
    v, p, r, s = zip(*grid)
    return Identities(np.array(p, np.int32), np.array(r, np.float32), np.array(s, np.int32), np.array(v, np.int32))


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


def trace_sample(params: TrialParams, record: StepRecord, metrics: Metrics) -> dict[str, jax.Array]:
    """What a sweep keeps of every ``record_every``-th step (``Results.traces``), by name."""
    return {
        "xy": record.pose[:2],  # axle position
        "collisions": metrics.collisions,  # so far
        "association": degree_of_association(record.weights, params.w_init, params.w_target),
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
    network: Params  # variant 0's
    start_poses: np.ndarray | None = None  # (n, 3) each trial's start pose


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
    return load_params(config.network)[0] if config.network is not None else _trained_network(config.train)


_TRAINED: dict = {}


def _trained_network(train) -> Params:
    """Training is a pure function of its config, so the variants of a study that share a
    ``train:`` section train it once per process (configs/robustness.yaml: 3 networks for
    44 variants; training each anew took 22 s of every run), and a sweep's memory estimate
    and its run train it once. Only concrete networks are kept (a caller tracing this under
    ``jax.eval_shape`` gets a traced one)."""
    net = _TRAINED.get(train)
    if net is None:
        net = train_touch_network(train)
        if not any(isinstance(leaf, jax.core.Tracer) for leaf in jax.tree_util.tree_leaves(net)):
            _TRAINED[train] = net
    return net


def make_config_env(config: SweepConfig, n_walls: int | None = None, n_zones: int | None = None) -> Env:
    """The world of ``config`` (its arena and parameters, its ``world:`` section)."""
    return make_env(config.arena, config.world, corridor_width=config.corridor_width, dead_end_depth=config.dead_end_depth,
                    n_walls=n_walls, n_zones=n_zones)


def build_trial(config: SweepConfig) -> tuple[Env, Params, Trial]:
    """The world, the network and the bound trial that ``config`` describes."""
    env = make_config_env(config)
    net = load_network(config)
    trial = make_trial(env, net, config.sensitivity_matrix(), clamp=config.clamp, conditioned=config.conditioned,
                       bell=config.bell, blind_after=config.blind_after, dissociation_rate=config.dissociation_rate)
    return env, net, trial


def start_pose_table(config: SweepConfig, env: Env) -> dict[int, np.ndarray]:
    """Pose number -> (x, y, yaw) of every start of ``config`` in ``env``'s arena: the named
    ones, then ``random_starts`` seeded random ones (:func:`aspjax.sim.arenas.random_start_poses`)."""
    table = {p: env.start_poses[p - 1] for p in config.start_poses}
    drawn = random_start_poses(env.arena, config.random_starts, config.base_seed) if config.random_starts else []
    table.update({RANDOM_POSE_BASE + i + 1: pose for i, pose in enumerate(drawn)})
    return table


class Variants(NamedTuple):
    """The variants of one compiled program: the bound trial (the structure they share),
    each variant's :class:`TrialParams` stacked on a leading axis, its start poses, its
    network and its env."""

    trial: Trial
    params: TrialParams  # (V, ...) leaves
    start_poses: np.ndarray  # (V, P, 3), P = config.pose_numbers
    networks: list
    envs: list

    def trial_starts(self, config: SweepConfig, ids: Identities) -> np.ndarray:
        """(n, 3) each trial's start pose, from its variant and pose number."""
        return self.start_poses[ids.variant, np.searchsorted(np.asarray(config.pose_numbers), ids.pose_number)]

    def trial_params(self, variant: np.ndarray) -> TrialParams:
        """Each trial's :class:`TrialParams` (host arrays, trial axis first), from its variant index."""
        return jax.tree_util.tree_map(lambda x: x[variant], self.params)


def build_variants(configs: list[SweepConfig]) -> Variants:
    """Envs, networks and :class:`TrialParams` of ``configs`` (variants that share every
    structural setting: see :func:`aspjax.sweep.config.structure`), walls, zones and hidden
    units padded to the largest, so that all run in one compiled program."""
    first = configs[0]
    for c in configs[1:]:
        if structure(c) != structure(first):
            raise ValueError(f"variant {c.name!r} differs from {first.name!r} in more than data (aspjax.sweep.config.DATA_KEYS): "
                             "start poses, rates, seeds, duration, bumpers, ...; variants of one program share them")
    arenas = [get_arena(c.arena, c.corridor_width, c.dead_end_depth) for c in configs]
    n_walls = max(len(a.walls) for a in arenas)
    n_zones = max(max(1, len(a.dead_end_zones)) for a in arenas)
    envs = [make_config_env(c, n_walls, n_zones) for c in configs]
    nets = [load_network(c) for c in configs]
    hidden = max(int(n.w1.shape[0]) for n in nets)
    trial = make_trial(envs[0], nets[0], first.sensitivity_matrix(), clamp=first.clamp, conditioned=first.conditioned,
                       bell=first.bell, blind_after=first.blind_after, dissociation_rate=first.dissociation_rate)
    params = [trial_params(e, n, c.sensitivity_matrix(), c.conditioned, hidden) for e, n, c in zip(envs, nets, configs)]
    stacked = jax.tree_util.tree_map(lambda *x: np.stack([np.asarray(v) for v in x]), *params)
    poses = np.stack([np.stack([start_pose_table(c, e)[p] for p in c.pose_numbers]) for c, e in zip(configs, envs)]).astype(np.float32)
    return Variants(trial, stacked, poses, nets, envs)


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
    """``chunk(carry, rates, raw_keys, params, records, tail) -> (carry, traces)``: every
    trial runs ``records * record_every + tail`` steps with its own :class:`TrialParams`;
    ``carry`` is (TrialState, Metrics) per trial.

    The time loops run over the block's vmapped step (scan of vmap), not over one trial's
    step under vmap: the same program after batching, but vmap of a scan batches the
    scan's body again at every nesting level, and tracing the chunk took ~2 s longer
    (docs/metrics.md, Speed)."""
    # every leaf (zero-size ones too) keeps the trial axis sharded, so chunk i's output
    # is exactly the input chunk i + 1 was compiled for
    @functools.partial(numerics.jit, static_argnames=("records", "tail"), out_shardings=sharding)
    def chunk(carry, rates, raw_keys, params, records: int, tail: int):
        def run_block(c, r, k, p):
            keys = jax.vmap(jax.random.wrap_key_data)(k)
            step_block = jax.vmap(lambda c, r, k, p: measured_step(trial, c, r, k, p))
            advance = lambda c, _: (step_block(c, r, keys, p)[0], None)

            def sample(c, _):
                # only the last step's record is kept: the others are never stacked (a scan's
                # stacked outputs are not pruned; for long record_every they cost GiBs)
                if record_every > 1:
                    c = jax.lax.scan(advance, c, None, length=record_every - 1)[0]
                c, last = step_block(c, r, keys, p)
                return c, jax.vmap(trace_sample)(p, last, c[1])

            c, traces = jax.lax.scan(sample, c, None, length=records)
            if tail:
                c = jax.lax.scan(advance, c, None, length=tail)[0]
            return c, jax.tree_util.tree_map(lambda x: jnp.moveaxis(x, 0, 1), traces)  # (block, records, ...)

        return blockwise(run_block, block, sharding)(carry, rates, raw_keys, params)

    return chunk


#: Trials simulated together before their results are written out and the next wave
#: starts: memory is bounded by the wave, not the sweep (docs/metrics.md).
WAVE_TRIALS = 2048


def wave_blocks(n_trials: int, block: int, wave_trials: int = WAVE_TRIALS) -> int:
    """Blocks per wave: the largest divisor of the sweep's block count that holds at most
    ``wave_trials`` trials (at least one block). A divisor, so every wave has the same
    padded shape and one compiled chunk serves them all; the waves are consecutive runs
    of blocks, the same whatever the device layout."""
    n_blocks = -(-n_trials // block)
    return max(b for b in range(1, n_blocks + 1) if n_blocks % b == 0 and (b == 1 or b * block <= wave_trials))


def wave_count(n_trials: int, block: int, wave_trials: int = WAVE_TRIALS) -> int:
    """How many waves of :func:`wave_blocks` blocks the sweep runs in."""
    return -(-n_trials // (wave_blocks(n_trials, block, wave_trials) * block))


def memory_estimate(config: SweepConfig, n_devices: int, wave_trials: int = WAVE_TRIALS) -> int:
    """Bytes a run of ``config`` is expected to need at its peak, from the shapes of one
    trial's state and trace sample (``jax.eval_shape`` and :func:`aspjax.trial.blank_record`:
    no step is traced or run; a network to train is trained, once per process, as the run
    then needs it anyway) and the trial counts only: a fixed base for JAX and the compiled
    program, the wave's state (on the devices and its checkpoint copy) and traces (as
    gathered, concatenated and saved), every trial's trials.csv row, and the rows of one
    rate a figure reads back.
    Calibrated in benchmarks/sweep_memory.py."""
    _, _, trial = build_trial(config)
    pose = jnp.zeros(3, jnp.float32)
    carry = jax.eval_shape(lambda p: (trial.init(p, trial.params), trial.init_metrics(p)), pose)
    sample = jax.eval_shape(lambda c: trace_sample(trial.params, blank_record(c[0]), c[1]), carry)
    nbytes = lambda tree: sum(x.size * x.dtype.itemsize for x in jax.tree_util.tree_leaves(tree))
    n, block = config.n_trials, config.trials_per_block
    wave = wave_blocks(n, block, wave_trials) * block
    wave_padded = padded_trials(min(n, wave), n_devices, block)
    records = sum(r for r, _ in chunk_plan(config))
    trace_row = records * nbytes(sample)
    base = 1 << 30
    return int(base + wave_padded * (3 * nbytes(carry) + nbytes(trial.params) + 3 * trace_row) + n * 400 + -(-n // len(config.rates)) * trace_row)


class TraceStore:
    """The traces of every trial, ``(n_trials, records, ...)`` per name, filled wave by
    wave: ``.npy`` files under ``folder``, written with plain file writes and read back
    memory-mapped (``arrays``), so a sweep's traces never need to fit in memory; or host
    arrays when ``folder`` is None."""

    def __init__(self, folder: pathlib.Path | None, n_trials: int, records: int):
        self.folder, self.n, self.records, self.arrays = folder, n_trials, records, {}

    def write(self, start: int, traces: dict[str, np.ndarray]) -> None:
        """Rows ``start ..`` of every trace (a finished wave's, all its records)."""
        for name, values in traces.items():
            shape, dtype = (self.n, self.records) + values.shape[2:], values.dtype
            if self.folder is None:
                self.arrays.setdefault(name, np.zeros(shape, dtype))[start:start + len(values)] = values
                continue
            path = self.folder / f"{name}.npy"
            if name not in self.arrays:
                self.folder.mkdir(parents=True, exist_ok=True)
                old = np.load(path, mmap_mode="r") if path.exists() else None
                if old is None or old.shape != shape or old.dtype != dtype:
                    del old
                    np.lib.format.open_memmap(path, mode="w+", dtype=dtype, shape=shape).flush()  # header + sparse file
                self.arrays[name] = np.load(path, mmap_mode="r")
            row = int(np.prod(shape[1:])) * dtype.itemsize
            with open(path, "r+b") as f:  # not through the mapping: written pages never count as this process's memory
                f.seek(self.arrays[name].offset + start * row)
                f.write(np.ascontiguousarray(values).tobytes())


def run(
    config: SweepConfig,
    out_dir: str | os.PathLike | None = None,
    on_progress: Callable[[Progress], None] | None = None,
    stop_after_chunks: int | None = None,
    devices: int | None = None,
    on_note: Callable[[str], None] = lambda message: None,
    wave_trials: int = WAVE_TRIALS,
    variants: list[SweepConfig] | None = None,
) -> Results:
    """Run every trial of ``config`` as one batched rollout, wave by wave.

    ``variants`` (default ``[config]``): configs that differ only in what can be data
    (:func:`aspjax.sweep.config.structure`: arena, its parameters, the network, the noise
    levels) and share ``config``'s poses, rates and seeds; their trials (variant-major) run
    in the same compiled program, each with its own :class:`TrialParams`.

    The trial axis is sharded over ``devices`` local devices per process (all when None;
    see :func:`aspjax.sweep.processes.trial_sharding`), each device running its share in
    blocks of ``config.trials_per_block`` trials (:func:`blockwise`), so the results are
    the same whatever the device or process count; padding trials are dropped. Sweeps of
    more than ``wave_trials`` trials run in waves of whole blocks (:func:`wave_blocks`;
    the paper's 450 trials are one wave): a wave's per-trial rows are kept and its traces
    written out (to ``out_dir/traces/*.npy``) before the next starts, so memory does not
    grow with the number of trials beyond those rows. Results do not depend on the wave
    size. With ``out_dir`` a checkpoint is written there after each chunk and an existing
    one of the same config fingerprint is resumed (one process: whatever the device count;
    several: with the same layout; an unreadable one is moved aside and ``on_note`` told).
    ``on_progress`` is called after compiling and after each chunk.
    ``stop_after_chunks`` stops early (for tests of resuming); the returned Results then
    cover only the trials finished.
    """
    t_start = time.perf_counter()
    variants = [config] if variants is None else variants
    built = build_variants(variants)
    trial = built.trial
    ids = trial_identities(config, len(variants))
    n = len(ids)
    fingerprint = config.fingerprint() if len(variants) == 1 else hashlib.sha256(" ".join(v.fingerprint() for v in variants).encode()).hexdigest()
    sharding = trial_sharding(devices)
    key_data = ids.key_data(config.base_seed)
    start_poses = built.trial_starts(config, ids)
    init, chunk = _programs(trial, config, sharding, fingerprint, built.networks)
    params_of = lambda lo, hi: built.trial_params(ids.variant[lo:hi])
    ckpt = None
    if out_dir is not None:
        pathlib.Path(out_dir).mkdir(parents=True, exist_ok=True)
        ckpt = pathlib.Path(out_dir) / checkpoints.checkpoint_name()
    done_chunks, resume_from = checkpoints.resume_point(ckpt, fingerprint, sharding, on_note)
    meta = checkpoints.checkpoint_meta(resume_from) if resume_from is not None else None
    per_wave = meta["wave_blocks"] if meta else wave_blocks(n, config.trials_per_block, wave_trials)
    wave_size = per_wave * config.trials_per_block
    n_waves = -(-n // wave_size)  # wave_count, but with the checkpoint's wave size on a resume
    plan, every = chunk_plan(config), config.record_every
    steps_of = [r * every + t for r, t in plan]
    lead = jax.process_index() == 0
    store = TraceStore(None if out_dir is None else pathlib.Path(out_dir) / "traces", n, sum(r for r, _ in plan)) if lead else None
    rows = {}  # trials.csv column -> (n,) host array, filled as waves finish

    def wave_inputs(w: int):
        lo, hi = w * wave_size, min(n, (w + 1) * wave_size)
        layout = TrialLayout(sharding, hi - lo, config.trials_per_block)
        params = jax.tree_util.tree_map(layout.put, params_of(lo, hi))
        carry = init(layout.put(start_poses[lo:hi]), params)
        return lo, hi, layout, carry, layout.put(ids.rate[lo:hi]), layout.put(key_data[lo:hi]), params

    wave = 0 if not done_chunks else (done_chunks - 1) // len(plan)
    lo, hi, layout, carry, rates, keys, params = wave_inputs(wave)
    traces = {}  # name -> (wave trials, records so far, ...)
    if resume_from is not None:
        _, saved, traces, rows = checkpoints.load_checkpoint(resume_from, layout.checkpoint_rows, layout.local_rows(carry))
        carry = layout.from_local_rows(saved)

    # trace and compile each distinct chunk shape ahead of time, so both are reported apart
    # (a warm persistent compilation cache skips the compiling, never the tracing); a run
    # whose every chunk is in the checkpoint only rewrites its outputs and compiles nothing
    shapes = sorted(set(plan)) if done_chunks < n_waves * len(plan) else []
    t0 = time.perf_counter()
    lowered = {shape: chunk.lower(carry, rates, keys, params, records=shape[0], tail=shape[1]) for shape in shapes}
    t1 = time.perf_counter()
    compiled = {shape: low.compile() for shape, low in lowered.items()}
    trace_s, compile_s = t1 - t0, time.perf_counter() - t1

    n_chunks = len(plan)
    g = done_chunks  # chunks done over all waves; the checkpoint holds the wave of the last one
    steps_done = sum(min(wave_size, n - (c // n_chunks) * wave_size) * steps_of[c % n_chunks] for c in range(g))  # trial-steps
    compute_s, steps_this_run, chunks_run = 0.0, 0, 0
    report = on_progress or (lambda progress: None)
    report(Progress(steps_done / n, config.total_steps, 0, 0.0, n))
    finished = wave * wave_size  # trials whose rows are in ``rows``
    while True:
        if g - wave * n_chunks == n_chunks:  # the wave is complete: keep its rows, write its traces
            _finish_wave(params_of(lo, hi), config, layout.gather(carry), traces, lo, rows, store, n)
            finished, wave = hi, wave + 1
            if wave == n_waves:
                break
            lo, hi, layout, carry, rates, keys, params = wave_inputs(wave)
            traces = {}
            continue
        if stop_after_chunks is not None and chunks_run >= stop_after_chunks:
            break
        t0 = time.perf_counter()
        carry, chunk_traces = compiled[plan[g % n_chunks]](carry, rates, keys, params)
        new = layout.gather(chunk_traces)
        compute_s += time.perf_counter() - t0
        traces = {k: np.concatenate([traces[k], v], axis=1) if k in traces else v for k, v in new.items()}
        steps_this_run += (hi - lo) * steps_of[g % n_chunks]
        steps_done += (hi - lo) * steps_of[g % n_chunks]
        g, chunks_run = g + 1, chunks_run + 1
        if ckpt is not None:
            checkpoints.save_checkpoint(ckpt, g, fingerprint, layout.checkpoint_rows, layout.local_rows(carry), traces,
                                        rows, wave_blocks=per_wave, keep_previous=not layout.single)
        report(Progress(steps_done / n, config.total_steps, steps_this_run / n, compute_s, n))

    failed_step = rows["failed_step"][:finished] if rows else np.zeros(0, np.int64)
    metrics = {k: v[:finished] for k, v in rows.items() if k != "failed_step"}
    kept = {k: v[:finished] for k, v in (store.arrays if store is not None else {}).items()}
    timing = {"devices": layout.n_devices, "block_trials": layout.block, "padded_trials": layout.n_padded * n_waves, "waves": n_waves,
              "wave_trials": wave_size, "trace_s": trace_s, "compile_s": compile_s, "compute_s": compute_s,
              "wall_s": time.perf_counter() - t_start, "steps_this_run": steps_this_run / n, "steps_done": steps_done / n,
              "env_steps_per_s": steps_this_run / compute_s if compute_s else 0.0}
    done_ids = ids.take(slice(0, finished))
    return Results(config, done_ids, metrics, kept, failed_step >= 0, failed_step, timing, built.networks[0],
                   start_poses=start_poses[:finished])


_PROGRAMS: dict = {}
MAX_KEPT_PROGRAMS = 8


def _programs(trial: Trial, config: SweepConfig, sharding, fingerprint: str, networks: list) -> tuple[Callable, Callable]:
    """The jitted ``init`` and chunk functions of a run, kept per process (the last
    ``MAX_KEPT_PROGRAMS`` built) for runs of the same configs and network weights: jit's own
    caches then skip re-tracing them, as when a stopped run is resumed in the same process."""
    weights = hashlib.sha256(b"".join(np.asarray(x).tobytes() for x in jax.tree_util.tree_leaves(networks))).hexdigest()
    block = config.trials_per_block
    key = (fingerprint, weights, config.record_every, block, sharding)
    if key not in _PROGRAMS:
        if len(_PROGRAMS) >= MAX_KEPT_PROGRAMS:
            _PROGRAMS.pop(next(iter(_PROGRAMS)))
        init = numerics.jit(blockwise(jax.vmap(lambda pose, p: (trial.init(pose, p), trial.init_metrics(pose))), block, sharding),
                            out_shardings=sharding)
        _PROGRAMS[key] = init, make_chunk_fn(trial, config.record_every, block, sharding)
    return _PROGRAMS[key]


def _finish_wave(params: TrialParams, config: SweepConfig, final, traces, lo: int, rows: dict, store: TraceStore | None, n: int) -> None:
    """Add a finished wave's trials.csv rows (from its final ``(state, metrics)`` and its
    trials' params on the host) to ``rows`` at ``lo``, and write its traces to ``store``."""
    state, metrics = final
    columns = trial_columns(metrics, state.w, params.w_init, params.w_target, params.hidden, config.control_dt, config.duration)
    columns["failed_step"] = np.asarray(metrics.failed_step).astype(np.int64)
    for name, values in columns.items():
        rows.setdefault(name, np.zeros(n, values.dtype))[lo:lo + len(values)] = values
    if store is not None:
        store.write(lo, traces)
