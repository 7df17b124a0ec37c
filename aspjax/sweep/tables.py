"""A run's numbers as tables: ``trials.csv`` (one row per trial, every variant's: the one
format of a sweep and a study), the group statistics per (rate, start pose) and per rate,
and ``summary.csv``."""

from __future__ import annotations

import csv
import pathlib

import numpy as np

from aspjax.metrics import METRIC_COLUMNS, rate_str
from aspjax.sweep.config import pose_label

#: Metrics summarised per group (the *_at_s times are undefined for most trials).
SUMMARY_METRICS = [m for m in METRIC_COLUMNS if not m.endswith("_at_s")]
INTEGER_COLUMNS = ("collisions", "confined", "trapped", "collisions_refractory")


def metric_cell(metric: str, value) -> int | str:
    """A metric's trials.csv cell: integers as such, other numbers to 6 digits, NaN empty."""
    return int(value) if metric in INTEGER_COLUMNS else ("" if np.isnan(value) else f"{float(value):.6g}")


def trials_header(study: bool) -> list[str]:
    """trials.csv's columns: a study's start with ``variant``; nothing else differs."""
    return (["variant"] if study else []) + ["trial", "start_pose", "rate", "seed", *METRIC_COLUMNS, "failed", "failed_step"]


def write_trials_csv(path: pathlib.Path, res) -> None:
    """One row per trial, streamed: its variant (a study's), its index in the run, its start
    label (``1`` named, ``r1`` random), rate and seed, every metric of
    :data:`METRIC_COLUMNS`, and its failure."""
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(trials_header(res.is_study))
        for i in range(len(res.ids)):
            row = [res.names[res.ids.variant[i]]] if res.is_study else []
            row += [i, pose_label(int(res.ids.pose_number[i])), rate_str(res.ids.rate[i]), int(res.ids.seed[i])]
            row += [metric_cell(m, res.metrics[m][i]) for m in METRIC_COLUMNS]
            row += [int(res.failed[i]), int(res.failed_step[i])]
            w.writerow(row)


def group_stats(res) -> list[dict]:
    """Mean and sample std of every metric per (rate, start pose), and per rate over all
    poses ("all"), counting finished (not failed) trials only; with the change in mean
    collisions against AR 0 of the same start pose."""
    rows = []
    ok = ~res.failed
    poses = list(res.config.pose_numbers)
    base = {}
    for rate in res.config.rates:
        for pose in poses + ["all"]:
            sel = ok & np.isclose(res.ids.rate, rate) & ((res.ids.pose_number == pose) if pose != "all" else True)
            row = {"rate": rate, "start_pose": pose, "n": int(sel.sum())}
            for m in SUMMARY_METRICS:
                v = res.metrics[m][sel].astype(np.float64)
                row[f"{m}_mean"] = float(v.mean()) if len(v) else np.nan
                row[f"{m}_std"] = float(v.std(ddof=1)) if len(v) > 1 else np.nan
            rows.append(row)
            if rate == 0.0:
                base[pose] = row["collisions_mean"]
    for row in rows:
        b = base.get(row["start_pose"], np.nan)
        row["collisions_change_pct"] = 100.0 * (row["collisions_mean"] - b) / b if b and np.isfinite(b) else np.nan
    return rows


def find_row(rows: list[dict], rate, pose) -> dict | None:
    """The group row of (rate, start pose or "all"); None if there is none."""
    for r in rows:
        if np.isclose(r["rate"], rate) and r["start_pose"] == pose:
            return r
    return None


def mean_std(row: dict | None, metric: str, fmt: str = "{:.1f}") -> str:
    """``mean ± std`` of ``metric`` in a group row; ``n/a`` without one."""
    if row is None or not np.isfinite(row[f"{metric}_mean"]):
        return "n/a"
    std = row[f"{metric}_std"]
    return (fmt + " ± " + fmt).format(row[f"{metric}_mean"], std if np.isfinite(std) else 0.0)


def write_summary_csv(path: pathlib.Path, rows: list[dict]) -> None:
    """summary.csv: the group rows, starts labelled as in trials.csv (``all`` for the pooled rows)."""
    keys = list(rows[0].keys())
    label = lambda pose: pose if pose == "all" else pose_label(pose)
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        for r in rows:
            w.writerow({k: label(v) if k == "start_pose" else (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()})
