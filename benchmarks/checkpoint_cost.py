"""The host's work between chunks (gathering the chunk's traces, keeping them, writing the
checkpoint) as a run goes on, this checkout against another git revision, in the same run.

    python benchmarks/checkpoint_cost.py [--against REV] [--chunks 20] [--trials 450] [--rounds 2]

A sweep of ``--trials`` trials (the paper's shape, seeds scaled) in ``--chunks`` chunks, every
step recorded, with an output folder (so a checkpoint after every chunk). The host's time
after chunk i is the wall time between two progress reports less the simulated time between
them (``Progress.compute_s``). An engine that re-concatenates the wave's traces and rewrites
them all at every checkpoint grows linearly per chunk (quadratic in total); one that writes
each chunk into its slice stays flat. Prints, per engine, the median over rounds of the host
time after the first 3 and the last 3 chunks, the total, and the ratio of totals. Each engine
runs in its own process (``--against``: a temporary ``git worktree``, default ``HEAD``).
"""

from __future__ import annotations

import argparse
import json
import os
import pathlib
import statistics
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parents[1]

PROBE = r"""
import json, sys, tempfile, time
from aspjax import numerics
numerics.configure_process()
from aspjax.sweep import load_config, run
chunks, trials = int(sys.argv[1]), int(sys.argv[2])
duration = 1.6 * chunks
config = load_config(sys.argv[3], {"seeds": max(1, trials // 15), "duration": duration, "chunk_seconds": 1.6, "record_every": 1})
stamps = []
def on_progress(p):
    stamps.append((time.perf_counter(), p.compute_s))
with tempfile.TemporaryDirectory() as out:
    run(config, out, on_progress=on_progress)
host = [(t1 - t0) - (c1 - c0) for (t0, c0), (t1, c1) in zip(stamps, stamps[1:])]
print("RESULT " + json.dumps(host))
"""


def probe(tree: pathlib.Path, chunks: int, trials: int) -> list[float]:
    env = {**os.environ, "PYTHONPATH": str(tree)}
    proc = subprocess.run([sys.executable, "-c", PROBE, str(chunks), str(trials), str(ROOT / "configs" / "smoke.yaml")],
                          cwd=tree, env=env, capture_output=True, text=True)
    found = [line for line in proc.stdout.splitlines() if line.startswith("RESULT ")]
    if proc.returncode != 0 or not found:
        raise SystemExit(f"checkpoint_cost: the probe in {tree} failed (exit {proc.returncode}): {proc.stderr.strip()[-600:]}")
    return json.loads(found[0][len("RESULT "):])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--against", default="HEAD", help="git revision of the other engine (default HEAD)")
    parser.add_argument("--chunks", type=int, default=20)
    parser.add_argument("--trials", type=int, default=450)
    parser.add_argument("--rounds", type=int, default=2)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        other = pathlib.Path(tmp) / "other"
        subprocess.run(["git", "worktree", "add", "--detach", str(other), args.against], cwd=ROOT, check=True, capture_output=True)
        try:
            engines = {"this checkout": ROOT, f"{args.against}": other}
            results = {name: [] for name in engines}
            for _ in range(args.rounds):
                for name, tree in engines.items():  # alternately: the machine is shared and noisy
                    results[name].append(probe(tree, args.chunks, args.trials))
        finally:
            subprocess.run(["git", "worktree", "remove", "--force", str(other)], cwd=ROOT, capture_output=True)
    totals = {}
    for name, runs in results.items():
        med = [statistics.median(r[i] for r in runs) for i in range(len(runs[0]))]
        totals[name] = sum(med)
        print(f"{name}: host seconds after each chunk (median of {len(runs)}): first 3 {', '.join(f'{x:.3f}' for x in med[:3])}; "
              f"last 3 {', '.join(f'{x:.3f}' for x in med[-3:])}; total {totals[name]:.2f} s over {len(med)} chunks")
    mine, theirs = totals["this checkout"], totals[args.against]
    print(f"ratio of totals, this checkout / {args.against}: {mine / theirs:.2f}")


if __name__ == "__main__":
    main()
