"""Peak memory of a sweep against its number of trials: the paper's sweep with 30, 300 and
3,000 seeds (450, 4,500 and 45,000 trials), each a real ``aspjax-sweep`` process, side by
side with the estimate the CLI prints in its first line.

    python benchmarks/sweep_memory.py [--duration 60] [--seeds 30 300 3000] [--config configs/paper.yaml] [--warm] [--rounds 1]

Memory is the process's peak resident set (``done:`` line); the compilation cache is off,
so every run includes compiling (the largest transient). ``--warm`` runs each sweep once
unmeasured with the default compilation cache first and then measures it warm, as a user's
second run is (no compiling: the peak is the run's own). Sweeps beyond 512 trials run
in waves (aspjax/sweep/driver.py), so the peak should stay flat beyond the per-trial rows.
``--rounds N`` runs the seed counts N times, alternately, and prints each count's median
peak and the medians' ratio to the first count's, with each round's own ratios: one run of
the same sweep varies by several per cent. The peak is the child's own (``os.wait4``), in
MiB, not the done line's rounded GiB.
"""

from __future__ import annotations

import argparse
import os
import re
import statistics
import subprocess
import sys
import tempfile


def measured(cmd: list[str]) -> tuple[subprocess.CompletedProcess, float]:
    """Run ``cmd``; its result and its own peak resident set in MiB (``os.wait4``)."""
    with tempfile.TemporaryFile("w+") as out, tempfile.TemporaryFile("w+") as err:
        proc = subprocess.Popen(cmd, stdout=out, stderr=err, text=True)
        _, status, usage = os.wait4(proc.pid, 0)
        proc.returncode = os.waitstatus_to_exitcode(status)
        out.seek(0), err.seek(0)
        return subprocess.CompletedProcess(cmd, proc.returncode, out.read(), err.read()), usage.ru_maxrss / 1024


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--config", default="configs/paper.yaml")
    parser.add_argument("--duration", type=float, default=60.0)
    parser.add_argument("--seeds", type=int, nargs="+", default=[30, 300, 3000])
    parser.add_argument("--warm", action="store_true", help="measure with a warm compilation cache (one unmeasured run first)")
    parser.add_argument("--rounds", type=int, default=1, help="run the seed counts this many times, alternately; print medians")
    args = parser.parse_args()
    cache = [] if args.warm else ["--no-compile-cache"]
    print(f"{args.config} at {args.duration:g} s per trial, one process each, {'warm' if args.warm else 'no'} compilation cache")
    print(f"{'trials':>8} {'waves':>6} {'estimate GiB':>13} {'peak GiB':>9} {'peak MiB':>9} {'wall s':>7}  done line")
    peaks: dict[int, list[float]] = {seeds: [] for seeds in args.seeds}
    for seeds in [s for _ in range(args.rounds) for s in args.seeds]:
        with tempfile.TemporaryDirectory() as out:
            cmd = [sys.executable, "-m", "aspjax.commands.sweep", args.config, "--seeds", str(seeds), "--duration", str(args.duration),
                   "--out", out, "--fresh", *cache]
            if args.warm and not peaks[seeds]:
                subprocess.run(cmd, capture_output=True, text=True)
            res, peak_mib = measured(cmd)
        if res.returncode != 0:
            print(f"{seeds} seeds: exit {res.returncode}: {res.stderr.strip().splitlines()[-1]}")
            continue
        first = res.stderr.splitlines()[0]
        estimate = float(re.search(r"memory about ([\d.]+) GiB", first).group(1))
        waves = re.search(r"(\d+) waves", first)
        done = next(line for line in res.stdout.splitlines() if line.startswith("done:"))
        peak = float(re.search(r"peak memory ([\d.]+) GiB", done).group(1))
        wall = float(re.search(r"in ([\d.]+) s wall", done).group(1))
        trials = int(re.search(r"done: (\d+) trials", done).group(1))
        peaks[seeds].append(peak_mib)
        print(f"{trials:>8,} {int(waves.group(1)) if waves else 1:>6} {estimate:>13.2f} {peak:>9.2f} {peak_mib:>9.0f} {wall:>7.1f}  {done}", flush=True)
    first = peaks[args.seeds[0]]
    if args.rounds > 1 and first:
        for seeds, values in peaks.items():
            rounds = ", ".join(f"{v / f:.2f}" for v, f in zip(values, first))
            print(f"{seeds} seeds: median peak {statistics.median(values):.0f} MiB, x{statistics.median(values) / statistics.median(first):.3f} "
                  f"of {args.seeds[0]} seeds' (rounds {rounds})")


if __name__ == "__main__":
    main()
