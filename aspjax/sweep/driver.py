"""The one run path: :func:`run` runs every variant of a config (a plain sweep is a study of
one variant), one compiled program per structure (:func:`aspjax.sweep.builder.programs_of`),
each program wave by wave and chunk by chunk with a checkpoint after each chunk
(:func:`run_program`), and returns one :class:`aspjax.sweep.results.Results`. The plan of
programs and the memory they need: :mod:`aspjax.sweep.plan`.
"""

from __future__ import annotations

import os
import pathlib
import time
from collections.abc import Mapping
from typing import Callable, NamedTuple

import jax
import numpy as np

from aspjax import compile_cache, numerics
from aspjax.metrics import trial_columns
from aspjax.sweep import checkpoints
from aspjax.sweep.builder import Program
from aspjax.sweep.config import SweepConfig
from aspjax.sweep.identity import Identities, trial_identities
from aspjax.sweep.plan import Plan, planned_programs, program_fingerprint, program_folder
from aspjax.sweep.processes import TrialLayout, trial_sharding
from aspjax.sweep.program import WAVE_TRIALS, chunk_plan, program_description, program_functions, trace_records, wave_blocks
from aspjax.sweep.results import Results, TraceStore, _RowTraces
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
) -> Results:
    """Run every trial of every variant of ``config`` (a plain sweep: one variant) and
    return them as one :class:`Results`, variant-major.

    Variants that share their structure run as ONE batched rollout (:func:`run_program`),
    their differences per-trial data; each program checkpoints in
    :func:`program_folder` of ``out_dir`` and resumes from there. ``on_program(k, n,
    names)`` is told before program ``k`` of ``n`` starts. ``stop_after_chunks`` stops
    after that many chunks in all (for tests of resuming); the Results then hold the trials
    finished. ``planned``: :func:`aspjax.sweep.plan.planned_programs` of ``config``, when
    the caller built it already (the CLI, for its memory plan). With the kinematic drive results do not
    depend on the device or process count, the wave size, the chunking or resumes
    (:mod:`aspjax.sweep.program`); the dynamic drive's last bits depend on the layout
    (docs/metrics.md, Reproducibility)."""
    t_start = time.perf_counter()
    names, configs, programs = planned or planned_programs(config)
    parts: list[ProgramRun] = []
    budget = stop_after_chunks
    for k, program in enumerate(programs):
        on_program(k, len(programs), [names[i] for i in program.members])
        group = [configs[i] for i in program.members]
        part = run_program(program, group, program_folder(out_dir, k, len(programs)), on_progress=on_progress,
                           stop_after_chunks=budget, devices=devices, on_note=on_note, wave_trials=wave_trials)
        parts.append(part)
        if budget is not None:
            budget -= part.timing.chunks_run
            if budget <= 0 and k + 1 < len(programs):
                break
    # variant-major order over the programs (a program holds any variants of the run)
    order = np.argsort(np.concatenate([p.ids.variant for p in parts]), kind="stable")
    cat = lambda xs: np.concatenate(xs)[order]
    all_ids = Identities(*(cat([getattr(p.ids, f) for p in parts]) for f in ("pose_number", "rate", "seed", "variant")))
    offsets = np.cumsum([0] + [len(p.ids) for p in parts])
    if len(parts) == 1:
        traces = parts[0].traces
    else:  # each program's rows, at their places in the merged order
        mine = [(order >= lo) & (order < lo + len(p.ids)) for p, lo in zip(parts, offsets)]
        traces = _RowTraces(len(order), [(p.traces, np.flatnonzero(m), order[m] - lo) for p, lo, m in zip(parts, offsets, mine) if m.any()])
    failed_step = cat([p.failed_step for p in parts])
    metrics = {m: cat([p.metrics[m] for p in parts]) for m in parts[0].metrics}
    networks = [b.network for program in programs for b in program.built]
    by_variant = dict(zip([i for program in programs for i in program.members], networks))
    return Results(config, names, configs, all_ids, metrics, traces, failed_step >= 0, failed_step,
                   _run_timing([p.timing for p in parts], config.n_trials * len(configs), len(programs), len(all_ids), t_start),
                   [by_variant[i] for i in sorted(by_variant)], cat([p.start_poses for p in parts]), numerics.math_line())


