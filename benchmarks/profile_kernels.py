"""The paper sweep's chunk program as XLA:CPU runs it, kernel by kernel.

    python benchmarks/profile_kernels.py [--config configs/paper.yaml] [--seconds 3.2] [--top 20]

The sweep runs through ``aspjax.sweep.run`` (its blocks, chunk loop, records and trace
gathering, one chunk of ``--seconds``), once to compile and once under ``jax.profiler``.
The profile's kernel events are read back from its trace and matched to the optimized
HLO that XLA dumps (``--xla_dump_to``), whose metadata names the source file of every
kernel's operations: that file is the kernel's stage of the step (MJX's smooth dynamics,
collision, constraint and solver; the sensors; the network; the rule; the metrics; the
records). Prints the top kernels with their share of the chunk's kernel time, the time per
stage, the kernels launched per env-step and per block-step, and the loops' own time per
kernel launched (the dispatch floor: what XLA:CPU's thunk executor spends between kernels).
One CPU device; the profiler's own cost per event inflates the thunk times, so the
unprofiled simulate time is printed beside them. Compilation is excluded:
the first run compiles into a fresh persistent cache (and XLA dumps its HLO), the
profiled one reads it back; the profiler traces no Python.
"""

from __future__ import annotations

import argparse
import collections
import gzip
import json
import os
import pathlib
import re
import sys
import tempfile
import time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1]))

#: A kernel's stage, from the innermost frame of its operations' Python stack that is not a
#: helper (jax's own code, MJX's math and scan helpers, aspjax's fixed-order sums).
STAGES = (("mujoco/mjx/_src/collision", "mjx collision"), ("mujoco/mjx/_src/constraint", "mjx constraint"),
          ("mujoco/mjx/_src/solver", "mjx solver"), ("mujoco/mjx/_src/smooth", "mjx smooth dynamics"),
          ("mujoco/mjx/_src/forward", "mjx forward (velocity, actuation, Euler)"), ("mujoco/mjx", "mjx other"),
          ("aspjax/sim/small_linalg", "mjx smooth dynamics"),
          ("aspjax/sim/lean_stages", "mjx collision"), ("aspjax/sim/closed_form", "physics in closed form (kinematic drive)"), ("aspjax/sim/geometry", "sensing (sonar rays, bumpers)"),
          ("aspjax/sim/env", "env step (drive, noise)"), ("aspjax/sim/drive", "env step (drive, noise)"),
          ("aspjax/train/network", "network"), ("aspjax/plasticity", "rule (Eq. 8, Eq. 9)"), ("aspjax/metrics", "metrics"),
          ("aspjax/stimulus", "sensing (sonar rays, bumpers)"), ("aspjax/trial", "trial step (glue)"),
          ("aspjax/sweep/program", "records, chunk loop"))
HELPERS = ("jax/_src", "mujoco/mjx/_src/math.py", "mujoco/mjx/_src/scan.py", "mujoco/mjx/_src/support.py", "aspjax/numerics.py")


def stage_of(files: list[str]) -> str:
    """The stage of a kernel whose stack is ``files``, innermost first."""
    for f in files:
        if any(h in f for h in HELPERS):
            continue
        for prefix, stage in STAGES:
            if prefix in f:
                return stage
    return "jax internals (loops, random, copies)"


def kernel_sources(dump: pathlib.Path) -> dict[str, list[str]]:
    """Instruction name -> the files of its Python stack, innermost first, from the largest
    optimized HLO module XLA dumped (the chunk program) and its stack-frame tables."""
    modules = sorted(dump.glob("*after_optimizations.txt"), key=lambda p: p.stat().st_size)
    text = modules[-1].read_text()
    tables, section = {"FileNames": {}, "FileLocations": {}, "StackFrames": {}}, None
    stacks = {}
    for line in text.splitlines():
        if line in ("FileNames", "FunctionNames", "FileLocations", "StackFrames"):
            section = line
            continue
        if section in tables and re.match(r"^\d+ ", line):
            key, rest = line.split(" ", 1)
            tables[section][int(key)] = rest
            continue
        m = re.match(r'^\s*(?:ROOT )?%?([\w.\-]+) = .*stack_frame_id=(\d+)', line)
        if m:
            stacks[m.group(1)] = int(m.group(2))
    field = lambda text, name: int(re.search(rf"{name}=(\d+)", text).group(1))

    def files(frame: int) -> list[str]:
        out, seen = [], set()
        while frame in tables["StackFrames"] and frame not in seen:
            seen.add(frame)
            entry = tables["StackFrames"][frame]
            location = tables["FileLocations"][field(entry, "file_location_id")]
            out.append(tables["FileNames"][field(location, "file_name_id")].strip('"'))
            parent = field(entry, "parent_frame_id")
            frame = parent if parent != frame else -1
        return out

    return {name: files(frame) for name, frame in stacks.items()}


