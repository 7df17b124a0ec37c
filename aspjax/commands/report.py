"""``aspjax-report FOLDER [FOLDER ...]``: rewrite result folders' tables and figures from
their ``resolved.yaml`` and ``trials.csv`` alone, in seconds, without simulating: a change
in the statistics never needs a rerun. A sweep's or a study's folder:
:func:`aspjax.sweep.reload.rewrite_folder`; an ``aspjax-tune`` folder (``learned.csv``
beside ``heldout/``): its held-out study, then heldout.csv and heldout.md
(:func:`aspjax.tune.heldout.rewrite_tune_folder`; the training-arena fitness and the
superstition columns, which need the search's check and the traces, are carried over).

Exit codes: 0 done; 2 bad input (no such folder, no resolved.yaml / trials.csv, a
trials.csv that does not match its config).
"""

from __future__ import annotations

import pathlib
import sys
import time

from aspjax.commands.common import CliParser
from aspjax.sweep.reload import FolderError, rewrite_folder


def report(folder: str | pathlib.Path) -> list[pathlib.Path]:
    """Rewrite one folder, a sweep's, a study's or an aspjax-tune run's."""
    folder = pathlib.Path(folder)
    if not folder.is_dir():
        raise FolderError(f"{folder} is not a folder")
    if (folder / "learned.csv").exists() and (folder / "heldout").is_dir():
        from aspjax.tune.heldout import rewrite_tune_folder

        return rewrite_tune_folder(folder)
    return rewrite_folder(folder)


def main(argv: list[str] | None = None) -> int:
    parser = CliParser(prog="aspjax-report", description="Rewrite result folders' tables and figures from their trials.csv, without simulating.")
    parser.add_argument("folders", nargs="+", help="result folders of aspjax-sweep or aspjax-tune, e.g. sweeps/paper")
    args = parser.parse_args(argv)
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
