"""``aspjax-tune CONFIG``: evolve the sensitivity matrix S (Eq. 5) on training arenas, then
test it against Table 1, the uniform matrix and AR 0 on held-out arenas (docs/tune.md).

    aspjax-tune configs/tune_sensitivity.yaml [--generations N] [--out DIR] [--fresh] [--quiet]
        [--skip-heldout] [--devices N] [--cpu-devices N] [--compile-cache DIR | --no-compile-cache]

Writes to ``--out`` (default sweeps/<config name>/): resolved.yaml, learned.csv (every
search's matrix), fitness.csv (every search's history), training.csv (the final matrices
on fresh training draws), stability.csv (the fitness's rank stability), fitness.png,
matrices.png, searches.csv and heldout.md (the verdicts over searches) and heldout/ (the
held-out study: config.yaml, trials.csv, distractors.csv). A checkpoint after every generation, and the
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

#: Fresh training draws the final matrices are compared on (training.csv, fitness.png, heldout.md).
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
    from aspjax.tune import heldout, search, summary

    if args.fresh:
        for path in (out / search.CHECKPOINT, out / "heldout" / "checkpoint.npz"):
            path.unlink(missing_ok=True)
    out.mkdir(parents=True, exist_ok=True)
    (out / "resolved.yaml").write_text(f"# {numerics.math_line()}\n" + yaml.safe_dump(tune.to_mapping(), sort_keys=False))
    s = tune.search
    evaluator = search.Evaluator(tune, args.devices)
    batch = s.searches * s.population * evaluator.per_candidate
    _say(args.quiet, f"aspjax-tune: {s.searches} searches side by side, {s.strategy} over {tune.n_genes} genes, population {s.population}, "
                     f"{s.generations} generations; each generation {batch} trials x {tune.training.duration:g} s in one batched rollout; in {out}")

    def on_generation(row):
        _say(args.quiet, f"generation {row['generation'] + 1}/{s.generations}: best {row['best']:.3f}, median search's best "
                         f"{row['median_best']:.3f}, mean {row['mean']:.3f} | {row['seconds']:.1f} s, {row['env_steps_per_s']:,.0f} env-steps/s")

    try:
        result = search.run_search(tune, out, on_generation=on_generation, evaluator=evaluator)
    except ValueError as err:  # a checkpoint of a longer search
        return _error(err)
    learned, learned_rates = search.learned_matrices(tune, result.means)
    base = tune.sweep()
    _write_learned(out / "learned.csv", result.indices, learned, learned_rates if s.search_rate else None)
    _write_fitness(out / "fitness.csv", result.histories)
    training = _training_check(tune, evaluator, result)
    stability = _stability(tune, evaluator, result)
    summary.write_rows(out / "training.csv", training)
    summary.write_rows(out / "stability.csv", stability)
    heldout.plot_fitness(out / "fitness.png", result.histories, training)
    heldout.plot_matrices(out / "matrices.png", learned, base.stimulus.named_matrix("table1"))
    written = ["resolved.yaml", "learned.csv", "fitness.csv", "training.csv", "stability.csv", "fitness.png", "matrices.png"]
    if not args.skip_heldout:
        written += _heldout(out, tune, result.indices, learned, learned_rates, training, stability, args)
    wall = time.perf_counter() - t_start
    per = f"{np.median(result.seconds):.1f} s per generation (median of {len(result.seconds)}, {np.median(result.env_steps_per_s):,.0f} env-steps/s)" if result.seconds else "all generations were in the checkpoint"
    done = f"done in {wall:.1f} s wall: {per}; search trace {result.trace_s:.1f} s, compile {result.compile_s:.1f} s"
    write_run_file(out, numerics.provenance(), done)
    print(f"wrote {out}/: {' '.join(written)} {RUN_FILE}")
    print(f"{len(result.indices)} learned matrices in learned.csv; training fitness on fresh draws: "
          + ", ".join(f"{t['matrix']} {t['fitness']:.3f}" for t in training if not t["matrix"].startswith("learned"))
          + f", learned (median search) {np.median([t['fitness'] for t in training if t['matrix'].startswith('learned')]):.3f}")
    print(done)
    return 0


def _batches(evaluator, genes, draws, batch: int):
    """``genes`` on ``draws`` in batches of ``batch`` candidates (the generations' size: no new compilation), padded."""
    import numpy as np

    fitness, per_metre = [], []
    from aspjax.tune.fitness import per_metre_fitness

    for lo in range(0, len(genes), batch):
        g, d = genes[lo:lo + batch], list(draws[lo:lo + batch])
        n = len(g)
        g = np.concatenate([g, np.repeat(g[:1], batch - n, axis=0)])
        r = evaluator.evaluate(g, d + [d[0]] * (batch - n))
        fitness.append(r.fitness[:n])
        per_metre.append(per_metre_fitness(r.columns, r.candidate, batch)[:n])
    return np.concatenate(fitness), np.concatenate(per_metre)


def _training_check(tune, evaluator, result) -> list[dict]:
    """The final matrices (each search's learned one, Table 1, uniform) on CHECK_GENERATIONS fresh
    training draws (never searched on), the same draws for every matrix."""
    import numpy as np

    from aspjax.tune import search

    base, s = tune.sweep(), tune.search
    rate_gene = [np.log10(tune.training.rate)] if s.search_rate else []
    names = [f"learned{k}" for k in result.indices] + ["table1", "uniform"]
    genes = np.concatenate([result.means, np.stack([np.concatenate([base.stimulus.named_matrix(m).ravel(), rate_gene]) for m in ("table1", "uniform")])])
    genes = np.asarray(genes, np.float32)
    draws = [(search.CHECK_STREAM, d) for d in range(CHECK_GENERATIONS) for _ in names]
    fitness, _ = _batches(evaluator, np.tile(genes, (CHECK_GENERATIONS, 1)), draws, s.searches * s.population)
    fitness = fitness.reshape(CHECK_GENERATIONS, len(names)).mean(axis=0)
    return [{"matrix": m, "fitness": float(f), "trials": evaluator.per_candidate * CHECK_GENERATIONS} for m, f in zip(names, fitness)]


def _stability(tune, evaluator, result) -> list[dict]:
    """Each search's last population (asked once more from its final state) scored on two
    independent training draws: the rank correlation of the two, with the tune's fitness and
    with the per-metre sums."""
    import jax
    import numpy as np

    from aspjax.tune import population, search

    es, params, _ = search.strategy(tune)
    s = tune.search
    genes = [np.asarray(es.ask(jax.random.fold_in(search.search_key(tune, k), 0x57AB), state, params)[0])
             for k, state in zip(result.indices, result.states)]
    genes = np.concatenate(genes)
    scored = [_batches(evaluator, genes, [(search.STABILITY_STREAM, d)] * len(genes), s.searches * s.population) for d in (0, 1)]
    out = []
    for j, k in enumerate(result.indices):
        part = slice(j * s.population, (j + 1) * s.population)
        out.append({"search": k, "rank_correlation": population.rank_stability(scored[0][0][part], scored[1][0][part]),
                    "rank_correlation_per_metre": population.rank_stability(scored[0][1][part], scored[1][1][part]),
                    "trials": evaluator.per_candidate})
    return out


def _heldout(out: pathlib.Path, tune, searches, learned, learned_rates, training, stability, args) -> list[str]:
    import yaml

    from aspjax import numerics
    from aspjax.reports import report, tables
    from aspjax.sweep import driver
    from aspjax.sweep.config import dump_config, from_dict, variant_configs
    from aspjax.tune import heldout

    folder = out / "heldout"
    folder.mkdir(parents=True, exist_ok=True)
    raw = heldout.heldout_raw(tune, searches, learned)
    (folder / "config.yaml").write_text("# the held-out study of aspjax-tune (aspjax-sweep reruns it)\n" + yaml.safe_dump(raw, sort_keys=False))
    config = from_dict(raw, str(folder / "config.yaml"))
    (folder / "resolved.yaml").write_text(f"# {numerics.math_line()}\n" + dump_config(config))
    n = sum(c.n_trials for _, c in variant_configs(config))
    _say(args.quiet, f"aspjax-tune: held-out test: {n:,} trials ({len(heldout.matrix_names(searches))} matrices x {len(tune.heldout.geometries)} "
                     f"geometries x {config.n_networks} networks x {len(config.pose_numbers)} starts x {config.seeds} seed(s), and AR 0), "
                     f"{config.duration:g} s each, in {folder}")
    bar = ProgressBar(config.control_dt, args.quiet)
    try:
        res = driver.run(config, folder, on_progress=bar.update, devices=args.devices)
    finally:
        bar.close()
    tables.write_trials_csv(folder / "trials.csv", res)
    measures = heldout.distractor_measures(res)
    if measures:
        heldout.write_distractors_csv(folder / "distractors.csv", res, measures)
    write_summary(out, tune, report.as_written(res), heldout.read_distractors_csv(folder / "distractors.csv"), searches,
                  heldout.report_rate(tune, learned_rates), training, stability)
    t = res.timing
    _say(args.quiet, f"aspjax-tune: held-out test done: simulate {t.compute_s:.1f} s at {t.env_steps_per_s:,.0f} env-steps/s, "
                     f"compile {t.compile_s:.1f} s")
    return ["searches.csv", "heldout.md", "heldout/"]


def write_summary(out: pathlib.Path, tune, res, distractors, searches, rate, training, stability) -> list[pathlib.Path]:
    """searches.csv and heldout.md from the held-out results (as trials.csv holds them)."""
    from aspjax.tune import summary

    verdicts = summary.contrasts(tune, res, distractors, searches, rate)
    table = summary.described(tune, res, distractors, searches, rate)
    networks = res.config.n_networks
    starts = len(res.config.pose_numbers) * len(tune.heldout.geometries)
    summary.write_searches_csv(out / "searches.csv", searches, verdicts, training, stability)
    lines = summary.heldout_lines(tune, searches, verdicts, table, rate, training, stability, networks, starts)
    (out / "heldout.md").write_text("\n".join(lines) + "\n")
    return [out / "searches.csv", out / "heldout.md"]


def _write_learned(path: pathlib.Path, searches, matrices, rates) -> None:
    """learned.csv: per search one row per conditioned input (c1..c16, then D1.. the
    distractors), columns u1..u5; with a searched rate, a row ``rate`` per search."""
    from aspjax.train.network import N_SONAR, N_TOUCH

    with open(path, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(["search", "input"] + [f"u{k + 1}" for k in range(N_TOUCH)])
        for i, (k, matrix) in enumerate(zip(searches, matrices)):
            for j, row in enumerate(matrix):
                w.writerow([k, f"c{j + 1}" if j < N_SONAR else f"D{j - N_SONAR + 1}"] + [f"{v:.6f}" for v in row])
            if rates is not None:
                w.writerow([k, "rate", f"{rates[i]:.6g}"] + [""] * (N_TOUCH - 1))


def read_learned(path: pathlib.Path):
    """learned.csv back: (search indices, (K, q, 5) matrices, (K,) rates or None)."""
    import numpy as np

    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    searches = tuple(dict.fromkeys(int(r["search"]) for r in rows))
    cols = [k for k in rows[0] if k.startswith("u")]
    matrices = np.array([[[float(r[c]) for c in cols] for r in rows if int(r["search"]) == k and r["input"] != "rate"] for k in searches])
    rates = [float(r["u1"]) for r in rows if r["input"] == "rate"]
    return searches, matrices, (np.array(rates) if rates else None)


def _write_fitness(path: pathlib.Path, histories: list) -> None:
    from aspjax.tune.search import HISTORY

    with open(path, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(HISTORY)
        for history in histories:
            for i in range(len(history["generation"])):
                w.writerow([int(history[k][i]) if k in ("search", "generation") else f"{history[k][i]:.9g}" for k in HISTORY])


if __name__ == "__main__":
    sys.exit(main())
