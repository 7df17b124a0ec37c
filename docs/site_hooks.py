"""mkdocs hooks: the README as the site's home page, and the
repository files that pages link to outside docs/ (sweeps/..., configs/..., examples/...) as
files of the site at their repository paths. The pages stay the repository's own markdown,
with links that work on a plain checkout, and ``mkdocs build --strict`` checks every one."""

from __future__ import annotations

import os
import pathlib
import posixpath
import re

from mkdocs.plugins import event_priority
from mkdocs.structure.files import File

ROOT = pathlib.Path(__file__).resolve().parents[1]
#: Repository files outside docs/ that are pages of the site: repository path -> site path.
PAGES = {"README.md": "index.md"}
#: A markdown link or image target (up to a space, a closing parenthesis or an anchor).
LINK = re.compile(r"(\]\()([^)#\s]+)")


def _site_path(repo_path: str) -> str:
    """Where a repository file lies in the site: docs/x at x, the PAGES at theirs, the rest at their own path."""
    if repo_path in PAGES:
        return PAGES[repo_path]
    return repo_path[len("docs/"):] if repo_path.startswith("docs/") else repo_path


def _repo_path(site_path: str) -> str:
    inverse = {v: k for k, v in PAGES.items()}
    return inverse.get(site_path, f"docs/{site_path}")


def _targets(repo_page: str, text: str):
    """(match, the repository file a link of ``repo_page`` points to) for every local link."""
    for match in LINK.finditer(text):
        target = match.group(2)
        if "://" in target or target.startswith("mailto:"):
            continue
        path = (ROOT / repo_page).parent / target
        if path.is_file():
            yield match, pathlib.Path(os.path.normpath(path)).relative_to(ROOT).as_posix()


@event_priority(100)
def on_files(files, config):
    for repo_path, site_path in PAGES.items():
        files.append(File.generated(config, site_path, abs_src_path=str(ROOT / repo_path)))
    pages = [f"docs/{p.relative_to(ROOT / 'docs').as_posix()}" for p in (ROOT / "docs").rglob("*.md")] + ["README.md"]
    wanted = {target for page in pages for _, target in _targets(page, (ROOT / page).read_text())}
    for repo_path in sorted(wanted - set(PAGES)):
        if not repo_path.startswith("docs/"):
            files.append(File.generated(config, repo_path, abs_src_path=str(ROOT / repo_path)))
    return files


def on_page_markdown(markdown, page, config, files):
    """Each local link rewritten from the repository's layout to the site's."""
    repo_page = _repo_path(page.file.src_uri)
    here = posixpath.dirname(page.file.src_uri)
    out, last = [], 0
    for match, repo_path in _targets(repo_page, markdown):
        out += [markdown[last:match.start(2)], posixpath.relpath(_site_path(repo_path), here or ".")]
        last = match.end(2)
    return "".join(out) + markdown[last:]
