"""One generation of ``aspjax-tune`` beside the paper sweep, in the same process, alternately.

    python benchmarks/tune_generation.py [--config configs/tune_sensitivity.yaml] [--rounds 3]
        [--sweep configs/paper.yaml] [--cpu-devices 2]

A generation is the search's whole population (32 candidates x 4 geometries x 3 starts x 1
seed = 384 trials of 60 s in the default config) in one batched rollout; the sweep is the
paper's 450 trials, cut to the generation's trial length so that both simulate the same
seconds per trial. Compile time is reported apart (first call of each); every round then
times one generation (a fresh population of the strategy) and one sweep. Prints each
round's seconds and env-steps/s, their medians, and the ratio of env-steps/s (tune / sweep):
the machine is shared and noisy, so read the ratio.
"""

from __future__ import annotations

import argparse
import statistics
import time

from aspjax.commands.common import usable_cores


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--config", default="configs/tune_sensitivity.yaml")
    parser.add_argument("--sweep", default="configs/paper.yaml")
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--cpu-devices", type=int, default=usable_cores())
    args = parser.parse_args()

    import jax

    jax.config.update("jax_num_cpu_devices", args.cpu_devices)
    import numpy as np

    from aspjax import compile_cache, numerics
    from aspjax.sweep import driver
    from aspjax.sweep.config import load_config
    from aspjax.tune.config import load_tune_config
    from aspjax.tune.search import Evaluator, strategy

    numerics.configure_process()
    compile_cache.enable(compile_cache.default_cache_dir())
    tune = load_tune_config(args.config)
    sweep = load_config(args.sweep, {"duration": tune.training.duration})
    es, params, mean = strategy(tune)
    state = es.init(jax.random.key(0), mean, params)

    evaluator = Evaluator(tune)
    t0 = time.perf_counter()
    population, state = es.ask(jax.random.key(1), state, params)
    first = evaluator.evaluate(np.asarray(population), 0)
    print(f"tune: first generation {time.perf_counter() - t0:.1f} s (trace {evaluator.trace_s:.1f} s, compile {evaluator.compile_s:.1f} s, "
          f"rollout {first.seconds:.1f} s)")
    res = driver.run(sweep)
    print(f"sweep: first run trace {res.timing.trace_s:.1f} s, compile {res.timing.compile_s:.1f} s, simulate {res.timing.compute_s:.1f} s")

    gen_s, gen_rate, sweep_s, sweep_rate = [], [], [], []
    for r in range(args.rounds):
        population, state = es.ask(jax.random.key(2 + r), state, params)
        t0 = time.perf_counter()
        result = evaluator.evaluate(np.asarray(population), 1 + r)
        wall = time.perf_counter() - t0  # the whole generation on the host: matrices, rollout, fitness
        gen_s.append(wall)
        gen_rate.append(result.env_steps / result.seconds)
        res = driver.run(sweep)
        sweep_s.append(res.timing.compute_s)
        sweep_rate.append(res.timing.env_steps_per_s)
        print(f"round {r + 1}: generation {wall:.2f} s ({result.seconds:.2f} s rollout, {gen_rate[-1]:,.0f} env-steps/s, "
              f"{len(population)} x {evaluator.per_candidate} trials x {tune.training.duration:g} s); "
              f"paper sweep {sweep_s[-1]:.2f} s ({sweep_rate[-1]:,.0f} env-steps/s, {len(res.ids)} trials x {sweep.duration:g} s)")
    med = statistics.median
    print(f"median: generation {med(gen_s):.2f} s at {med(gen_rate):,.0f} env-steps/s; paper sweep {med(sweep_rate):,.0f} env-steps/s; "
          f"env-steps/s ratio tune / sweep = {med(gen_rate) / med(sweep_rate):.2f}")


if __name__ == "__main__":
    main()
