"""What moved between two copies of a result folder, as a regeneration reports it: the files
that differ, the table rows that differ (matched by identity), the verdicts and choices that
moved (old -> new) and the placebos' false-alarm counts before and after
(:func:`folder_changes`). ``aspjax-regenerate`` prints and records these;
``python -m aspjax.commands.compare`` prints the column-by-column view of the same tables.
"""

from __future__ import annotations

import csv
import dataclasses
import fnmatch
import pathlib
import re

#: Files and folders of a result folder that are never committed (.gitignore): the run's
#: processor and timings, checkpoints, traces, the programs' folders of a study, locks.
NOT_COMMITTED = ("run.txt", "checkpoint*", ".aspjax-*.lock", "traces", "programs")

#: Tables whose rows have an identity: file name -> the identity columns.
ROW_KEYS = {"trials.csv": ("variant", "network", "start_pose", "rate", "seed"),
            "results.csv": ("rule", "rate", "paradigm", "group", "network", "seed")}

#: Where a folder states its verdicts and choices: file name -> (identity columns, verdict column).
VERDICT_COLUMNS = {"claims.csv": (("variant", "claim"), "verdict"), "effects.csv": (("rule", "rate", "paradigm"), "verdict"),
                   "robot.csv": (("rule", "paradigm"), "verdict"), "sensitivity.csv": (("changes", "rule", "rate", "paradigm"), "verdict"),
                   "calibration.csv": (("rule", "rate"), "chosen"), "baseline.csv": (("variant",), "chosen")}

#: A family of contrasts (aspjax.commands.contrast, e.g. sweeps/rules/contrasts.csv): each
#: (contrast, reading, metric)'s verdict and each contrast's joint reading of contact and exploration.
CONTRAST_TABLES = "contrasts*.csv"
JOINT = "contact and exploration"

#: The claims table of a plain sweep's summary.md (a study has claims.csv).
SUMMARY_CLAIMS = "## The paper's claims, point by point"
FALSE_ALARMS = re.compile(r"All claims: (\d+) of (\d+)")


def committed_files(folder: pathlib.Path) -> list[str]:
    """The paths (relative, sorted) of the files of ``folder`` that a regeneration compares:
    all but :data:`NOT_COMMITTED`, at any depth."""
    if not folder.is_dir():
        return []
    out = []
    for path in folder.rglob("*"):
        rel = path.relative_to(folder)
        if path.is_file() and not any(fnmatch.fnmatch(part, pattern) for part in rel.parts for pattern in NOT_COMMITTED):
            out.append(rel.as_posix())
    return sorted(out)


def read_rows(path: pathlib.Path) -> list[dict[str, str]]:
    """A CSV file's rows as dicts of strings."""
    with path.open(newline="") as f:
        return list(csv.DictReader(f))


def rows_that_differ(old: pathlib.Path, new: pathlib.Path, keys: tuple[str, ...]) -> tuple[int, int]:
    """(rows of ``new`` that differ from the ``old`` row of their identity or have none, rows of ``new``)."""
    a, b = read_rows(old), read_rows(new)
    key = [k for k in keys if (a and k in a[0]) or (b and k in b[0])]
    strip = lambda r: {k: v for k, v in r.items() if k != "trial"}
    index = {tuple(r.get(k) for k in key): strip(r) for r in a}
    return sum(index.get(tuple(r.get(k) for k in key)) != strip(r) for r in b), len(b)


#: A verdict withheld for its design quotes the measured coverage ("too few units (coverage
#: 95 %)"); the coverage has its own line, and a point of it is not a verdict that moved.
_COVERAGE_NOTE = re.compile(r"\s*\(coverage [\d.]+ %\)")


def _summary_verdicts(path: pathlib.Path) -> dict[tuple, str]:
    """A plain sweep's claims table in summary.md: the paper's words -> the verdict (without
    the measured coverage a withheld verdict quotes)."""
    lines = path.read_text().splitlines()
    if SUMMARY_CLAIMS not in lines:
        return {}
    out, header = {}, None
    for line in lines[lines.index(SUMMARY_CLAIMS) + 1:]:
        if line.startswith("## "):
            break
        if not line.startswith("|"):
            if header is not None and out:
                break
            continue
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if header is None:
            header = cells
        elif not set(line) <= set("|- "):
            out[(cells[0],)] = _COVERAGE_NOTE.sub("", cells[header.index("verdict")].strip("*"))
    return out


def verdicts(folder: pathlib.Path) -> dict[tuple, str]:
    """Every verdict and choice the folder states: (file, identity...) -> value."""
    out = {}
    for rel in committed_files(folder):
        path, name = folder / rel, pathlib.PurePosixPath(rel).name
        if name in VERDICT_COLUMNS:
            keys, column = VERDICT_COLUMNS[name]
            for row in read_rows(path):
                if column in row:
                    out[(rel, *(row.get(k, "") for k in keys))] = row[column]
        elif fnmatch.fnmatch(name, CONTRAST_TABLES):
            for row in read_rows(path):
                out[(rel, row["contrast"], row.get("reads", ""), row["metric"])] = row["verdict"]
                out[(rel, row["contrast"], row.get("reads", ""), JOINT)] = row["joint"]
        elif name == "summary.md":
            out.update({(rel, *k): v for k, v in _summary_verdicts(path).items()})
    return out


