"""``python -m aspjax.commands.calibrate FOLDER``: each rule's calibrated rate from a
calibration study's folder (``aspjax-sweep configs/rules_calibration.yaml`` writes it):
calibration.csv (the fitness curve per rule, with intervals, and the chosen rate),
calibration.md and calibration.png, from its trials.csv alone, and prints each rule's
chosen rate and its grid in the contest (configs/rules.yaml)
(:mod:`aspjax.tune.calibration`). Exit 2 for a folder without trials.csv.
"""

from __future__ import annotations

import pathlib
import sys

from aspjax.commands.common import CliParser, command_error


def main(argv: list[str] | None = None) -> int:
    """The command (the module's doc): its exit code."""
    parser = CliParser(prog="aspjax-calibrate", description="Each rule's calibrated rate from a calibration study's trials.csv.")
    parser.add_argument("folder", help="the calibration study's result folder, e.g. sweeps/rules_calibration")
    args = parser.parse_args(argv)
    folder = pathlib.Path(args.folder)
    if not (folder / "trials.csv").is_file():
        return command_error("aspjax-calibrate", f"{folder} has no trials.csv (run aspjax-sweep configs/rules_calibration.yaml first)")
    from aspjax.tune.calibration import chosen_rates, contest_rates, optimum_place, write_calibration

    rows = write_calibration(folder)
    print(f"wrote {folder}/: calibration.csv calibration.md calibration.png")
    grids = contest_rates(rows)
    for rule, rate in chosen_rates(rows).items():
        print(f"  {rule}: rate {rate:g} ({optimum_place(rows, rule)}); the contest's rates {[float(r) for r in grids[rule]]}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
