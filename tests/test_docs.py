"""The documentation: the site builds with ``mkdocs build --strict`` (a broken link, a
missing page or an API reference that does not resolve fails), and every public function
and class of the package, and every public method of the API reference's classes, has a
docstring."""

import importlib
import inspect
import pathlib
import re
import subprocess
import sys

from shapes import ROOT


def test_the_site_builds_strict(tmp_path):
    res = subprocess.run([sys.executable, "-m", "mkdocs", "build", "--strict", "--site-dir", str(tmp_path / "site")], cwd=ROOT,
                         capture_output=True, text=True, env={**__import__("os").environ, "NO_MKDOCS_2_WARNING": "1"})
    assert res.returncode == 0, res.stderr[-3000:]
    assert (tmp_path / "site" / "index.html").is_file() and (tmp_path / "site" / "api" / "plasticity" / "index.html").is_file()
    home = (tmp_path / "site" / "index.html").read_text()
    assert "sweeps/paper_starts/fig2.png" in home and (tmp_path / "site" / "sweeps" / "paper_starts" / "fig2.png").is_file()
    api = (tmp_path / "site" / "api" / "plasticity" / "index.html").read_text()
    assert "asp_update" in api and "Eq. 8" in api  # the reference is the docstrings'
    assert (tmp_path / "site" / "tutorial" / "index.html").is_file()


def _modules():
    for path in sorted((ROOT / "aspjax").rglob("*.py")):
        parts = path.relative_to(ROOT).with_suffix("").parts
        yield ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _api_modules() -> set[str]:
    return {m for p in (ROOT / "docs" / "api").glob("*.md") for m in re.findall(r"^::: ([\w.]+)", p.read_text(), re.M)}


def test_every_public_function_and_class_has_a_docstring():
    api, missing = _api_modules(), []
    assert "aspjax.plasticity.asp" in api and "aspjax.sim.env" in api and "aspjax.sweep.driver" in api
    for name in _modules():
        module = importlib.import_module(name)
        for key, value in vars(module).items():
            if key.startswith("_") or not (inspect.isfunction(value) or inspect.isclass(value)) or value.__module__ != name:
                continue
            if not (value.__doc__ or "").strip():
                missing.append(f"{name}.{key}")
            if inspect.isclass(value) and name in api:
                for attr, member in vars(value).items():
                    fn = member.fget if isinstance(member, property) else getattr(member, "__func__", member)
                    if not attr.startswith("_") and inspect.isfunction(fn) and not (fn.__doc__ or "").strip():
                        missing.append(f"{name}.{key}.{attr}")
    assert not missing, "no docstring: " + ", ".join(missing)
