"""A run's numbers as tables: ``trials.csv`` (one row per trial, every variant's: the one
format of a sweep and a study), the group statistics per (rate, start pose) and per rate,
and ``summary.csv``."""

from __future__ import annotations

import csv
import dataclasses
import pathlib

import numpy as np

from aspjax.columns import METRIC_COLUMNS, PHASE_COLUMNS, pose_label, rate_str

#: Metrics summarised per group (the *_at_s times are undefined for most trials).
SUMMARY_METRICS = [m for m in METRIC_COLUMNS if not m.endswith("_at_s")]
INTEGER_COLUMNS = ("collisions", "confined", "trapped", "collisions_refractory", "collisions_second_phase")


def metric_cell(metric: str, value) -> int | str:
    """A metric's trials.csv cell: integers as such, other numbers to 6 digits, NaN empty
    (a second-phase count of a trial without phases, in a study with them)."""
    if np.isnan(value):
        return ""
    return int(value) if metric in INTEGER_COLUMNS else f"{float(value):.6g}"


def trials_header(study: bool, networks: bool = False, phases: bool = False) -> list[str]:
    """trials.csv's columns: a study's start with ``variant``; a run over several networks
    (``networks:``) has ``network`` (its training seed) before ``start_pose``; a run with a
    paradigm's phases has the :data:`~aspjax.columns.PHASE_COLUMNS` after the metrics."""
    return ((["variant"] if study else []) + ["trial"] + (["network"] if networks else []) + ["start_pose", "rate", "seed", *METRIC_COLUMNS]
            + (list(PHASE_COLUMNS) if phases else []) + ["failed", "failed_step"])


def write_trials_csv(path: pathlib.Path, res) -> None:
    """One row per trial, streamed: its variant (a study's), its index in the run, its
    network's training seed (a run over networks), its start label (``1`` named, ``r1``
    random), rate and seed, every metric of :data:`METRIC_COLUMNS`, and its failure."""
    networks = res.ids.network is not None
    metrics = [*METRIC_COLUMNS, *(m for m in PHASE_COLUMNS if m in res.metrics)]
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(trials_header(res.is_study, networks, len(metrics) > len(METRIC_COLUMNS)))
        for i in range(len(res.ids)):
            row = [res.names[res.ids.variant[i]]] if res.is_study else []
            row += [i] + ([int(res.ids.network[i])] if networks else [])
            row += [pose_label(int(res.ids.pose_number[i])), rate_str(res.ids.rate[i]), int(res.ids.seed[i])]
            row += [metric_cell(m, res.metrics[m][i]) for m in metrics]
            row += [int(res.failed[i]), int(res.failed_step[i])]
            w.writerow(row)


def units(res) -> list[tuple[int | None, int]]:
    """The cells of the independent units, as (network's training seed, start pose): every
    network from every start, network-major (a run over ``networks:``); else (None, pose),
    the start poses alone."""
    networks = res.config.network_seeds or (None,)
    return [(n, pose) for n in networks for pose in res.config.pose_numbers]


def crossing(res) -> tuple[int, int] | None:
    """(networks, starts) of a run whose units are crossed (:func:`units`), for the pigeonhole
    bootstrap (:func:`aspjax.reports.statistics.drawn_units`); None: the starts alone."""
    return None if res.config.network_seeds is None else (res.config.n_networks, len(res.config.pose_numbers))


def _unit_rows(res) -> dict:
    """(rate, network, pose) -> the finished trials' rows in seed order, built once per Results."""
    rows = res.__dict__.get("_unit_rows")
    if rows is None:
        rows = {}
        for rate in res.config.rates:
            at = np.flatnonzero(res.select(rate=rate))
            for network, pose in units(res):
                idx = at[(res.ids.pose_number[at] == pose) & (True if network is None else res.ids.network[at] == network)]
                rows[(rate, network, pose)] = idx[np.argsort(res.ids.seed[idx], kind="stable")]
        res.__dict__["_unit_rows"] = rows
    return rows


def unit_values(res, metric: str, rate: float) -> list[np.ndarray]:
    """``metric`` of the finished trials at ``rate``, one array per unit (:func:`units`: a
    start pose, or a (network, start) cell), each in seed order."""
    rows = _unit_rows(res)
    values = np.asarray(res.metrics[metric], np.float64)
    return [values[rows[(rate, network, pose)]] for network, pose in units(res)]


