"""How many random starts (and seeds per start) configs/paper_starts.yaml needs: the power
argument, from pilot data only (the committed robustness study), fixed before that sweep runs.

Criterion, stated first: the verdicts read a 99 % interval (docs/metrics.md), and a
reduction can only be told to "agree" with the paper when its interval fits inside the
band, 30 percentage points wide (the paper's value ± 15). So we want the **median 99 %
two-stage interval width of the AR-1 and AR-0.01 reductions to be at most 20 points** (room
for the interval to sit inside the band), at the fewest trials.

Two pilots, and the design must meet the target under both: (a) the committed paper sweep's
three starts (this very geometry: bay, 0.9 m, 0.3 m; one of the three traps the AR-0 robot);
(b) the robustness study's six kinematic `bay` variants (widths 0.55 / 0.7 / 0.9 m, depths
0.1 / 0.3 m; 18 seeded random starts, most of which trap the AR-0 robot in the narrower
geometries). Each simulated experiment draws k starts from a pilot with replacement and n
of each start's 30 seeds without replacement, and computes the 99 % two-stage interval
(2,000 resamples) of both reductions; 100 experiments per (k, n).

    python configs/power_starts.py            # ~2 min on a 2-core machine

Over networks and starts (``--crossed``, issue 52): the same criterion for a design of N
networks x S starts x n seeds, the pilot being ``sweeps/paper_starts_pilot`` (10 networks x
10 starts x 4 seeds, configs/paper_starts_pilot.yaml). Each simulated experiment draws N of
the pilot's networks and S of its starts with replacement, independently, takes every
drawn (network, start) cell with n of its seeds (without replacement), and computes the
99 % pigeonhole interval (2,000 resamples) of both reductions; 50 experiments per design.

    python configs/power_starts.py --crossed  # ~5 min on a 2-core machine

For the studies (``--studies``: configs/robustness.yaml, rules.yaml, paradigms_robot.yaml),
designs of at least 5 networks x 20 starts, each variant its own design: the same width
target on the pilot, and the 99 % interval's coverage measured for the design on
``sweeps/paper_starts`` (aspjax/reports/coverage.py, resampling, 400 experiments), which
must lie within 2 points of 99 % for a verdict to be printed. The cheapest design that
meets both is the studies' design.

    python configs/power_starts.py --studies  # ~3 min on a 2-core machine
"""

from __future__ import annotations

import pathlib
import sys

import numpy as np

from aspjax.reports import statistics as st
from aspjax.reports.claims import _reduction
from aspjax.commands.report import load_results
from aspjax.reports.tables import crossing, unit_values

ROOT = pathlib.Path(__file__).resolve().parents[1]
PILOT = [f"bay w={w} d={d} drive=kinematic" for w in (0.55, 0.7, 0.9) for d in (0.1, 0.3)]
STARTS = (10, 20, 30, 40, 60)
SEEDS = (2, 4, 8)
TARGET = 20.0  # median 99 % interval width, percentage points
EXPERIMENTS = 100


def pilot_pool(folder: pathlib.Path, variants=None) -> dict[float, list[np.ndarray]]:
    """rate -> one array of collision counts per pilot start (its 30 seeds), of ``variants`` (all: None)."""
    res = load_results(folder).design()
    pool: dict[float, list[np.ndarray]] = {0.0: [], 0.01: [], 1.0: []}
    for v, name in enumerate(res.names):
        if variants is None or name in variants:
            view = res.variant(v)
            for rate in pool:
                pool[rate] += unit_values(view, "collisions", rate)
    return pool


def widths(pool, k: int, n: int, rng: np.random.Generator) -> dict[float, float]:
    """Median 99 % interval width of each reduction over simulated experiments of k starts x n seeds."""
    out = {}
    for rate in (0.01, 1.0):
        got = []
        for e in range(EXPERIMENTS):
            starts = rng.integers(0, len(pool[0.0]), k)
            arms = [[pool[r][s][rng.choice(len(pool[r][s]), n, replace=False)] for s in starts] for r in (0.0, rate)]
            _, lo, hi = st.cluster_bootstrap(arms, _reduction, rng, n_resamples=2000, level=st.VERDICT_CONFIDENCE)
            got.append(hi - lo)
        out[rate] = float(np.median(got))
    return out


CROSSED_DESIGNS = [(10, 30, 2), (10, 30, 4), (10, 40, 4), (10, 60, 2), (15, 40, 2), (20, 30, 2), (20, 40, 2)]
CROSSED_EXPERIMENTS = 50


