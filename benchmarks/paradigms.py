"""The conditioning phenomena battery's cost, stage by stage (docs/paradigms.md).

    python benchmarks/paradigms.py [--config configs/paradigms.yaml] [--runs 3]

Prints the time to build the schedules and train the networks, to trace and lower, to
compile (apart), each of ``--runs`` runs of the compiled program, the report's bootstrap,
each sensitivity run of the config (a battery of its own), and the whole against the
issue's target of 2 minutes. The persistent
compilation cache is off, so the compile time is a fresh compile's.
"""

from __future__ import annotations

import argparse
import os
import pathlib
import sys
import time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1]))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--config", default="configs/paradigms.yaml")
    parser.add_argument("--runs", type=int, default=3)
    args = parser.parse_args()

    import jax
    import numpy as np

    from aspjax.paradigms.battery import BatteryRows, battery_inputs, battery_program, load_battery_config
    from aspjax.processor import processor
    from aspjax.reports.paradigms import effect_rows

    config = load_battery_config(args.config)
    t0 = time.perf_counter()
    columns, inputs = battery_inputs(config)
    jax.block_until_ready(inputs)
    t_inputs = time.perf_counter() - t0
    t0 = time.perf_counter()
    lowered = battery_program(config).lower(*inputs)
    t_lower = time.perf_counter() - t0
    t0 = time.perf_counter()
    compiled = lowered.compile()
    t_compile = time.perf_counter() - t0
    runs = []
    for _ in range(args.runs):
        t0 = time.perf_counter()
        curves = jax.block_until_ready(compiled(*inputs))
        runs.append(time.perf_counter() - t0)
    steps = columns.pop("steps")
    rows = BatteryRows(columns=columns, curves=np.concatenate([np.asarray(c) for c in curves]), steps=steps)
    t0 = time.perf_counter()
    effects = effect_rows(rows.results(), config.base_seed, config.margin)
    t_report = time.perf_counter() - t0
    n_steps = int(steps.sum())
    from aspjax.paradigms.battery import change_label, run_battery, varied

    sensitivity = []
    for changes in config.sensitivity or []:
        t0 = time.perf_counter()
        run = varied(config, changes)
        effect_rows(run_battery(run).results(), run.base_seed, run.margin)
        sensitivity.append((change_label(changes), time.perf_counter() - t0))
    total = t_inputs + t_lower + t_compile + min(runs) + t_report + sum(t for _, t in sensitivity)
    print(f"{processor()}; {len(steps)} rows, {n_steps:,} rule steps, {len(effects)} effects")
    print(f"  schedules and {config.networks} networks trained: {t_inputs:6.2f} s")
    print(f"  trace and lower:                  {t_lower:6.2f} s")
    print(f"  compile (apart):                  {t_compile:6.2f} s")
    print(f"  run, {args.runs} times:                   " + ", ".join(f"{r:.2f}" for r in runs) + f" s ({n_steps / min(runs):,.0f} rule steps/s)")
    print(f"  report's bootstrap:               {t_report:6.2f} s")
    for label, t in sensitivity:
        print(f"  sensitivity run {label + ':':18s} {t:6.2f} s (its training, compile, run and bootstrap)")
    print(f"  the whole battery:                {total:6.2f} s (target: at most 120 s)")


if __name__ == "__main__":
    os.environ.setdefault("JAX_ENABLE_COMPILATION_CACHE", "false")  # before JAX starts: a fresh compile
    main()
