"""``aspjax-paradigms CONFIG``: the conditioning phenomena battery (docs/paradigms.md).

    aspjax-paradigms configs/paradigms.yaml [--networks N] [--seeds S] [--out DIR] [--report-only] [--quiet]
        [--compile-cache DIR | --no-compile-cache] [--native-math]

Every rule of the config (default: every registered rule) x every paradigm x its rates x
the trained networks x the noise seeds runs as one jitted program (aspjax.paradigms);
the folder (default sweeps/<name>/) gets resolved.yaml, results.csv (one row per rule,
rate, paradigm, group, network and seed), curves.csv (the figure's mean curves),
effects.csv, paradigms.md and paradigms.png (aspjax.reports.paradigms), and an
uncommitted run.txt (processor and timings). Where the config's ``robot`` folder holds
the robot analogues' study (``aspjax-sweep configs/paradigms_robot.yaml``), their
effects are robot.csv and a column of paradigms.md, with the arena's reversal study
(``reversal``: ``aspjax-sweep configs/reversal_robot.yaml``) in a section. The config's ``sensitivity`` runs
(each a battery with one detail changed) go to sensitivity.csv and a section of
paradigms.md. ``--report-only`` rewrites the report from results.csv, curves.csv and
sensitivity.csv. Exit 2 on bad input, also while another run holds the folder or it holds another
config's results (unless ``--fresh``).
"""

from __future__ import annotations

import pathlib
import sys
import time

import numpy as np
import yaml

from aspjax.commands.common import (CliParser, OutputTaken, add_compile_arguments, claim_output, command_error, from_compile_arguments,
                                    held_identity, write_run_file)

PROG = "aspjax-paradigms"


def _log(quiet: bool, message: str) -> None:
    if not quiet:
        print(message, file=sys.stderr, flush=True)


def write_rows(out: pathlib.Path, config, rows) -> None:
    """results.csv (every row's CR to its test stimulus after its last step, and the measure
    of its paradigm's requirement) and curves.csv (the figure rules' mean curves, at their
    reported rate, after each trial)."""
    from aspjax.reports.paradigms import CURVE_COLUMNS, RESULT_COLUMNS, write_csv

    c, final = rows.columns, rows.final
    requirement = ("" if np.isnan(v) else f"{v:.4f}" for v in rows.requirement)
    write_csv(out / "results.csv", RESULT_COLUMNS, zip(c["rule"], (f"{r:g}" for r in c["rate"]), c["paradigm"], c["group"], c["network"],
                                                       c["seed"], (f"{v:.4f}" for v in final), requirement))
    curve_rows = []
    for entry in config.entries:
        if entry.name not in config.figure_rules:
            continue
        rate = sorted(entry.rates)[min(config.report_rate, len(entry.rates) - 1)]
        for p in config.paradigms:
            for group in ("experimental", "control"):
                mask = (c["rule"] == entry.name) & (c["rate"] == rate) & (c["paradigm"] == p) & (c["group"] == group)
                # after each trial's last (blank) step; a row's trials may differ in length (serial compounds)
                mean = np.stack([curve[ends] for curve, ends in zip(rows.curves[mask], rows.trial_end[mask])]).mean(axis=0)
                curve_rows += [(entry.name, f"{rate:g}", p, group, t + 1, f"{v:.3f}") for t, v in enumerate(mean)]
    write_csv(out / "curves.csv", CURVE_COLUMNS, curve_rows)


def write_sensitivity(out: pathlib.Path, config, log) -> None:
    """sensitivity.csv: each of the config's ``sensitivity`` runs, a battery of its own with
    one detail changed, and its verdicts (aspjax.reports.paradigms.sensitivity_lines)."""
    from aspjax.paradigms.battery import change_label, run_battery, varied
    from aspjax.reports.paradigms import SENSITIVITY_COLUMNS, effect_rows, write_csv

    (out / "sensitivity.csv").unlink(missing_ok=True)
    rows = []
    for changes in config.sensitivity or []:
        run = varied(config, changes)
        effects = effect_rows(run_battery(run).results(), run.base_seed, run.margin)
        rows += [(change_label(changes), r["rule"], f"{r['rate']:g}", r["paradigm"], f"{r['effect']:.4g}", f"{r['low99']:.4g}",
                  f"{r['high99']:.4g}", r["verdict"]) for r in effects]
        log(f"sensitivity: {change_label(changes)}")
    if rows:
        write_csv(out / "sensitivity.csv", SENSITIVITY_COLUMNS, rows)


