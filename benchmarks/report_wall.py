"""The report's own work, this checkout against another git revision, run alternately on
the same machine: ``aspjax-report`` rewriting a copy of a result folder (its tables and
by-rate figures from trials.csv), cold (an empty cache: the claims' measured coverage is
bootstrapped anew, as on a first run) and warm (read back), and ``aspjax-report --coverage``
(the coverage of the folder's design, measured on sweeps/paper_starts: thousands of
bootstraps).

    python benchmarks/report_wall.py [--folder sweeps/paper] [--against REV] [--rounds 3]

Each run is a fresh process with its own cache folder (``XDG_CACHE_HOME``); the time is the
process's wall from outside (imports included). Prints every run, the medians and their
ratios. The machine is shared and noisy: read the ratios over several rounds.
"""

from __future__ import annotations

import argparse
import os
import pathlib
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parents[1]
CASES = ("cold", "warm", "coverage")


def timed(tree: pathlib.Path, args: list[str], cache: pathlib.Path) -> float:
    env = {**os.environ, "PYTHONPATH": str(tree), "XDG_CACHE_HOME": str(cache)}
    cmd = [sys.executable, "-c", "import sys; from aspjax.commands.report import main; sys.exit(main())", *args]
    start = time.perf_counter()
    proc = subprocess.run(cmd, cwd=tree, env=env, capture_output=True, text=True)
    seconds = time.perf_counter() - start
    if proc.returncode != 0:
        raise SystemExit(f"report_wall: {' '.join(args)} in {tree} failed (exit {proc.returncode}): {proc.stderr.strip()[-400:]}")
    return seconds


def one_round(tree: pathlib.Path, folder: pathlib.Path, tmp: pathlib.Path) -> dict[str, float]:
    copy, cache = tmp / "folder", tmp / "cache"
    for path in (copy, cache):
        shutil.rmtree(path, ignore_errors=True)
    shutil.copytree(folder, copy)
    out = {"cold": timed(tree, [str(copy)], cache)}
    out["warm"] = timed(tree, [str(copy)], cache)
    shutil.rmtree(cache)
    out["coverage"] = timed(tree, ["--coverage", str(folder), "--reference", str(ROOT / "sweeps" / "paper_starts")], cache)
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--folder", default="sweeps/paper", help="a result folder of this checkout (copied for each run)")
    parser.add_argument("--against", default="HEAD", help="git revision of the other engine")
    parser.add_argument("--rounds", type=int, default=3)
    args = parser.parse_args()
    folder = (ROOT / args.folder).resolve()
    with tempfile.TemporaryDirectory(prefix="report_wall_") as tmp:
        other = pathlib.Path(tmp) / "other"
        subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", "-q", str(other), args.against], check=True)
        try:
            trees = {"this checkout": ROOT, args.against: other}
            times: dict[str, list[dict[str, float]]] = {name: [] for name in trees}
            for i in range(args.rounds):
                for name, tree in trees.items():
                    seconds = one_round(tree, folder, pathlib.Path(tmp))
                    print(f"round {i + 1}, {name}: " + ", ".join(f"{c} {seconds[c]:.2f} s" for c in CASES), flush=True)
                    times[name].append(seconds)
        finally:
            subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force", str(other)], check=True)
    med = {name: {c: statistics.median(t[c] for t in runs) for c in CASES} for name, runs in times.items()}
    for name, m in med.items():
        print(f"median of {args.rounds}, {name}: " + ", ".join(f"{c} {m[c]:.2f} s" for c in CASES))
    this, against = med["this checkout"], med[args.against]
    print(f"ratio this checkout / {args.against}: " + ", ".join(f"{c} {this[c] / against[c]:.2f}" for c in CASES))


if __name__ == "__main__":
    main()
