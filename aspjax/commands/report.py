"""``aspjax-report FOLDER [FOLDER ...]``: rewrite result folders' tables and figures from
their ``resolved.yaml`` and ``trials.csv`` alone, in seconds, without simulating: a change
in the statistics never needs a rerun.

A sweep's or a study's folder (:func:`rewrite_folder`) gets every file
:func:`aspjax.reports.report.write_outputs` writes from trials (``trials.csv`` is read,
never written; :func:`load_results` reads a finished run back). What reads the per-step
traces (association.png, trajectories.png, a stimulus's figures and its summary.md section)
is kept as it is: those do not depend on the statistics, and the committed folders do not
hold their traces. An ``aspjax-tune`` folder (``learned.csv`` beside ``heldout/``,
:func:`rewrite_tune_folder`): its searches.csv and heldout.md from its held-out trials and
their distractor measures (heldout/distractors.csv, which the traces gave), the training
check and rank stability read from training.csv and stability.csv. ``aspjax-sweep CONFIG --report-only`` does the same for
its folder. The claims' measured coverage is kept in the compilation cache's folder
(``$JAX_COMPILATION_CACHE_DIR``, else ``~/.cache/aspjax/jax``), as ``aspjax-sweep`` keeps
it, so a second rewrite reads it back.

``aspjax-report --coverage FOLDER ...`` rewrites nothing: it prints how often the verdicts'
99 % intervals cover for each folder's design (units per factor, seeds per cell), measured
on the study over networks and starts (``--reference``, default ``sweeps/paper_starts``;
:mod:`aspjax.reports.coverage`).

Exit codes: 0 done; 2 bad input (no such folder, no resolved.yaml / trials.csv, a
trials.csv that does not match its config).
"""

from __future__ import annotations

import csv
import pathlib
import re
import sys
import time

import numpy as np

from aspjax.commands.common import CliParser
from aspjax.decoding import ConfigError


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
    from aspjax.sweep.config import load_config, variant_configs
    from aspjax.sweep.program import programs_of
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
    if config.network_seeds is not None and "network" not in rows[0]:
        raise FolderError(f"{trials}: no network column, but {resolved.name} replicates over networks")
    network = None if config.network_seeds is None else np.array([int(r["network"]) for r in rows], np.int32)
    ids = Identities(np.array([parse_pose_label(r["start_pose"]) for r in rows], np.int32), np.array([float(r["rate"]) for r in rows], np.float32),
                     np.array([int(r["seed"]) for r in rows], np.int32), variant, network)
    expected = config.n_trials * len(names)
    if len(rows) != expected:
        raise FolderError(f"{trials}: {len(rows)} trials, but {resolved.name} describes {expected}")
    metrics = {m: np.array([float(r[m]) if r[m] != "" else np.nan for r in rows]) for m in METRIC_COLUMNS}
    failed_step = np.array([int(r["failed_step"]) for r in rows], np.int64)
    timing = RunTiming(programs=len(programs_of(configs)))  # as the run grouped them: by structure and padded width
    return Results(config, names, configs, ids, metrics, {}, failed_step >= 0, failed_step, timing, [[None] * c.n_networks for c in configs], None, _provenance(resolved))


def rewrite_folder(folder: str | pathlib.Path) -> list[pathlib.Path]:
    """Every file of a run's report that reads trials only, rewritten (the module's doc)."""
    from aspjax.reports import report

    return report.write_outputs(pathlib.Path(folder), load_results(folder), trials_csv=False)