def _run_timing(timings: list[ProgramTiming], planned: int, n_programs: int, n_trials: int, t_start: float) -> dict[str, float]:
    """``Results.timing``: the programs' seconds summed, their layout; per-trial step counts
    are over every trial of the run (``planned``), finished or not."""
    total = lambda field: sum(getattr(t, field) for t in timings)
    compute_s, steps = total("compute_s"), total("steps_this_run")
    return {"devices": timings[-1].devices, "block_trials": timings[-1].block_trials, "waves": total("waves"),
            "padded_trials": total("padded_trials"), "wave_trials": max(t.wave_trials for t in timings),
            "programs": n_programs, "trace_s": total("trace_s"), "compile_s": total("compile_s"), "compute_s": compute_s,
            "wall_s": time.perf_counter() - t_start, "trials": n_trials, "steps_this_run": steps / planned,
            "steps_done": total("steps_done") / planned, "env_steps_per_s": steps / compute_s if compute_s else 0.0}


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


class _Wave(NamedTuple):
    """One wave's trials on the devices: rows ``lo:hi`` of the program."""

    lo: int
    hi: int
    layout: TrialLayout
    carry: object
    rates: jax.Array
    keys: jax.Array
    params: TrialParams


class _Waves:
    """The program's trials cut into waves of whole blocks, and each wave put on the
    devices with its first carry (the init program compiled once per wave shape)."""

    def __init__(self, program: Program, config: SweepConfig, ids: Identities, sharding, per_wave: int, description: dict):
        self.program, self.config, self.ids, self.sharding, self.description = program, config, ids, sharding, description
        self.size = per_wave * config.trials_per_block
        self.count = -(-len(ids) // self.size)
        self.key_data = ids.key_data(config.base_seed)
        self.start_poses = program.trial_starts(config, ids)
        self.init, self.chunk = program_functions(program.trial, config, sharding, program.params)
        self.init_programs, self.trace_s, self.compile_s = {}, 0.0, 0.0

    def params(self, lo: int, hi: int) -> TrialParams:
        return self.program.trial_params(self.ids.variant[lo:hi])

    def open(self, w: int) -> _Wave:
        lo, hi = w * self.size, min(len(self.ids), (w + 1) * self.size)
        layout = TrialLayout(self.sharding, hi - lo, self.config.trials_per_block)
        params = jax.tree_util.tree_map(layout.put, self.params(lo, hi))
        poses, rates = layout.put(self.start_poses[lo:hi]), layout.put(self.ids.rate[lo:hi])
        if poses.shape not in self.init_programs:
            self.init_programs[poses.shape], t_trace, t_compile = compile_cache.compile_traced(
                self.init, (poses, rates, params), name="init", description=self.description, out_shardings=self.sharding,
                compiler_options=numerics.COMPILER_OPTIONS)
            self.trace_s, self.compile_s = self.trace_s + t_trace, self.compile_s + t_compile
        carry = self.init_programs[poses.shape](poses, rates, params)
        return _Wave(lo, hi, layout, carry, rates, layout.put(self.key_data[lo:hi]), params)


def _compile_chunks(waves: _Waves, wave: _Wave, shapes) -> tuple[dict, float, float]:
    """Each distinct chunk shape traced and compiled ahead of time, so both are reported
    apart (a stored trace skips the tracing, the compilation cache the compiling:
    compile_cache.compile_traced)."""
    compiled, trace_s, compile_s = {}, 0.0, 0.0
    for shape in shapes:
        compiled[shape], t_trace, t_compile = compile_cache.compile_traced(
            waves.chunk, (wave.carry, wave.rates, wave.keys, wave.params), {"records": shape[0], "tail": shape[1]}, name="chunk",
            description=waves.description, out_shardings=waves.sharding, compiler_options=numerics.rollout_options(waves.sharding))
        trace_s, compile_s = trace_s + t_trace, compile_s + t_compile
    return compiled, trace_s, compile_s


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
) -> ProgramRun:
    """Run the trials of one compiled program (its variants ``configs``, which share their
    poses, rates and seeds), wave by wave, as one batched rollout.

    The trial axis is sharded over ``devices`` local devices per process (all when None;
    see :func:`aspjax.sweep.processes.trial_sharding`), each device running its share, a
    whole number of blocks of ``trials_per_block`` trials, as one batch
    (:func:`aspjax.sweep.program.blockwise`); the results are the same whatever the device
    or process count; padding trials are dropped.
    Programs of more than ``wave_trials`` trials run in waves of whole blocks
    (:func:`aspjax.sweep.program.wave_blocks`): a wave's per-trial rows are kept before the
    next starts, and each chunk's traces are written into their slice of the
    :class:`TraceStore` (``out_dir/traces/*.npy``) as it finishes, so memory does not grow
    with the number of trials or chunks and a checkpoint's cost does not grow with the
    chunks done. With ``out_dir`` a checkpoint is written there after each chunk and an
    existing one of the same fingerprint is resumed (one process: whatever the device count;
    several: with the same layout; an unreadable one is moved aside and ``on_note`` told).
    ``on_progress`` is called after compiling and after each chunk."""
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
    lead = jax.process_index() == 0
    store = TraceStore(None if out_dir is None else pathlib.Path(out_dir) / "traces", n, trace_records(config)) if lead else None
    done_chunks, resume_from, per_wave = _resume(ckpt, fingerprint, sharding, store, wave_trials, n, config, on_note)
    waves = _Waves(program, config, ids, sharding, per_wave, program_description(program, configs))
    plan = chunk_plan(config)
    steps_of = [r * config.record_every + t for r, t in plan]
    record_at = np.cumsum([0] + [r for r, _ in plan])  # each chunk's first trace record
    n_chunks = len(plan)

    w = 0 if not done_chunks else (done_chunks - 1) // n_chunks
    wave = waves.open(w)
    rows = {}  # trials.csv column -> (n,) host array, filled as waves finish
    if resume_from is not None:
        _, saved, old_traces, rows = checkpoints.load_checkpoint(resume_from, wave.layout.checkpoint_rows, wave.layout.local_rows(wave.carry))
        wave = wave._replace(carry=wave.layout.from_local_rows(saved))
        if store is not None and old_traces:  # an older checkpoint that holds its wave's traces
            store.write(wave.lo, old_traces)

    # a run whose every chunk is in the checkpoint only rewrites its outputs and compiles nothing
    shapes = sorted(set(plan)) if done_chunks < waves.count * n_chunks else []
    compiled, trace_s, compile_s = _compile_chunks(waves, wave, shapes)
    trace_s, compile_s = trace_s + waves.trace_s, compile_s + waves.compile_s

    g = done_chunks  # chunks done over all waves; the checkpoint holds the wave of the last one
    steps_done = sum(min(waves.size, n - (c // n_chunks) * waves.size) * steps_of[c % n_chunks] for c in range(g))  # trial-steps
    compute_s, steps_this_run, chunks_run = 0.0, 0, 0
    report = on_progress or (lambda progress: None)
    report(Progress(steps_done / n, config.total_steps, 0, 0.0, n))
    finished = w * waves.size  # trials whose rows are in ``rows``
    while True:
        if g - w * n_chunks == n_chunks:  # the wave is complete: keep its rows
            _finish_wave(waves.params(wave.lo, wave.hi), config, wave.layout.gather(wave.carry), wave.lo, rows, n)
            finished, w = wave.hi, w + 1
            if w == waves.count:
                break
            wave = waves.open(w)
            continue
        if stop_after_chunks is not None and chunks_run >= stop_after_chunks:
            break
        t0 = time.perf_counter()
        c = g % n_chunks
        carry, chunk_traces = compiled[plan[c]](wave.carry, wave.rates, wave.keys, wave.params)
        new = wave.layout.gather(chunk_traces)
        wave = wave._replace(carry=carry)
        compute_s += time.perf_counter() - t0
        if store is not None:
            store.write(wave.lo, new, int(record_at[c]))
        steps_this_run += (wave.hi - wave.lo) * steps_of[c]
        steps_done += (wave.hi - wave.lo) * steps_of[c]
        g, chunks_run = g + 1, chunks_run + 1
        if ckpt is not None:
            checkpoints.save_checkpoint(ckpt, g, fingerprint, wave.layout.checkpoint_rows, wave.layout.local_rows(wave.carry), {},
                                        rows, wave_blocks=per_wave, keep_previous=not wave.layout.single)
        report(Progress(steps_done / n, config.total_steps, steps_this_run / n, compute_s, n))

    kept = {k: v[:finished] for k, v in (store.arrays if store is not None else {}).items()}
    timing = ProgramTiming(wave.layout.n_devices, wave.layout.block, wave.layout.n_padded * waves.count, waves.count, waves.size,
                           trace_s, compile_s, compute_s, time.perf_counter() - t_start, steps_this_run, steps_done, chunks_run)
    return ProgramRun(ids.take(slice(0, finished)), {k: v[:finished] for k, v in rows.items() if k != "failed_step"},
                      rows["failed_step"][:finished] if rows else np.zeros(0, np.int64), kept, waves.start_poses[:finished], timing)


def _finish_wave(params: TrialParams, config: SweepConfig, final, lo: int, rows: dict, n: int) -> None:
    """Add a finished wave's trials.csv rows (from its final ``(state, metrics)`` and its
    trials' params on the host) to ``rows`` at ``lo``."""
    state, metrics = final
    w_target = config.stimulus.measured_target(params.w_init, params.w_target)  # the test sonars' alone in a paradigm's analogue
    columns = trial_columns(metrics, state.w, params.w_init, w_target, params.hidden, config.control_dt, config.duration)
    columns["failed_step"] = np.asarray(metrics.failed_step).astype(np.int64)
    for name, values in columns.items():
        rows.setdefault(name, np.zeros(n, values.dtype))[lo:lo + len(values)] = values
