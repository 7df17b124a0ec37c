"""``aspjax-tune CONFIG``: evolve the sensitivity matrix S (Eq. 5) on training arenas, then
test it against Table 1, the uniform matrix and AR 0 on held-out arenas (docs/tune.md).

    aspjax-tune configs/tune_sensitivity.yaml [--generations N] [--out DIR] [--fresh] [--quiet]
        [--skip-heldout] [--devices N] [--cpu-devices N] [--compile-cache DIR | --no-compile-cache]

Writes to ``--out`` (default sweeps/<config name>/): resolved.yaml, learned.csv,
fitness.csv, fitness.png, matrices.png, heldout.csv, heldout.md and heldout/ (the
held-out study: trials.csv, claims.md, ...). A checkpoint after every generation, and the
held-out study's own: rerun the same command to resume, bitwise.

Exit codes: 0 done; 2 bad input (config, a folder holding another config's tune, a folder
in use); 130 interrupted (rerun to resume).
"""

from __future__ import annotations

import csv
import pathlib
import sys
import time

from aspjax.commands.common import (RUN_FILE, CliParser, OutputTaken, ProgressBar, add_compile_arguments, claim_output, command_error,
                                    from_compile_arguments, held_identity, usable_cores, write_run_file)

#: Fresh training seed sets the final matrices are compared on (fitness.png, heldout.md).
CHECK_GENERATIONS = 4


def _error(message) -> int:
    return command_error("aspjax-tune", message)


def _say(quiet: bool, message: str) -> None:
    if not quiet:
        print(message, file=sys.stderr, flush=True)


def _parser() -> CliParser:
    parser = CliParser(prog="aspjax-tune", description="Evolve the sensitivity matrix of Eq. 5 and test it on held-out arenas.")
    parser.add_argument("config", help="tune YAML, e.g. configs/tune_sensitivity.yaml")
    parser.add_argument("--generations", type=int, help="generations of the search (config key search.generations)")
    parser.add_argument("--out", help="output folder (default sweeps/<config name>/)")
    parser.add_argument("--fresh", action="store_true", help="discard a checkpoint or results of another config in --out")
    parser.add_argument("--quiet", action="store_true", help="no progress lines")
    parser.add_argument("--skip-heldout", action="store_true", help="search only: no held-out test")
    parser.add_argument("--devices", type=int, help="shard the trials over this many local devices (default: all)")
    parser.add_argument("--cpu-devices", type=int, help="expose this many CPU devices (default: one per core)")
    add_compile_arguments(parser)
    return parser


def _fingerprint_of(resolved: pathlib.Path) -> str:
    from aspjax.tune.config import load_tune_config

    return load_tune_config(resolved).fingerprint()


def main(argv: list[str] | None = None) -> int:
    """The command (the module's doc): its exit code."""
    args = _parser().parse_args(argv)
    t_start = time.perf_counter()
    import importlib.util

    if importlib.util.find_spec("evosax") is None:  # an extra: the main install leaves flax & co. out
        return _error('aspjax-tune needs evosax and flax, the "tune" extra: pip install -e ".[tune]"')

    from aspjax.decoding import ConfigError
    from aspjax.tune.config import load_tune_config

    try:
        tune = load_tune_config(args.config, {"search.generations": args.generations})
    except ConfigError as err:
        return _error(err)
    if args.cpu_devices is not None and not 1 <= args.cpu_devices <= 256:
        return _error(f"--cpu-devices must be in 1..256, got {args.cpu_devices}")
    import jax

    try:
        jax.config.update("jax_num_cpu_devices", args.cpu_devices or usable_cores())
    except RuntimeError:
        pass  # JAX already runs in this process (main() from Python): keep its devices
    from_compile_arguments(args)
    out = pathlib.Path(args.out) if args.out else pathlib.Path("sweeps") / tune.name
    from aspjax.sweep import processes
    from aspjax.sweep.lock import FolderBusy

    try:
        processes.trial_sharding(args.devices)
    except ValueError as err:  # --devices out of range
        return _error(err)
    try:
        with claim_output(out, ".aspjax-tune.lock", held_identity(out / "resolved.yaml", _fingerprint_of), tune.fingerprint(), args.fresh):
            return _run_in(out, tune, args, t_start)
    except (OutputTaken, FolderBusy) as err:
        return _error(err)
    except KeyboardInterrupt:
        print(f"\naspjax-tune: interrupted; run the same command again to resume from the checkpoints in {out}", file=sys.stderr)
        return 130


