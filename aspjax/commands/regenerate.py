"""``aspjax-regenerate``: every committed result folder made again by the commands of
``sweeps/MANIFEST.yaml``, compared with its committed copy, and with ``--apply`` put in its
place, saying what moved (docs/regenerate.md).

    aspjax-regenerate --check [FOLDER ...] [--workspace DIR] [--root DIR]
    aspjax-regenerate --apply [FOLDER ...] [--date YYYY-MM-DD]

The commands run as written, one folder after another in the manifest's order, from a
workspace (default ``.regenerate/``, ignored by git) whose ``configs`` is the repository's
and whose ``sweeps/`` holds only what this regeneration made, so a command's relative paths
read the folders made before it; a folder that reads one not regenerated here gets the
committed copy. For each folder it prints one line: unchanged, or the table rows that differ,
the verdicts that moved and the placebos' false alarms before and after
(:mod:`aspjax.commands.changes`). Resumable: a folder whose commands finished with the same
engine (the package's source, the configs and the library versions) is not run again; one
that was interrupted resumes through its commands' own checkpoints.

``--check`` exits 0 only when every checked folder is unchanged (1 when one moved);
``--apply`` replaces each regenerated folder and writes the record of the regeneration,
``docs/regenerations/DATE.md`` (the table of what moved). Exit 2: bad input, or a command
that failed (its log is named).
"""

from __future__ import annotations

import dataclasses
import datetime
import hashlib
import json
import pathlib
import shlex
import shutil
import subprocess
import sys
import time

from aspjax.commands.changes import FolderChanges, changes_table, committed_files, folder_changes
from aspjax.commands.common import CliParser, command_error

PROG = "aspjax-regenerate"
MANIFEST = pathlib.Path("sweeps") / "MANIFEST.yaml"
RECORDS = pathlib.Path("docs") / "regenerations"
#: The libraries whose versions are part of the engine (pinned in pyproject.toml).
LIBRARIES = ("jax", "jaxlib", "mujoco", "mujoco-mjx", "numpy", "scipy", "evosax", "matplotlib")


class RegenerateError(Exception):
    """Bad input or a failed command: one line."""


@dataclasses.dataclass(frozen=True)
class Entry:
    """One committed folder: the commands that make it, and the folders they read."""

    name: str
    commands: tuple[str, ...]
    reads: tuple[str, ...] = ()


def load_manifest(path: pathlib.Path) -> list[Entry]:
    """The manifest's folders in order; a :class:`RegenerateError` naming what is wrong."""
    import yaml

    try:
        raw = yaml.safe_load(path.read_text())
    except (OSError, yaml.YAMLError) as err:
        raise RegenerateError(f"{path}: {err}") from None
    folders = raw.get("folders") if isinstance(raw, dict) else None
    if not isinstance(folders, dict) or not folders:
        raise RegenerateError(f"{path}: needs a 'folders:' mapping of folder name -> its commands")
    entries = []
    for name, spec in folders.items():
        spec = {"commands": spec} if isinstance(spec, list) else spec
        if not isinstance(spec, dict) or not spec.get("commands") or not all(isinstance(c, str) for c in spec["commands"]):
            raise RegenerateError(f"{path}: folder {name!r} needs a list of commands (or commands: and reads:)")
        unknown = [r for r in spec.get("reads", []) if r not in [e.name for e in entries]]
        if unknown or set(spec) - {"commands", "reads"}:
            raise RegenerateError(f"{path}: folder {name!r}: " + (f"reads {unknown}, which no earlier folder is" if unknown else
                                                                  f"unknown keys {sorted(set(spec) - {'commands', 'reads'})}"))
        entries.append(Entry(str(name), tuple(spec["commands"]), tuple(spec.get("reads", []))))
    return entries


def engine_digest(root: pathlib.Path) -> str:
    """What a folder's bytes depend on besides its commands: the package's source, the
    configs and the libraries' versions."""
    from importlib import metadata

    import aspjax

    h = hashlib.sha256()
    for base in (pathlib.Path(aspjax.__file__).parent, root / "configs"):
        for path in sorted(p for p in base.rglob("*") if p.is_file() and p.suffix in (".py", ".yaml")):
            h.update(path.relative_to(base).as_posix().encode() + b"\0" + path.read_bytes())
    for name in LIBRARIES:
        try:
            h.update(f"{name}=={metadata.version(name)}".encode())
        except metadata.PackageNotFoundError:
            h.update(f"{name} missing".encode())
    return h.hexdigest()


