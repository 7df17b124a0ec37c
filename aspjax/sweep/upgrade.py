"""The earlier forms of a sweep config, read with one note: the keys that moved into a
section (:data:`MOVED_KEYS`: the geometry into ``world:``, the dissociation rate into
``rule:``), in the config and in its variants, so that old configs and old result folders
(``resolved.yaml``) keep working and resolve to the same config and fingerprint."""

from __future__ import annotations

import warnings
from typing import Callable

from aspjax.decoding import ConfigError

#: Keys of the config's earlier forms, before the world's geometry moved into ``world:`` and
#: ASP's dissociation rate into ``rule:``.
MOVED_KEYS = {"arena": "world.arena", "corridor_width": "world.corridor_width", "dead_end_depth": "world.dead_end_depth",
              "dissociation_rate": "rule.dissociation_rate"}


def _note(message: str) -> None:
    warnings.warn(message, FutureWarning, stacklevel=3)


def upgrade(raw: dict, where: str, on_note: Callable[[str], None] | None = None) -> dict:
    """``raw`` with the keys of the config's earlier forms (:data:`MOVED_KEYS`: the geometry
    and the dissociation rate at the top level) moved to their place in ``world:`` and
    ``rule:``, in the config and in its variants; ``on_note`` (default: a FutureWarning) is
    told once, in one line. A key given in both places is a :class:`ConfigError`."""
    note = on_note or _note
    raw, moved = dict(raw), []
    for old, new in MOVED_KEYS.items():
        if old in raw:
            name, leaf = new.split(".", 1)
            section = raw.get(name)
            section = dict(section) if isinstance(section, dict) else {} if section is None else section
            if not isinstance(section, dict):
                continue  # decode reports the bad section
            if leaf in section:
                raise ConfigError(f"{where}: key '{old}' is given twice, at the top level (the old form) and as '{new}'; keep '{new}'")
            section[leaf] = raw.pop(old)
            raw[name] = section
            moved.append(old)
    spec = raw.get("variants")
    if isinstance(spec, dict):
        spec = dict(spec)
        grid = spec.get("grid")
        if isinstance(grid, dict) and any(k in MOVED_KEYS for k in grid):
            moved += [k for k in grid if k in MOVED_KEYS]
            spec["grid"] = {MOVED_KEYS.get(k, k): v for k, v in grid.items()}
        named = spec.get("named")
        if isinstance(named, list) and any(isinstance(v, dict) and set(v) & set(MOVED_KEYS) for v in named):
            moved += [k for v in named if isinstance(v, dict) for k in v if k in MOVED_KEYS]
            spec["named"] = [{MOVED_KEYS.get(k, k): x for k, x in v.items()} if isinstance(v, dict) else v for v in named]
        raw["variants"] = spec
    if moved:
        keys = list(dict.fromkeys(moved))
        note(f"{where}: read in the old form: {', '.join(repr(k) for k in keys)} now live{'s' if len(keys) == 1 else ''} in a section "
             f"({', '.join(repr(MOVED_KEYS[k]) for k in keys)}); resolved.yaml is written in the new form")
    return raw