def pooled_units(views: list, metric: str, rate: float) -> tuple[list[np.ndarray], tuple[int, int] | None]:
    """The units of several variants pooled (a study's settings: (arena, start) pairs), with
    their crossing: each network from every variant's every start, network-major (the same
    networks in each variant), so the pigeonhole bootstrap draws networks across them all."""
    cells = [unit_values(v, metric, rate) for v in views]
    cross = crossing(views[0])
    if cross is None:
        return [u for c in cells for u in c], None
    n = cross[0]
    per = [len(c) // n for c in cells]
    return [c[i * p + j] for i in range(n) for c, p in zip(cells, per) for j in range(p)], (n, sum(per))


def start_values(res, metric: str, rate: float) -> list[np.ndarray]:
    """``metric`` of the finished trials at ``rate``, one array per start pose: its cells'
    values, network after network (the same as :func:`unit_values` without networks)."""
    cells = unit_values(res, metric, rate)
    k = len(res.config.pose_numbers)
    return cells if len(cells) == k else [np.concatenate(cells[u::k]) for u in range(k)]


@dataclasses.dataclass
class MetricSummary:
    """One metric over a group's trials: mean, sample std, median, interquartile mean, and
    the 95 % interval of the mean (NaN where none was computed)."""

    mean: float
    std: float
    median: float
    iqm: float
    ci_low: float = np.nan
    ci_high: float = np.nan


@dataclasses.dataclass
class GroupRow:
    """The trials of one rate and start pose (``start_pose`` a pose number, or "all": pooled
    over the starts), every metric of :data:`SUMMARY_METRICS` summarised; the change of mean
    collisions against AR 0 of the same start (or pooled), in %, with its interval."""

    rate: float
    start_pose: int | str
    n: int
    interval_unit: str
    metrics: dict[str, MetricSummary]
    change_pct: float = np.nan
    change_ci: tuple[float, float] | None = None  # None: no interval computed

    def __getitem__(self, metric: str) -> MetricSummary:
        return self.metrics[metric]

    def csv_row(self, label) -> dict:
        """summary.csv's columns of this row, in order (``label``: a start's label)."""
        row = {"rate": self.rate, "start_pose": self.start_pose if self.start_pose == "all" else label(self.start_pose), "n": self.n,
               "interval_unit": self.interval_unit}
        for m, x in self.metrics.items():
            row.update({f"{m}_mean": x.mean, f"{m}_std": x.std, f"{m}_median": x.median, f"{m}_iqm": x.iqm})
        if self.change_ci is not None:
            row.update({f"{m}_{end}": getattr(x, end) for m, x in self.metrics.items() for end in ("ci_low", "ci_high")})
        row["collisions_change_pct"] = self.change_pct
        if self.change_ci is not None:
            row["collisions_change_ci_low"], row["collisions_change_ci_high"] = self.change_ci
        return row


def _summary(v: np.ndarray) -> MetricSummary:
    from aspjax.reports import statistics as st

    return MetricSummary(mean=float(v.mean()) if len(v) else np.nan, std=float(v.std(ddof=1)) if len(v) > 1 else np.nan,
                         median=float(np.median(v)) if len(v) else np.nan, iqm=float(st.iqm(v)) if len(v) else np.nan)


def group_stats(res, intervals: bool = True) -> list[GroupRow]:
    """Per (rate, start pose), and per rate over all poses ("all"), of every metric: mean,
    sample std, median and interquartile mean (IQM), and with ``intervals`` a 95 % interval
    of the mean: over the seeds of that start (BCa, ``scipy.stats.bootstrap``), or for
    "all" over the start poses (the two-stage bootstrap: docs/metrics.md); with the change
    in mean collisions against AR 0 of the same start (or pooled), and its interval.
    Finished (not failed) trials only."""
    from aspjax.reports import statistics as st

    cfg = res.config
    ok = ~res.failed
    poses = list(cfg.pose_numbers)
    cross = crossing(res)
    rows = []
    for rate in cfg.rates:
        for pose in poses + ["all"]:
            sel = ok & np.isclose(res.ids.rate, rate) & ((res.ids.pose_number == pose) if pose != "all" else True)
            unit = ("seeds of this start (BCa)" if cross is None else "trials of this start, networks pooled (BCa)") if pose != "all" else (
                st.UNIT if cross is None else st.CROSSED_UNIT) if len(poses) > 1 or cross is not None else "seeds of the one start"
            rows.append(GroupRow(rate, pose, int(sel.sum()), unit, {m: _summary(res.metrics[m][sel].astype(np.float64)) for m in SUMMARY_METRICS}))
    if intervals:
        for m in SUMMARY_METRICS:
            per_start = [r for r in rows if r.start_pose != "all"]
            ci = st.seed_intervals([start_values(res, m, r.rate)[poses.index(r.start_pose)] for r in per_start],
                                   st.stream(cfg.base_seed, cfg.statistics_key(), "summary", m))
            for r, (lo, hi) in zip(per_start, ci):
                r.metrics[m].ci_low, r.metrics[m].ci_high = float(lo), float(hi)
        for r in rows:  # pooled: every metric's mean from the same two-stage resamples
            if r.start_pose == "all":
                cells = [np.stack(values, axis=-1) for values in zip(*(unit_values(res, m, r.rate) for m in SUMMARY_METRICS))]
                with np.errstate(all="ignore"):
                    reps = st.resample_arms([cells], st.stream(cfg.base_seed, cfg.statistics_key(), "summary", r.rate), crossed=cross)[:, 0]
                for j, m in enumerate(SUMMARY_METRICS):
                    r.metrics[m].ci_low, r.metrics[m].ci_high = st.percentile_interval(reps[:, j])
    base = {r.start_pose: r.metrics["collisions"].mean for r in rows if r.rate == 0.0}
    reduction = lambda a: 100.0 * (a[..., 1] / a[..., 0] - 1.0)
    for row in rows:
        b = base.get(row.start_pose, np.nan)
        row.change_pct = 100.0 * (row.metrics["collisions"].mean - b) / b if b and np.isfinite(b) else np.nan
        if not intervals:
            continue
        lo = hi = np.nan
        if row.rate != 0.0 and np.isfinite(row.change_pct):
            seed = st.stream(cfg.base_seed, cfg.statistics_key(), "summary change", row.rate, row.start_pose)
            if row.start_pose == "all":
                at = [unit_values(res, "collisions", r) for r in (0.0, row.rate)]
                _, lo, hi = st.cluster_bootstrap(at, reduction, seed, crossed=cross)
            else:
                at = [start_values(res, "collisions", r) for r in (0.0, row.rate)]
                u = poses.index(row.start_pose)
                lo, hi = st.seed_contrast_interval(lambda *m: reduction(np.stack(m, -1)), [at[0][u], at[1][u]], seed)
        row.change_ci = (lo, hi)
    return rows


def find_row(rows: list[GroupRow], rate, pose) -> GroupRow | None:
    """The group row of (rate, start pose or "all"); None if there is none."""
    for r in rows:
        if np.isclose(r.rate, rate) and r.start_pose == pose:
            return r
    return None


def interval(row: GroupRow | None, metric: str, fmt: str = "{:.1f}") -> str:
    """``[low, high]``, the 95 % interval of ``metric``'s mean in a group row."""
    if row is None or not np.isfinite(row[metric].ci_low):
        return "[n/a]"
    return ("[" + fmt + ", " + fmt + "]").format(row[metric].ci_low, row[metric].ci_high)


def mean_std(row: GroupRow | None, metric: str, fmt: str = "{:.1f}") -> str:
    """``mean ± std`` of ``metric`` in a group row; ``n/a`` without one."""
    if row is None or not np.isfinite(row[metric].mean):
        return "n/a"
    std = row[metric].std
    return (fmt + " ± " + fmt).format(row[metric].mean, std if np.isfinite(std) else 0.0)


def write_summary_csv(path: pathlib.Path, rows: list[GroupRow]) -> None:
    """summary.csv: the group rows, starts labelled as in trials.csv (``all`` for the pooled rows)."""
    cells = [r.csv_row(pose_label) for r in rows]
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(cells[0]))
        w.writeheader()
        for r in cells:
            w.writerow({k: f"{v:.6g}" if isinstance(v, float) else v for k, v in r.items()})

