"""When each process of a plain ``aspjax-sweep`` run reaches the end of each phase: the run's
simulation, its report import, its group statistics and tables, and the figures' process's
imports and figures (aspjax/commands/figure_worker.py), in seconds after the run's ``main``
starts (a figure drawn by the run itself shows as the run's).

    python benchmarks/report_timeline.py [--config configs/paper.yaml] [--one-step] [--rounds 3]

Unlike ``warm_phases.py``, nothing is imported ahead of ``main``: each round is the CLI itself
(``--fresh --quiet``, its own output folder, the default caches), with a ``sitecustomize``
module on its path that wraps the phases' functions as their modules are imported and
writes a timestamp after each, in both processes. One unmeasured round warms the caches.
Prints each event's median over the rounds, and the done line of each round.
"""

from __future__ import annotations

import argparse
import os
import pathlib
import statistics
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parents[1]

# the hook: (module, function path, the event written when the call starts or ends, "start"/"end")
HOOK = r'''
import importlib.abc, importlib.machinery, os, sys, time
LOG = os.environ["REPORT_TIMELINE_LOG"]
WRAP = __WRAP__
def stamp(event):
    with open(LOG, "a") as f:
        f.write(f"{os.getpid()} {time.time():.4f} {event}\n")
def wrapped(fn, event, when):
    def call(*a, **k):
        if when == "start":
            stamp(event)
        out = fn(*a, **k)
        if when == "end":
            stamp(event)
        if when == "writers":  # a dict of file writers: each stamps once it has written
            out = {name: wrapped(w, f"{event} {name}", "end") for name, w in out.items()}
        return out
    return call
class Loader(importlib.abc.Loader):
    def __init__(self, inner): self.inner = inner
    def __getattr__(self, name): return getattr(self.inner, name)  # runpy's get_code, and the rest
    def create_module(self, spec): return self.inner.create_module(spec)
    def exec_module(self, module):
        self.inner.exec_module(module)
        for path, event, when in WRAP.get(module.__name__, ()):
            owner, (*parents, leaf) = module, path.split(".")
            for part in parents:
                owner = getattr(owner, part)
            setattr(owner, leaf, wrapped(getattr(owner, leaf), event, when))
class Finder(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path, target=None):
        if name not in WRAP:
            return None
        spec = importlib.machinery.PathFinder.find_spec(name, path)
        if spec is not None:
            spec.loader = Loader(spec.loader)
        return spec
sys.meta_path.insert(0, Finder())
'''

WRAP = {
    "aspjax.commands.sweep": [("main", "main starts", "start")],
    "aspjax.sweep.driver": [("run", "simulation and gathers done", "end")],
    "aspjax.reports.report": [("write_outputs", "report imported", "start"),
                              ("trace_figures", "figure drawn:", "writers"), ("rate_figures", "figure drawn:", "writers")],
    "aspjax.reports.tables": [("group_stats", "group statistics computed", "end")],
    "aspjax.commands.figure_worker": [("FigureWorker.drawn", "tables written", "start")],
    "aspjax.figure": [("subplots", "first figure begun (imports done)", "end")],
}


def one_round(config: str, out: pathlib.Path, hook_dir: pathlib.Path) -> tuple[dict[str, float], str]:
    log = hook_dir / "log.txt"
    log.unlink(missing_ok=True)
    env = {**os.environ, "REPORT_TIMELINE_LOG": str(log), "PYTHONPATH": os.pathsep.join([str(hook_dir), str(ROOT)])}
    # as the console script calls it (with -m the module would be __main__, which the hook does not see)
    cmd = [sys.executable, "-c", "import sys; from aspjax.commands.sweep import main; sys.exit(main())", config, "--out", str(out), "--fresh", "--quiet"]
    proc = subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True)
    done = [line for line in proc.stdout.splitlines() if line.startswith("done:")]
    if proc.returncode != 0 or not done:
        raise SystemExit(f"report_timeline: the run failed (exit {proc.returncode}): {proc.stderr.strip()[-600:]}")
    rows = [line.split(" ", 2) for line in log.read_text().splitlines()]
    run_pid, t0 = next((pid, float(t)) for pid, t, event in rows if event == "main starts")
    events: dict[str, float] = {}
    for pid, t, event in rows:
        t, who = float(t) - t0, "the run: " if pid == run_pid else "the figures' process: "
        if event.startswith("figure drawn:"):  # the last figure's
            events[who + "figures drawn"] = max(events.get(who + "figures drawn", t), t)
        else:  # the first call's
            events[who + event] = min(events.get(who + event, t), t)
    return events, done[0]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--config", default="configs/paper.yaml")
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--one-step", action="store_true", help="one control step per trial, a record every step")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory(prefix="report_timeline_") as tmp:
        hook_dir = pathlib.Path(tmp)
        (hook_dir / "sitecustomize.py").write_text(HOOK.replace("__WRAP__", repr(WRAP)))
        config = str(ROOT / args.config)
        if args.one_step:  # as warm_phases.py --one-step
            import yaml

            raw = yaml.safe_load(pathlib.Path(config).read_text())
            raw.update(duration=raw.get("world", {}).get("control_dt", 0.032), record_every=1)
            config = str(hook_dir / "one_step.yaml")
            pathlib.Path(config).write_text(yaml.safe_dump(raw))
        one_round(config, hook_dir / "out", hook_dir)  # warms the caches
        rounds = []
        for _ in range(args.rounds):
            events, done = one_round(config, hook_dir / "out", hook_dir)
            print(done, flush=True)
            rounds.append(events)
    order = sorted({e for r in rounds for e in r}, key=lambda e: statistics.median(r[e] for r in rounds if e in r))
    print(f"\nmedian over {args.rounds} rounds, seconds after the run's main starts ({args.config}{', one step' if args.one_step else ''}):")
    for event in order:
        values = [r[event] for r in rounds if event in r]
        print(f"  {statistics.median(values):6.2f}  {event}" + ("" if len(values) == len(rounds) else f" ({len(values)} of {len(rounds)} rounds)"))


if __name__ == "__main__":
    main()
