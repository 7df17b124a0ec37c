"""The pilot that sized the tune's training trials: how stably two independent training
draws rank one population, for the tune's fitness (mean log cost) and the per-metre sums.

    python benchmarks/tune_rank_stability.py --starts 3 --population 32
    python benchmarks/tune_rank_stability.py --starts 6 --population 16

Two populations of configs/tune_sensitivity.yaml's genes: one from the initial
distribution (mean 0.5, step 0.2), one around its first candidate with step 0.05 (a late
search's spread). Each is scored on two independent training draws (new starts and
seeds; aspjax.tune.search.STABILITY_STREAM) and Spearman's rank correlation of the two
scorings printed. The committed tune measures the same on its searches' last populations
(stability.csv).
"""

import argparse
import dataclasses
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1]))


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--starts", type=int, default=6, help="training starts per geometry")
    parser.add_argument("--population", type=int, default=16)
    args = parser.parse_args()
    import jax
    import jax.numpy as jnp
    import numpy as np

    jax.config.update("jax_num_cpu_devices", 2)
    from aspjax.tune import search
    from aspjax.tune.config import load_tune_config
    from aspjax.tune.fitness import per_metre_fitness
    from aspjax.tune.population import rank_stability

    root = pathlib.Path(__file__).resolve().parents[1]
    tune = load_tune_config(root / "configs" / "tune_sensitivity.yaml")
    tune = dataclasses.replace(tune, training=dataclasses.replace(tune.training, starts=args.starts),
                               search=dataclasses.replace(tune.search, population=args.population))
    evaluator = search.Evaluator(tune)
    es, params, mean = search.strategy(tune)
    initial = np.asarray(es.ask(jax.random.key(2), es.init(jax.random.key(1), mean, params), params)[0])
    narrow = params.replace(std_init=jnp.float32(0.05))
    late = np.asarray(es.ask(jax.random.key(3), es.init(jax.random.key(1), jnp.asarray(initial[0]), narrow), narrow)[0])
    for name, genes in (("initial", initial), ("step 0.05", late)):
        scored = []
        for draw in (0, 1):
            r = evaluator.evaluate(genes, [(search.STABILITY_STREAM, draw)] * len(genes))
            scored.append((r.fitness, per_metre_fitness(r.columns, r.candidate, len(genes))))
        print(f"{name}: {args.starts} starts x {len(tune.training.geometries)} geometries, population {len(genes)}: rank correlation "
              f"log cost {rank_stability(scored[0][0], scored[1][0]):.2f}, per-metre sums {rank_stability(scored[0][1], scored[1][1]):.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
