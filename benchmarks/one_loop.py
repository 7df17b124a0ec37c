"""A candidate chunk program with ONE copy of the step, side by side with the engine's.

    python benchmarks/one_loop.py [--config configs/paper.yaml] [--seeds 30] [--rounds 2]
        [--cpu-devices N] [--block-trials B]

The engine's chunk (aspjax.sweep.program.make_chunk_fn) holds the block's step twice, or
three times: a scan of ``record_every - 1`` steps whose records are dropped, the record's
own step, and a scan for a chunk's tail. XLA compiles each copy on its own, so the step's
machine code is built two or three times, and the two copies are fused differently (in
one the record's fields are live, in the other dead), which is why a trial's bits depend
on which copy ran each of its steps.

The candidate runs every step through one scan of ``records * record_every + tail``
steps; a step whose index ends a record writes its trace sample into the chunk's trace
buffer under ``lax.cond`` (no copy of the step). The same trials, keys and arithmetic
per step, but one copy of the machine code: it compiles faster and runs faster, and its
bits are not the committed sweeps' (the step's fusions differ from both of the engine's
copies). Each round runs the config through ``aspjax.sweep.run`` once with the engine's
chunk and once with the candidate, in this process, with no persistent compilation cache
so that both trace and compile; prints compile and simulate seconds per engine, their ratios, and how
many trials.csv cells of the candidate differ from the engine's.
"""

from __future__ import annotations

import argparse
import pathlib
import statistics
import sys
import tempfile

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1]))

import jax
import jax.numpy as jnp

from aspjax.sweep import program
from aspjax.sweep.program import blockwise, trace_sample
from aspjax.trial import measured_step

ROOT = pathlib.Path(__file__).resolve().parents[1]


def make_one_loop_chunk_fn(trial, record_every: int, block: int, sharding):
    """:func:`aspjax.sweep.program.make_chunk_fn`'s signature and results, with one scan over
    every step of the chunk and the trace samples written under ``lax.cond``."""
    def chunk(carry, rates, raw_keys, params, records: int, tail: int):
        def run_block(c, r, k, p):
            keys = jax.vmap(jax.random.wrap_key_data)(k)
            step_block = jax.vmap(lambda c, r, k, p: measured_step(trial, c, r, k, p))
            sample_of = lambda last, metrics: jax.vmap(lambda p, r, m: trace_sample(p, r, m, trial.stimulus))(p, last, metrics)
            shapes = jax.eval_shape(lambda c: sample_of(step_block(c, r, keys, p)[1], c[1]), c)
            traces = jax.tree_util.tree_map(lambda s: jnp.zeros((records,) + s.shape, s.dtype), shapes)

            def body(state, i):
                c, traces = state
                c, last = step_block(c, r, keys, p)

                def write(traces):
                    return jax.tree_util.tree_map(lambda t, x: jax.lax.dynamic_update_index_in_dim(t, x, i // record_every, 0),
                                                  traces, sample_of(last, c[1]))

                if not records:  # a chunk of tail steps only (the tune's training runs)
                    return (c, traces), None
                ends_record = (i % record_every == record_every - 1) & (i < records * record_every)
                return (c, jax.lax.cond(ends_record, write, lambda t: t, traces)), None

            (c, traces), _ = jax.lax.scan(body, (c, traces), jnp.arange(records * record_every + tail))
            return c, jax.tree_util.tree_map(lambda x: jnp.moveaxis(x, 0, 1), traces)  # (block, records, ...)

        return blockwise(run_block, block, sharding)(carry, rates, raw_keys, params)

    return chunk


def timed(config, make_chunk_fn) -> tuple[dict, object]:
    """One ``aspjax.sweep.run`` of ``config`` with ``make_chunk_fn`` as the chunk, traced and
    compiled afresh (no persistent cache, JAX's in-memory caches cleared); its timing and results."""
    from aspjax.sweep import run

    program.make_chunk_fn = make_chunk_fn
    jax.clear_caches()
    res = run(config)
    return res.timing, res


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--config", default="configs/paper.yaml")
    parser.add_argument("--seeds", type=int, help="seeds per (start, rate) (default: the config's)")
    parser.add_argument("--rounds", type=int, default=2)
    parser.add_argument("--cpu-devices", type=int, help="JAX CPU devices (default: one per usable core, as aspjax-sweep)")
    parser.add_argument("--block-trials", type=int, help="trials per block, both engines (default: the config's)")
    args = parser.parse_args()
    from aspjax import numerics
    from aspjax.commands.common import usable_cores
    from aspjax.processor import model_number, processor
    from aspjax.reports.tables import write_trials_csv
    from aspjax.sweep import load_config

    numerics.configure_process()
    jax.config.update("jax_num_cpu_devices", args.cpu_devices or usable_cores())
    changes = {**({"seeds": args.seeds} if args.seeds else {}), **({"block_trials": args.block_trials} if args.block_trials else {})}
    config = load_config(ROOT / args.config, changes)
    engines = {"engine": program.make_chunk_fn, "one loop": make_one_loop_chunk_fn}
    seen: dict[str, list[dict]] = {name: [] for name in engines}
    tables = {}
    print(f"{args.config}, {config.n_trials} trials x {config.duration:g} s in blocks of {config.trials_per_block}, "
          f"{jax.device_count()} CPU devices, on {processor()} (model {model_number()})")
    for r in range(args.rounds):
        for name, fn in engines.items():
            timing, res = timed(config, fn)
            seen[name].append(timing)
            with tempfile.TemporaryDirectory() as tmp:
                write_trials_csv(pathlib.Path(tmp) / "trials.csv", res)
                tables[name] = (pathlib.Path(tmp) / "trials.csv").read_text().splitlines()
            print(f"  round {r + 1} {name:>8}: trace {timing.trace_s:.1f} s, compile {timing.compile_s:.1f} s, "
                  f"simulate {timing.compute_s:.1f} s at {timing.env_steps_per_s:,.0f} env-steps/s")
    median = lambda name, field: statistics.median(t[field] for t in seen[name])
    for field in ("compile_s", "compute_s"):
        print(f"median {field}: engine {median('engine', field):.2f}, one loop {median('one loop', field):.2f}, "
              f"ratio one loop / engine {median('one loop', field) / median('engine', field):.2f}")
    header, *old = tables["engine"]
    new = tables["one loop"][1:]
    cells = sum(a != b for x, y in zip(old, new) for a, b in zip(x.split(","), y.split(",")))
    rows = sum(x != y for x, y in zip(old, new))
    print(f"trials.csv: {rows} of {len(old)} rows, {cells} cells differ between the engines")


if __name__ == "__main__":
    main()