def rewrite_tune_folder(folder: str | pathlib.Path) -> list[pathlib.Path]:
    """An aspjax-tune folder's searches.csv and heldout.md rewritten from its held-out trials
    (heldout/trials.csv, heldout/distractors.csv) and the training check and rank stability
    the run wrote (training.csv, stability.csv)."""
    from aspjax.commands.tune import read_learned, write_summary
    from aspjax.tune.config import load_tune_config
    from aspjax.tune.heldout import read_distractors_csv, report_rate
    from aspjax.tune.summary import read_rows

    folder = pathlib.Path(folder)
    try:
        tune = load_tune_config(folder / "resolved.yaml")
    except ConfigError as err:
        raise FolderError(f"{folder / 'resolved.yaml'}: {err}") from None
    res = load_results(folder / "heldout")
    searches, _, rates = read_learned(folder / "learned.csv")
    rate = report_rate(tune, rates if rates is not None else [tune.training.rate])
    return write_summary(folder, tune, res, read_distractors_csv(folder / "heldout" / "distractors.csv"), searches, rate,
                         read_rows(folder / "training.csv"), read_rows(folder / "stability.csv"))


def report(folder: str | pathlib.Path) -> list[pathlib.Path]:
    """Rewrite one folder, a sweep's, a study's or an aspjax-tune run's."""
    folder = pathlib.Path(folder)
    if not folder.is_dir():
        raise FolderError(f"{folder} is not a folder")
    if (folder / "learned.csv").exists() and (folder / "heldout").is_dir():
        return rewrite_tune_folder(folder)
    return rewrite_folder(folder)


def coverage_report(folders: list[str], reference: str, experiments: int) -> list[str]:
    """The measured coverage of the verdicts' intervals for each folder's design(s) (one
    line a variant design), on ``reference`` (:mod:`aspjax.reports.coverage`)."""
    from aspjax.reports.coverage import Design, coverage_lines, read_reference

    if not (pathlib.Path(reference) / "trials.csv").is_file():
        raise FolderError(f"{reference} holds no trials.csv: not a result folder of aspjax-sweep")
    try:
        ref = read_reference(pathlib.Path(reference))
    except ValueError as err:
        raise FolderError(str(err)) from None
    designs: dict = {}
    for folder in folders:
        res = load_results(folder)
        for v in range(len(res.names)):
            named = designs.setdefault(Design.of(res.variant(v)), [])
            if folder not in named:
                named.append(folder)
    return coverage_lines(ref, [(", ".join(names), design) for design, names in designs.items()], experiments=experiments)


def main(argv: list[str] | None = None) -> int:
    """The command (the module's doc): its exit code."""
    parser = CliParser(prog="aspjax-report", description="Rewrite result folders' tables and figures from their trials.csv, without simulating.")
    parser.add_argument("folders", nargs="+", help="result folders of aspjax-sweep or aspjax-tune, e.g. sweeps/paper")
    parser.add_argument("--coverage", action="store_true", help="print how often the verdicts' 99 %% intervals cover for each folder's design, "
                        "measured on --reference; rewrites nothing")
    parser.add_argument("--reference", default="sweeps/paper_starts", help="the study over networks and starts that --coverage draws from")
    parser.add_argument("--experiments", type=int, default=400, help="experiments per design for --coverage (default 400)")
    args = parser.parse_args(argv)
    if args.experiments < 1:
        parser.error(f"--experiments must be at least 1, got {args.experiments}")
    if args.coverage:
        try:
            print("\n".join(coverage_report(args.folders, args.reference, args.experiments)))
        except (FolderError, OSError) as err:
            print(f"aspjax-report: error: {err}", file=sys.stderr)
            return 2
        return 0
    from aspjax import compile_cache

    try:  # the claims' measured coverage, kept where a sweep keeps it (not bootstrapped again on every rewrite)
        compile_cache.enable()
    except OSError:  # no writable cache folder: the coverage is measured on every rewrite, as before
        pass
    for folder in args.folders:
        t0 = time.perf_counter()
        try:
            written = report(folder)
        except (FolderError, OSError) as err:
            print(f"aspjax-report: error: {err}", file=sys.stderr)
            return 2
        print(f"{folder}: rewrote {' '.join(sorted({str(p.relative_to(folder)) for p in written}))} in {time.perf_counter() - t0:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