def command_argv(command: str) -> list[str]:
    """A manifest command as this interpreter runs it: ``aspjax-X`` -> ``python -m`` its
    module (pyproject's console scripts), ``python`` -> this interpreter."""
    from importlib import metadata

    argv = shlex.split(command)
    scripts = {e.name: e.value.split(":")[0] for e in metadata.entry_points(group="console_scripts") if e.name.startswith("aspjax-")}
    if argv[0] in scripts:
        return [sys.executable, "-m", scripts[argv[0]], *argv[1:]]
    if argv[0] in ("python", "python3"):
        return [sys.executable, *argv[1:]]
    raise RegenerateError(f"manifest command {command!r}: starts with neither an aspjax-* command nor python")


@dataclasses.dataclass
class Workspace:
    """Where a regeneration runs: ``configs`` (a link to the repository's), ``sweeps/``
    (what it made), ``logs/`` and ``state/`` (per folder: the engine it ran with, done or not)."""

    folder: pathlib.Path
    root: pathlib.Path

    def prepare(self) -> None:
        for sub in ("sweeps", "logs", "state"):
            (self.folder / sub).mkdir(parents=True, exist_ok=True)
        link = self.folder / "configs"
        if link.is_symlink() or link.exists():
            if link.resolve() == (self.root / "configs").resolve():
                return
            link.unlink() if link.is_symlink() else shutil.rmtree(link)
        link.symlink_to((self.root / "configs").resolve(), target_is_directory=True)

    def state(self, name: str) -> dict:
        path = self.folder / "state" / f"{name}.json"
        return json.loads(path.read_text()) if path.is_file() else {}

    def set_state(self, name: str, **state) -> None:
        (self.folder / "state" / f"{name}.json").write_text(json.dumps(state))

    def made(self, name: str) -> pathlib.Path:
        return self.folder / "sweeps" / name

    def committed(self, name: str) -> pathlib.Path:
        return self.root / "sweeps" / name


def make_folder(entry: Entry, ws: Workspace, engine: str, say) -> float:
    """Run ``entry``'s commands in ``ws`` unless they finished there with ``engine``; the
    seconds they took (this time or the time that finished them)."""
    state = ws.state(entry.name)
    if state.get("engine") == engine and state.get("done"):
        say("  made before with this engine: not run again")
        return state["seconds"]
    if state.get("engine") != engine:  # another engine's partial run: start afresh
        shutil.rmtree(ws.made(entry.name), ignore_errors=True)
    for dep in entry.reads:
        if not ws.state(dep).get("done") or ws.state(dep).get("engine") != engine:
            shutil.rmtree(ws.made(dep), ignore_errors=True)
            copy_committed(ws.committed(dep), ws.made(dep))
            say(f"  reads {dep}: the committed copy (not regenerated here)")
    ws.set_state(entry.name, engine=engine, done=False)
    t0 = time.perf_counter()
    log = ws.folder / "logs" / f"{entry.name}.log"
    with log.open("a") as out:
        for command in entry.commands:
            out.write(f"$ {command}\n")
            out.flush()
            rc = subprocess.run(command_argv(command), cwd=ws.folder, stdout=out, stderr=subprocess.STDOUT).returncode
            if rc != 0:
                raise RegenerateError(f"{entry.name}: `{command}` exited {rc}; its output is in {log}")
    seconds = time.perf_counter() - t0
    ws.set_state(entry.name, engine=engine, done=True, seconds=seconds)
    return seconds


def copy_committed(src: pathlib.Path, dst: pathlib.Path) -> None:
    """Replace ``dst``'s committed files with ``src``'s (the rest of ``dst`` is kept)."""
    for rel in committed_files(dst):
        (dst / rel).unlink()
    for rel in committed_files(src):
        (dst / rel).parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(src / rel, dst / rel)


