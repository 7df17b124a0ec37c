"""The paper's sweep on 1 CPU device and sharded over 2, side by side in one process.

    python benchmarks/sweep_devices.py [--config configs/paper.yaml] [--repeats 2] [--duration S]

Times the config's block size on 1 and on 2 devices (the speed-up) and, as the baseline,
one device running all trials as a single block. Since 2026-12-22 every device runs its
whole share as one batch whatever the block size (aspjax/sweep/program.py: ``blockwise``),
so on one device the two rows run the same program and should agree within the noise.
Compile time is reported apart. Checks that 1 and 2 devices give bit-identical per-trial
metrics and traces.
"""

from __future__ import annotations

import argparse
import dataclasses

import jax

jax.config.update("jax_num_cpu_devices", 2)  # before JAX starts: this script's own setting

import numpy as np  # noqa: E402

from aspjax.sweep import load_config, run  # noqa: E402
from aspjax.sweep.results import differing_results  # noqa: E402

def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--config", default="configs/paper.yaml")
    parser.add_argument("--repeats", type=int, default=2)
    parser.add_argument("--duration", type=float, help="simulated seconds per trial (default: the config's)")
    args = parser.parse_args()
    config = load_config(args.config, {"duration": args.duration})
    block = config.trials_per_block
    print(f"{config.n_trials} trials x {config.duration:g} s ({args.config}), blocks of {block}; "
          f"{len(jax.devices())} CPU devices; jax {jax.__version__}")
    runs = {
        f"1 device, blocks of {block}": (config, 1),
        f"2 devices, blocks of {block}": (config, 2),
        f"1 device, one block of {config.n_trials}": (dataclasses.replace(config, block_trials=config.n_trials), 1),
    }
    sim: dict[str, list[float]] = {name: [] for name in runs}
    results = {}
    for i in range(args.repeats):
        for name, (cfg, devices) in runs.items():
            res = run(cfg, devices=devices)
            t = res.timing
            sim[name].append(t["compute_s"])
            results[name] = res
            print(f"  run {i + 1}, {name}: compile {t['compile_s']:.1f} s, simulate {t['compute_s']:.1f} s "
                  f"({t['env_steps_per_s']:,.0f} env-steps/s), wall {t['wall_s']:.1f} s", flush=True)
    med = {name: float(np.median(v)) for name, v in sim.items()}
    one, two, plain = med.values()
    print(f"median simulate: 1 device {one:.1f} s, 2 devices {two:.1f} s, speed-up {one / two:.2f}x")
    print(f"median simulate: 1 device as one block {plain:.1f} s; 2 devices are {plain / two:.2f}x its speed, "
          f"1 device in blocks {plain / one:.2f}x")
    one_res, two_res = list(results.values())[:2]
    print(f"per-trial metrics and traces bit-identical on 1 and 2 devices: {not differing_results(one_res, two_res)}")


if __name__ == "__main__":
    main()
