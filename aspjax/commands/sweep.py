"""``aspjax-sweep CONFIG``: run a whole conditioning experiment and write its results.

    aspjax-sweep configs/paper.yaml [--seeds N] [--duration S] [--block-trials B] [--out DIR] [--fresh] [--quiet]
        [--devices N] [--cpu-devices N] [--coordinator HOST:PORT --num-processes P --process-id I]
        [--compile-cache DIR | --no-compile-cache] [--ignore-memory-estimate] [--report-only]

A plain sweep is a study of one variant: one run, one set of files (aspjax/reports/report.py).
``--report-only`` simulates nothing: it rewrites the output folder's tables and figures from
its trials.csv (``aspjax-report FOLDER`` does the same for any folder: :mod:`aspjax.commands.report`).
The first line gives the trial count, env-steps, programs, device layout, waves and a memory
estimate; a sweep whose estimate exceeds the available memory is refused before anything is
written.

Compiled programs are kept in JAX's persistent compilation cache (aspjax/compile_cache.py),
so a second run of the same config skips compiling. While a run works in ``--out`` it holds
a lock there (aspjax/sweep/lock.py): a second run on the same folder is refused.

Exit codes: 0 done; 2 bad input (config, network file, a folder holding another config's
run, a folder in use by another run, an estimate beyond the available memory); 3 some trials turned non-finite (marked failed,
the others finished), or an allocation failed (the checkpoint stays: rerun to resume); 130 interrupted
(rerun the same command to resume).
"""

from __future__ import annotations

import pathlib
import sys
import threading
import time

from aspjax.commands import figure_worker
from aspjax.commands.common import (RUN_FILE, CliParser, OutputTaken, ProgressBar, add_compile_arguments, available_memory, claim_output,
                                    command_error, from_compile_arguments, held_identity, out_of_memory, peak_memory_gib, usable_cores,
                                    write_run_file)

MAX_CPU_DEVICES = 256
MAX_PROCESSES = 1024


def _error(message) -> int:
    return command_error("aspjax-sweep", message)


