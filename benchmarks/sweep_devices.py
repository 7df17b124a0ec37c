"""The paper's sweep on 1 CPU device and sharded over 2, side by side in one process.

    python benchmarks/sweep_devices.py [--config configs/paper.yaml] [--repeats 2]

Prints compile and simulation time of each and the speed-up, and checks that both give the
same per-trial metrics.
"""

from __future__ import annotations

import argparse

import jax

jax.config.update("jax_num_cpu_devices", 2)  # before JAX starts: this script's own setting

import numpy as np  # noqa: E402

from aspjax.sweep import engine, load_config  # noqa: E402


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--config", default="configs/paper.yaml")
    parser.add_argument("--repeats", type=int, default=2)
    args = parser.parse_args()
    config = load_config(args.config)
    print(f"{config.n_trials} trials x {config.duration:g} s ({args.config}); {len(jax.devices())} CPU devices; jax {jax.__version__}")
    sim = {1: [], 2: []}
    results = {}
    for i in range(args.repeats):
        for devices in (1, 2):
            res = engine.run(config, devices=devices)
            t = res.timing
            sim[devices].append(t["compute_s"])
            results[devices] = res
            print(f"  run {i + 1}, {devices} device(s): compile {t['compile_s']:.1f} s, simulate {t['compute_s']:.1f} s "
                  f"({t['env_steps_per_s']:,.0f} env-steps/s), wall {t['wall_s']:.1f} s")
    one, two = np.median(sim[1]), np.median(sim[2])
    print(f"median simulate: 1 device {one:.1f} s, 2 devices {two:.1f} s, speed-up {one / two:.2f}x")
    same = all(np.array_equal(results[1].metrics[k], results[2].metrics[k], equal_nan=True) for k in results[1].metrics)
    print(f"per-trial metrics identical on 1 and 2 devices: {same}")


if __name__ == "__main__":
    main()
