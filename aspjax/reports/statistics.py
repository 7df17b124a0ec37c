"""Intervals over the independent units, and the verdict rule that reads them
(docs/metrics.md, "Verdicts and their intervals").

A trial is (variant, start pose, rate, seed). The seeds of one start vary only the sensor
and slip noise and are nearly repeats, so the independent units are the start poses (in a
study pooled over arenas, the (arena, start) pairs). Two kinds of interval:

- **over seeds**, within one start: :func:`seed_intervals`, ``scipy.stats.bootstrap``
  (BCa) on the seeds of that start;
- **over units**, pooled: :func:`cluster_bootstrap`, the two-stage (hierarchical)
  bootstrap of Saravanan, Berman & Sober (2020) and Davison & Hinkley (1997, ch. 3.8):
  resample the units with replacement, then the seeds within each chosen unit, compute
  the statistic on the pooled resample. A contrast between rates (the "arms") resamples
  every arm's trials inside the same chosen units, so the pairing by start is kept.
  Percentile intervals.

Robust aggregates: the median and the IQM (rliable's, Agarwal et al. 2021: ``trim_mean(x, 0.25)``).

Every generator is seeded from the config's ``base_seed`` and the names of what it
estimates (:func:`stream`), so an interval does not depend on which others are computed.
"""

from __future__ import annotations

import warnings
import zlib
from typing import Callable, Sequence

import numpy as np
import scipy.stats

CONFIDENCE = 0.95  # the level of the tables' intervals
#: The level of the intervals a verdict reads: 99 %, not 95 %, because at 95 % the placebo
#: of "AR 0.001 worse than the other positive ARs" came out "opposite" in 10.9 % of the
#: robustness study's placebos (the plan fixed in docs/metrics.md before: raise the level
#: for every claim; at 99 % it is 2.5 %).
VERDICT_CONFIDENCE = 0.99
RESAMPLES = 10_000  # bootstrap resamples of an interval that is printed
SLICE_ELEMENTS = 1_000_000  # values a bootstrap holds at once (resample_arms; scipy's BCa half of it: its jackknife and resamples hold copies)
PLACEBO_RESAMPLES = 2_000  # of each placebo split's interval (it is judged, not printed)

#: The verdicts of a claim, from its effect's interval (:func:`verdict`).
AGREES, OTHER_SIZE, NO_EFFECT, OPPOSITE, INCONCLUSIVE = "agrees", "other size, same direction", "no effect", "opposite", "inconclusive"
VERDICTS = (AGREES, OTHER_SIZE, NO_EFFECT, OPPOSITE, INCONCLUSIVE)
#: What a claims table reports in place of a verdict where the interval's coverage, measured
#: for the design (:mod:`aspjax.reports.coverage`), is not within 2 points of its level.
TOO_FEW_UNITS = "too few units"
REPORTED_VERDICTS = VERDICTS + (TOO_FEW_UNITS,)
#: The verdicts that are false alarms when nothing changed (the placebo's): every verdict
#: that says something changed ("other size, same direction" too, stricter than agrees /
#: opposite alone).
FALSE_ALARMS = (AGREES, OTHER_SIZE, OPPOSITE)
#: |effect| below this (in the effect's unit: % or percentage points) is "no effect".
NO_EFFECT_MARGIN = 15.0
#: The unit of a pooled interval, as the tables name it.
UNIT = "start poses (two-stage bootstrap: starts, then seeds)"
#: ... and of a run over several networks, crossed with the starts.
CROSSED_UNIT = "networks x start poses (pigeonhole bootstrap: networks and starts, then seeds)"


def stream(base_seed: int, *names) -> np.random.Generator:
    """A generator for one estimate, from the config's seed and the estimate's names."""
    return np.random.default_rng([int(base_seed), *(zlib.crc32(str(n).encode()) for n in names)])


def iqm(x, axis=-1):
    """Interquartile mean: the mean of the middle 50 % (rliable's IQM)."""
    return scipy.stats.trim_mean(x, 0.25, axis=axis)