def default_cpu_devices(config) -> int:
    """One CPU device per usable core, but no more than there are blocks of trials. The
    results do not depend on it (docs/reproducibility.md); only the speed does."""
    cores = usable_cores()
    blocks = -(-config.n_trials // config.trials_per_block)
    return max(1, min(cores, blocks))


def _fingerprint_of(resolved: pathlib.Path) -> str:
    """The fingerprint of the config a folder's resolved.yaml holds."""
    from aspjax.sweep.config import load_config

    return load_config(resolved, on_note=lambda message: None).fingerprint()


def _report_only(config, out: pathlib.Path) -> int:
    """``--report-only``: the folder's report rewritten from its trials.csv, if it holds this config's run."""
    from aspjax.commands.report import FolderError, rewrite_folder

    if held_identity(out / "resolved.yaml", _fingerprint_of) != config.fingerprint():
        return _error(f"{out} holds no finished run of this config (resolved.yaml differs or is missing); --report-only rewrites a finished run's report")
    t0 = time.perf_counter()
    try:
        written = rewrite_folder(out)
    except (FolderError, OSError) as err:
        return _error(err)
    print(f"{out}: rewrote {' '.join(p.name for p in written)} in {time.perf_counter() - t0:.1f} s")
    return 0


def _parser() -> CliParser:
    parser = CliParser(prog="aspjax-sweep", description="Run a conditioning sweep (start poses x association rates x seeds) as one batched rollout.")
    parser.add_argument("config", help="sweep YAML, e.g. configs/paper.yaml")
    parser.add_argument("--seeds", type=int, help="runs per (start pose, rate)")
    parser.add_argument("--duration", type=float, help="seconds of simulated time per trial")
    parser.add_argument("--block-trials", type=int, help="trials per block (config key block_trials): the unit of padding and waves; a device runs its whole share as one batch")
    parser.add_argument("--out", help="output folder (default sweeps/<config name>/)")
    parser.add_argument("--fresh", action="store_true", help="discard a checkpoint or results of another config in --out")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    parser.add_argument("--devices", type=int, help="shard the trials over this many local devices (default: all)")
    parser.add_argument("--cpu-devices", type=int, help="expose this many CPU devices (XLA host platform); default: one per core, at most one per block of trials")
    parser.add_argument("--coordinator", metavar="HOST:PORT", help="multi-host run: address of process 0 (jax.distributed)")
    parser.add_argument("--num-processes", type=int, help="multi-host run: number of processes")
    parser.add_argument("--process-id", type=int, help="multi-host run: this process's index, 0..num-processes-1")
    parser.add_argument("--ignore-memory-estimate", action="store_true", help="run even when the estimated memory exceeds what is available")
    parser.add_argument("--report-only", action="store_true", help="simulate nothing: rewrite --out's tables and figures from its trials.csv (as aspjax-report does)")
    add_compile_arguments(parser)
    return parser


def _flag_problem(args) -> str | None:
    """What is wrong with the device and process flags (one line), or None."""
    if args.cpu_devices is not None and not 1 <= args.cpu_devices <= MAX_CPU_DEVICES:
        return f"--cpu-devices must be in 1..{MAX_CPU_DEVICES} (XLA starts threads for each), got {args.cpu_devices}"
    multi = [args.coordinator, args.num_processes, args.process_id]
    if all(v is None for v in multi):
        return None
    if any(v is None for v in multi):
        return "a multi-host run needs all of --coordinator, --num-processes and --process-id"
    if not 1 <= args.num_processes <= MAX_PROCESSES:
        return f"--num-processes must be in 1..{MAX_PROCESSES}, got {args.num_processes}"
    if not 0 <= args.process_id < args.num_processes:
        return f"--process-id must be in 0..{args.num_processes - 1}, got {args.process_id}"
    host, _, port = args.coordinator.rpartition(":")
    if not (host and port.isdigit() and 1 <= int(port) <= 65535):
        return f"--coordinator must be HOST:PORT with a port in 1..65535, got {args.coordinator!r}"
    return None


def _start_jax(args, config) -> str | None:
    """The CPU devices, the math mode and the cache, the processes of a multi-host run: set
    before JAX starts its backends. A problem as one line, or None."""
    import jax

    try:  # only possible before JAX starts its backends
        jax.config.update("jax_num_cpu_devices", args.cpu_devices or default_cpu_devices(config))
    except RuntimeError as err:
        if args.cpu_devices is not None:
            return f"--cpu-devices: {err}"
        # called in a process whose JAX already runs (main() from Python): keep its devices
    from_compile_arguments(args)
    if args.coordinator is not None:
        jax.config.update("jax_cpu_collectives_implementation", "gloo")  # CPU collectives across processes
        jax.distributed.initialize(coordinator_address=args.coordinator, num_processes=args.num_processes, process_id=args.process_id)
    return None


def _announce(config, planned, n_dev: int, needed: int, available: int, out: pathlib.Path, resume: bool) -> None:
    """The first line: trials, env-steps, programs, layout, waves, the memory estimate."""
    from aspjax.sweep.processes import padded_trials
    from aspjax.sweep.program import wave_count

    names, groups, block = planned.names, [program.members for program in planned.programs], config.trials_per_block
    sizes = [config.n_trials * len(g) for g in groups]
    n_all, n_waves = config.n_trials * len(names), sum(wave_count(n, block) for n in sizes)
    layout = f"{n_dev} device(s) x blocks of {block} trials"
    padded = padded_trials(sizes[0], n_dev, block)
    layout += f", {n_waves} waves" if n_waves > len(groups) else f" ({padded - sizes[0]} of them padding)" if len(groups) == 1 and padded > sizes[0] else ""
    shape = ((f"{len(names)} variants x " if len(names) > 1 else "") + (f"{config.n_networks} networks x " if config.networks is not None else "")
             + f"{len(config.pose_numbers)} start poses x {len(config.rates)} rates x {config.seeds} seeds"
             + (f", + {config.placebo_seeds} placebo seeds at rate 0" if config.placebo_seeds else ""))
    print(f"aspjax-sweep: {n_all:,} trials ({shape}), {config.duration:g} s each, {n_all * config.total_steps:.3g} env-steps, "
          f"in {len(groups)} compiled program(s) on {layout}; memory about {needed / 2**30:.1f} GiB of {available / 2**30:.1f} GiB "
          f"available; in {out}{' (resuming)' if resume else ''}", file=sys.stderr)


def main(argv: list[str] | None = None) -> int:
    """The command (the module's doc): its exit code."""
    args = _parser().parse_args(argv)
    t_start = time.perf_counter()
    lead = args.process_id in (None, 0)  # process 0 writes the outputs and talks
    worker = figure_worker.start() if lead and not args.report_only else None  # its imports overlap the run's
    try:
        return _main(args, t_start, lead, worker)
    finally:
        if worker is not None:
            worker.close()


def _main(args, t_start: float, lead: bool, worker) -> int:
    problem = _flag_problem(args)
    if problem:
        return _error(problem)
    from aspjax.sweep.config import ConfigError, load_config  # starts no JAX backend: the CPU device count can still be set

    notes = []  # a config in the old form is read with one note, unless it fails anyway (then its error is the one line)
    try:
        config = load_config(args.config, {"seeds": args.seeds, "duration": args.duration, "block_trials": args.block_trials}, on_note=notes.append)
    except ConfigError as err:
        return _error(err)
    for message in notes if lead else []:
        print(f"aspjax-sweep: note: {message}", file=sys.stderr)
    out = pathlib.Path(args.out) if args.out else pathlib.Path("sweeps") / config.name
    if args.report_only:
        from_compile_arguments(args)  # the claims' measured coverage is read from the cache, as a run reads it
        return _report_only(config, out)
    problem = _start_jax(args, config)
    if problem:
        return _error(problem)
    import jax

    from aspjax.sweep import checkpoints, processes
    from aspjax.sweep.lock import FolderBusy
    from aspjax.sweep.plan import memory_plan, planned_programs
    from aspjax.train.io import ParamsFileError

    try:  # the variants and their programs, built once for the memory plan and the run
        sharding = processes.trial_sharding(args.devices)  # ValueError: --devices out of range
        planned = planned_programs(config)
        if worker is not None and len(planned.configs) > 1:
            worker.close()  # a study's report draws its own figures (aspjax.reports.study)
        needed, available = memory_plan(config, sharding.mesh.size, planned=planned), available_memory()
    except (ValueError, ParamsFileError) as err:
        return _error(err)
    if lead and not args.quiet:
        meta = checkpoints.checkpoint_meta(out / checkpoints.checkpoint_name())
        _announce(config, planned, sharding.mesh.size, needed, available, out, meta is not None and meta["fingerprint"] == config.fingerprint())
    if needed > available and not args.ignore_memory_estimate:
        return _error(f"this sweep needs about {needed / 2**30:.3g} GiB of memory but {available / 2**30:.3g} GiB are available; "
                      "run fewer trials (--seeds) or pass --ignore-memory-estimate")
    lock_name = ".aspjax-sweep.lock" if jax.process_count() == 1 else f".aspjax-sweep-{jax.process_index()}-of-{jax.process_count()}.lock"
    try:
        with claim_output(out, lock_name, held_identity(out / "resolved.yaml", _fingerprint_of), config.fingerprint(), args.fresh) as lock:
            return _run_in(out, config, planned, args, lead, sharding, lock, t_start, worker)
    except (OutputTaken, FolderBusy) as err:
        return _error(err)


def _clear_checkpoints(out: pathlib.Path) -> None:
    """``--fresh``: every program's checkpoint, the folder's own (one program) and programs/<k>/'s (several)."""
    from aspjax.sweep import checkpoints

    for folder in [out, *sorted((out / "programs").glob("*"))]:
        mine = folder / checkpoints.checkpoint_name()
        for path in (mine, checkpoints.previous_checkpoint(mine)):
            path.unlink(missing_ok=True)


class _ReportAhead:
    """:func:`aspjax.reports.report.prepare` of the run's variants in a thread, started when
    XLA compiles a program the run traced anew (a first run: seconds on one core, without
    Python's lock), joined before the report is written: a first run's report imports and
    measured coverage done meanwhile (docs/speed.md). Not started on a
    warm run, whose programs are read from the caches at once: there the work would only
    share the simulation's cores. Whatever fails there is left to the report, which does
    the same work again and says what went wrong."""

    def __init__(self, configs):
        self.configs, self.thread = configs, None

    def start(self) -> None:
        if self.thread is None:
            self.thread = threading.Thread(target=self._prepare, name="aspjax-report-ahead", daemon=True)
            self.thread.start()

    def _prepare(self) -> None:
        try:
            from aspjax.reports import report

            report.prepare(self.configs)
        except Exception:  # noqa: BLE001 (the report redoes this work in the main thread and raises there)
            pass

    def join(self) -> None:
        if self.thread is not None:
            self.thread.join()


def _simulate(out: pathlib.Path, config, planned, args, quiet: bool, before_compile=None):
    """The run, with its progress bar: ``(Results, None)``, or ``(None, exit code)``."""
    from aspjax.sweep import driver
    from aspjax.train.io import ParamsFileError

    bar = ProgressBar(config.control_dt, quiet)

    def on_program(k, n, names):
        bar.close()
        bar.bar = None
        if not quiet and n > 1:
            print(f"aspjax-sweep: program {k + 1} of {n}: {len(names)} variant(s): {', '.join(names)}", file=sys.stderr)

    note = lambda message: print(f"aspjax-sweep: note: {message}", file=sys.stderr)
    try:
        return driver.run(config, out, on_progress=bar.update, devices=args.devices, on_note=note, on_program=on_program, planned=planned,
                          before_compile=before_compile), None
    except (ParamsFileError, ValueError) as err:  # ValueError: e.g. a checkpoint of another process layout
        return None, _error(err)
    except Exception as err:  # an allocation that failed despite the estimate: the checkpoints so far stay
        if not out_of_memory(err):
            raise
        print(f"aspjax-sweep: error: out of memory ({type(err).__name__}: {str(err).splitlines()[0][:160] if str(err) else 'allocation failed'}); "
              f"the checkpoint in {out} keeps the chunks done: rerun the same command to resume, with fewer --cpu-devices or smaller "
              "block_trials", file=sys.stderr)
        return None, 3
    except KeyboardInterrupt:
        print(f"\naspjax-sweep: interrupted; run the same command again to resume from the last checkpoint in {out}", file=sys.stderr)
        return None, 130
    finally:
        bar.close()


def _run_in(out: pathlib.Path, config, planned, args, lead: bool, sharding, lock, t_start: float, worker) -> int:
    """The part of ``main`` that runs while this process holds the output folder."""
    import jax

    from aspjax import numerics
    from aspjax.sweep import processes
    from aspjax.sweep.config import dump_config

    if lock.previous:
        print(f"aspjax-sweep: note: took over {lock.path.name} from pid {lock.previous.get('pid', '?')} on {lock.previous.get('host', '?')}, "
              "which stopped without releasing it", file=sys.stderr)
    if args.fresh:
        _clear_checkpoints(out)
    out.mkdir(parents=True, exist_ok=True)
    if lead:
        (out / "resolved.yaml").write_text(f"# {numerics.math_line()}\n" + dump_config(config))
    ahead = _ReportAhead(planned.configs) if lead else None
    res, code = _simulate(out, config, planned, args, args.quiet or not lead, None if ahead is None else ahead.start)
    if res is None:
        return code
    if lead:
        ahead.join()
        from aspjax.reports import report

        written = [out / "resolved.yaml"] + report.write_outputs(out, res, worker=worker)
    if jax.process_count() > 1:
        # every process leaves together once the outputs are written, then shuts the
        # distributed runtime down itself rather than at interpreter exit
        processes.sync_processes(sharding)
        jax.distributed.shutdown()
    failed = int(res.failed.sum())
    if not lead:
        return 3 if failed else 0
    t = res.timing
    if t.steps_this_run == 0:
        print(f"all chunks were already done in {out}: outputs rewritten from its checkpoint(s) (use --fresh to rerun)")
    programs = f"; {len(res.names)} variants in {t.programs} program(s)" if res.is_study else ""
    done = (f"done: {len(res.ids)} trials x {config.duration:g} s in {time.perf_counter() - t_start:.1f} s wall (trace {t.trace_s:.1f} s, "
            f"compile {t.compile_s:.1f} s, simulate {t.compute_s:.1f} s at {t.env_steps_per_s:,.0f} env-steps/s){programs}, "
            f"peak memory {peak_memory_gib():.2f} GiB" + ("" if worker is None or worker.peak_gib is None else f" (the figures' process {worker.peak_gib:.2f} GiB)"))
    write_run_file(out, numerics.provenance(), done)
    print(f"wrote {out}/: {' '.join(p.name for p in written)} {RUN_FILE}")
    print(done)
    if failed:
        print(f"aspjax-sweep: {failed} of {len(res.ids)} trials turned non-finite and are marked failed in trials.csv", file=sys.stderr)
        return 3
    return 0


if __name__ == "__main__":
    sys.exit(main())
