"""Verdicts with the search as the unit (docs/tune.md). NumPy only.

A tune's K searches are independent replicates of one procedure, and each learned matrix is
tested on the same held-out units: (network, start) cells of reflex networks crossed with
(geometry, start) pairs. So a contrast is a (K, R, C) array, searches x networks x starts
(e.g. a trial's :func:`aspjax.tune.fitness.log_cost` under search k's matrix minus under
Table 1, on the same trial's noise), and its replicates draw the searches, the networks and
the starts, each with replacement and independently (the pigeonhole bootstrap of Owen
2007, one factor more). Reported:

- per search, the mean over units with its interval over networks and starts;
- for the population, the median search's mean, with its interval over searches, then
  networks and starts; and how many searches' own intervals lie below, above or across 0.

The verdict, stated before any run: ``better`` where the population's interval lies below
0, ``worse`` above, ``equivalent`` where it lies within +-``margin``, else ``unclear``.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

#: Replicates per interval.
RESAMPLES = 4000
BETTER, WORSE, EQUIVALENT, UNCLEAR = "better", "worse", "equivalent", "unclear"


class PopulationVerdict(NamedTuple):
    per_search: np.ndarray  # (K,) the mean over units
    per_search_low: np.ndarray  # (K,) its interval over networks and starts
    per_search_high: np.ndarray
    median: float  # the median search's mean
    low: float  # its interval over searches, then networks and starts
    high: float
    below: int  # searches whose own interval lies below 0
    above: int  # ... above 0
    verdict: str


def crossed_draws(rng: np.random.Generator, n: int, shape: tuple[int, int, int]):
    """(n, K), (n, R), (n, C) indices: searches, networks and starts, each drawn with replacement."""
    k, r, c = shape
    return rng.integers(0, k, (n, k)), rng.integers(0, r, (n, r)), rng.integers(0, c, (n, c))


def _unit_means(values: np.ndarray, rows: np.ndarray, cols: np.ndarray) -> np.ndarray:
    """(n, K) each search's mean over the drawn networks x starts (NaN cells left out)."""
    out = np.empty((len(rows), values.shape[0]))
    for b in range(len(rows)):
        with np.errstate(all="ignore"):
            out[b] = np.nanmean(values[:, rows[b]][:, :, cols[b]].reshape(values.shape[0], -1), axis=1)
    return out


def interval(replicates: np.ndarray, level: float) -> tuple[float, float]:
    """The percentile interval of ``replicates`` at ``level`` (NaN-free ones)."""
    x = replicates[np.isfinite(replicates)]
    if not len(x):
        return np.nan, np.nan
    a = (1 - level) / 2
    return float(np.quantile(x, a)), float(np.quantile(x, 1 - a))


def judge(low: float, high: float, margin: float) -> str:
    """The verdict of an interval: below 0 better, above worse, within +-margin equivalent."""
    if not (np.isfinite(low) and np.isfinite(high)):
        return UNCLEAR
    if high < 0:
        return BETTER
    if low > 0:
        return WORSE
    return EQUIVALENT if -margin <= low and high <= margin else UNCLEAR


def population_verdict(values: np.ndarray, rng: np.random.Generator, margin: float, level: float = 0.95,
                       n_resamples: int = RESAMPLES) -> PopulationVerdict:
    """The contrast ``values`` (K searches, R networks, C starts; NaN: a missing cell) judged
    with the search as the unit (the module's doc)."""
    values = np.asarray(values, np.float64)
    k, r, c = values.shape
    with np.errstate(all="ignore"):
        point = np.nanmean(values.reshape(k, -1), axis=1)
    searches, rows, cols = crossed_draws(rng, n_resamples, values.shape)
    units = _unit_means(values, rows, cols)  # (n, K): units drawn once, shared by the searches (crossed)
    own = np.array([interval(units[:, j], level) for j in range(k)])
    pooled = np.nanmedian(np.take_along_axis(units, searches, axis=1), axis=1)
    low, high = interval(pooled, level)
    return PopulationVerdict(point, own[:, 0], own[:, 1], float(np.median(point)), low, high, int((own[:, 1] < 0).sum()),
                             int((own[:, 0] > 0).sum()), judge(low, high, margin))


def rank_stability(first: np.ndarray, second: np.ndarray) -> float:
    """Spearman's rank correlation of one population's fitness on two independent draws (NaN
    where either scoring is constant: no ranking to compare)."""
    import scipy.stats

    if np.ptp(first) == 0 or np.ptp(second) == 0:
        return float("nan")
    return float(scipy.stats.spearmanr(first, second)[0])
