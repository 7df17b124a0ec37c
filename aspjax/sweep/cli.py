"""``aspjax-sweep CONFIG``: run a whole conditioning experiment and write its results.

    aspjax-sweep configs/paper.yaml [--seeds N] [--duration S] [--block-trials B] [--out DIR] [--fresh] [--quiet]
        [--devices N] [--cpu-devices N] [--coordinator HOST:PORT --num-processes P --process-id I]

Exit codes: 0 done; 2 bad input (config, network file, a folder holding another config's
run); 3 some trials turned non-finite (marked failed, the others finished); 130 interrupted
(rerun the same command to resume).
"""

from __future__ import annotations

import argparse
import os
import pathlib
import resource
import sys
import time


def _peak_memory_gib() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 2**20  # KiB on Linux


def default_cpu_devices(config) -> int:
    """One CPU device per usable core, but no more than there are blocks of trials. The
    results do not depend on it (docs/metrics.md); only the speed does."""
    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)
    blocks = -(-config.n_trials // config.trials_per_block)
    return max(1, min(cores, blocks))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="aspjax-sweep", description="Run a conditioning sweep (start poses x association rates x seeds) as one batched rollout.")
    parser.add_argument("config", help="sweep YAML, e.g. configs/paper.yaml")
    parser.add_argument("--seeds", type=int, help="runs per (start pose, rate)")
    parser.add_argument("--duration", type=float, help="seconds of simulated time per trial")
    parser.add_argument("--block-trials", type=int, help="trials per block on a device (config key block_trials); e.g. the trial count on a GPU")
    parser.add_argument("--out", help="output folder (default sweeps/<config name>/)")
    parser.add_argument("--fresh", action="store_true", help="discard a checkpoint or results of another config in --out")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    parser.add_argument("--devices", type=int, help="shard the trials over this many local devices (default: all)")
    parser.add_argument("--cpu-devices", type=int, help="expose this many CPU devices (XLA host platform); default: one per core, at most one per block of trials")
    parser.add_argument("--coordinator", metavar="HOST:PORT", help="multi-host run: address of process 0 (jax.distributed)")
    parser.add_argument("--num-processes", type=int, help="multi-host run: number of processes")
    parser.add_argument("--process-id", type=int, help="multi-host run: this process's index, 0..num-processes-1")
    args = parser.parse_args(argv)
    t_start = time.perf_counter()
    if args.cpu_devices is not None and args.cpu_devices < 1:
        print(f"aspjax-sweep: error: --cpu-devices must be >= 1, got {args.cpu_devices}", file=sys.stderr)
        return 2
    multi = [args.coordinator, args.num_processes, args.process_id]
    if any(v is not None for v in multi):
        if any(v is None for v in multi):
            print("aspjax-sweep: error: a multi-host run needs all of --coordinator, --num-processes and --process-id", file=sys.stderr)
            return 2
        if not (args.num_processes >= 1 and 0 <= args.process_id < args.num_processes):
            print(f"aspjax-sweep: error: --process-id must be in 0..{args.num_processes - 1}, got {args.process_id}", file=sys.stderr)
            return 2
    lead = args.process_id in (None, 0)  # process 0 writes the outputs and talks
    quiet = args.quiet or not lead

    # loading the config starts no JAX backend, so the CPU device count can still be set
    from aspjax.sweep.config import ConfigError, load_config
    from aspjax.train.io import ParamsFileError

    try:
        config = load_config(args.config, {"seeds": args.seeds, "duration": args.duration, "block_trials": args.block_trials})
    except ConfigError as err:
        print(f"aspjax-sweep: error: {err}", file=sys.stderr)
        return 2

    import jax

    try:  # only possible before JAX starts its backends
        jax.config.update("jax_num_cpu_devices", args.cpu_devices or default_cpu_devices(config))
    except RuntimeError as err:
        if args.cpu_devices is not None:
            print(f"aspjax-sweep: error: --cpu-devices: {err}", file=sys.stderr)
            return 2
        # called in a process whose JAX already runs (main() from Python): keep its devices
    if args.coordinator is not None:
        jax.config.update("jax_cpu_collectives_implementation", "gloo")  # CPU collectives across processes
        jax.distributed.initialize(coordinator_address=args.coordinator, num_processes=args.num_processes, process_id=args.process_id)
    out = pathlib.Path(args.out) if args.out else pathlib.Path("sweeps") / config.name

    from aspjax.sweep import engine, report
    from aspjax.sweep.config import dump_config, load_config as _load

    try:
        sharding = engine.trial_sharding(args.devices)
    except ValueError as err:  # --devices out of range
        print(f"aspjax-sweep: error: {err}", file=sys.stderr)
        return 2

    resolved = out / "resolved.yaml"
    ckpt = out / engine.checkpoint_name()
    if resolved.exists():
        try:
            previous = _load(resolved).fingerprint()
        except ConfigError:
            previous = None
        if previous != config.fingerprint():
            if not args.fresh:
                print(f"aspjax-sweep: error: {out} holds results of a different config; pass --fresh to replace them or choose --out", file=sys.stderr)
                return 2
    if args.fresh:
        for path in (ckpt, engine.previous_checkpoint(ckpt)):
            path.unlink(missing_ok=True)
    out.mkdir(parents=True, exist_ok=True)
    if lead:
        resolved.write_text(dump_config(config))

    if not quiet:
        resume = ckpt.exists() and engine.checkpoint_fingerprint(ckpt) == config.fingerprint()
        n_dev = sharding.mesh.size
        padded = engine.padded_trials(config.n_trials, n_dev, config.trials_per_block)
        layout = f"{n_dev} device(s) x {padded // n_dev // config.trials_per_block} block(s) of {config.trials_per_block} trials"
        if padded > config.n_trials:
            layout += f", {padded - config.n_trials} of them padding"
        print(f"aspjax-sweep: {config.n_trials} trials ({len(config.start_poses)} start poses x {len(config.rates)} rates x {config.seeds} seeds), "
              f"{config.duration:g} s each, on {layout}, in {out}{' (resuming)' if resume else ''}", file=sys.stderr)
    try:
        res = engine.run(config, out, quiet=quiet, devices=args.devices)
    except ParamsFileError as err:
        print(f"aspjax-sweep: error: {err}", file=sys.stderr)
        return 2
    except ValueError as err:  # e.g. a checkpoint of another process layout
        print(f"aspjax-sweep: error: {err}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"\naspjax-sweep: interrupted; run the same command again to resume from the last checkpoint in {out}", file=sys.stderr)
        return 130
    if lead:
        written = report.write_outputs(out, res)
    if jax.process_count() > 1:
        # every process leaves together once the outputs are written, then shuts the
        # distributed runtime down itself rather than at interpreter exit
        engine.sync_processes(sharding)
        jax.distributed.shutdown()
    if not lead:
        return 3 if res.failed.any() else 0
    t = res.timing
    wall = time.perf_counter() - t_start
    if t["steps_this_run"] == 0:
        print(f"all chunks were already done in {out}: outputs rewritten from its checkpoint (use --fresh to rerun)")
    print(f"wrote {out}/: {' '.join(p.name for p in written)}")
    print(f"done: {len(res.ids)} trials x {config.duration:g} s in {wall:.1f} s wall (compile {t['compile_s']:.1f} s, simulate {t['compute_s']:.1f} s at "
          f"{t['env_steps_per_s']:,.0f} env-steps/s), peak memory {_peak_memory_gib():.2f} GiB")
    if res.failed.any():
        print(f"aspjax-sweep: {int(res.failed.sum())} of {len(res.ids)} trials turned non-finite and are marked failed in trials.csv", file=sys.stderr)
        return 3
    return 0


if __name__ == "__main__":
    sys.exit(main())
