"""How often the tune's verdict interval over searches covers the truth, for the committed
design (K searches x R networks x C starts) and variance components read from a tune folder.

    python benchmarks/tune_coverage.py sweeps/tune [--replications 400] [--contrast learned_vs_table1]

The model is the crossed random model the bootstrap assumes: a contrast's value in cell
(k, r, c) is mu + search_k + network_r + start_c + (search x unit)_krc, each normal with
the variance measured on the folder's contrast (method of moments). The truth is mu, the
population's median search. Prints the coverage of the interval at the level heldout.md
prints (aspjax.tune.summary.FAMILY_LEVEL), with its binomial 95 % interval, and how often
the verdict is not `unclear` when mu = 0 (a false alarm: `better` or `worse`).
"""

from __future__ import annotations

import argparse
import pathlib
import sys

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1]))

from aspjax.tune.population import BETTER, WORSE, population_verdict  # noqa: E402
from aspjax.tune.summary import CONTRASTS, FAMILY_LEVEL, contrast_values, trial_values  # noqa: E402


def components(values: np.ndarray) -> dict[str, float]:
    """Method-of-moments variances of the crossed model (negative estimates set to 0)."""
    k, r, c = values.shape
    x = values - np.nanmean(values)
    search, network, start = np.nanmean(x, (1, 2)), np.nanmean(x, (0, 2)), np.nanmean(x, (0, 1))
    resid = x - search[:, None, None] - network[None, :, None] - start[None, None, :]
    s2 = float(np.nanvar(resid) * (k * r * c) / max(1, (k - 1) * (r * c - 1)))
    return {"search": max(0.0, float(np.var(search, ddof=1)) - s2 / (r * c)), "network": max(0.0, float(np.var(network, ddof=1)) - s2 / (k * c)),
            "start": max(0.0, float(np.var(start, ddof=1)) - s2 / (k * r)), "residual": s2}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("folder", help="an aspjax-tune folder, e.g. sweeps/tune")
    parser.add_argument("--replications", type=int, default=400)
    parser.add_argument("--contrast", default="learned_vs_table1", choices=[c[0] for c in CONTRASTS])
    args = parser.parse_args()
    from aspjax.commands.report import load_results
    from aspjax.commands.tune import read_learned
    from aspjax.tune.config import load_tune_config
    from aspjax.tune.heldout import read_distractors_csv

    folder = pathlib.Path(args.folder)
    tune = load_tune_config(folder / "resolved.yaml")
    res = load_results(folder / "heldout")
    searches, _, _ = read_learned(folder / "learned.csv")
    row = next(r for r in CONTRASTS if r[0] == args.contrast)
    values = trial_values(tune, res, read_distractors_csv(folder / "heldout" / "distractors.csv"))
    data = contrast_values(res, values, searches, tune.training.rate, row)  # the cells heldout.md's verdict reads
    var = components(data)
    k, r, c = data.shape
    rng = np.random.default_rng(20261224)
    covered = alarms = 0
    for _ in range(args.replications):
        sim = (rng.normal(0, np.sqrt(var["search"]), (k, 1, 1)) + rng.normal(0, np.sqrt(var["network"]), (1, r, 1))
               + rng.normal(0, np.sqrt(var["start"]), (1, 1, c)) + rng.normal(0, np.sqrt(var["residual"]), (k, r, c)))
        v = population_verdict(sim, rng, row[4], FAMILY_LEVEL, n_resamples=1000)
        covered += v.low <= 0.0 <= v.high
        alarms += v.verdict in (BETTER, WORSE)
    n = args.replications
    half = 1.96 * np.sqrt(covered / n * (1 - covered / n) / n)
    print(f"{args.contrast}: {k} searches x {r} networks x {c} starts; variance components "
          + ", ".join(f"{name} {v:.4g}" for name, v in var.items()))
    print(f"coverage of the {100 * FAMILY_LEVEL:g} % interval: {100 * covered / n:.1f} % [{100 * max(0.0, covered / n - half):.1f}, "
          f"{100 * min(1.0, covered / n + half):.1f}] over {n} replications; false alarms at no effect {100 * alarms / n:.1f} %")
    return 0


if __name__ == "__main__":
    sys.exit(main())