def _run_in(out: pathlib.Path, tune, args, t_start: float) -> int:
    import numpy as np
    import yaml

    from aspjax import numerics
    from aspjax.tune import heldout, search

    if args.fresh:
        for path in (out / search.CHECKPOINT, out / "heldout" / "checkpoint.npz"):
            path.unlink(missing_ok=True)
    out.mkdir(parents=True, exist_ok=True)
    (out / "resolved.yaml").write_text(f"# {numerics.math_line()}\n" + yaml.safe_dump(tune.to_mapping(), sort_keys=False))
    s = tune.search
    evaluator = search.Evaluator(tune, args.devices)
    _say(args.quiet, f"aspjax-tune: {s.strategy} over {tune.n_genes} genes, population {s.population}, {s.generations} generations; "
                     f"each generation {s.population * evaluator.per_candidate} trials x {tune.training.duration:g} s in one batched rollout; in {out}")

    def on_generation(row):
        _say(args.quiet, f"generation {row['generation'] + 1}/{s.generations}: best {row['best']:.3f}, mean {row['mean']:.3f}, "
                         f"step size {row['step_size']:.3f} | {row['seconds']:.1f} s, {row['env_steps_per_s']:,.0f} env-steps/s")

    try:
        result = search.run_search(tune, out, on_generation=on_generation, evaluator=evaluator)
    except ValueError as err:  # a checkpoint of a longer search
        return _error(err)
    learned, learned_rate = search.learned_matrix(tune, result.mean)
    base = tune.sweep()
    q = base.stimulus.n_inputs
    _write_learned(out / "learned.csv", learned, learned_rate if s.search_rate else None)
    _write_fitness(out / "fitness.csv", result.history)

    # the final matrices on fresh training seeds (never searched on): in-sample against Table 1
    rate_gene = [np.log10(tune.training.rate)] if s.search_rate else []
    named = {"learned": np.asarray(result.mean), "table1": np.concatenate([base.stimulus.named_matrix("table1").ravel(), rate_gene]),
             "uniform": np.concatenate([base.stimulus.named_matrix("uniform").ravel(), rate_gene])}
    genes = np.stack([named[k] for k in heldout.MATRICES] * -(-s.population // 3))[: s.population].astype(np.float32)
    checks = [evaluator.evaluate(genes, s.generations + k).fitness[:3] for k in range(CHECK_GENERATIONS)]
    per_candidate = evaluator.per_candidate * CHECK_GENERATIONS
    training = [{"matrix": m, "fitness": float(np.mean([c[i] for c in checks])), "trials": per_candidate} for i, m in enumerate(heldout.MATRICES)]
    heldout.plot_fitness(out / "fitness.png", result.history, training)
    heldout.plot_matrices(out / "matrices.png", learned, base.stimulus.named_matrix("table1"))
    written = ["resolved.yaml", "learned.csv", "fitness.csv", "fitness.png", "matrices.png"]
    if not args.skip_heldout:
        written += _heldout(out, tune, learned, learned_rate, training, args)
    wall = time.perf_counter() - t_start
    per = f"{np.median(result.seconds):.1f} s per generation (median of {len(result.seconds)}, {np.median(result.env_steps_per_s):,.0f} env-steps/s)" if result.seconds else "all generations were in the checkpoint"
    done = f"done in {wall:.1f} s wall: {per}; search trace {result.trace_s:.1f} s, compile {result.compile_s:.1f} s"
    write_run_file(out, numerics.provenance(), done)
    print(f"wrote {out}/: {' '.join(written)} {RUN_FILE}")
    print(f"learned matrix ({q} x 5) in learned.csv; training fitness on fresh seeds: "
          + ", ".join(f"{t['matrix']} {t['fitness']:.3f}" for t in training))
    print(done)
    return 0


def _heldout(out: pathlib.Path, tune, learned, learned_rate, training, args) -> list[str]:
    import yaml

    from aspjax import numerics
    from aspjax.reports import report
    from aspjax.sweep import driver
    from aspjax.sweep.config import dump_config, from_dict
    from aspjax.tune import heldout

    folder = out / "heldout"
    folder.mkdir(parents=True, exist_ok=True)
    raw = heldout.heldout_raw(tune, learned)
    (folder / "config.yaml").write_text("# the held-out study of aspjax-tune (aspjax-sweep reruns it)\n" + yaml.safe_dump(raw, sort_keys=False))
    config = from_dict(raw, str(folder / "config.yaml"))
    (folder / "resolved.yaml").write_text(f"# {numerics.math_line()}\n" + dump_config(config))
    n = config.n_trials * len(tune.heldout.geometries) * len(heldout.MATRICES)
    _say(args.quiet, f"aspjax-tune: held-out test: {n:,} trials ({len(heldout.MATRICES)} matrices x {len(tune.heldout.geometries)} geometries x "
                     f"{len(config.pose_numbers)} starts x {len(config.rates)} rates x {config.seeds} seeds), {config.duration:g} s each, in {folder}")
    bar = ProgressBar(config.control_dt, args.quiet)
    try:
        res = driver.run(config, folder, on_progress=bar.update, devices=args.devices)
    finally:
        bar.close()
    report.write_outputs(folder, res)
    rate = heldout.report_rate(tune, learned_rate)
    # the metrics as trials.csv holds them, as aspjax-report reads them back: the run and a rewrite give the same bytes
    rows = heldout.heldout_rows(tune, report.as_written(res), folder / "claims.csv", rate)
    heldout.write_heldout_csv(out / "heldout.csv", rows)
    (out / "heldout.md").write_text("\n".join(heldout.heldout_lines(tune, rows, rate, training)) + "\n")
    t = res.timing
    _say(args.quiet, f"aspjax-tune: held-out test done: simulate {t.compute_s:.1f} s at {t.env_steps_per_s:,.0f} env-steps/s, "
                     f"compile {t.compile_s:.1f} s")
    return ["heldout.csv", "heldout.md", "heldout/"]


def _write_learned(path: pathlib.Path, matrix, rate: float | None) -> None:
    """learned.csv: one row per conditioned input (c1..c16, then D1.. the distractors), columns u1..u5."""
    from aspjax.train.network import N_SONAR, N_TOUCH

    with open(path, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(["input"] + [f"u{k + 1}" for k in range(N_TOUCH)])
        for j, row in enumerate(matrix):
            w.writerow([f"c{j + 1}" if j < N_SONAR else f"D{j - N_SONAR + 1}"] + [f"{v:.6f}" for v in row])
        if rate is not None:
            w.writerow(["rate", f"{rate:.6g}"] + [""] * (N_TOUCH - 1))


def _write_fitness(path: pathlib.Path, history: dict) -> None:
    from aspjax.tune.search import HISTORY

    with open(path, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(HISTORY)
        for i in range(len(history["generation"])):
            w.writerow([int(history[k][i]) if k == "generation" else f"{history[k][i]:.9g}" for k in HISTORY])


if __name__ == "__main__":
    sys.exit(main())
