"""XLA:CPU's cost per kernel launch with an (almost) empty body, unprofiled.

    python benchmarks/dispatch_floor.py [--steps 20000] [--repeats 5] [--width 45]

A ``lax.scan`` of ``--steps`` iterations whose body is a chain of K steps
``x = x * (1 + 1e-3 max(x))`` on a ``--width``-element float32 vector (the sweep's block
of 45 trials): each step's reduction must finish before the next step's elementwise
kernel starts, so XLA cannot fuse the chain (elementwise chains, even with
``lax.optimization_barrier`` between them, it fuses into one kernel). The kernels each
iteration launches are counted in the optimized HLO; the time per iteration against that
count is the dispatch floor: what a kernel of almost no work costs. It is not one number:
per kernel it grows with the kernels per iteration (measured 2026-12-20: 16 ns at 4, 195
ns at 385), so the printout gives the cost per kernel at each length and at the chain
whose length is nearest the engine's. Compiled with the engine's options
(aspjax.numerics.COMPILER_OPTIONS), one CPU device, compile time apart, median of
``--repeats``. With the kernel count of the paper sweep's block-step
(benchmarks/profile_kernels.py: 297) this says how much of a step is launching kernels.
"""

from __future__ import annotations

import argparse
import pathlib
import re
import statistics
import sys
import time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1]))

import jax
import jax.numpy as jnp
import numpy as np

from aspjax import numerics

#: chain lengths timed (99: 298 kernels, the nearest to the engine's 297)
CHAIN = (1, 8, 32, 99, 128)
#: kernels per block-step of the paper sweep's chunk program (benchmarks/profile_kernels.py)
ENGINE_KERNELS = 297


def chain(kernels: int, steps: int):
    """``scan`` of ``steps`` iterations, each a chain of ``kernels`` reduce-then-scale steps."""
    def body(x, _):
        for _ in range(kernels):
            x = jax.lax.optimization_barrier(x * (1.0 + 1e-3 * jnp.max(x)))
        return x, None

    return numerics.jit(lambda x: jax.lax.scan(body, x, None, length=steps)[0])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=20000)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--width", type=int, default=45)
    args = parser.parse_args()
    from aspjax.processor import model_number, processor

    numerics.configure_process()
    x = jnp.ones(args.width, jnp.float32)
    per_iteration, launched = [], []
    print(f"on {processor()} (model {model_number()}), {jax.device_count()} device(s), width {args.width}")
    for k in CHAIN:
        fn = chain(k, args.steps)
        t0 = time.perf_counter()
        compiled = fn.lower(x).compile()
        compile_s = time.perf_counter() - t0
        text = compiled.as_text()
        body = text[text.index("%region_0"):] if "%region_0" in text else text  # the while body's instructions
        body = body[:body.index("\n}\n")]
        fusions = len(re.findall(r" fusion\(", body))
        compiled(x).block_until_ready()
        times = []
        for _ in range(args.repeats):
            t0 = time.perf_counter()
            compiled(x).block_until_ready()
            times.append(time.perf_counter() - t0)
        us = statistics.median(times) / args.steps * 1e6
        per_iteration.append(us)
        launched.append(fusions)
        print(f"  chain of {k:>3}: {fusions:>4} kernels per iteration (optimized HLO), {us:8.3f} us per iteration = "
              f"{us / fusions * 1e3:6.1f} ns per kernel (compile {compile_s:.2f} s)")
    nearest = int(np.argmin(np.abs(np.array(launched) - ENGINE_KERNELS)))
    floor = per_iteration[nearest] / launched[nearest]
    print(f"dispatch floor at {launched[nearest]} kernels per iteration: {floor * 1e3:.0f} ns per kernel; the paper sweep's "
          f"{ENGINE_KERNELS} kernels per block-step of 45 trials would spend {ENGINE_KERNELS * floor:.1f} us per block-step = "
          f"{ENGINE_KERNELS * floor / 45:.2f} core-us per env-step launching kernels")


if __name__ == "__main__":
    main()
