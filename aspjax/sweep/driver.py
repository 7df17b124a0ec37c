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
from typing import Callable, NamedTuple

import jax
import numpy as np

from aspjax import compile_cache, numerics
from aspjax.metrics import trial_columns
from aspjax.sweep import checkpoints
from aspjax.sweep.builder import Program
from aspjax.sweep.config import SweepConfig
from aspjax.sweep.identity import Identities, trial_identities
from aspjax.sweep.plan import planned_programs, program_fingerprint, program_folder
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
    planned: tuple | None = None,
) -> Results:
    """Run every trial of every variant of ``config`` (a plain sweep: one variant) and
    return them as one :class:`Results`, variant-major.

    Variants that share their structure run as ONE batched rollout (:func:`run_program`),
    their differences per-trial data; each program checkpoints in
    :func:`program_folder` of ``out_dir`` and resumes from there. ``on_program(k, n,
    names)`` is told before program ``k`` of ``n`` starts. ``stop_after_chunks`` stops
    after that many chunks in all (for tests of resuming); the Results then hold the trials
    finished. ``planned``: :func:`aspjax.sweep.plan.planned_programs` of ``config``, when
    the caller built it already (the CLI, for its memory plan). Results do not depend on
    the device or process count, the wave size, the chunking or resumes
    (:mod:`aspjax.sweep.program`)."""
    t_start = time.perf_counter()
    names, configs, programs = planned or planned_programs(config)
    parts, totals = [], {"trace_s": 0.0, "compile_s": 0.0, "compute_s": 0.0, "steps": 0.0, "steps_done": 0.0}
    budget = stop_after_chunks
    layout_timing = {}
    for k, program in enumerate(programs):
        on_program(k, len(programs), [names[i] for i in program.members])
        group = [configs[i] for i in program.members]
        part, timing = run_program(program, group, program_folder(out_dir, k, len(programs)), on_progress=on_progress,
                                   stop_after_chunks=budget, devices=devices, on_note=on_note, wave_trials=wave_trials)
        parts.append(part)
        for key in ("trace_s", "compile_s", "compute_s"):
            totals[key] += timing[key]
        totals["steps"] += timing["steps_this_run"]
        totals["steps_done"] += timing["steps_done"]
        layout_timing.update(devices=timing["devices"], block_trials=timing["block_trials"],
                             waves=layout_timing.get("waves", 0) + timing["waves"],
                             padded_trials=layout_timing.get("padded_trials", 0) + timing["padded_trials"],
                             wave_trials=max(layout_timing.get("wave_trials", 0), timing["wave_trials"]))
        if budget is not None:
            budget -= timing["chunks_run"]
            if budget <= 0 and k + 1 < len(programs):
                break
    # variant-major order over the programs (a program holds any variants of the run)
    ids = [p["ids"] for p in parts]
    order = np.argsort(np.concatenate([i.variant for i in ids]), kind="stable")
    cat = lambda xs: np.concatenate(xs)[order]
    all_ids = Identities(*(cat([getattr(i, f) for i in ids]) for f in ("pose_number", "rate", "seed", "variant")))
    offsets = np.cumsum([0] + [len(i) for i in ids])
    if len(parts) == 1:
        traces = parts[0]["traces"]
    else:  # each program's rows, at their places in the merged order
        mine = [(order >= lo) & (order < lo + len(p["ids"])) for p, lo in zip(parts, offsets)]
        traces = _RowTraces(len(order), [(p["traces"], np.flatnonzero(m), order[m] - lo) for p, lo, m in zip(parts, offsets, mine) if m.any()])
    planned = config.n_trials * len(configs)  # per-trial step counts are over every trial of the run, finished or not
    timing = {**layout_timing, "programs": len(programs), "trace_s": totals["trace_s"], "compile_s": totals["compile_s"],
              "compute_s": totals["compute_s"], "wall_s": time.perf_counter() - t_start, "trials": len(all_ids),
              "steps_this_run": totals["steps"] / planned, "steps_done": totals["steps_done"] / planned,
              "env_steps_per_s": totals["steps"] / totals["compute_s"] if totals["compute_s"] else 0.0}
    failed_step = cat([p["failed_step"] for p in parts])
    metrics = {m: cat([p["metrics"][m] for p in parts]) for m in parts[0]["metrics"]}
    networks = [b.network for program in programs for b in program.built]
    by_variant = dict(zip([i for program in programs for i in program.members], networks))
    return Results(config, names, configs, all_ids, metrics, traces, failed_step >= 0, failed_step, timing,
                   [by_variant[i] for i in sorted(by_variant)], cat([p["start_poses"] for p in parts]), numerics.math_line())


