"""Compare two result folders of ``aspjax-sweep`` column by column: is a rerun the committed
result, and if not, where does it differ?

    python -m aspjax.commands.compare OLD_DIR NEW_DIR [--files trials.csv summary.csv ...]

Rows are matched by their identity (variant, start, rate, seed for trials.csv; variant,
rate, start for the tables), not by position, and the file formats of earlier engines are
read too: random starts labelled ``101, 102, ...`` (now ``r1, r2, ...``) and the geometry
columns of variants.csv named ``arena, corridor_width, dead_end_depth`` (now ``world.*``).
For each file it prints the columns only one side has, then per common column the number
of rows whose cells differ. Other files (summary.md, claims.md, claims.csv, ...) are
compared byte for byte. Exit 0 when every common column and every other file is identical,
1 otherwise, 2 for a folder or file that is missing.
"""

from __future__ import annotations

import csv
import pathlib
import sys

from aspjax.commands.common import CliParser
from aspjax.columns import RANDOM_POSE_BASE

#: Columns renamed since the first file formats: old name -> new name.
RENAMED = {"arena": "world.arena", "corridor_width": "world.corridor_width", "dead_end_depth": "world.dead_end_depth"}
#: Identity columns of each table, in the order they key a row.
KEYS = {"trials.csv": ("variant", "start_pose", "rate", "seed"), "summary.csv": ("rate", "start_pose"),
        "variants.csv": ("variant", "rate", "start_pose"), "baseline.csv": ("variant",)}
#: Columns that number rows rather than describe them (not compared).
ROW_NUMBERS = ("trial",)


def start_label(cell: str) -> str:
    """A start pose cell in today's labels: ``101`` (an earlier engine's random start 1) -> ``r1``."""
    if cell.isdigit() and int(cell) > RANDOM_POSE_BASE:
        return f"r{int(cell) - RANDOM_POSE_BASE}"
    return cell


def read_table(path: pathlib.Path) -> tuple[list[str], list[dict[str, str]]]:
    """A CSV file's columns and rows, in today's column names and start labels."""
    with path.open(newline="") as f:
        reader = csv.DictReader(f)
        columns = [RENAMED.get(c, c) for c in reader.fieldnames or []]
        rows = [{RENAMED.get(k, k): (start_label(v) if k == "start_pose" else v) for k, v in row.items()} for row in reader]
    return columns, rows


def compare_table(old: pathlib.Path, new: pathlib.Path, keys: tuple[str, ...]) -> tuple[bool, list[str]]:
    """(identical, lines) for two tables: columns on one side only, then per common column
    how many matched rows differ."""
    old_cols, old_rows = read_table(old)
    new_cols, new_rows = read_table(new)
    lines = []
    only_old = [c for c in old_cols if c not in new_cols]
    only_new = [c for c in new_cols if c not in old_cols]
    if only_old:
        lines.append(f"  only in {old.parent.name or old.parent}: {', '.join(only_old)}")
    if only_new:
        lines.append(f"  only in {new.parent.name or new.parent}: {', '.join(only_new)}")
    key = [k for k in keys if k in old_cols and k in new_cols]
    index = lambda rows: {tuple(r[k] for k in key): r for r in rows}
    a, b = index(old_rows), index(new_rows)
    same = len(a) == len(old_rows) and len(b) == len(new_rows) and set(a) == set(b)
    if not same:
        lines.append(f"  rows: {len(old_rows)} and {len(new_rows)}, {len(set(a) & set(b))} with the same identity ({', '.join(key)})")
    common = [c for c in old_cols if c in new_cols and c not in key and c not in ROW_NUMBERS]
    shared = sorted(set(a) & set(b))
    for column in common:
        differ = sum(a[k][column] != b[k][column] for k in shared)
        lines.append(f"  {column}: {'identical' if not differ else f'differs in {differ} of {len(shared)} rows'}")
        same = same and not differ
    return same, lines


def compare_folders(old: pathlib.Path, new: pathlib.Path, files: list[str] | None = None) -> tuple[bool, list[str]]:
    """(identical, report lines) for two result folders."""
    names = files or sorted({p.name for p in old.iterdir() if p.is_file() and p.suffix in (".csv", ".md")}
                            | {p.name for p in new.iterdir() if p.is_file() and p.suffix in (".csv", ".md")})
    all_same, lines = True, []
    for name in names:
        a, b = old / name, new / name
        if not (a.is_file() and b.is_file()):
            lines.append(f"{name}: only in {(a if a.is_file() else b).parent}")
            all_same = False
            continue
        if name in KEYS:
            same, detail = compare_table(a, b, KEYS[name])
            lines.append(f"{name}: {'identical in every common column' if same else 'differs'}")
            lines += detail
        else:
            same = a.read_bytes() == b.read_bytes()
            lines.append(f"{name}: {'byte-identical' if same else 'differs'}")
        all_same = all_same and same
    return all_same, lines


def main(argv: list[str] | None = None) -> int:
    """The command (the module's doc): its exit code."""
    parser = CliParser(prog="python -m aspjax.commands.compare", description=__doc__.splitlines()[0])
    parser.add_argument("old", type=pathlib.Path)
    parser.add_argument("new", type=pathlib.Path)
    parser.add_argument("--files", nargs="+", help="files to compare (default: every .csv and .md of either folder)")
    args = parser.parse_args(argv)
    for folder in (args.old, args.new):
        if not folder.is_dir():
            print(f"compare: error: {folder} is not a folder", file=sys.stderr)
            return 2
    same, lines = compare_folders(args.old, args.new, args.files)
    print("\n".join(lines))
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
