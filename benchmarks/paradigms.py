"""The committed battery (``aspjax-paradigms configs/paradigms.yaml``: the battery and its
sensitivity runs), timed in its stages, this checkout against another git revision.

    python benchmarks/paradigms.py [--config configs/paradigms.yaml] [--against REV] [--rounds 3]

Each round runs the whole command once in each engine (``--fresh --quiet --no-compile-cache``,
each into its own temporary folder; the other engine from a temporary ``git worktree`` of
``REV``, default ``HEAD``), alternately, and reads the stage lines the command prints
(trained, compiled, ran: the main battery's; then the sensitivity runs and the report).
Prints each run's seconds and the medians, and the ratio of the medians of the whole
command. The issue's bound: the whole committed battery in 2 minutes on these 2-core
machines. The machine is shared and noisy: read the ratios over rounds, not one time.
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
import time

ROOT = pathlib.Path(__file__).resolve().parents[1]


def timed_run(tree: pathlib.Path, config: str, out: pathlib.Path) -> dict[str, float]:
    """One ``aspjax-paradigms`` run of the checkout at ``tree``: its stages' seconds (from the
    command's progress lines) and the whole command's wall seconds."""
    env = {**os.environ, "PYTHONPATH": str(tree)}
    t0 = time.perf_counter()
    proc = subprocess.run([sys.executable, "-m", "aspjax.commands.paradigms", config, "--out", str(out), "--fresh", "--no-compile-cache"],
                          cwd=tree, env=env, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    if proc.returncode != 0:
        raise SystemExit(f"{tree}: aspjax-paradigms failed:\n{proc.stderr[-2000:]}")
    stages = {m.group(1): float(m.group(2)) for m in re.finditer(r"^  (trained|compiled|ran|writing)\b.*?\(([\d.]+) s\)$", proc.stderr, re.M)}
    return {"battery": stages.get("ran", float("nan")), "with sensitivity": stages.get("writing", float("nan")), "wall": wall}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--config", default="configs/paradigms.yaml")
    parser.add_argument("--against", default="HEAD", help="the other engine's git revision")
    parser.add_argument("--rounds", type=int, default=3)
    args = parser.parse_args()
    runs: dict[str, list[dict[str, float]]] = {"this": [], args.against: []}
    with tempfile.TemporaryDirectory() as tmp:
        other = pathlib.Path(tmp) / "other"
        subprocess.run(["git", "worktree", "add", "--detach", "-f", str(other), args.against], cwd=ROOT, check=True, capture_output=True)
        try:
            for r in range(args.rounds):
                for name, tree in (("this", ROOT), (args.against, other)):
                    times = timed_run(tree, args.config, pathlib.Path(tmp) / f"{name}-{r}")
                    runs[name].append(times)
                    print(f"round {r + 1} {name}: " + ", ".join(f"{k} {v:.1f} s" for k, v in times.items()), flush=True)
        finally:
            subprocess.run(["git", "worktree", "remove", "--force", str(other)], cwd=ROOT, capture_output=True)
    medians = {name: {k: statistics.median(t[k] for t in ts) for k in ts[0]} for name, ts in runs.items()}
    for name, m in medians.items():
        print(f"median {name}: " + ", ".join(f"{k} {v:.1f} s" for k, v in m.items()))
    print(f"ratio of the medians of wall seconds, this / {args.against}: {medians['this']['wall'] / medians[args.against]['wall']:.2f}")


if __name__ == "__main__":
    main()