def run_program(
    program: Program,
    configs: list[SweepConfig],
    out_dir: pathlib.Path | None = None,
    on_progress: Callable[[Progress], None] | None = None,
    stop_after_chunks: int | None = None,
    devices: int | None = None,
    on_note: Callable[[str], None] = lambda message: None,
    wave_trials: int = WAVE_TRIALS,
) -> tuple[dict, dict]:
    """Run the trials of one compiled program (its variants ``configs``, which share their
    poses, rates and seeds), wave by wave, as one batched rollout.

    The trial axis is sharded over ``devices`` local devices per process (all when None;
    see :func:`aspjax.sweep.processes.trial_sharding`), each device running its share in
    blocks of ``trials_per_block`` trials (:func:`aspjax.sweep.program.blockwise`), so the
    results are the same whatever the device or process count; padding trials are dropped.
    Programs of more than ``wave_trials`` trials run in waves of whole blocks
    (:func:`aspjax.sweep.program.wave_blocks`): a wave's per-trial rows are kept and its
    traces written out (to ``out_dir/traces/*.npy``) before the next starts, so memory does
    not grow with the number of trials beyond those rows. With ``out_dir`` a checkpoint is
    written there after each chunk and an existing one of the same fingerprint is resumed
    (one process: whatever the device count; several: with the same layout; an unreadable
    one is moved aside and ``on_note`` told). ``on_progress`` is called after compiling and
    after each chunk. Returns the finished trials' columns and the timing."""
    t_start = time.perf_counter()
    config = configs[0]
    trial = program.trial
    ids = trial_identities(config, program.members)
    n = len(ids)
    fingerprint = program_fingerprint(configs)
    sharding = trial_sharding(devices)
    key_data = ids.key_data(config.base_seed)
    start_poses = program.trial_starts(config, ids)
    init, chunk = program_functions(trial, config, sharding)
    params_of = lambda lo, hi: program.trial_params(ids.variant[lo:hi])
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
    store = TraceStore(None if out_dir is None else pathlib.Path(out_dir) / "traces", n, trace_records(config)) if lead else None
    rows = {}  # trials.csv column -> (n,) host array, filled as waves finish

    description = program_description(program, configs)
    init_programs, init_timing = {}, [0.0, 0.0]  # per wave shape (all waves but a short last one share it)

    def wave_inputs(w: int):
        lo, hi = w * wave_size, min(n, (w + 1) * wave_size)
        layout = TrialLayout(sharding, hi - lo, config.trials_per_block)
        params = jax.tree_util.tree_map(layout.put, params_of(lo, hi))
        poses, rates = layout.put(start_poses[lo:hi]), layout.put(ids.rate[lo:hi])
        if poses.shape not in init_programs:
            init_programs[poses.shape], t_trace, t_compile = compile_cache.compile_traced(
                init, (poses, rates, params), name="init", description=description, out_shardings=sharding,
                compiler_options=numerics.COMPILER_OPTIONS)
            init_timing[0] += t_trace
            init_timing[1] += t_compile
        carry = init_programs[poses.shape](poses, rates, params)
        return lo, hi, layout, carry, rates, layout.put(key_data[lo:hi]), params

    wave = 0 if not done_chunks else (done_chunks - 1) // len(plan)
    lo, hi, layout, carry, rates, keys, params = wave_inputs(wave)
    traces = {}  # name -> (wave trials, records so far, ...)
    if resume_from is not None:
        _, saved, traces, rows = checkpoints.load_checkpoint(resume_from, layout.checkpoint_rows, layout.local_rows(carry))
        carry = layout.from_local_rows(saved)

    # trace and compile each distinct chunk shape ahead of time, so both are reported apart
    # (a stored trace skips the tracing, the compilation cache the compiling:
    # compile_cache.compile_traced); a run whose every chunk is in the checkpoint only
    # rewrites its outputs and compiles nothing
    shapes = sorted(set(plan)) if done_chunks < n_waves * len(plan) else []
    compiled, trace_s, compile_s = {}, init_timing[0], init_timing[1]
    for shape in shapes:
        compiled[shape], t_trace, t_compile = compile_cache.compile_traced(
            chunk, (carry, rates, keys, params), {"records": shape[0], "tail": shape[1]}, name="chunk",
            description=description, out_shardings=sharding, compiler_options=numerics.COMPILER_OPTIONS)
        trace_s, compile_s = trace_s + t_trace, compile_s + t_compile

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
              "wall_s": time.perf_counter() - t_start, "steps_this_run": steps_this_run, "steps_done": steps_done,
              "chunks_run": chunks_run, "env_steps_per_s": steps_this_run / compute_s if compute_s else 0.0}
    part = {"ids": ids.take(slice(0, finished)), "metrics": metrics, "traces": kept, "failed_step": failed_step,
            "start_poses": start_poses[:finished]}
    return part, timing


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