def _parser() -> CliParser:
    parser = CliParser(prog=PROG, description="Every plasticity rule through the canonical Pavlovian paradigms, as one jitted program.")
    parser.add_argument("config", help="battery YAML, e.g. configs/paradigms.yaml")
    parser.add_argument("--networks", type=int, help="trained networks (the intervals' units)")
    parser.add_argument("--seeds", type=int, help="noise seeds per network")
    parser.add_argument("--out", help="output folder (default sweeps/<config name>/)")
    parser.add_argument("--fresh", action="store_true", help="replace the results of another config in --out")
    parser.add_argument("--report-only", action="store_true", help="rewrite the report from the folder's results.csv and curves.csv")
    parser.add_argument("--quiet", action="store_true", help="no progress lines")
    add_compile_arguments(parser)
    return parser


def _run(out: pathlib.Path, config, resolved: str, args) -> None:
    """The battery, its sensitivity runs and the report (resolved.yaml last: a folder without it is an interrupted run)."""
    from aspjax import numerics
    from aspjax.paradigms.battery import run_battery

    from_compile_arguments(args)
    n_rows = sum(len(e.rates) for e in config.entries) * len(config.paradigms) * 2 * config.networks * config.seeds
    _log(args.quiet, f"{PROG}: {len(config.entries)} rules x {len(config.paradigms)} paradigms x 2 groups x their rates x "
                     f"{config.networks} networks x {config.seeds} seeds = {n_rows} rows, one program")
    t0 = time.perf_counter()
    (out / "resolved.yaml").unlink(missing_ok=True)
    rows = run_battery(config, on_stage=lambda stage: _log(args.quiet, f"  {stage} ({time.perf_counter() - t0:.1f} s)"))
    write_rows(out, config, rows)
    write_sensitivity(out, config, lambda text: _log(args.quiet, f"  {text} ({time.perf_counter() - t0:.1f} s)"))
    simulated = time.perf_counter() - t0
    _log(args.quiet, f"  writing the report ({simulated:.1f} s)")
    _report(out, config)
    (out / "resolved.yaml").write_text(resolved)
    write_run_file(out, numerics.provenance(), f"battery in {simulated:.1f} s (training, compiling and running), report in "
                                               f"{time.perf_counter() - t0 - simulated:.1f} s")


def _report(out: pathlib.Path, config) -> None:
    from aspjax.reports.paradigms import write_report

    write_report(out, config.base_seed, config.margin, config.report_rate, config.networks, config.seeds, config.robot, config.reversal)


def main(argv: list[str] | None = None) -> int:
    """The command (the module's doc): its exit code."""
    args = _parser().parse_args(argv)
    from aspjax.decoding import ConfigError, to_plain, with_changes
    from aspjax.paradigms.battery import load_battery_config

    try:
        config = load_battery_config(args.config)
        changes = {k: v for k, v in (("networks", args.networks), ("seeds", args.seeds)) if v is not None}
        config = with_changes(config, changes) if changes else config
    except ConfigError as err:
        return command_error(PROG, err)
    out = pathlib.Path(args.out or f"sweeps/{config.name}")
    resolved = yaml.safe_dump({**to_plain(config), "rules": to_plain(config.entries)}, sort_keys=False)
    held = held_identity(out / "resolved.yaml", lambda path: path.read_text())
    from aspjax.sweep.lock import FolderBusy

    try:
        with claim_output(out, ".aspjax-paradigms.lock", held, resolved, args.fresh):
            if not args.report_only:
                _run(out, config, resolved, args)
            elif held != resolved or not (out / "results.csv").is_file():
                return command_error(PROG, f"{out} holds no finished run of this config (resolved.yaml differs or is missing)")
            else:
                _report(out, config)
                print(f"{out}: rewrote effects.csv paradigms.md paradigms.png")
                return 0
    except (OutputTaken, FolderBusy) as err:
        return command_error(PROG, err)
    print(f"wrote {out}/: resolved.yaml results.csv curves.csv effects.csv paradigms.md paradigms.png"
          + "".join(f" {f}" for f in ("sensitivity.csv", "robot.csv") if (out / f).is_file()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
