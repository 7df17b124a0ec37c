"""No hand-copied number goes stale: every number that the README and docs/ quote from a
committed result sits in a block that names the files it comes from,

    <!-- numbers: sweeps/paper/summary.md sweeps/paper_starts/summary.md -->
    ... the quoting text or table ...
    <!-- /numbers -->

and every number in such a block is found, as printed, in one of its files; and every
effect quoted with an interval ("96 % [92, 97]") stands in such a block. A regeneration
that moves a quoted number fails here until the text is brought up to date. The records of
regenerations (docs/regenerations/) quote the numbers of then and are left out."""

import pathlib
import re

import pytest

from shapes import ROOT

BLOCK = re.compile(r"<!-- numbers: (?P<sources>.*?) -->(?P<body>.*?)<!-- /numbers -->", re.S)
#: A number as a report prints it: optional sign, digits with thousands commas, decimals.
NUMBER = re.compile(r"(?<![\w.\-+])[-+−]?\d[\d,]*(?:\.\d+)?(?![\w.]*\w)")
#: Not quotes: references to the paper's equations, tables and figures, and sections.
REFERENCE = re.compile(r"\b(?:Eq|Eqs|Table|Fig|Section|issue)\.? \d+(?:[-–]\d+)?")
#: An effect quoted with its interval: a number (maybe with a unit) then "[low, high]".
INTERVAL = re.compile(r"\d(?: ?%| m\^2| s| points)?\)? \[[-+]?\d[\d.,]*, [-+]?\d[\d.]*\]")


def pages() -> list[pathlib.Path]:
    return [ROOT / "README.md"] + sorted(p for p in (ROOT / "docs").rglob("*.md") if "regenerations" not in p.parts)


def normal(number: str) -> str:
    """A number without its sign and thousands commas, as compared."""
    return number.lstrip("+-−").replace(",", "")


def numbers_in(text: str, table: bool = False) -> set[str]:
    """Every number of a file's text (``table``: a CSV file, whose commas separate cells)."""
    return {normal(n) for n in NUMBER.findall(text.replace(",", " ") if table else text)}


def quoted(body: str) -> list[str]:
    """The numbers a block quotes: its text without code spans, link targets, comments and references."""
    body = re.sub(r"`[^`]*`", " ", body)
    body = re.sub(r"\]\([^)]*\)", "]", body)
    body = re.sub(r"<!--.*?-->", " ", body, flags=re.S)
    body = REFERENCE.sub(" ", body)
    body = "\n".join(line for line in body.splitlines() if not re.fullmatch(r"\s*\|?[\s|:-]*", line))  # table rules
    return [normal(n) for n in NUMBER.findall(body)]


@pytest.mark.parametrize("page", pages(), ids=lambda p: str(p.relative_to(ROOT)))
def test_every_quoted_number_is_in_the_files_its_block_names(page):
    text = page.read_text()
    assert text.count("<!-- numbers:") == text.count("<!-- /numbers -->"), "an unclosed numbers block"
    missing = []
    for block in BLOCK.finditer(text):
        sources = block.group("sources").split()
        assert sources, f"a numbers block without its files in {page.name}"
        found = set()
        for source in sources:
            path = ROOT / source
            assert path.is_file(), f"{page.name}: a numbers block names {source}, which is not a committed file"
            found |= numbers_in(path.read_text(), table=path.suffix == ".csv")
        line = text[:block.start()].count("\n") + 1
        missing += [f"{page.relative_to(ROOT)}:{line}: {n} (not in {' '.join(sources)})" for n in quoted(block.group("body")) if n not in found]
    assert not missing, "numbers that no named file holds:\n" + "\n".join(missing)


@pytest.mark.parametrize("page", pages(), ids=lambda p: str(p.relative_to(ROOT)))
def test_every_interval_quoted_stands_in_a_numbers_block(page):
    text = page.read_text()
    spans = [(b.start(), b.end()) for b in BLOCK.finditer(text)]
    outside = [text[:m.start()].count("\n") + 1 for m in INTERVAL.finditer(text) if not any(lo <= m.start() < hi for lo, hi in spans)]
    assert not outside, f"{page.relative_to(ROOT)}: intervals quoted outside a numbers block, lines {sorted(set(outside))}"


def test_the_check_can_fail(tmp_path):
    """A number that its file does not hold is found missing; one it holds is not."""
    source = tmp_path / "s.md"
    source.write_text("| AR 1 | 96% [92, 97] | 2,400 trials |\n")
    assert set(quoted("AR 1: 96 % [92, 97] of 2,400")) <= numbers_in(source.read_text())
    assert "95" in set(quoted("96 % [95, 97]")) - numbers_in(source.read_text())
    assert quoted("Eq. 8, Table 1 and `configs/paper.yaml --seeds 30` [link](sweeps/x_2.md)") == []