def crossed_pool(folder: pathlib.Path) -> tuple[dict[float, list[list[np.ndarray]]], dict]:
    """rate -> [network][start] collision counts of the pilot's cells (its seeds), and the
    shares of the collisions' variance per factor at each rate."""
    res = load_results(folder).design()
    n_net, n_start = crossing(res)
    pool = {}
    for rate in (0.0, 0.01, 1.0):
        cells = unit_values(res, "collisions", rate)
        pool[rate] = [cells[i * n_start:(i + 1) * n_start] for i in range(n_net)]
    return pool, {rate: st.variance_shares(unit_values(res, "collisions", rate), (n_net, n_start)) for rate in res.config.rates}


def crossed_widths(pool, networks: int, starts: int, n: int, rng: np.random.Generator) -> dict[float, float]:
    """Median 99 % pigeonhole interval width of each reduction over simulated experiments."""
    n_net, n_start = len(pool[0.0]), len(pool[0.0][0])
    out = {}
    for rate in (0.01, 1.0):
        got = []
        for e in range(CROSSED_EXPERIMENTS):
            nets, sts = rng.integers(0, n_net, networks), rng.integers(0, n_start, starts)
            arms = [[pool[r][i][j][rng.choice(len(pool[r][i][j]), n, replace=False)] for i in nets for j in sts] for r in (0.0, rate)]
            _, lo, hi = st.cluster_bootstrap(arms, _reduction, rng, n_resamples=2000, level=st.VERDICT_CONFIDENCE, crossed=(networks, starts))
            got.append(hi - lo)
        out[rate] = float(np.median(got))
    return out


def main_crossed() -> int:
    pool, shares = crossed_pool(ROOT / "sweeps" / "paper_starts_pilot")
    for rate, share in shares.items():
        print(f"pilot AR {rate:g}: variance shares " + ", ".join(f"{k} {v:.2f}" for k, v in share.items()))
    rng = np.random.default_rng(0)
    print("| networks | starts | seeds | trials (x 5 ARs) | AR 0.01 / AR 1 width | meets the target |")
    print("|---|---|---|---|---|---|")
    for networks, starts, n in CROSSED_DESIGNS:
        w = crossed_widths(pool, networks, starts, n, rng)
        print(f"| {networks} | {starts} | {n} | {networks * starts * n * 5:,} | {w[0.01]:.1f} / {w[1.0]:.1f} | {'yes' if max(w.values()) <= TARGET else 'no'} |", flush=True)
    return 0


STUDY_DESIGNS = ((5, 20, 1), (5, 12, 2), (5, 20, 2), (5, 30, 1), (8, 20, 1), (10, 20, 1))


def main_studies() -> int:
    from aspjax.reports import coverage as cov

    pool, _ = crossed_pool(ROOT / "sweeps" / "paper_starts_pilot")
    reference = cov.read_reference(ROOT / "sweeps" / "paper_starts")
    rng = np.random.default_rng(0)
    print("| networks | starts | seeds | trials per variant (x 5 ARs) | AR 0.01 / AR 1 width | AR 0.01 / AR 1 coverage | meets both |")
    print("|---|---|---|---|---|---|---|")
    for networks, starts, n in STUDY_DESIGNS:
        w = crossed_widths(pool, networks, starts, n, rng)
        c = [cov.measured_coverage(reference, cov.Design(networks, starts, n), rate) for rate in (0.01, 1.0)]
        ok = max(w.values()) <= TARGET and all(cov.enough_units(x) for x in c)
        print(f"| {networks} | {starts} | {n} | {networks * starts * n * 5:,} | {w[0.01]:.1f} / {w[1.0]:.1f} | "
              f"{100 * c[0].covered:.1f} / {100 * c[1].covered:.1f} % | {'yes' if ok else 'no'} |", flush=True)
    return 0


def main() -> int:
    if "--crossed" in sys.argv[1:]:
        return main_crossed()
    if "--studies" in sys.argv[1:]:
        return main_studies()
    pilots = {"paper sweep (3 starts)": pilot_pool(ROOT / "sweeps" / "paper"),
              "robustness bay, kinematic (18 starts)": pilot_pool(ROOT / "sweeps" / "robustness", PILOT)}
    for name, pool in pilots.items():
        print(f"pilot {name}: AR-0 start means {np.round(sorted(u.mean() for u in pool[0.0]), 1).tolist()}")
    rng = np.random.default_rng(0)
    print("| starts | seeds | trials (x 5 ARs) | " + " | ".join(f"{p}: AR 0.01 / AR 1 width" for p in pilots) + " | meets the target |")
    print("|---|---|---|" + "---|" * len(pilots) + "---|")
    for k in STARTS:
        for n in SEEDS:
            w = [widths(pool, k, n, rng) for pool in pilots.values()]
            ok = max(max(x.values()) for x in w) <= TARGET
            print(f"| {k} | {n} | {k * n * 5} | " + " | ".join(f"{x[0.01]:.1f} / {x[1.0]:.1f}" for x in w) + f" | {'yes' if ok else 'no'} |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