def record(root: pathlib.Path, date: str, changes: list[FolderChanges], seconds: dict[str, float]) -> pathlib.Path:
    """docs/regenerations/DATE.md: the machine, the engine's commit, the math mode the
    folders were made in (their resolved.yaml say it) and what moved."""
    from aspjax.processor import family_number, model_number, processor

    maths = sorted({lines[0].lstrip("# ") for c in changes if (path := root / "sweeps" / c.name / "resolved.yaml").is_file()
                    and (lines := path.read_text().splitlines()) and lines[0].startswith("# math:")})
    try:
        commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=root, capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        commit = "unknown"
    lines = [f"# The regeneration of {date}", "", f"`aspjax-regenerate --apply` on commit {commit} (the engine; uncommitted changes "
             f"are not named), on {processor()}, family {family_number()} model {model_number()}; the folders' {'; '.join(maths) or 'math mode unrecorded'}. Each folder was made "
             "again by its commands in `sweeps/MANIFEST.yaml` and compared with the copy committed before; the committed folders "
             "are now the new ones.", ""]
    lines += changes_table(changes)
    lines += ["", "Wall time per folder: " + ", ".join(f"`{c.name}` {seconds[c.name]:.0f} s" for c in changes) + "."]
    path = root / RECORDS / f"{date}.md"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(lines) + "\n")
    return path


def regenerate(root: pathlib.Path, names: list[str], apply: bool, workspace: pathlib.Path, date: str, say=print) -> int:
    """The command without its flags: 0 unchanged (or applied), 1 moved (``--check``)."""
    entries = load_manifest(root / MANIFEST)
    unknown = [n for n in names if n not in [e.name for e in entries]]
    if unknown:
        raise RegenerateError(f"no folder {unknown} in {MANIFEST}: it lists {', '.join(e.name for e in entries)}")
    chosen = [e for e in entries if not names or e.name in names]
    ws = Workspace(workspace, root)
    ws.prepare()
    engine = engine_digest(root)
    changes, seconds = [], {}
    t0 = time.perf_counter()
    for k, entry in enumerate(chosen):
        say(f"[{k + 1}/{len(chosen)}] {entry.name}: {len(entry.commands)} command(s), log {ws.folder / 'logs' / (entry.name + '.log')}")
        seconds[entry.name] = make_folder(entry, ws, engine, say)
        change = folder_changes(entry.name, ws.committed(entry.name), ws.made(entry.name))
        changes.append(change)
        if apply and not change.unchanged:
            copy_committed(ws.made(entry.name), ws.committed(entry.name))
        say(f"[{k + 1}/{len(chosen)}] {entry.name}: {seconds[entry.name]:.0f} s: {change.line()}{' (applied)' if apply and not change.unchanged else ''}")
    say(f"{sum(c.unchanged for c in changes)} of {len(changes)} folder(s) unchanged, in {time.perf_counter() - t0:.0f} s")
    say("\n".join(changes_table(changes)))
    if apply:
        say(f"wrote {record(root, date, changes, seconds).relative_to(root)}")
        return 0
    return 0 if all(c.unchanged for c in changes) else 1


def main(argv: list[str] | None = None) -> int:
    """The command (the module's doc): its exit code."""
    parser = CliParser(prog=PROG, description="Make every committed result folder again (sweeps/MANIFEST.yaml) and say what moved.")
    mode = parser.add_mutually_exclusive_group(required=True)
    mode.add_argument("--check", action="store_true", help="compare with the committed folders; exit 0 only when all are unchanged")
    mode.add_argument("--apply", action="store_true", help="also replace the committed folders and write docs/regenerations/DATE.md")
    parser.add_argument("folders", nargs="*", help="folders of the manifest (default: all, in its order)")
    parser.add_argument("--root", default=".", help="the repository (default: here)")
    parser.add_argument("--workspace", help="where the commands run (default: ROOT/.regenerate; kept, so a rerun resumes)")
    parser.add_argument("--date", default=datetime.date.today().isoformat(), help="the record's date (default: today)")
    args = parser.parse_args(argv)
    root = pathlib.Path(args.root).resolve()
    if not (root / MANIFEST).is_file():
        return command_error(PROG, f"no {MANIFEST} in {root}: run from the repository's root or pass --root")
    try:
        return regenerate(root, args.folders, args.apply, pathlib.Path(args.workspace or root / ".regenerate").resolve(), args.date,
                          say=lambda line: print(line, flush=True))
    except RegenerateError as err:
        return command_error(PROG, err)
    except KeyboardInterrupt:
        print(f"\n{PROG}: interrupted; run the same command again to resume", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
