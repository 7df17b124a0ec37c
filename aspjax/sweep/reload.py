"""A finished run's results read back from its folder (:func:`load_results`: resolved.yaml
and trials.csv), and its report rewritten from them without simulating
(:func:`rewrite_folder`; the command is ``aspjax-report``, :mod:`aspjax.commands.report`, and
``aspjax-sweep CONFIG --report-only``).

A sweep's or a study's folder gets every file :func:`aspjax.reports.report.write_outputs`
writes from trials (``trials.csv`` is read, never written). What reads the per-step traces
(association.png, trajectories.png, a stimulus's figures and its summary.md section) is
kept as it is: those do not depend on the statistics, and the committed folders do not hold
their traces.
"""

from __future__ import annotations

import csv
import pathlib
import re

import numpy as np

from aspjax.config import ConfigError


class FolderError(ValueError):
    """A folder that cannot be reported on, in one line."""


def _provenance(resolved: pathlib.Path) -> str | None:
    """The math line of resolved.yaml's first line (an older folder's also named the processor)."""
    first = resolved.read_text().splitlines()[0] if resolved.exists() else ""
    found = re.match(r"# (?:made on .*?, )?(math: .*)$", first)
    return found.group(1) if found else None


def load_results(folder: str | pathlib.Path):
    """The :class:`~aspjax.sweep.results.Results` of a finished run, from its folder's
    ``resolved.yaml`` and ``trials.csv``: identities, metrics (as trials.csv holds them) and
    failures; no traces, start poses or networks."""
    from aspjax.columns import METRIC_COLUMNS, parse_pose_label
    from aspjax.sweep.config import load_config, structure, variant_configs
    from aspjax.sweep.identity import Identities
    from aspjax.sweep.results import Results, RunTiming

    folder = pathlib.Path(folder)
    resolved, trials = folder / "resolved.yaml", folder / "trials.csv"
    for path in (resolved, trials):
        if not path.is_file():
            raise FolderError(f"{folder} holds no {path.name}: not a result folder of aspjax-sweep")
    try:
        config = load_config(resolved, on_note=lambda message: None)
    except ConfigError as err:
        raise FolderError(f"{resolved}: {err}") from None
    named = variant_configs(config)
    names, configs = [n for n, _ in named], [c for _, c in named]
    with open(trials, newline="") as f:
        rows = list(csv.DictReader(f))
    missing = [c for c in ("trial", "start_pose", "rate", "seed", *METRIC_COLUMNS, "failed", "failed_step") if rows and c not in rows[0]]
    if not rows or missing:
        raise FolderError(f"{trials}: " + ("no trials" if not rows else f"missing column(s) {', '.join(missing)}"))
    index = {n: i for i, n in enumerate(names)}
    try:
        variant = np.array([index[r["variant"]] if config.variants is not None else 0 for r in rows], np.int32)
    except KeyError as err:
        raise FolderError(f"{trials}: variant {err} is not one of {resolved.name}'s") from None
    ids = Identities(np.array([parse_pose_label(r["start_pose"]) for r in rows], np.int32), np.array([float(r["rate"]) for r in rows], np.float32),
                     np.array([int(r["seed"]) for r in rows], np.int32), variant)
    expected = config.n_trials * len(names)
    if len(rows) != expected:
        raise FolderError(f"{trials}: {len(rows)} trials, but {resolved.name} describes {expected}")
    metrics = {m: np.array([float(r[m]) if r[m] != "" else np.nan for r in rows]) for m in METRIC_COLUMNS}
    failed_step = np.array([int(r["failed_step"]) for r in rows], np.int64)
    timing = RunTiming(programs=len({structure(c) for c in configs}))
    return Results(config, names, configs, ids, metrics, {}, failed_step >= 0, failed_step, timing, [None] * len(names), None, _provenance(resolved))


def rewrite_folder(folder: str | pathlib.Path) -> list[pathlib.Path]:
    """Every file of a run's report that reads trials only, rewritten (module doc)."""
    from aspjax.reports import report

    return report.write_outputs(pathlib.Path(folder), load_results(folder), trials_csv=False)
