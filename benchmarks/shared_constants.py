"""The engine's chunk, which holds a program's shared world and network as constants,
side by side with the same chunk reading them as per-trial data; and whether the two
round alike.

    python benchmarks/shared_constants.py [--config configs/paper.yaml] [--rounds 2]
        [--bits-config configs/smoke.yaml] [--bits-duration 24] [--isa AVX2]

Every trial carries its :class:`aspjax.trial.TrialParams` (walls, noise levels, the MJX
model's wall fields, the network, w', w'', the sensitivity S), so that one compiled
program serves trials of any world and network. Where a program's variants all have the
same params (a sweep of one variant, the paper's), its chunk holds them as constants
(:func:`aspjax.sweep.program.shared_params`) and XLA folds what depends on them alone.
The ``params as data`` engine is the same chunk with the params as data, as a study of
several worlds runs them.

Each round runs ``--config`` through ``aspjax.sweep.run`` once per engine in this process,
traced and compiled afresh (no persistent cache), and prints compile and simulate seconds
and their ratio. Then the bits: ``--bits-config`` (default the tests' short shape,
configs/smoke.yaml with one seed, ``--bits-duration`` s) and ``--config`` run once per
engine, and the trials.csv cells and trace values that differ are counted. They must not:
a trial's bits may not depend on whether it shares its program with other worlds.

``--isa`` compiles for another instruction-set cap than portable math's (XLA's
``--xla_cpu_max_isa``; oneDNN keeps portable math's cap). Capped at AVX2, whose FMA lets
LLVM contract ``a * b + c`` into one rounding where a folded constant makes a new pattern
(``1 * x + y`` becomes ``x + y``), the two engines round differently; capped at AVX, the
portable math's cap, they do not (docs/metrics.md, Speed).
"""

from __future__ import annotations

import argparse
import os
import pathlib
import statistics
import sys
import tempfile

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1]))

ROOT = pathlib.Path(__file__).resolve().parents[1]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--config", default="configs/paper.yaml")
    parser.add_argument("--rounds", type=int, default=2)
    parser.add_argument("--bits-config", default="configs/smoke.yaml")
    parser.add_argument("--bits-duration", type=float, default=24.0)
    parser.add_argument("--isa", help="XLA's instruction-set cap instead of portable math's, e.g. AVX2")
    args = parser.parse_args()
    from aspjax import processor

    if args.isa:  # before JAX starts: XLA reads the cap once
        os.environ["ASPJAX_NATIVE_MATH"] = "1"  # so that importing aspjax.sim leaves this cap alone
        processor.configure_process(native=True)
        os.environ["XLA_FLAGS"] = f"{os.environ.get('XLA_FLAGS', '')} --xla_cpu_max_isa={args.isa}".strip()
        os.environ["ONEDNN_MAX_CPU_ISA"] = processor.ONEDNN_ISA
    else:
        processor.configure_process(native=False)

    import jax
    import numpy as np

    from aspjax.commands.common import usable_cores
    from aspjax.reports.tables import write_trials_csv
    from aspjax.sweep import driver, load_config, program, run

    jax.config.update("jax_num_cpu_devices", usable_cores())
    engines = {"engine": program.program_functions,
               "params as data": lambda trial, config, sharding, params=None: program.program_functions(trial, config, sharding)}

    def run_with(config, name: str):
        driver.program_functions = engines[name]
        jax.clear_caches()
        try:
            return run(config)
        finally:
            driver.program_functions = program.program_functions

    def outputs(res) -> tuple[list[str], dict]:
        with tempfile.TemporaryDirectory() as tmp:
            write_trials_csv(pathlib.Path(tmp) / "trials.csv", res)
            rows = (pathlib.Path(tmp) / "trials.csv").read_text().splitlines()[1:]
        return rows, {name: np.asarray(res.traces[name]) for name in res.traces}

    def differing(a, b) -> str:
        (rows_a, traces_a), (rows_b, traces_b) = a, b
        cells = sum(x != y for r, s in zip(rows_a, rows_b) for x, y in zip(r.split(","), s.split(",")))
        values = sum(int((traces_a[k] != traces_b[k]).sum()) for k in traces_a)
        total = sum(traces_a[k].size for k in traces_a)
        return f"{cells} trials.csv cells of {len(rows_a)} rows and {values:,} of {total:,} trace values differ"

    config = load_config(ROOT / args.config)
    cap = args.isa or f"{processor.PORTABLE_ISA} (portable math)"
    print(f"{args.config}, {config.n_trials} trials x {config.duration:g} s in blocks of {config.trials_per_block}, "
          f"{jax.device_count()} CPU devices, XLA capped at {cap}, on {processor.processor()} (model {processor.model_number()})")
    seen: dict[str, list[dict]] = {name: [] for name in engines}
    kept = {}
    for r in range(args.rounds):
        for name in engines:
            res = run_with(config, name)
            seen[name].append(res.timing)
            kept[name] = outputs(res)
            t = res.timing
            print(f"  round {r + 1} {name:>14}: trace {t['trace_s']:.1f} s, compile {t['compile_s']:.1f} s, "
                  f"simulate {t['compute_s']:.1f} s at {t['env_steps_per_s']:,.0f} env-steps/s")
    median = lambda name, field: statistics.median(t[field] for t in seen[name])
    print(f"median simulate: engine {median('engine', 'compute_s'):.2f} s, params as data {median('params as data', 'compute_s'):.2f} s "
          f"(data / engine = {median('params as data', 'compute_s') / median('engine', 'compute_s'):.2f}x); "
          f"compile {median('engine', 'compile_s'):.1f} against {median('params as data', 'compile_s'):.1f} s")
    print(f"  bits, {args.config}: {differing(kept['engine'], kept['params as data'])}")
    small = load_config(ROOT / args.bits_config, {"seeds": 1, "duration": args.bits_duration})
    small_kept = {name: outputs(run_with(small, name)) for name in engines}
    print(f"  bits, {args.bits_config} ({small.n_trials} trials x {small.duration:g} s): "
          f"{differing(small_kept['engine'], small_kept['params as data'])}")


if __name__ == "__main__":
    main()
