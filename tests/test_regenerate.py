"""aspjax-regenerate on a repository of one small folder: --apply makes and records it,
--check then finds it unchanged without running it again, and finds the rows, verdicts and
files that moved when the committed copy differs; the committed manifest names every
committed folder, in an order in which each reads only folders made before it."""

import pathlib

import pytest
import yaml

from aspjax.commands import regenerate as rg
from aspjax.commands.changes import committed_files, folder_changes
from shapes import ROOT, short


@pytest.fixture
def repo(tmp_path):
    (tmp_path / "configs").mkdir()
    (tmp_path / "configs" / "short.yaml").write_text(yaml.safe_dump(short(name="short")))
    (tmp_path / "sweeps").mkdir()
    (tmp_path / "sweeps" / "MANIFEST.yaml").write_text(yaml.safe_dump({"folders": {"short": ["aspjax-sweep configs/short.yaml --quiet"]}}))
    return tmp_path


@pytest.mark.xdist_group("short")  # tests/shapes.py
def test_apply_then_check_then_a_moved_row_and_verdict(repo, tmp_path):
    lines = []
    ws = tmp_path / "ws"
    assert rg.regenerate(repo, [], True, ws, "2026-01-02", say=lines.append) == 0
    committed = repo / "sweeps" / "short"
    assert {"trials.csv", "summary.md", "resolved.yaml", "fig2.png"} <= set(committed_files(committed))
    assert "run.txt" not in committed_files(committed) and (ws / "sweeps" / "short" / "run.txt").is_file()
    record = (repo / "docs" / "regenerations" / "2026-01-02.md").read_text()
    assert "| `short` |" in record and "`trials.csv`" in record

    lines.clear()
    assert rg.regenerate(repo, ["short"], False, ws, "2026-01-03", say=lines.append) == 0
    assert any("not run again" in line for line in lines) and any("short: " in line and "unchanged (15 table rows" in line for line in lines)

    trials = (committed / "trials.csv").read_text().splitlines()
    header = trials[0].split(",")
    cells = trials[1].split(",")
    cells[header.index("collisions")] = str(int(cells[header.index("collisions")]) + 1)
    (committed / "trials.csv").write_text("\n".join([trials[0], ",".join(cells), *trials[2:]]) + "\n")
    summary = (committed / "summary.md").read_text()
    verdict_line = next(line for line in summary.splitlines() if line.startswith("| AR 1: about 96% fewer collisions than AR 0 |"))
    old = verdict_line.split("|")[3].strip().strip("*")
    new = "agrees" if old != "agrees" else "opposite"
    (committed / "summary.md").write_text(summary.replace(verdict_line, verdict_line.replace(f"**{old}**", f"**{new}**")))
    lines.clear()
    assert rg.regenerate(repo, ["short"], False, ws, "2026-01-03", say=lines.append) == 1
    line = next(line for line in lines if line.startswith("[1/1] short:") and "moved" in line)
    assert "trials.csv: 1 of 15 rows differ" in line and "verdicts: 1 of" in line
    change = folder_changes("short", committed, ws / "sweeps" / "short")
    withheld = old.split(" (coverage")[0]  # a withheld verdict's quoted coverage is not part of it
    assert change.moved == ((("summary.md", "AR 1: about 96% fewer collisions than AR 0"), new, withheld),)
    assert set(change.differing_files) == {"trials.csv", "summary.md"}


def test_bad_manifests_and_folders_are_one_line(repo, tmp_path, capsys):
    manifest = repo / "sweeps" / "MANIFEST.yaml"
    for text, words in (("folders: 3\n", "needs a 'folders:' mapping"), ("folders: {a: {commands: [x], reads: [b]}}\n", "reads ['b']"),
                        ("folders: {a: [ls -l]}\n", "neither an aspjax-* command nor python")):
        manifest.write_text(text)
        assert rg.main(["--check", "--root", str(repo), "--workspace", str(tmp_path / "ws")]) == 2
        err = capsys.readouterr().err.strip()
        assert len(err.splitlines()) == 1 and words in err, err
    assert rg.main(["--check", "--root", str(tmp_path / "nowhere")]) == 2
    assert "no sweeps/MANIFEST.yaml" in capsys.readouterr().err
    manifest.write_text("folders: {short: [aspjax-sweep configs/short.yaml]}\n")
    assert rg.main(["--check", "nosuch", "--root", str(repo), "--workspace", str(tmp_path / "ws")]) == 2
    assert "no folder ['nosuch']" in capsys.readouterr().err