def _sorted_rows_stat(rows: np.ndarray, kind: str, absent: bool | None = None) -> np.ndarray:
    """``kind`` ("mean", "std", "median", "iqm") of each row of (B, m), NaN meaning absent
    (a row with nothing present: NaN). ``absent``: whether to take the path for absent
    values (default: where any value is NaN), so that slices of one batch agree with it."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # rows of absent values (a start whose trials all failed)
        return _rows_stat(rows, kind, bool(np.isnan(rows).any()) if absent is None else absent)


def _rows_stat(rows: np.ndarray, kind: str, absent: bool) -> np.ndarray:
    if kind == "mean":
        return np.nanmean(rows, axis=1) if absent else rows.mean(axis=1)
    if kind == "std":  # the sample std
        return np.nanstd(rows, axis=1, ddof=1) if absent else rows.std(axis=1, ddof=1)
    valid = ~np.isnan(rows)
    if not absent:
        return np.median(rows, axis=1) if kind == "median" else iqm(rows, axis=1)
    if kind == "median":
        return np.nanmedian(rows, axis=1)
    s = np.sort(rows, axis=1)  # NaN last
    count = valid.sum(axis=1)
    cut = (0.25 * count).astype(np.int64)  # scipy.stats.trim_mean's cut
    cs = np.concatenate([np.zeros((len(s), 1)), np.cumsum(np.nan_to_num(s), axis=1)], axis=1)
    r = np.arange(len(s))
    with np.errstate(invalid="ignore", divide="ignore"):
        return (cs[r, count - cut] - cs[r, cut]) / (count - 2 * cut)


def aggregate(values: np.ndarray, kind: str = "mean") -> float:
    """``kind`` of one pooled sample (NaN if empty)."""
    values = np.asarray(values, np.float64)
    return float(_sorted_rows_stat(values[None, :], kind)[0]) if values.size else float("nan")


def seed_intervals(rows: Sequence[np.ndarray], rng: np.random.Generator | int, statistic: str = "mean") -> np.ndarray:
    """(G, 2) 95 % BCa intervals of ``statistic`` ("mean", "median", "iqm") of each sample
    in ``rows`` (the seeds of one start each), by ``scipy.stats.bootstrap``. Samples of
    equal size go to scipy as one batch (it draws the same resample indices for every row,
    so each row's interval is scipy's for that row alone with the same ``rng``). A constant
    sample gets its value twice (BCa is undefined there); fewer than 2 values, NaN."""
    fn = {"mean": np.mean, "median": np.median, "iqm": iqm}[statistic]
    out = np.full((len(rows), 2), np.nan)
    by_size: dict[int, list[int]] = {}
    for g, r in enumerate(rows):
        by_size.setdefault(len(r), []).append(g)
    seed = rng if isinstance(rng, (int, np.integer)) else int(rng.integers(2**63))
    for n, members in by_size.items():
        if n < 2:
            continue
        data = np.asarray([rows[g] for g in members], np.float64)
        constant = np.all(data == data[:, :1], axis=1)
        lo, hi = data[:, 0].copy(), data[:, 0].copy()
        vary = ~constant & np.all(np.isfinite(data), axis=1)
        if vary.any():
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")  # degenerate BCa rows warn; they fall back below
                ci = scipy.stats.bootstrap((data[vary],), lambda x, axis: fn(x, axis=axis), vectorized=True, axis=-1, n_resamples=RESAMPLES,
                                           confidence_level=CONFIDENCE, method="BCa", rng=np.random.default_rng(seed),
                                           batch=max(1, SLICE_ELEMENTS // 2 // max(1, vary.sum() * n))).confidence_interval
            lo[vary], hi[vary] = ci.low, ci.high
        lo = np.where(np.all(np.isfinite(data), axis=1), lo, np.nan)
        hi = np.where(np.all(np.isfinite(data), axis=1), hi, np.nan)
        out[members, 0], out[members, 1] = lo, hi
    return out


def seed_contrast_interval(effect: Callable[..., np.ndarray], samples: Sequence[np.ndarray], rng: np.random.Generator | int,
                           level: float = CONFIDENCE) -> tuple[float, float]:
    """BCa interval (at ``level``) of a contrast between independent samples of one start (e.g. a
    reduction: rate x's seeds against rate 0's), ``effect(*means) -> value``, by
    ``scipy.stats.bootstrap`` with each sample resampled on its own, in batches of SLICE_ELEMENTS
    values (memory flat; to 50 seeds a sample one batch, the unbatched draw). Where BCa is
    undefined (constant samples) the point value twice."""
    samples = [np.asarray(s, np.float64) for s in samples]
    with np.errstate(all="ignore"):
        point = float(effect(*(s.mean() for s in samples))) if all(len(s) for s in samples) else np.nan
    if any(len(s) < 2 for s in samples):
        return (np.nan, np.nan)
    seed = rng if isinstance(rng, (int, np.integer)) else int(rng.integers(2**63))
    with warnings.catch_warnings(), np.errstate(all="ignore"):
        warnings.simplefilter("ignore")
        ci = scipy.stats.bootstrap(samples, lambda *xs, axis: effect(*(x.mean(axis=axis) for x in xs)), vectorized=True, axis=-1,
                                   n_resamples=RESAMPLES, confidence_level=level, method="BCa", rng=np.random.default_rng(seed),
                                   batch=max(1, SLICE_ELEMENTS // sum(len(s) for s in samples))).confidence_interval
    lo, hi = float(ci.low), float(ci.high)
    return (lo, hi) if np.isfinite(lo) and np.isfinite(hi) else (point, point) if np.isfinite(point) else (np.nan, np.nan)


def drawn_units(rng: np.random.Generator, n_resamples: int, k: int, crossed: tuple[int, int] | None = None) -> np.ndarray:
    """(B, k) the units of each bootstrap replicate, drawn with replacement. With ``crossed``
    (R, C), R * C = k, the units are the cells of two crossed random factors, row-major
    (networks x starts): each replicate draws R rows and C columns with replacement, each
    independently, and takes every (row, column) cell of the draw: the pigeonhole bootstrap
    of Owen (2007, Ann. Appl. Stat. 1(2), 386-411). With one row it is the one-factor draw,
    the same numbers from ``rng``."""
    if crossed is None or crossed[0] == 1:
        return rng.integers(0, k, (n_resamples, k))
    rows, cols = crossed
    if rows * cols != k:
        raise ValueError(f"a crossed design of {rows} x {cols} cells has {rows * cols} units, not {k}")
    r, c = rng.integers(0, rows, (n_resamples, rows)), rng.integers(0, cols, (n_resamples, cols))  # rows drawn first
    return (r[:, :, None] * cols + c[:, None, :]).reshape(n_resamples, k)


def resample_arms(arms: Sequence[Sequence[np.ndarray]], rng: np.random.Generator, n_resamples: int = RESAMPLES,
                  statistic: str = "mean", resample_units: bool = True, per_unit: bool = False,
                  crossed: tuple[int, int] | None = None) -> np.ndarray:
    """Two-stage bootstrap replicates of each arm's ``statistic``.

    ``arms[a][u]``: the values of arm ``a`` (e.g. a rate) in unit ``u`` (e.g. a start, or a
    (network, start) cell), the units aligned across arms; (n,) arrays, or (n, M) for M
    metrics of the same trials at once (``statistic`` "mean" only). Each replicate draws
    the units with replacement (:func:`drawn_units`: with ``crossed`` (networks, starts),
    networks and starts each, the pigeonhole bootstrap; all of them, in order, with
    ``resample_units=False``: a stratified bootstrap over seeds alone), then, for every arm,
    the seeds of each chosen unit with replacement. Returns (B, arms) of the statistic over
    the pooled resample, or with ``per_unit`` (B, arms, units) per chosen unit; with M
    metrics a trailing axis of M."""
    k = len(arms[0])
    units = drawn_units(rng, n_resamples, k, crossed) if resample_units else np.broadcast_to(np.arange(k), (n_resamples, k))
    out = []
    for arm in arms:
        sizes = np.array([len(u) for u in arm])
        n_max = max(1, int(sizes.max()))
        extra = np.asarray(arm[0]).shape[1:]
        if extra and (statistic != "mean" or per_unit):
            raise ValueError("several metrics at once: the pooled mean only")
        padded = np.full((k, n_max) + extra, np.nan)
        for u, values in enumerate(arm):
            padded[u, :len(values)] = values
        chosen, offsets = sizes[units], units[..., None] * n_max  # (B, k), (B, k, 1): where each chosen unit's seeds start in padded
        ragged = bool((sizes != n_max).any())
        absent = ragged or bool(np.isnan(padded).any())  # one path for the whole batch, whatever its slices hold
        step = max(1, SLICE_ELEMENTS // (k * n_max * int(np.prod(extra))))  # slices of replicates (memory flat in the trials), drawing what one draw of all would
        parts = []
        for lo in range(0, n_resamples, step):
            part = chosen[lo:lo + step]
            pick = rng.random(part.shape + (n_max,))
            pick *= part[..., None]
            index = pick.astype(np.int64)
            index += offsets[lo:lo + step]  # one flat index a value: half the time of indexing by (unit, seed)
            values = padded.reshape((k * n_max,) + extra)[index]
            if ragged:
                values[np.arange(n_max) >= part[..., None]] = np.nan
            if extra:
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore", RuntimeWarning)  # a start whose trials all failed
                    parts.append(np.nanmean(values, axis=(1, 2)) if ragged else values.mean(axis=(1, 2)))
            elif per_unit:
                parts.append(_sorted_rows_stat(values.reshape(-1, n_max), statistic, absent).reshape(len(part), k))
            else:
                parts.append(_sorted_rows_stat(values.reshape(len(part), -1), statistic, absent))
        out.append(np.concatenate(parts))
    return np.stack(out, axis=1)


def variance_shares(cells: Sequence[np.ndarray], crossed: tuple[int, int]) -> dict[str, float]:
    """The shares of the variance of one metric in a crossed design (``cells``: the trials'
    values of each (network, start) cell, network-major; ``crossed`` (networks, starts)):
    networks, starts, their interaction and the seeds within a cell, by the method of
    moments of the two-way random model with replication (Searle, Casella & McCulloch 1992,
    ch. 4), negative estimates set to 0; the cells' harmonic mean count stands in for an
    unbalanced one (failed trials). ``networks`` and ``starts`` are the ICCs per factor."""
    n_rows, n_cols = crossed
    means = np.array([np.mean(c) if len(c) else np.nan for c in cells]).reshape(n_rows, n_cols)
    counts = np.array([len(c) for c in cells], np.float64)
    if not np.all(counts > 1) or n_rows < 2 or n_cols < 2:
        return {k: np.nan for k in ("networks", "starts", "network x start", "seeds")}
    n = len(counts) / np.sum(1.0 / counts)
    grand = means.mean()
    row, col = means.mean(1), means.mean(0)
    ms_rows = n_cols * n * np.sum((row - grand) ** 2) / (n_rows - 1)
    ms_cols = n_rows * n * np.sum((col - grand) ** 2) / (n_cols - 1)
    ms_cells = n * np.sum((means - row[:, None] - col[None, :] + grand) ** 2) / ((n_rows - 1) * (n_cols - 1))
    ms_seeds = sum(np.sum((np.asarray(c, np.float64) - np.mean(c)) ** 2) for c in cells) / np.sum(counts - 1)
    parts = {"networks": max(0.0, (ms_rows - ms_cells) / (n_cols * n)), "starts": max(0.0, (ms_cols - ms_cells) / (n_rows * n)),
             "network x start": max(0.0, (ms_cells - ms_seeds) / n), "seeds": ms_seeds}
    total = sum(parts.values())
    return {k: (v / total if total > 0 else np.nan) for k, v in parts.items()}


def cell_reductions(base: Sequence[np.ndarray], treated: Sequence[np.ndarray], crossed: tuple[int, int], rng: np.random.Generator,
                    n_resamples: int = RESAMPLES, level: float = CONFIDENCE) -> dict[str, float]:
    """The per-cell view of a reduction (100 (1 - mean_treated / mean_base) in each
    (network, start) cell, the cells network-major): its median over the cells with its
    percentile interval by the pigeonhole draw of networks and starts (:func:`drawn_units`;
    the cells' own means, the seeds not redrawn), its quartiles, and how many cells the
    treatment raises (mean_treated > mean_base). Cells without a base count are left out."""
    b = np.array([np.mean(x) if len(x) else np.nan for x in base])
    t = np.array([np.mean(x) if len(x) else np.nan for x in treated])
    with np.errstate(all="ignore"):
        reduction = np.where(b > 0, 100.0 * (1.0 - t / b), np.nan)
    units = drawn_units(rng, n_resamples, len(b), crossed)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        medians = np.nanmedian(reduction[units], axis=1)
    lo, hi = percentile_interval(medians, level)
    valid = np.isfinite(b) & np.isfinite(t)
    q1, q3 = np.nanpercentile(reduction, [25, 75])
    return {"median": float(np.nanmedian(reduction)), "low": lo, "high": hi, "q1": float(q1), "q3": float(q3),
            "raised": int(np.sum(t[valid] > b[valid])), "cells": int(valid.sum())}


def percentile_interval(replicates: np.ndarray, level: float = CONFIDENCE) -> tuple[float, float]:
    """The central ``level`` of bootstrap replicates (NaN replicates ignored)."""
    r = np.asarray(replicates, np.float64)
    r = r[np.isfinite(r)]
    if not r.size:
        return (np.nan, np.nan)
    lo, hi = np.percentile(r, [50 * (1 - level), 100 - 50 * (1 - level)])
    return float(lo), float(hi)


def pooled_statistic(arms: Sequence[Sequence[np.ndarray]], statistic: str = "mean") -> np.ndarray:
    """(arms,): each arm's ``statistic`` over all its units' values pooled (the point estimate)."""
    return np.array([aggregate(np.concatenate([np.asarray(v, np.float64) for v in arm]) if len(arm) else np.array([]), statistic) for arm in arms])


def cluster_bootstrap(arms: Sequence[Sequence[np.ndarray]], effect: Callable[[np.ndarray], np.ndarray], rng: np.random.Generator,
                      statistic: str = "mean", n_resamples: int = RESAMPLES, level: float = CONFIDENCE,
                      crossed: tuple[int, int] | None = None) -> tuple[float, float, float]:
    """(point, low, high): ``effect`` of the arms' pooled ``statistic`` and its two-stage
    percentile interval at ``level`` over the units (:func:`resample_arms`; ``crossed``:
    (networks, starts) of a crossed design, the pigeonhole bootstrap). ``effect`` maps
    (B, arms) to (B,)."""
    pooled = pooled_statistic(arms, statistic)[None, :]
    with np.errstate(all="ignore"):
        point = float(effect(pooled)[0])
        lo, hi = percentile_interval(effect(resample_arms(arms, rng, n_resamples, statistic, crossed=crossed)), level)
    return point, lo, hi


def verdict(low: float, high: float, band: tuple[float, float] | None, margin: float = NO_EFFECT_MARGIN) -> str:
    """A claim's verdict from its effect's interval (at :data:`VERDICT_CONFIDENCE`) [low, high] (positive: the
    paper's direction) and the paper's value as a band (None: a direction alone):

    - opposite: the interval lies below 0;
    - agrees: it lies above 0 and inside the band (any positive interval without a band);
    - other size, same direction: above 0 and clear of the band;
    - no effect: it holds 0 and lies within +-``margin``;
    - inconclusive: anything else (too wide to tell).
    """
    if not (np.isfinite(low) and np.isfinite(high)):
        return INCONCLUSIVE
    if high < 0:
        return OPPOSITE
    if low > 0:
        if band is None or band[0] <= low and high <= band[1]:
            return AGREES
        return OTHER_SIZE if high < band[0] or low > band[1] else INCONCLUSIVE
    return NO_EFFECT if -margin <= low and high <= margin else INCONCLUSIVE


def bound_verdict(low: float, high: float, bound: float) -> str:
    """The verdict of a claim that a quantity is small (at most ``bound``): agrees when its
    whole interval is, opposite when none of it is, else inconclusive."""
    if not (np.isfinite(low) and np.isfinite(high)):
        return INCONCLUSIVE
    return AGREES if high <= bound else OPPOSITE if low > bound else INCONCLUSIVE


def placebo_arms(units: Sequence[np.ndarray], n_arms: int) -> list[list[np.ndarray]]:
    """Rate-0 trials dealt into ``n_arms`` placebo arms, unit by unit: each unit's trials
    (in seed order) go to the arms in turn, by seed parity for two arms. Nothing differs
    between the arms but chance."""
    out = [[] for _ in range(n_arms)]
    for values in units:
        values = np.asarray(values)
        for a in range(n_arms):
            out[a].append(values[a::n_arms])
    return out


def format_interval(point: float, low: float, high: float, fmt: str = "{:.0f}", unit: str = "") -> str:
    """``point [low, high]`` (with a unit after each number), ``n/a`` when undefined."""
    if not np.isfinite(point):
        return "n/a"
    if not (np.isfinite(low) and np.isfinite(high)):
        return f"{fmt.format(point)}{unit} [n/a]"
    return f"{fmt.format(point)}{unit} [{fmt.format(low)}, {fmt.format(high)}]"
