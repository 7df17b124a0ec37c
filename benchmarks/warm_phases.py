"""Where a warm ``aspjax-sweep`` run's wall goes: import, config, plan (worlds, network,
programs), memory plan, trace and lower (or the stored trace), compile (or the cache),
simulate, gather, checkpoints, each table and each figure.

    python benchmarks/warm_phases.py [--config configs/paper.yaml] [--rounds 3] [--one-step]

Each round is a fresh process that runs the CLI's ``main`` (``--fresh --quiet``, its own
output folder, the default caches) with timers wrapped around the functions of each phase;
the imports are done first, one package at a time, so their seconds are the import's and
not the phase that would import them. ``--one-step``: the config with one control step per
trial and a record every step (the fixed cost alone). One unmeasured round warms the caches. Prints each
phase's median over the rounds (seconds of wall, nested phases indented and inside their
parent) and the median ``done:`` line's wall. A phase's timer adds microseconds per call.
The figures' process (aspjax/commands/figure_worker.py) starts with ``main``, after the
imports here, so its imports overlap less of the run than in a plain ``aspjax-sweep``;
the figures it draws are timed as the wait for its answer.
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

# the child: imports timed package by package, then main() with the phase timers in place
CHILD = r"""
import json, sys, time
t0 = time.perf_counter()
seconds, order = {}, []
def add(name, s):
    if name not in seconds:
        order.append(name)
    seconds[name] = seconds.get(name, 0.0) + s
for module in ("numpy", "jax", "mujoco", "mujoco.mjx", "scipy.stats", "matplotlib", "aspjax.commands.sweep", "aspjax.sweep.config",
               "aspjax.sweep.driver", "aspjax.reports.report"):
    t = time.perf_counter()
    __import__(module)
    add("import " + module, time.perf_counter() - t)
import importlib
def timed(path, name, wrap_result=None):
    module_name, attr = path.rsplit(":", 1)
    owner = importlib.import_module(module_name)
    for part in attr.split(".")[:-1]:
        owner = getattr(owner, part)
    leaf = attr.split(".")[-1]
    fn = getattr(owner, leaf)
    def wrapper(*a, **k):
        t = time.perf_counter()
        try:
            out = fn(*a, **k)
        finally:
            add(name, time.perf_counter() - t)
        return wrap_result(out) if wrap_result else out
    setattr(owner, leaf, wrapper)
def timed_files(files):  # each report file's writer timed under its own name
    def wrap(name, write):
        def writer(p):
            t = time.perf_counter()
            write(p)
            add("  report " + name, time.perf_counter() - t)
        return writer
    return {name: wrap(name, w) for name, w in files.items()}
PHASES = __PHASES__
for path, name in PHASES:
    timed(path, name)
import aspjax.reports.report as report
timed("aspjax.reports.report:sweep_files", "  report tables", timed_files)
timed("aspjax.reports.study:study_files", "  report study tables", timed_files)
import aspjax.commands.sweep as cli
t = time.perf_counter()
code = cli.main(sys.argv[1:])
add("main (the done line's wall, less its imports)", time.perf_counter() - t)
add("process, after Python started", time.perf_counter() - t0)
print("PHASES " + json.dumps([[n, seconds[n]] for n in order]))
sys.exit(code)
"""

# (function, phase): nested phases are indented; their parent's seconds include theirs
PHASES = [
    ("aspjax.sweep.config:load_config", "config"),
    ("aspjax.sweep.plan:planned_programs", "plan: variants, worlds, network, programs"),
    ("aspjax.sweep.builder:load_networks", "  the trained reflex (stored result)"),
    ("aspjax.sweep.plan:memory_plan", "memory plan"),
    ("aspjax.sweep.driver:run", "run (driver)"),
    ("aspjax.rollout:CompiledProgram.prepare", "  trace and lower, or the stored trace; compile, or the cache"),
    ("aspjax.compile_cache:compile_traced", "    compile_traced"),
    ("aspjax.rollout:CompiledProgram.chunk", "  simulate (chunks)"),
    ("aspjax.sweep.processes:TrialLayout.gather", "  gather to the host"),
    ("aspjax.sweep.driver:FinishedRows.add", "  finished rows (metrics)"),
    ("aspjax.sweep.checkpoints:save_checkpoint", "  checkpoints"),
    ("aspjax.sweep.results:TraceStore.write", "  traces written"),
    ("aspjax.reports.report:write_outputs", "report (every file)"),
    ("aspjax.reports.tables:write_trials_csv", "  report trials.csv"),
    ("aspjax.reports.report:as_written", "  report metrics as written"),
    ("aspjax.reports.tables:group_stats", "  report group statistics"),
    ("aspjax.commands.figure_worker:FigureWorker.draw_traces", "  the traces sent to the figures' process (until it reads them)"),
    ("aspjax.commands.figure_worker:FigureWorker.drawn", "  waiting for the figures' process"),
    ("aspjax.commands.sweep:write_run_file", "run.txt"),
]


def one_round(config: str, out: pathlib.Path, cold: bool = False) -> dict[str, float]:
    child = CHILD.replace("__PHASES__", repr(PHASES))
    cmd = [sys.executable, "-c", child, config, "--out", str(out), "--fresh", "--quiet"]
    env = dict(os.environ)
    with tempfile.TemporaryDirectory(prefix="warm_phases_cache_") as cache:
        if cold:  # a first run: no compilation cache, stored trace, stored numbers or matplotlib font cache
            env.update(XDG_CACHE_HOME=cache, MPLCONFIGDIR=cache + "/matplotlib")
            env.pop("JAX_COMPILATION_CACHE_DIR", None)
        proc = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, env=env)
    found = [line for line in proc.stdout.splitlines() if line.startswith("PHASES ")]
    if proc.returncode != 0 or not found:
        raise SystemExit(f"warm_phases: the run failed (exit {proc.returncode}): {proc.stderr.strip()[-600:]}")
    done = [line for line in proc.stdout.splitlines() if line.startswith("done:")]
    print("  " + done[0], flush=True)
    return dict(json.loads(found[0][len("PHASES "):]))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--config", default="configs/paper.yaml")
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--one-step", action="store_true", help="one control step per trial, a record every step")
    parser.add_argument("--cold", action="store_true", help="every round a first run: fresh caches (no warm-up round)")
    args = parser.parse_args()
    label = args.config
    with tempfile.TemporaryDirectory(prefix="warm_phases_") as tmp:
        if args.one_step:  # the same config, one step long: the CLI's --duration alone would leave record_every above it
            import yaml

            raw = yaml.safe_load((ROOT / args.config).read_text())
            raw.update(duration=raw.get("world", {}).get("control_dt", 0.032), record_every=1)
            args.config = str(pathlib.Path(tmp) / "one_step.yaml")
            pathlib.Path(args.config).write_text(yaml.safe_dump(raw))
        if not args.cold:
            print("warm-up round (not measured):")
            one_round(args.config, pathlib.Path(tmp) / "out")
        print(f"{args.rounds} measured rounds{' (cold)' if args.cold else ''}:")
        rounds = [one_round(args.config, pathlib.Path(tmp) / "out", args.cold) for _ in range(args.rounds)]
    names = list(rounds[0])
    print(f"\nmedian over {args.rounds} rounds, seconds of wall ({label}{', one step' if args.one_step else ''}{', cold' if args.cold else ''}):")
    for name in names:
        values = [r.get(name, 0.0) for r in rounds]
        print(f"  {statistics.median(values):7.3f}  {name}")


if __name__ == "__main__":
    main()