def false_alarms(folder: pathlib.Path) -> dict[str, tuple[int, int]]:
    """File -> (false alarms, placebos) as its report states them: the claims' "All claims:
    X of Y" line, and the battery's placebo rows (effects.csv, any verdict but "absent")."""
    out = {}
    for rel in committed_files(folder):
        path = folder / rel
        if rel.endswith(".md") and (m := FALSE_ALARMS.search(path.read_text())):
            out[rel] = (int(m.group(1)), int(m.group(2)))
        elif pathlib.PurePosixPath(rel).name == "effects.csv":
            placebo = [r for r in read_rows(path) if r.get("paradigm") == "placebo"]
            if placebo:
                out[rel] = (sum(r["verdict"] != "absent" for r in placebo), len(placebo))
    return out


@dataclasses.dataclass(frozen=True)
class FolderChanges:
    """What moved between the committed copy of a folder and a new one."""

    name: str
    differing_files: tuple[str, ...]  # byte-wise, either side's committed files
    only_old: tuple[str, ...]
    only_new: tuple[str, ...]
    rows: tuple[tuple[str, int, int], ...]  # (table, rows that differ, rows)
    moved: tuple[tuple[tuple, str, str], ...]  # (identity, old verdict, new verdict)
    n_verdicts: int
    false_alarms: tuple[tuple[str, tuple[int, int] | None, tuple[int, int] | None], ...]  # (file, before, after)

    @property
    def unchanged(self) -> bool:
        return not (self.differing_files or self.only_old or self.only_new)

    def line(self) -> str:
        """One line: unchanged, or what moved."""
        if self.unchanged:
            return f"unchanged ({sum(n for _, _, n in self.rows):,} table rows, {self.n_verdicts} verdicts)"
        parts = []
        rows = [f"{t}: {d:,} of {n:,} rows differ" for t, d, n in self.rows if d]
        parts += rows
        parts.append(f"verdicts: {len(self.moved)} of {self.n_verdicts} moved" if self.n_verdicts else "")
        parts += [f"false alarms ({f}) {_count(a)} -> {_count(b)}" for f, a, b in self.false_alarms if a != b]
        files = self.differing_files + tuple(f"{f} (only before)" for f in self.only_old) + tuple(f"{f} (new)" for f in self.only_new)
        parts.append(f"{len(files)} file(s) differ: {', '.join(files[:8])}{' ...' if len(files) > 8 else ''}")
        return "moved: " + "; ".join(p for p in parts if p)


def _count(pair: tuple[int, int] | None) -> str:
    return "none" if pair is None else f"{pair[0]} of {pair[1]}"


def folder_changes(name: str, old: pathlib.Path, new: pathlib.Path) -> FolderChanges:
    """What moved from ``old`` (the committed copy) to ``new``."""
    before, after = set(committed_files(old)), set(committed_files(new))
    common = sorted(before & after)
    differing = tuple(f for f in common if (old / f).read_bytes() != (new / f).read_bytes())
    rows = tuple((f, *rows_that_differ(old / f, new / f, ROW_KEYS[pathlib.PurePosixPath(f).name]))
                 for f in common if pathlib.PurePosixPath(f).name in ROW_KEYS)
    v_old, v_new = verdicts(old), verdicts(new)
    moved = tuple((k, v_old.get(k, "-"), v_new.get(k, "-")) for k in sorted(set(v_old) | set(v_new)) if v_old.get(k) != v_new.get(k))
    fa_old, fa_new = false_alarms(old), false_alarms(new)
    alarms = tuple((f, fa_old.get(f), fa_new.get(f)) for f in sorted(set(fa_old) | set(fa_new)))
    return FolderChanges(name, differing, tuple(sorted(before - after)), tuple(sorted(after - before)), rows, moved,
                         len(set(v_old) | set(v_new)), alarms)


def changes_table(changes: list[FolderChanges]) -> list[str]:
    """The markdown record of a regeneration: a row per folder, then each folder's moved verdicts."""
    lines = ["| folder | table rows that differ | verdicts that moved | false alarms before -> after | files that differ |",
             "|---|---|---|---|---|"]
    for c in changes:
        rows = "; ".join(f"`{t}` {d:,} of {n:,}" for t, d, n in c.rows) or "-"
        verdict = f"{len(c.moved)} of {c.n_verdicts}" if c.n_verdicts else "-"
        alarms = "; ".join(f"`{f}` {_count(a)} -> {_count(b)}" for f, a, b in c.false_alarms) or "-"
        files = ("none" if c.unchanged else ", ".join(f"`{f}`" for f in c.differing_files + c.only_old + c.only_new))
        lines.append(f"| `{c.name}` | {rows} | {verdict} | {alarms} | {files} |")
    for c in changes:
        if c.moved:
            lines += ["", f"`{c.name}`, the verdicts that moved:", ""]
            lines += [f"- {' / '.join(k[1:])} (`{k[0]}`): {a} -> {b}" for k, a, b in c.moved]
    return lines
