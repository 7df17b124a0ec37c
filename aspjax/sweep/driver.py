"""The one run path: :func:`run` runs every variant of a config (a plain sweep is a study of
one variant), one compiled program per structure (:func:`aspjax.sweep.program.programs_of`),
each program wave by wave and chunk by chunk with a checkpoint after each chunk
(:func:`run_program`), and returns one :class:`aspjax.sweep.results.Results`. The plan of
programs and the memory they need: :mod:`aspjax.sweep.plan`; the compiled functions:
:mod:`aspjax.rollout`.
"""

from __future__ import annotations

import os
import pathlib
import time
from collections.abc import Mapping
from typing import Callable, NamedTuple

import jax
import numpy as np

from aspjax import numerics
from aspjax.metrics import trial_columns
from aspjax.rollout import CompiledProgram
from aspjax.sweep import checkpoints
from aspjax.sweep.config import SweepConfig
from aspjax.sweep.identity import Identities, concatenate, trial_identities
from aspjax.sweep.plan import Plan, planned_programs, program_fingerprint, program_folder
from aspjax.sweep.processes import TrialLayout, trial_sharding
from aspjax.sweep.program import WAVE_TRIALS, Program, chunk_plan, program_description, trace_records, wave_blocks
from aspjax.sweep.results import Results, RunTiming, TraceStore, _RowTraces
from aspjax.trial import TrialParams


class Progress(NamedTuple):
    """Reported after compiling and after every chunk (``run``'s ``on_progress``)."""

    steps_done: int  # control steps of every trial done, resumed ones included
    total_steps: int
    steps_this_run: int
    compute_s: float  # wall seconds spent simulating in this run
    n_trials: int


