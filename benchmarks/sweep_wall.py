"""The whole ``aspjax-sweep`` command, this checkout against another git revision, run
alternately on the same machine.

    python benchmarks/sweep_wall.py [--config configs/paper.yaml] [--against REV]
        [--against-config PATH] [--rounds 3]

Each round runs the command once in each engine (``--fresh``, ``--quiet``, each with its own
output folder and the default compilation cache), the other engine from a temporary
``git worktree`` of ``REV`` (default ``HEAD``: the committed engine against the working
tree). A first, unmeasured round warms the caches, so both are timed warm, as a user's
second run is; an engine older than the compilation cache compiles every time. Prints each
run's ``done:`` line, the medians of wall, trace, compile and simulate seconds, and the
ratio of the medians of wall seconds. The machine is shared and noisy: read the ratios,
over several rounds, not a single wall time.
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

ROOT = pathlib.Path(__file__).resolve().parents[1]
PARTS = ("wall", "trace", "compile", "simulate")


def timed_run(tree: pathlib.Path, config: str, out: pathlib.Path, flags: tuple[str, ...] = ()) -> tuple[str, dict[str, float]]:
    """Run the sweep CLI of the checkout at ``tree`` (with extra ``flags``); its ``done:``
    line and the seconds in it."""
    env = {**os.environ, "PYTHONPATH": str(tree)}
    module = "aspjax.commands.sweep" if (tree / "aspjax" / "commands" / "sweep.py").exists() else "aspjax.sweep.cli"  # where revisions before 2026-12-17 kept it
    cmd = [sys.executable, "-m", module, config, "--out", str(out), "--fresh", "--quiet", *flags]
    proc = subprocess.run(cmd, cwd=tree, env=env, capture_output=True, text=True)
    done = [line for line in proc.stdout.splitlines() if line.startswith("done:")]
    if proc.returncode != 0 or not done:
        raise SystemExit(f"sweep_wall: {' '.join(cmd)} in {tree} failed (exit {proc.returncode}): {proc.stderr.strip()[-400:]}")
    seconds = {"wall": float(re.search(r"in ([\d.]+) s wall", done[0]).group(1))}
    for part in PARTS[1:]:
        found = re.search(rf"{part} ([\d.]+) s", done[0])
        seconds[part] = float(found.group(1)) if found else 0.0  # older engines print no trace time
    return done[0], seconds


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--config", default="configs/paper.yaml", help="the config, relative to this checkout")
    parser.add_argument("--against", default="HEAD", help="git revision of the other engine")
    parser.add_argument("--against-config", help="its config, relative to its tree (default: --config)")
    parser.add_argument("--rounds", type=int, default=3)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory(prefix="sweep_wall_") as tmp:
        other = pathlib.Path(tmp) / "other"
        subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", "-q", str(other), args.against], check=True)
        try:
            engines = {"this checkout": (ROOT, args.config), args.against: (other, args.against_config or args.config)}
            times: dict[str, list[dict[str, float]]] = {name: [] for name in engines}
            for i in range(args.rounds + 1):
                for k, (name, (tree, config)) in enumerate(engines.items()):
                    line, seconds = timed_run(tree, config, pathlib.Path(tmp) / f"out_{k}")
                    label = "warm-up" if i == 0 else f"round {i}"
                    print(f"{label}, {name} ({config}): {line}", flush=True)
                    if i:
                        times[name].append(seconds)
        finally:
            subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force", str(other)], check=True)
    med = {name: {p: statistics.median(t[p] for t in runs) for p in PARTS} for name, runs in times.items()}
    for name, m in med.items():
        print(f"median of {args.rounds}, {name}: " + ", ".join(f"{p} {m[p]:.1f} s" for p in PARTS))
    this, against = med["this checkout"], med[args.against]
    print(f"wall ratio this checkout / {args.against} = {this['wall'] / against['wall']:.2f}; "
          f"without simulating: {(this['wall'] - this['simulate']) / (against['wall'] - against['simulate']):.2f}")


if __name__ == "__main__":
    main()
