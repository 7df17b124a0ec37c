"""The order in which XLA:CPU's library dot sums w'' = w_us S^T (Eq. 5) on this processor.

    python benchmarks/dot_order.py [--cases 200] [--hidden 32]
    ASPJAX_NATIVE_MATH=1 python benchmarks/dot_order.py      # oneDNN's own choice of kernel

``trial._network_arrays`` computes the target weights w'' (Eq. 5, ``target_weights``) once
per trial, at the trial's padded 32 hidden units, as an XLA ``dot`` that the CPU backend
hands to the oneDNN library. oneDNN picks its kernel by the processor at run time, past
XLA's instruction-set cap; portable math caps it too (``ONEDNN_MAX_CPU_ISA=AVX2``,
aspjax.processor). For a sensitivity row with three or more nonzero entries (a dense
learned matrix, the uniform one) the order of that sum shows in the last bit: found
2026-12-20 on an AVX-512 EPYC, where oneDNN's AVX-512 kernel and its AVX2 kernel give
other bytes at 32 hidden units (not at 10 or 16), and the tune's held-out study run with
oneDNN capped at AVX2 differed from the committed one in 449 of 2,700 rows, the count the
AVX2 EPYC had shown (docs/metrics.md, Reproducibility).

This script computes w'' with the engine's program for ``--cases`` random dense matrices
(``--hidden`` x 5 touch weights, 16 x 5 sensitivities) and compares it bit for bit with
candidate orders of the sum over the 5 touch inputs: each permutation as a plain chain
(``acc + w_k s_k``) and as a chain of fused multiply-adds (``fma(w_k, s_k, acc)``,
emulated in float64: a product of two float32 is exact there, and the float64 sum rounded
to float32 is the fused result but for rare double roundings, so a count one or two short
of all cases is still that order). It prints the orders that match, with their counts, or
that none of one accumulator does (the kernel splits the sum).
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
    parser.add_argument("--hidden", type=int, default=32, help="hidden units (the trial pads its network to 32)")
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
        w = rng.normal(size=(args.hidden, 5)).astype(np.float32)
        s = rng.uniform(0.01, 1.0, size=(16, 5)).astype(np.float32)
        got = np.asarray(program(w, s))
        for order in orders:
            matches["fma", order] += np.array_equal(got, fma_chain(w, s, order))
            matches["plain", order] += np.array_equal(got, plain_chain(w, s, order))
    print(f"on {processor()} (model {model_number()}), {numerics.math_line()}, {args.cases} random dense cases of "
          f"w'' = w_us S^T at {args.hidden} hidden units:")
    found = [(n, kind, order) for (kind, order), n in matches.items() if n]
    for n, kind, order in sorted(found, reverse=True)[:5]:
        print(f"  {kind} chain over touch inputs {order}: {n} of {args.cases} cases bit for bit")
    if not found:
        print("  no chain of one accumulator matches: the kernel splits the sum")


if __name__ == "__main__":
    main()
