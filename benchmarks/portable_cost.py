"""What portable math costs: the engine with XLA capped at AVX2 (the default) against
``--native-math`` (XLA's own instruction set), side by side in one run, alternately.

    python benchmarks/portable_cost.py [--rounds 3] [--config configs/paper.yaml]
        [--robots 450] [--steps 500]

Each round runs ``benchmarks/step_throughput.py --drive both`` (the MJX env-step alone,
kinematic and dynamic drive) and the whole ``aspjax-sweep`` command (warm caches, a first
unmeasured round) once in each mode. XLA reads its instruction-set cap once per process,
so every run is its own process. Prints each run, the medians and the ratios portable /
native (above 1: portable is faster). On a processor without AVX-512 the two modes
compile the same programs and the ratios only show the noise.
"""

from __future__ import annotations

import argparse
import os
import pathlib
import re
import statistics
import subprocess
import sys
import tempfile

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from sweep_wall import ROOT, timed_run  # noqa: E402

MODES = {"portable": "", "native": "1"}


def step_rates(mode: str, robots: int, steps: int) -> dict[str, float]:
    """env-steps/s of the MJX path per drive, from one step_throughput.py run in ``mode``."""
    env = {**os.environ, "ASPJAX_NATIVE_MATH": MODES[mode]}
    cmd = [sys.executable, str(ROOT / "benchmarks" / "step_throughput.py"), "--drive", "both", "--repeats", "1", "--cpu-devices", "1",
           "--robots", str(robots), "--steps", str(steps)]
    proc = subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True)
    if proc.returncode != 0:
        raise SystemExit(f"portable_cost: {' '.join(cmd)} failed: {proc.stderr.strip()[-400:]}")
    found = re.findall(r"^(\w+) drive: median (MJX[^:]*): ([\d,]+) env-steps/s", proc.stdout, re.M)
    return {f"{drive} {path}": float(rate.replace(",", "")) for drive, path, rate in found}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--config", default="configs/paper.yaml")
    parser.add_argument("--robots", type=int, default=450)
    parser.add_argument("--steps", type=int, default=500)
    args = parser.parse_args()
    steps = {m: [] for m in MODES}
    sweeps = {m: [] for m in MODES}
    with tempfile.TemporaryDirectory(prefix="portable_cost_") as tmp:
        for i in range(args.rounds + 1):
            for mode in MODES:
                label = "warm-up" if i == 0 else f"round {i}"
                flags = ("--native-math",) if mode == "native" else ()
                line, seconds = timed_run(ROOT, args.config, pathlib.Path(tmp) / mode, flags)
                print(f"{label}, {mode}, sweep: {line}", flush=True)
                if i:
                    sweeps[mode].append(seconds)
                    rates = step_rates(mode, args.robots, args.steps)
                    print(f"{label}, {mode}, step_throughput: " + ", ".join(f"{k} {v:,.0f}" for k, v in rates.items()), flush=True)
                    steps[mode].append(rates)
    for mode in MODES:
        s = {p: statistics.median(r[p] for r in sweeps[mode]) for p in ("wall", "simulate")}
        r = {k: statistics.median(x[k] for x in steps[mode]) for k in steps[mode][0]}
        print(f"median of {args.rounds}, {mode}: sweep wall {s['wall']:.1f} s, simulate {s['simulate']:.1f} s; "
              + ", ".join(f"{k} {v:,.0f} env-steps/s" for k, v in r.items()))
    med = lambda mode, key: statistics.median(x[key] for x in steps[mode])
    sim = lambda mode: statistics.median(x["simulate"] for x in sweeps[mode])
    print(f"portable / native: sweep simulate speed {sim('native') / sim('portable'):.2f}; "
          + ", ".join(f"{k} {med('portable', k) / med('native', k):.2f}" for k in steps["portable"][0]))


if __name__ == "__main__":
    main()
