"""Simulation speed of the paper's sweep against the block size, side by side in one process.

    python benchmarks/sweep_blocks.py [--config configs/paper.yaml] [--blocks 45 75 150 225 450]
                                      [--duration 60] [--repeats 2] [--devices 1]

Each device's share of the trials is a whole number of blocks of ``block_trials``, run as
one batch (aspjax/sweep/program.py: ``blockwise``; until 2026-12-22 as ``lax.map`` over the
blocks). The block size now sets only the padding and the waves: on one device every row
runs the whole batch, so the rows should agree within the machine's noise. Compile time
is reported apart.
"""

from __future__ import annotations

import argparse
import dataclasses

import numpy as np

from aspjax.sweep import load_config, run


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--config", default="configs/paper.yaml")
    parser.add_argument("--blocks", type=int, nargs="+", default=[45, 75, 150, 225, 450])
    parser.add_argument("--duration", type=float, default=60.0, help="simulated seconds per trial")
    parser.add_argument("--repeats", type=int, default=2)
    args = parser.parse_args()
    base = dataclasses.replace(load_config(args.config), duration=args.duration)
    print(f"{base.n_trials} trials x {base.duration:g} s ({args.config}), 1 device")
    sim: dict[int, list[float]] = {b: [] for b in args.blocks}
    for i in range(args.repeats):
        for block in args.blocks:
            res = run(dataclasses.replace(base, block_trials=block), devices=1)
            t = res.timing
            sim[block].append(t["compute_s"])
            print(f"  run {i + 1}, block {block:4d}: compile {t['compile_s']:.1f} s, simulate {t['compute_s']:.1f} s "
                  f"({t['env_steps_per_s']:,.0f} env-steps/s)", flush=True)
    ref = max(args.blocks)
    for block in args.blocks:
        print(f"median simulate, block {block:4d}: {np.median(sim[block]):.1f} s, "
              f"{np.median(sim[ref]) / np.median(sim[block]):.2f}x the speed of block {ref}")


if __name__ == "__main__":
    main()