def test_the_manifest_makes_every_committed_folder_in_an_order_that_reads_only_earlier_ones():
    entries = rg.load_manifest(ROOT / rg.MANIFEST)
    names = [e.name for e in entries]
    committed = sorted(p.name for p in (ROOT / "sweeps").iterdir() if p.is_dir())
    assert sorted(names) == committed
    for entry in entries:
        for command in entry.commands:
            argv = rg.command_argv(command)
            assert argv[1] == "-m" and argv[2].startswith("aspjax.commands."), command
            for word in argv[3:]:
                if word.startswith("sweeps/"):  # a folder a command reads or writes: its own, or one made before it
                    folder = word.split("/")[1]
                    assert folder == entry.name or names.index(folder) < names.index(entry.name), (entry.name, word)
                if word.startswith("configs/"):
                    assert (ROOT / word).is_file(), word
    paradigms = yaml.safe_load((ROOT / "configs" / "paradigms.yaml").read_text())
    entry = entries[names.index("paradigms")]
    assert paradigms["robot"] == "sweeps/paradigms_robot" and "paradigms_robot" in entry.reads
    assert names.index("rules_calibration") < names.index("rules")


def test_a_withheld_verdicts_coverage_is_not_a_moved_verdict(tmp_path):
    """A verdict withheld for its design quotes its measured coverage; a point of coverage
    changes the file, not the verdict (a change of the verdict word still counts)."""
    from aspjax.commands.changes import SUMMARY_CLAIMS

    def folder(name, verdict):
        path = tmp_path / name
        path.mkdir()
        (path / "summary.md").write_text(f"# x\n\n{SUMMARY_CLAIMS}\n\n| claim | we found | verdict | note |\n|---|---|---|---|\n"
                                         f"| AR 1: fewer collisions | 97% | **{verdict}** | - |\n")
        return path

    old = folder("old", "too few units (coverage 95 %)")
    coverage = folder_changes("f", old, folder("coverage", "too few units (coverage 96 %)"))
    assert coverage.differing_files == ("summary.md",) and coverage.moved == () and coverage.n_verdicts == 1
    word = folder_changes("f", old, folder("word", "agrees"))
    assert word.moved == ((("summary.md", "AR 1: fewer collisions"), "too few units", "agrees"),)


def test_a_family_of_contrasts_counts_each_metric_verdict_and_each_joint_reading(tmp_path):
    """contrasts*.csv (aspjax.commands.contrast): a verdict per contrast and metric, and the
    contrast's joint reading once; a moved interval end that keeps its verdict moves none."""
    def folder(name, rows):
        path = tmp_path / name
        path.mkdir()
        lines = ["contrast,reads,metric,point,low,high,bound,verdict,joint"] + [",".join(r) for r in rows]
        (path / "contrasts_x.csv").write_text("\n".join(lines) + "\n")
        return path

    rows = [["b against a", "", "contact_time_s", "-80", "-97", "10", "20", "not distinguishable", "trade"],
            ["b against a", "", "explored_area_m2", "-50", "-60", "-40", "20", "worse", "trade"]]
    old = folder("old", rows)
    interval = folder_changes("f", old, folder("interval", [rows[0][:4] + ["-98"] + rows[0][5:], rows[1]]))
    assert interval.differing_files == ("contrasts_x.csv",) and interval.moved == () and interval.n_verdicts == 3
    moved = folder_changes("f", old, folder("moved", [rows[0][:7] + ["better", "avoids better"], rows[1][:8] + ["avoids better"]]))
    assert moved.moved == ((("contrasts_x.csv", "b against a", "", "contact and exploration"), "trade", "avoids better"),
                           (("contrasts_x.csv", "b against a", "", "contact_time_s"), "not distinguishable", "better"))
