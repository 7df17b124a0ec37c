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

And a third, free of the reference's own units: **synthetic** experiments from a crossed
model fitted to the reference (:func:`fit_crossed`, a Gaussian copula: network, start and
interaction effects with their covariance over the two arms, fitted to the ranks of the
reference's cell means, mapped back through those cell means and their seed deviations),
whose true reduction is known exactly.
"""

from __future__ import annotations

import csv
import hashlib
import pathlib
from typing import NamedTuple

import numpy as np
import scipy.stats

from aspjax.compile_cache import stored_numbers
from aspjax.reports import statistics as st
from aspjax.reports.copula import CrossedModel, fit_crossed, reduction  # noqa: F401 (the coverage's names)
from aspjax.reports.tables import crossing, unit_values


#: A verdict is printed only where its interval's measured coverage is within this many
#: points of its stated level (issue 52); elsewhere the table says "too few units".
COVERAGE_TOLERANCE = 2.0
EXPERIMENTS = 400  # per design: a 99 % coverage's binomial standard error about 0.5 points
RESAMPLES = 1000  # of each experiment's interval


class Design(NamedTuple):
    """The units per factor and seeds per cell of a run the engine judges."""

    networks: int
    starts: int
    seeds: int

    @classmethod
    def of(cls, res) -> "Design":
        """The design of a run (one variant's :class:`~aspjax.sweep.results.Results`)."""
        return cls.of_config(res.config)

    @classmethod
    def of_config(cls, config) -> "Design":
        """The design of a run of ``config`` (one variant's :class:`~aspjax.sweep.config.SweepConfig`)."""
        return cls(config.n_networks, len(config.pose_numbers), config.seeds)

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


def binomial_interval(hits: int, n: int) -> tuple[float, float]:
    """The 95 % Wilson score interval of ``hits`` of ``n`` (Wilson 1927; ``scipy.stats.binomtest``)."""
    if n == 0:
        return (np.nan, np.nan)
    ci = scipy.stats.binomtest(int(hits), int(n)).proportion_ci(0.95, method="wilson")
    return (float(ci.low), float(ci.high))


def reference_cells(res, rates=(0.0, 0.01, 1.0)) -> dict[float, np.ndarray]:
    """rate -> (networks, starts) object array of each cell's collision counts (its seeds), of
    a run over networks (``res``)."""
    out = {}
    for rate in rates:
        grid = np.empty(np.prod(crossing(res)), object)
        grid[:] = unit_values(res, "collisions", rate)  # network-major cells
        out[rate] = grid.reshape(crossing(res))
    return out


def read_reference(folder: pathlib.Path, rates=(0.0, 0.01, 1.0)) -> dict[float, np.ndarray]:
    """:func:`reference_cells` of a committed folder's trials.csv (its ``network``,
    ``start_pose``, ``rate``, ``seed``, ``collisions`` and ``failed`` columns; failed trials
    left out, and the placebo's fresh rate-0 runs: seeds past those of the other rates),
    read with the csv module alone."""
    with open(pathlib.Path(folder) / "trials.csv", newline="") as f:
        rows = [r for r in csv.DictReader(f) if r["failed"] == "0"]
    design_seeds = max((int(r["seed"]) for r in rows if float(r["rate"]) != 0.0), default=None)
    rows = [r for r in rows if design_seeds is None or int(r["seed"]) <= design_seeds]
    if not rows or "network" not in rows[0]:
        raise ValueError(f"{folder}: the reference study must replicate over networks (a network column in trials.csv)")
    networks = list(dict.fromkeys(r["network"] for r in rows))
    starts = list(dict.fromkeys(r["start_pose"] for r in rows))
    out = {}
    for rate in rates:
        grid = np.empty((len(networks), len(starts)), object)
        cells: dict = {}
        for r in rows:
            if abs(float(r["rate"]) - rate) < 1e-12:
                cells.setdefault((r["network"], r["start_pose"]), []).append((int(r["seed"]), float(r["collisions"])))
        for i, n in enumerate(networks):
            for j, p in enumerate(starts):
                grid[i, j] = np.array([v for _, v in sorted(cells.get((n, p), []))], np.float64)
        out[rate] = grid
    return out


def measured_coverage(reference: dict[float, np.ndarray], design: Design, rate: float = 1.0, level: float = st.VERDICT_CONFIDENCE,
                      method: str = "resampling", experiments: int = EXPERIMENTS, seed: int = 0) -> Coverage:
    """The coverage of the ``level`` interval of the AR-``rate`` reduction against AR 0 for
    ``design``, measured on ``reference`` (:func:`reference_cells` or
    :func:`read_reference`) by ``method`` (the module's doc)."""
    return grid_coverage([reference[0.0], reference[rate]], reduction, design, level, method, experiments,
                         seed=(seed, int(rate * 1e6)), rate=rate)


def grid_coverage(grids: list[np.ndarray], effect, design: Design, level: float = st.VERDICT_CONFIDENCE, method: str = "resampling",
                  experiments: int = EXPERIMENTS, seed: tuple[int, ...] = (0,), rate: float = np.nan) -> Coverage:
    """The coverage of the ``level`` interval of ``effect`` (of the arms' pooled means: (B,
    arms) -> (B,)) for ``design``, measured on ``grids``: one (networks, starts) object array
    of each cell's values per arm, the cells aligned, by ``method`` (the module's doc). The
    truth is ``effect`` of the grids' own pooled means. ``seed``: the draws' (first, then after the design's sizes)."""
    truth = float(effect(np.array([[np.concatenate(list(g.ravel())).mean() for g in grids]]))[0])
    n_net, n_start = grids[0].shape
    replace = method == "resampling"
    if not replace and (design.networks > n_net or design.starts > n_start):
        raise ValueError(f"subsampling needs a design within the reference's {n_net} networks x {n_start} starts, got {design}")
    rng = np.random.default_rng([seed[0], design.networks, design.starts, design.seeds, *seed[1:], int(level * 1e4), replace])

    def experiment():
        nets = rng.choice(n_net, design.networks, replace=replace)
        starts = rng.choice(n_start, design.starts, replace=replace)

        def draw(cell):
            own = len(cell)
            if own == design.seeds == 1:  # rng.choice(1, 1, replace=False) draws nothing: the same numbers, faster
                return cell
            return cell[rng.choice(own, design.seeds, replace=False) if design.seeds <= own else rng.integers(0, own, design.seeds)]

        return [[draw(grid[i, j]) for i in nets for j in starts] for grid in grids]

    return _coverage(experiment, effect, truth, design, level, rng, experiments, rate, method)


def _coverage(experiment, effect, truth: float, design: Design, level: float, rng: np.random.Generator, experiments: int,
              rate: float, method: str) -> Coverage:
    """The share of ``experiments`` draws of ``experiment()`` (one experiment's arms) whose ``level``
    interval of ``effect``, judged as the engine judges ``design``, holds ``truth``."""
    crossed = (design.networks, design.starts) if design.networks > 1 else None
    hits = 0
    for _ in range(experiments):
        arms = experiment()
        with np.errstate(all="ignore"):
            _, lo, hi = st.cluster_bootstrap(arms, effect, rng, n_resamples=RESAMPLES, level=level, crossed=crossed)
        hits += bool(lo <= truth <= hi)
    return Coverage(design, level, rate, method, hits / experiments, experiments)


def synthetic_coverage(reference: dict[float, np.ndarray], design: Design, rate: float = 1.0, level: float = st.VERDICT_CONFIDENCE,
                       experiments: int = EXPERIMENTS, seed: int = 0) -> Coverage:
    """The coverage of the ``level`` interval of the AR-``rate`` reduction for ``design`` on
    synthetic experiments of :func:`fit_crossed` fitted to ``reference``, judged as the engine
    judges the design; the truth is the model's own (:meth:`CrossedModel.truth`)."""
    model = fit_crossed(reference[0.0], reference[rate])
    rng = np.random.default_rng([seed, design.networks, design.starts, design.seeds, int(rate * 1e6), int(level * 1e4), 2])
    return _coverage(lambda: model.draw(design, rng), reduction, model.truth(), design, level, rng, experiments, rate, "synthetic")


def enough_units(coverage: Coverage, tolerance: float = COVERAGE_TOLERANCE) -> bool:
    """Whether a verdict may be printed: the measured coverage within ``tolerance`` points of its level."""
    return within_tolerance(100.0 * coverage.covered, coverage.level, tolerance)


def within_tolerance(coverage_pct: float, level: float = st.VERDICT_CONFIDENCE, tolerance: float = COVERAGE_TOLERANCE) -> bool:
    """Whether a coverage (in %) is within ``tolerance`` points of ``level``."""
    return abs(coverage_pct - 100.0 * level) <= tolerance


def too_few_units(coverage_pct: float) -> str:
    """What a claims table says in place of a verdict whose interval's coverage (in %) is off."""
    return f"{st.TOO_FEW_UNITS} (coverage {coverage_pct:.0f} %)"


def coverage_lines(reference: dict[float, np.ndarray], designs: list[tuple[str, Design]], rates=(0.01, 1.0),
                   methods=("resampling", "synthetic"), experiments: int = EXPERIMENTS) -> list[str]:
    """A markdown table of the measured coverage of the verdicts' 99 % interval of each
    reduction for each named design, by each of ``methods`` ("subsampling", "resampling":
    :func:`measured_coverage`; "synthetic": :func:`synthetic_coverage`), with its binomial
    interval, and whether a verdict may be printed (by the first method, as the reports
    judge); ``reference``: :func:`read_reference` or :func:`reference_cells`."""
    n_net, n_start = reference[0.0].shape
    seeds = min(len(c) for c in reference[0.0].ravel())
    measure = lambda m, d, r: (synthetic_coverage(reference, d, r, experiments=experiments) if m == "synthetic"
                               else measured_coverage(reference, d, r, method=m, experiments=experiments))
    lines = [f"Coverage of the 99 % interval of the reductions against AR 0, measured on the reference ({Design(n_net, n_start, seeds)}) "
             f"by {' and by '.join(methods)} ({experiments} experiments per design and method; the truth: the reference's own estimate, "
             "or the synthetic model's, exact). A verdict is printed where the first is within "
             f"{COVERAGE_TOLERANCE:g} points of 99 % (docs/metrics.md, \"Coverage, measured\").", "",
             "| design | units | " + " | ".join(f"AR {r:g}, {m}" for r in rates for m in methods) + " | verdicts |",
             "|---|---|" + "---|" * (len(rates) * len(methods)) + "---|"]
    for name, design in designs:
        got = {(r, m): measure(m, design, r) for r in rates for m in methods}
        cells = [f"{100 * c.covered:.1f} % [{100 * c.interval()[0]:.1f}, {100 * c.interval()[1]:.1f}]" for c in got.values()]
        judged = [got[r, methods[0]] for r in rates]
        ok = all(enough_units(c) for c in judged)
        lines.append(f"| {name} | {design} | " + " | ".join(cells) + f" | {'printed' if ok else too_few_units(100 * min(c.covered for c in judged))} |")
    return lines


def coverage_summary(design: str, values: list[float]) -> str:
    """One design's measured coverage (in %) over the variants of a study that have it: one
    value, or the median and range, and in how many it lets a verdict be printed."""
    ok = sum(within_tolerance(v) for v in values)
    if len(set(values)) == 1:
        return f"{design}: {values[0]:.1f} % ({len(values)} variant{'s' if len(values) > 1 else ''})"
    return (f"{design}: median {np.median(values):.1f} % (from {min(values):.1f} to {max(values):.1f} %) over {len(values)} variants, "
            f"within {COVERAGE_TOLERANCE:g} points of 99 % in {ok}")


#: The committed study over networks and starts that a one-network run's coverage is
#: measured on (its trials.csv): ``sweeps/paper_starts`` of the working folder where there is
#: one (a regeneration's workspace makes it first: sweeps/MANIFEST.yaml), else the clone's.
REFERENCE = pathlib.Path("sweeps") / "paper_starts"
CLONE_REFERENCE = pathlib.Path(__file__).resolve().parents[2] / "sweeps" / "paper_starts"
_MEASURED: dict = {}


def reference_folder() -> pathlib.Path | None:
    """Where the reference study is (:data:`REFERENCE`, else :data:`CLONE_REFERENCE`); None: nowhere."""
    for folder in (REFERENCE, CLONE_REFERENCE):
        if (folder / "trials.csv").is_file():
            return folder.resolve()
    return None


def reference_coverage(design: Design, rates=(0.01, 1.0)) -> Coverage | None:
    """The lowest measured coverage, over the reductions at ``rates``, of the verdicts' 99 %
    interval for ``design``, on :func:`reference_folder` by resampling (None: no reference)."""
    folder = reference_folder()
    if folder is None:
        return None
    stat = (folder / "trials.csv").stat()
    version = ("digest", str(folder), stat.st_mtime_ns, stat.st_size)
    if version not in _MEASURED:  # read and hashed once per version of the file, not once per claim
        _MEASURED[version] = hashlib.sha256((folder / "trials.csv").read_bytes()).hexdigest()
    key = ("reference", _MEASURED[version])
    # the same reference and design measure the same coverage on every run: kept in the
    # CLIs' cache folder too (compile_cache.stored_numbers), 1.8 s of a warm paper sweep
    description = {"reference": key[1], "design": list(design), "rates": list(rates), "level": st.VERDICT_CONFIDENCE,
                   "experiments": EXPERIMENTS, "resamples": RESAMPLES}

    def measure() -> list:
        found = _kept(key, design, rates, lambda: read_reference(folder))
        return [found.level, found.rate, found.covered, found.experiments]

    level, rate, covered, experiments = stored_numbers("coverage", description, measure)
    return Coverage(design, level, rate, "resampling", covered, int(experiments))


def _kept(key, design: Design, rates, cells) -> Coverage:  # measured once per (reference, design, rates)
    if (key, design, rates) not in _MEASURED:
        if key not in _MEASURED:
            _MEASURED[key] = cells()
        got = [measured_coverage(_MEASURED[key], design, rate) for rate in rates]
        _MEASURED[(key, design, rates)] = min(got, key=lambda c: c.covered)
    return _MEASURED[(key, design, rates)]


def design_coverage(res, rates=(0.01, 1.0)) -> Coverage | None:
    """The lowest measured coverage, over the reductions at ``rates``, of the verdicts' 99 %
    interval for the design of ``res`` (one variant): measured on ``res`` itself by
    resampling where it replicates over two or more networks (a double bootstrap of its own
    networks and starts), else on :func:`reference_folder`; None where there is no reference to
    measure on. Kept per (reference, design) for the process: a study's variants share it."""
    rates = _judged_rates(res.config, rates)
    if not rates:
        return None
    if _on_reference(res.config):
        return reference_coverage(Design.of(res), rates)
    return _kept(("own", res.config.statistics_key(), len(res.ids)), Design.of(res), rates, lambda: reference_cells(res, (0.0, *rates)))


def measure_ahead(config, rates=(0.01, 1.0)) -> None:
    """What :func:`design_coverage` will read from the reference folder for a run of
    ``config``, measured now (kept as it keeps it): nothing where it would measure on the
    run itself or measure nothing. For work done ahead (:func:`aspjax.reports.report.prepare`)."""
    rates = _judged_rates(config, rates)
    if rates and _on_reference(config):
        reference_coverage(Design.of_config(config), rates)


def _judged_rates(config, rates) -> tuple:  # the reductions judged: rates of the run, against its rate 0
    return tuple(r for r in rates if r in config.rates and 0.0 in config.rates)


def _on_reference(config) -> bool:  # one network: its coverage is measured on the reference folder
    return config.network_seeds is None or config.n_networks == 1