def kernel_events(trace_dir: pathlib.Path, names: set[str]) -> dict[str, list[float]]:
    """Kernel name -> its executions' own durations (microseconds; a loop's or a call's
    time less the kernels inside it) in the profile."""
    trace = next(trace_dir.rglob("*.trace.json.gz"))
    events = json.load(gzip.open(trace))
    events = events["traceEvents"] if isinstance(events, dict) else events
    by_thread = collections.defaultdict(list)
    for e in events:
        if e.get("ph") == "X" and e.get("name") in names:
            by_thread[e.get("pid"), e.get("tid")].append((float(e["ts"]), float(e.get("dur", 0.0)), e["name"]))
    out = collections.defaultdict(list)
    for thread in by_thread.values():
        thread.sort(key=lambda x: (x[0], -x[1]))
        stack = []  # [end, name, own time]
        def close(item):
            out[item[1]].append(item[2])
        for ts, dur, name in thread:
            while stack and stack[-1][0] <= ts:
                close(stack.pop())
            if stack:
                stack[-1][2] -= dur
            stack.append([ts + dur, name, dur])
        while stack:
            close(stack.pop())
    return out


def control_flow(name: str) -> bool:
    """A loop or call thunk: its own time is the dispatch of the kernels inside it."""
    return name.split(".")[0] in ("while", "conditional", "call")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--config", default="configs/paper.yaml")
    parser.add_argument("--seconds", type=float, default=1.6, help="simulated seconds (one chunk; the profile keeps a million events)")
    parser.add_argument("--top", type=int, default=20)
    args = parser.parse_args()
    work = pathlib.Path(tempfile.mkdtemp(prefix="profile_kernels_"))
    os.environ["XLA_FLAGS"] = f"{os.environ.get('XLA_FLAGS', '')} --xla_dump_to={work / 'dump'} --xla_dump_hlo_as_text".strip()

    from aspjax.processor import configure_process, processor

    configure_process()
    import jax

    from aspjax import compile_cache

    compile_cache.enable(work / "cache")

    from aspjax.decoding import with_changes
    from aspjax.sweep import run
    from aspjax.sweep.config import load_config

    config = with_changes(load_config(args.config), {"duration": args.seconds, "chunk_seconds": args.seconds})
    run(config)  # compiles every program into the fresh cache and dumps their HLO
    plain = run(config)  # read back from the cache: the unprofiled speed
    options = jax.profiler.ProfileOptions()
    options.python_tracer_level = 0  # kernels only: Python events would fill the trace's million
    with jax.profiler.trace(str(work / "trace"), profiler_options=options):
        t0 = time.perf_counter()
        results = run(config)
        wall = time.perf_counter() - t0
    sources = kernel_sources(work / "dump")
    events = kernel_events(work / "trace", set(sources))
    steps, trials = config.total_steps, len(results.metrics["collisions"])
    env_steps, devices = trials * steps, plain.timing.devices  # a device's share is one batch (program.blockwise)
    total = sum(sum(d) for d in events.values())
    kernels = {n: d for n, d in events.items() if not control_flow(n)}
    launches = sum(len(d) for d in kernels.values())
    dispatch = sum(sum(d) for n, d in events.items() if control_flow(n))
    simulate = plain.timing.compute_s
    print(f"{processor()}; {args.config}: {trials} trials x {steps} steps in blocks of {config.trials_per_block}, "
          f"one chunk, {devices} device(s), each running its share as one batch")
    print(f"unprofiled: simulate {simulate:.3f} s = {simulate * 1e6 / env_steps:.2f} core-us per env-step; "
          f"under the profiler: {wall:.2f} s wall, {total / env_steps:.2f} core-us of thunks per env-step")
    print(f"{launches:,} kernel launches = {launches / env_steps:.2f} per env-step, {launches / (steps * devices):.0f} per batch-step "
          f"({len(kernels)} distinct kernels); the loops' own time (dispatch between kernels) {dispatch / env_steps:.2f} core-us "
          f"per env-step = {dispatch / max(launches, 1):.2f} us per launch (the dispatch floor)")
    by_stage = collections.defaultdict(float)
    for name, d in kernels.items():
        by_stage[stage_of(sources[name])] += sum(d)
    by_stage["dispatch (the loops' own time)"] = dispatch
    print("\nper stage: core-us per env-step under the profiler, share of the thunk time")
    for stage, t in sorted(by_stage.items(), key=lambda kv: -kv[1]):
        print(f"  {stage:42s} {t / env_steps:6.2f}  {100 * t / total:5.1f} %")
    print(f"\ntop {args.top} kernels: share, core-us per env-step, launches, mean us per launch, stage")
    for name, d in sorted(kernels.items(), key=lambda kv: -sum(kv[1]))[:args.top]:
        print(f"  {name:40s} {100 * sum(d) / total:5.1f} %  {sum(d) / env_steps:6.3f}  {len(d):8,}  {sum(d) / len(d):8.2f}  "
              f"{stage_of(sources[name])}")
    print(f"\n(HLO dump and trace: {work})")


if __name__ == "__main__":
    main()