def run(
    config: SweepConfig,
    out_dir: str | os.PathLike | None = None,
    on_progress: Callable[[Progress], None] | None = None,
    stop_after_chunks: int | None = None,
    devices: int | None = None,
    on_note: Callable[[str], None] = lambda message: None,
    wave_trials: int = WAVE_TRIALS,
    on_program: Callable[[int, int, list[str]], None] = lambda k, n, names: None,
    planned: Plan | None = None,
    before_compile: Callable[[], None] | None = None,
) -> Results:
    """Run every trial of every variant of ``config`` (a plain sweep: one variant) and
    return them as one :class:`Results`, variant-major.

    Variants that share their structure run as ONE batched rollout (:func:`run_program`),
    their differences per-trial data; each program checkpoints in
    :func:`program_folder` of ``out_dir`` and resumes from there. ``on_program(k, n,
    names)`` is told before program ``k`` of ``n`` starts. ``stop_after_chunks`` stops
    after that many chunks in all (for tests of resuming); the Results then hold the trials
    finished. ``planned``: :func:`aspjax.sweep.plan.planned_programs` of ``config``, when
    the caller built it already (the CLI, for its memory plan). ``before_compile()`` is called
    before each chunk program traced anew (a first run: not read from a stored trace) is
    compiled: XLA compiles for seconds on one core without Python's lock, so a caller's own
    work (the CLI's report preparation) can run in a thread meanwhile. With the kinematic drive results do not
    depend on the device or process count, the wave size, the chunking or resumes
    (:mod:`aspjax.rollout`); the dynamic drive's last bits depend on the layout
    (docs/reproducibility.md). An argument of the wrong type or range is one ValueError
    naming it, before anything runs."""
    if not isinstance(config, SweepConfig):
        raise ValueError(f"run: argument 'config' must be a SweepConfig (aspjax.sweep.load_config or from_dict), got {type(config).__name__}")
    for name, value, low in (("wave_trials", wave_trials, 1), ("stop_after_chunks", stop_after_chunks, 0), ("devices", devices, 1)):
        if value is not None and (isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < low):
            raise ValueError(f"run: argument '{name}' must be an integer >= {low}{'' if name == 'wave_trials' else ' or None'}, got {value!r}")
    t_start = time.perf_counter()
    names, configs, programs = planned or planned_programs(config)
    parts: list[ProgramRun] = []
    budget = stop_after_chunks
    for k, program in enumerate(programs):
        if budget is not None and budget <= 0 and parts:
            break
        on_program(k, len(programs), [names[i] for i in program.members])
        group = [configs[i] for i in program.members]
        parts.append(run_program(program, group, program_folder(out_dir, k, len(programs)), on_progress=on_progress,
                                 stop_after_chunks=budget, devices=devices, on_note=on_note, wave_trials=wave_trials,
                                 before_compile=before_compile))
        if budget is not None:
            budget -= parts[-1].timing.chunks_run
    # variant-major order over the programs (a program holds any variants of the run)
    order = np.argsort(np.concatenate([p.ids.variant for p in parts]), kind="stable")
    cat = lambda xs: np.concatenate(xs)[order]
    all_ids = concatenate([p.ids for p in parts], order)
    offsets = np.cumsum([0] + [len(p.ids) for p in parts])
    if len(parts) == 1:
        traces = parts[0].traces
    else:  # each program's rows, at their places in the merged order
        mine = [(order >= lo) & (order < lo + len(p.ids)) for p, lo in zip(parts, offsets)]
        traces = _RowTraces(len(order), [(p.traces, np.flatnonzero(m), order[m] - lo) for p, lo, m in zip(parts, offsets, mine) if m.any()])
    failed_step = cat([p.failed_step for p in parts])
    names_of = dict.fromkeys(m for p in parts for m in p.metrics)  # a program without phases has no second-phase columns: NaN there
    metrics = {m: cat([p.metrics[m] if m in p.metrics else np.full(len(p.ids), np.nan) for p in parts]) for m in names_of}
    by_variant = {i: [b.network for b in program.built[k * len(program.built) // len(program.members):(k + 1) * len(program.built) // len(program.members)]]
                  for program in programs for k, i in enumerate(program.members)}
    timing = RunTiming.of([p.timing for p in parts], config.n_trials * len(configs), len(programs), len(all_ids), time.perf_counter() - t_start)
    return Results(config, names, configs, all_ids, metrics, traces, failed_step >= 0, failed_step, timing,
                   [by_variant[i] for i in sorted(by_variant)], cat([p.start_poses for p in parts]), numerics.math_line())


class ProgramTiming(NamedTuple):
    """Where one program's time went, and its layout (:func:`run_program`)."""

    devices: int
    block_trials: int
    padded_trials: int
    waves: int
    wave_trials: int
    trace_s: float
    compile_s: float
    compute_s: float
    wall_s: float
    steps_this_run: int  # trial-steps simulated in this run
    steps_done: int  # trial-steps done, resumed ones included
    chunks_run: int


class ProgramRun(NamedTuple):
    """One program's finished trials (:func:`run_program`), in its trial order."""

    ids: Identities
    metrics: dict[str, np.ndarray]  # trials.csv column -> (finished,)
    failed_step: np.ndarray
    traces: Mapping[str, np.ndarray]  # name -> (finished, records, ...)
    start_poses: np.ndarray
    timing: ProgramTiming


class Cursor(NamedTuple):
    """Where a program's run stands: the wave running and how many of its chunks are done."""

    wave: int
    chunk: int

    @classmethod
    def after(cls, chunks_done: int, n_chunks: int) -> "Cursor":
        """After ``chunks_done`` chunks over all waves: a checkpoint holds the wave of its last chunk."""
        wave = max(0, chunks_done - 1) // n_chunks
        return cls(wave, chunks_done - wave * n_chunks)


class Wave(NamedTuple):
    """One wave's trials on the devices: rows ``lo:hi`` of the program."""

    lo: int
    hi: int
    layout: TrialLayout
    carry: object
    rates: jax.Array
    keys: jax.Array
    params: TrialParams


class Waves:
    """The program's trials cut into waves of whole blocks, each wave put on the devices with
    its first carry; every wave's programs compiled once (:class:`aspjax.rollout.CompiledProgram`)."""

    def __init__(self, program: Program, config: SweepConfig, ids: Identities, sharding, per_wave: int, description: dict,
                 before_compile: Callable[[], None] | None = None):
        self.program, self.config, self.ids, self.sharding = program, config, ids, sharding
        self.size = per_wave * config.trials_per_block
        self.count = -(-len(ids) // self.size)
        self.key_data = ids.key_data(config.base_seed)
        self.start_poses = program.trial_starts(config, ids)
        self.compiled = CompiledProgram(program.trial, config.trials_per_block, sharding, description,
                                        record_every=config.record_every, params=program.params, before_compile=before_compile)

    def params(self, lo: int, hi: int) -> TrialParams:
        """The :class:`TrialParams` of the program's trials ``lo:hi``, on the host."""
        return self.program.trial_params(self.ids.take(slice(lo, hi)))

    def open(self, w: int) -> Wave:
        """Wave ``w``'s trials on the devices, with their first carry."""
        lo, hi = w * self.size, min(len(self.ids), (w + 1) * self.size)
        layout = TrialLayout(self.sharding, hi - lo, self.config.trials_per_block)
        params = jax.tree_util.tree_map(layout.put, self.params(lo, hi))
        rates = layout.put(self.ids.rate[lo:hi])
        carry = self.compiled.init(layout.put(self.start_poses[lo:hi]), rates, params)
        return Wave(lo, hi, layout, carry, rates, layout.put(self.key_data[lo:hi]), params)


class FinishedRows:
    """The trials.csv columns of the program's finished waves, (n,) each, filled wave by wave."""

    def __init__(self, n: int, columns: dict[str, np.ndarray] | None = None):
        self.n, self.columns = n, dict(columns or {})

    def add(self, params: TrialParams, config: SweepConfig, final, lo: int) -> None:
        """A finished wave's rows (from its final ``(state, metrics)`` and its trials' params on the host), at ``lo``."""
        state, metrics = final
        w_target = config.stimulus.measured_target(params.w_init, params.w_target)  # the test sonars' alone in a paradigm's analogue
        columns = trial_columns(metrics, state.w, params.w_init, w_target, params.hidden, config.control_dt, config.duration,
                                phases=config.stimulus.boundary_step(config.control_dt) > 0)
        columns["failed_step"] = np.asarray(metrics.failed_step).astype(np.int64)
        for name, values in columns.items():
            self.columns.setdefault(name, np.zeros(self.n, values.dtype))[lo:lo + len(values)] = values


def _resume(ckpt, fingerprint: str, sharding, store: TraceStore | None, wave_trials: int, n: int, config: SweepConfig,
            on_note) -> tuple[int, pathlib.Path | None, int]:
    """``(chunks done, checkpoint to load, blocks per wave)``: a checkpoint of this program
    is resumed only when the trace folder holds its records too (or, in an older format, the
    checkpoint does); a fresh start claims the trace folder first."""
    def traces_kept(meta) -> bool:
        return store is None or store.folder is None or bool(meta["traces"]) or store.owner() == fingerprint

    done_chunks, resume_from = checkpoints.resume_point(ckpt, fingerprint, sharding, on_note, traces_kept)
    meta = checkpoints.checkpoint_meta(resume_from) if resume_from is not None else None
    if not done_chunks and store is not None:
        store.claim(fingerprint)
    return done_chunks, resume_from, meta["wave_blocks"] if meta else wave_blocks(n, config.trials_per_block, wave_trials)


def run_program(
    program: Program,
    configs: list[SweepConfig],
    out_dir: pathlib.Path | None = None,
    on_progress: Callable[[Progress], None] | None = None,
    stop_after_chunks: int | None = None,
    devices: int | None = None,
    on_note: Callable[[str], None] = lambda message: None,
    wave_trials: int = WAVE_TRIALS,
    before_compile: Callable[[], None] | None = None,
) -> ProgramRun:
    """Run the trials of one compiled program (its variants ``configs``, which share their
    poses, rates and seeds), wave by wave, as one batched rollout.

    The trial axis is sharded over ``devices`` local devices per process (all when None;
    see :func:`aspjax.sweep.processes.trial_sharding`), each device running its share, a
    whole number of blocks of ``trials_per_block`` trials, as one batch
    (:func:`aspjax.rollout.blockwise`); the results are the same whatever the device
    or process count; padding trials are dropped.
    Programs of more than ``wave_trials`` trials run in waves of whole blocks
    (:func:`aspjax.sweep.program.wave_blocks`): a wave's per-trial rows are kept before the
    next starts, and each chunk's traces are written into their slice of the
    :class:`TraceStore` (``out_dir/traces/*.npy``) as it finishes, so memory does not grow
    with the number of trials or chunks and a checkpoint's cost does not grow with the
    chunks done. With ``out_dir`` a checkpoint is written there after each chunk (while the
    next chunk runs: a chunk's traces and checkpoint are the host's work during the next) and an
    existing one of the same fingerprint is resumed (one process: whatever the device count;
    several: with the same layout; an unreadable one is moved aside and ``on_note`` told).
    ``on_progress`` is called after compiling and after each chunk; ``before_compile`` as in :func:`run`."""
    t_start = time.perf_counter()
    config = configs[0]
    ids = trial_identities(config, program.members, configs)
    n = len(ids)
    fingerprint = program_fingerprint(configs)
    sharding = trial_sharding(devices)
    ckpt = None
    if out_dir is not None:
        pathlib.Path(out_dir).mkdir(parents=True, exist_ok=True)
        ckpt = pathlib.Path(out_dir) / checkpoints.checkpoint_name()
    store = TraceStore(None if out_dir is None else pathlib.Path(out_dir) / "traces", n, trace_records(config)) if jax.process_index() == 0 else None
    done_chunks, resume_from, per_wave = _resume(ckpt, fingerprint, sharding, store, wave_trials, n, config, on_note)
    waves = Waves(program, config, ids, sharding, per_wave, program_description(program, configs), before_compile)
    plan = chunk_plan(config)
    steps_of = [r * config.record_every + t for r, t in plan]
    record_at = np.cumsum([0] + [r for r, _ in plan])  # each chunk's first trace record
    start = Cursor.after(done_chunks, len(plan))

    wave = waves.open(start.wave)
    rows = FinishedRows(n)
    if resume_from is not None:
        _, saved, old_traces, finished = checkpoints.load_checkpoint(resume_from, wave.layout.checkpoint_rows, wave.layout.local_rows(wave.carry))
        wave, rows = wave._replace(carry=wave.layout.from_local_rows(saved)), FinishedRows(n, finished)
        if store is not None and old_traces:  # an older checkpoint that holds its wave's traces
            store.write(wave.lo, old_traces)
    # a run whose every chunk is in the checkpoint only rewrites its outputs and compiles no chunk
    if done_chunks < waves.count * len(plan):
        waves.compiled.prepare(sorted(set(plan)), wave.carry, wave.rates, wave.keys, wave.params)

    wave_rows = lambda w: min(waves.size, n - w * waves.size)
    steps_done = sum(wave_rows(c // len(plan)) * steps_of[c % len(plan)] for c in range(done_chunks))  # trial-steps
    compute_s, steps_this_run, chunks_run, finished_trials = 0.0, 0, 0, start.wave * waves.size
    report = on_progress or (lambda progress: None)
    report(Progress(steps_done / n, config.total_steps, 0, 0.0, n))

    def finish(w: int, c: int, chunk_traces, after: Wave) -> None:
        """Chunk ``c`` of wave ``w``'s host work: its traces written, the checkpoint of its
        carry (``after``), the progress. Done while the next chunk runs (dispatch is asynchronous)."""
        nonlocal compute_s, steps_this_run
        t0 = time.perf_counter()
        new = after.layout.gather(chunk_traces)  # waits for the chunk
        compute_s += time.perf_counter() - t0
        if store is not None:
            store.write(after.lo, new, int(record_at[c]))
        steps_this_run += (after.hi - after.lo) * steps_of[c]
        if ckpt is not None:
            checkpoints.save_checkpoint(ckpt, w * len(plan) + c + 1, fingerprint, after.layout.checkpoint_rows,
                                        after.layout.local_rows(after.carry), {}, rows.columns, wave_blocks=per_wave,
                                        keep_previous=not after.layout.single)
        report(Progress((steps_done + steps_this_run) / n, config.total_steps, steps_this_run / n, compute_s, n))

    for w in range(start.wave, waves.count):
        if w > start.wave:
            wave = waves.open(w)
        pending, stopped = None, False  # pending: the chunk dispatched last, whose host work waits for the next dispatch
        for c in range(start.chunk if w == start.wave else 0, len(plan)):
            if stop_after_chunks is not None and chunks_run >= stop_after_chunks:
                stopped = True
                break
            t0 = time.perf_counter()
            carry, chunk_traces = waves.compiled.chunk(plan[c], wave.carry, wave.rates, wave.keys, wave.params)
            compute_s += time.perf_counter() - t0
            wave = wave._replace(carry=carry)
            chunks_run += 1
            if pending is not None:
                finish(*pending)
            pending = (w, c, chunk_traces, wave)
        if pending is not None:
            finish(*pending)
        if stopped:
            break  # stopped inside the wave
        rows.add(waves.params(wave.lo, wave.hi), config, wave.layout.gather(wave.carry), wave.lo)  # every chunk of the wave done: keep its rows
        finished_trials = wave.hi

    kept = {k: v[:finished_trials] for k, v in (store.arrays if store is not None else {}).items()}
    timing = ProgramTiming(wave.layout.n_devices, wave.layout.block, wave.layout.n_padded * waves.count, waves.count, waves.size,
                           waves.compiled.trace_s, waves.compiled.compile_s, compute_s, time.perf_counter() - t_start, steps_this_run,
                           steps_done + steps_this_run, chunks_run)
    columns = rows.columns
    return ProgramRun(ids.take(slice(0, finished_trials)), {k: v[:finished_trials] for k, v in columns.items() if k != "failed_step"},
                      columns["failed_step"][:finished_trials] if columns else np.zeros(0, np.int64), kept,
                      waves.start_poses[:finished_trials], timing)
