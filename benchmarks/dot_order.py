"""The order in which XLA:CPU's library dot sums w'' = w_us S^T (Eq. 5) on this processor.

    python benchmarks/dot_order.py [--cases 200]

``trial._network_arrays`` computes the target weights w'' (Eq. 5, ``target_weights``) once
per trial, as an XLA ``dot`` that the CPU backend hands to a library kernel. The ISA cap of
portable math (``--xla_cpu_max_isa=AVX2``, aspjax.numerics) applies to the code XLA
generates, not to that kernel, which picks its own code for the processor at run time; so
for a sensitivity row with three or more nonzero entries (a dense learned matrix, the
uniform one), where the order of the sum shows in the last bit, w'' can differ from one
processor to another. Table 1's rows have at most two nonzero entries, and its sweeps
agree on every processor seen so far (docs/metrics.md, Reproducibility).

This script computes w'' with the engine's program for ``--cases`` random dense matrices
(hidden x 5 touch weights, 16 x 5 sensitivities) and compares it bit for bit with the
candidate orders of the sum over the 5 touch inputs: each permutation as a plain chain
(``acc + w_k s_k``) and as a chain of fused multiply-adds (``fma(w_k, s_k, acc)``,
emulated in float64: a product of two float32 is exact there, and the float64 sum rounded
to float32 is the fused result but for rare double roundings, so a count one or two short
of all cases is still that order). It prints the orders that match, with their counts. Run it on two processors: where the matching order
differs, that dot is the operation that parts them.
"""

from __future__ import annotations

import argparse
import itertools
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1]))

import numpy as np


def fma_chain(w: np.ndarray, s: np.ndarray, order: tuple[int, ...]) -> np.ndarray:
    """w @ s.T summed in ``order`` as fused multiply-adds: each step rounds once to float32."""
    acc = np.zeros((w.shape[0], s.shape[0]), np.float32)
    for k in order:
        acc = (acc.astype(np.float64) + w[:, None, k].astype(np.float64) * s[None, :, k].astype(np.float64)).astype(np.float32)
    return acc


def plain_chain(w: np.ndarray, s: np.ndarray, order: tuple[int, ...]) -> np.ndarray:
    """w @ s.T summed in ``order``, each product and each sum rounded to float32."""
    acc = np.zeros((w.shape[0], s.shape[0]), np.float32)
    for k in order:
        acc = acc + w[:, None, k] * s[None, :, k]
    return acc


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", type=int, default=200)
    args = parser.parse_args()
    from aspjax import numerics
    from aspjax.plasticity import target_weights
    from aspjax.processor import model_number, processor

    numerics.configure_process()
    program = numerics.jit_small(target_weights)  # as trial._network_arrays compiles it
    rng = np.random.default_rng(0)
    orders = list(itertools.permutations(range(5)))
    matches = {(kind, order): 0 for kind in ("fma", "plain") for order in orders}
    for _ in range(args.cases):
        w = rng.normal(size=(10, 5)).astype(np.float32)
        s = rng.uniform(0.01, 1.0, size=(16, 5)).astype(np.float32)
        got = np.asarray(program(w, s))
        for order in orders:
            matches["fma", order] += np.array_equal(got, fma_chain(w, s, order))
            matches["plain", order] += np.array_equal(got, plain_chain(w, s, order))
    print(f"on {processor()} (model {model_number()}), {args.cases} random dense cases of w'' = w_us S^T:")
    found = [(n, kind, order) for (kind, order), n in matches.items() if n]
    for n, kind, order in sorted(found, reverse=True)[:5]:
        print(f"  {kind} chain over touch inputs {order}: {n} of {args.cases} cases bit for bit")
    if not found:
        print("  no chain of one accumulator matches: the kernel splits the sum")


if __name__ == "__main__":
    main()
