"""How often an interval covers, measured for a design (docs/metrics.md, "Coverage,
measured"): a reference study over networks and starts (``sweeps/paper_starts``) stands in
for the population, and experiments of the design's sizes (networks, starts, seeds per
cell) are drawn from it. Each is judged as the engine judges a run of that design (the
pigeonhole bootstrap over networks and starts, or the two-stage one over starts where the
design has one network), and the interval's coverage is the share of experiments whose
interval holds the reference's own estimate.

Two ways to draw an experiment from the reference:

- **subsampling**: networks and starts without replacement (a design no larger than the
  reference), seeds without replacement in each cell;
- **resampling**: networks and starts with replacement (any design, the reference's own
  size included: the double bootstrap of Davison & Hinkley 1997, ch. 3.9), seeds without
  replacement.

A design asks for at most as many seeds per cell as the reference has; more seeds are drawn
as many times over (the seeds of one cell are nearly repeats, docs/metrics.md).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from aspjax.reports import statistics as st
from aspjax.reports.tables import crossing, unit_values

#: A verdict is printed only where its interval's measured coverage is within this many
#: points of its stated level (issue 52); elsewhere the table says "too few units".
COVERAGE_TOLERANCE = 2.0
EXPERIMENTS = 400  # per design: a 99 % coverage's binomial standard error about 0.5 points
RESAMPLES = 1000  # of each experiment's interval


def _reduction(a: np.ndarray) -> np.ndarray:
    return 100.0 * (1.0 - a[..., 1] / a[..., 0])


class Design(NamedTuple):
    """The units per factor and seeds per cell of a run the engine judges."""

    networks: int
    starts: int
    seeds: int

    @classmethod
    def of(cls, res) -> "Design":
        """The design of a run (one variant's :class:`~aspjax.sweep.results.Results`)."""
        return cls(res.config.n_networks, len(res.config.pose_numbers), res.config.seeds)

    def __str__(self) -> str:
        return f"{self.networks} network{'s' if self.networks > 1 else ''} x {self.starts} starts x {self.seeds} seeds"


class Coverage(NamedTuple):
    design: Design
    level: float
    rate: float
    method: str  # "subsampling" or "resampling"
    covered: float  # share of experiments whose interval holds the reference's estimate
    experiments: int

    def interval(self) -> tuple[float, float]:
        """The 95 % Wilson interval of the coverage (a binomial share)."""
        return binomial_interval(round(self.covered * self.experiments), self.experiments)


def binomial_interval(hits: int, n: int, z: float = 1.959964) -> tuple[float, float]:
    """The Wilson score interval of ``hits`` of ``n`` (Wilson 1927)."""
    if n == 0:
        return (np.nan, np.nan)
    p = hits / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * np.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return (max(0.0, centre - half), min(1.0, centre + half))


def _cells(reference, rate: float) -> np.ndarray:
    """(networks, starts) object array of the reference's cells' collision counts at ``rate``."""
    n_net, n_start = crossing(reference)
    values = unit_values(reference, "collisions", rate)
    grid = np.empty((n_net, n_start), object)
    for i in range(n_net):
        for j in range(n_start):
            grid[i, j] = values[i * n_start + j]
    return grid


def measured_coverage(reference, design: Design, rate: float = 1.0, level: float = st.VERDICT_CONFIDENCE, method: str = "resampling",
                      experiments: int = EXPERIMENTS, seed: int = 0) -> Coverage:
    """The coverage of the ``level`` interval of the AR-``rate`` reduction against AR 0 for
    ``design``, measured on ``reference`` (a Results over networks and starts) by
    ``method`` (the module's doc)."""
    if crossing(reference) is None:
        raise ValueError("the reference study must replicate over networks (networks:)")
    base, at = _cells(reference, 0.0), _cells(reference, rate)
    truth = float(_reduction(np.array([np.concatenate(list(base.ravel())).mean(), np.concatenate(list(at.ravel())).mean()])))
    n_net, n_start = base.shape
    replace = method == "resampling"
    if not replace and (design.networks > n_net or design.starts > n_start):
        raise ValueError(f"subsampling needs a design within the reference's {n_net} networks x {n_start} starts, got {design}")
    rng = np.random.default_rng([seed, design.networks, design.starts, design.seeds, int(rate * 1e6), int(level * 1e4), replace])
    hits = 0
    for _ in range(experiments):
        nets = rng.choice(n_net, design.networks, replace=replace)
        starts = rng.choice(n_start, design.starts, replace=replace)

        def draw(cell):
            own = len(cell)
            picks = rng.choice(own, design.seeds, replace=False) if design.seeds <= own else rng.integers(0, own, design.seeds)
            return cell[picks]

        arms = [[draw(grid[i, j]) for i in nets for j in starts] for grid in (base, at)]
        crossed = (design.networks, design.starts) if design.networks > 1 else None
        _, lo, hi = st.cluster_bootstrap(arms, _reduction, rng, n_resamples=RESAMPLES, level=level, crossed=crossed)
        hits += bool(lo <= truth <= hi)
    return Coverage(design, level, rate, method, hits / experiments, experiments)


def enough_units(coverage: Coverage, tolerance: float = COVERAGE_TOLERANCE) -> bool:
    """Whether a verdict may be printed: the measured coverage within ``tolerance`` points of
    the stated level."""
    return abs(100.0 * (coverage.covered - coverage.level)) <= tolerance


def too_few_units(coverage: Coverage) -> str:
    """What a claims table says in place of a verdict whose interval's coverage is off."""
    return f"too few units (coverage {100 * coverage.covered:.0f} %)"


def coverage_lines(reference, designs: list[tuple[str, Design]], rates=(0.01, 1.0), method: str = "resampling",
                   experiments: int = EXPERIMENTS) -> list[str]:
    """A markdown table of the measured coverage of the verdicts' 99 % interval of each
    reduction for each named design, with its binomial interval and whether a verdict may
    be printed."""
    lines = [f"Coverage of the 99 % interval of the reductions against AR 0, measured by {method} the reference "
             f"({Design.of(reference)}; {experiments} experiments per design; the truth: the reference's own estimate).", "",
             "| design | units | " + " | ".join(f"AR {r:g}" for r in rates) + " | verdicts |", "|---|---|" + "---|" * len(rates) + "---|"]
    for name, design in designs:
        got = [measured_coverage(reference, design, rate, method=method, experiments=experiments) for rate in rates]
        cells = [f"{100 * c.covered:.1f} % [{100 * c.interval()[0]:.1f}, {100 * c.interval()[1]:.1f}]" for c in got]
        ok = all(enough_units(c) for c in got)
        lines.append(f"| {name} | {design} | " + " | ".join(cells) + f" | {'printed' if ok else too_few_units(min(got, key=lambda c: c.covered))} |")
    return lines
