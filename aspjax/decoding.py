"""One decoder for every configuration: plain mappings (YAML, flags, keyword arguments)
-> frozen dataclasses, driven by their type annotations.

Each config class (``EnvConfig``, ``TrainConfig``, ``BellSchedule``, ``SweepConfig``) keeps
its own range checks in ``__post_init__`` and raises :class:`InvalidValue` naming the key;
:func:`decode` checks types, rejects unknown keys and adds the source and the key's full
path, so every user error is one line: ``configs/x.yaml: key 'train.hidden' must be >= 1, got 0``.
"""

from __future__ import annotations

import dataclasses
import functools
import math
import pathlib
import types
import typing
from typing import Any, Literal, Mapping, Union

import yaml


class ConfigError(ValueError):
    """A user error in a configuration, as one line naming where and which key."""


class InvalidValue(ConfigError):
    """A range check failed for ``key`` (relative to its class); :func:`decode` adds the path."""

    def __init__(self, key: str, message: str):
        self.key, self.message = key, message
        super().__init__(f"key '{key}' {message}")


def require(ok: bool, key: str, message: str) -> None:
    """Raise :class:`InvalidValue` for ``key`` unless ``ok`` (the range checks' one helper)."""
    if not ok:
        raise InvalidValue(key, message)


class _StrictLoader(yaml.SafeLoader):
    """YAML's safe loader, refusing a mapping that repeats a key (YAML says keys are unique;
    PyYAML would keep the last value silently)."""

    def construct_mapping(self, node, deep=False):
        seen = {}
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=deep)
            if key in seen:
                raise _DuplicateKey(f"key '{key}' appears twice, on lines {seen[key] + 1} and {key_node.start_mark.line + 1}")
            seen[key] = key_node.start_mark.line
        return super().construct_mapping(node, deep)


class _DuplicateKey(yaml.YAMLError):
    pass


def read_yaml(path: str | pathlib.Path) -> dict:
    """A YAML file holding a mapping (empty file: ``{}``); :class:`ConfigError` otherwise,
    also for a key given twice."""
    path = pathlib.Path(path)
    try:
        text = path.read_text()
    except OSError as err:
        raise ConfigError(f"{path}: cannot read ({err.strerror})") from None
    try:
        raw = yaml.load(text, Loader=_StrictLoader)
    except _DuplicateKey as err:
        raise ConfigError(f"{path}: {err}") from None
    except yaml.YAMLError as err:
        raise ConfigError(f"{path}: not valid YAML ({str(err).splitlines()[0]})") from None
    raw = {} if raw is None else raw
    if not isinstance(raw, dict):
        raise ConfigError(f"{path}: expected a mapping of settings, got {type(raw).__name__}")
    return raw


@functools.cache
def _hints(cls) -> dict[str, Any]:
    return typing.get_type_hints(cls)


def _describe(want) -> str:
    origin, args = typing.get_origin(want), typing.get_args(want)
    if origin in (Union, types.UnionType):
        return " or ".join(_describe(a) for a in args)
    if origin is Literal:
        return "one of " + ", ".join(repr(a) for a in args)
    if want is float:
        return "a finite number"
    if origin is tuple:
        return f"a list of {_describe(args[0])}s"
    if dataclasses.is_dataclass(want):
        return "a mapping"
    return {int: "an integer", float: "a number", bool: "true or false", str: "a string", type(None): "null"}.get(want, str(want))


class _Mismatch(Exception):
    pass


def _value(want, value, where: str, path: str):
    """``value`` converted to the annotation ``want``; _Mismatch if it does not fit."""
    origin, args = typing.get_origin(want), typing.get_args(want)
    if origin in (Union, types.UnionType):
        for option in args:
            try:
                return _value(option, value, where, path)
            except _Mismatch:
                continue
        raise _Mismatch
    if origin is Literal:
        if value in args and not isinstance(value, bool):
            return value
        raise _Mismatch
    if origin is tuple:  # tuple[X, ...]
        if not isinstance(value, (list, tuple)):
            raise _Mismatch
        return tuple(_value(args[0], v, where, path) for v in value)
    if dataclasses.is_dataclass(want):
        if isinstance(value, want):
            return value
        if not isinstance(value, Mapping):
            raise _Mismatch
        return decode(want, value, where, prefix=f"{path}.")
    if want is type(None):
        if value is None:
            return None
        raise _Mismatch
    if want is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            raise _Mismatch
        return float(value)
    if want is int or want is bool or want is str:
        if isinstance(value, want) and not (want is int and isinstance(value, bool)):
            return value
        raise _Mismatch
    return value  # Any


def decode(cls, raw: Mapping, where: str = "config", prefix: str = ""):
    """Build the frozen dataclass ``cls`` from the mapping ``raw``.

    Missing keys take the class's defaults; nested dataclasses are decoded from nested
    mappings. Unknown keys, values of the wrong type and failed range checks raise
    :class:`ConfigError` with ``where`` (e.g. the file) and the key's path (``prefix`` +
    key) in one line.
    """
    if not isinstance(raw, Mapping):
        raise ConfigError(f"{where}: expected a mapping of {cls.__name__} settings, got {type(raw).__name__}")
    hints = _hints(cls)
    names = [f.name for f in dataclasses.fields(cls) if f.init]
    values = {}
    for key, value in raw.items():
        if key not in names:
            raise ConfigError(f"{where}: unknown key '{prefix}{key}' (value {value!r}); valid: {', '.join(names)}")
        try:
            values[key] = _value(hints[key], value, where, f"{prefix}{key}")
        except _Mismatch:
            raise ConfigError(f"{where}: key '{prefix}{key}' must be {_describe(hints[key])}, got {value!r}") from None
    try:
        return cls(**values)
    except InvalidValue as err:
        raise ConfigError(f"{where}: key '{prefix}{err.key}' {err.message}") from None


#: A field's role in a study (``dataclasses.field(metadata={ROLE: ...})``): ``DATA`` fields
#: are per-trial data (variants that differ only in them share one compiled program),
#: ``STRUCTURE`` fields change the compiled program (one program per value); a field with
#: neither is fixed for a whole run (a study cannot vary it).
ROLE, DATA, STRUCTURE = "aspjax_role", "data", "structure"


def data_field(default, **kwargs):
    """A config field that is per-trial data (:data:`ROLE`)."""
    return dataclasses.field(default=default, metadata={ROLE: DATA}, **kwargs)


def structure_field(default, **kwargs):
    """A config field that changes the compiled program (:data:`ROLE`)."""
    return dataclasses.field(default=default, metadata={ROLE: STRUCTURE}, **kwargs)


def field_roles(cls, prefix: str = "") -> dict[str, str]:
    """Dotted key -> :data:`DATA` or :data:`STRUCTURE` for every field of ``cls`` (and of its
    nested config classes) that declares a role, in declaration order."""
    roles = {}
    hints = _hints(cls)
    for f in dataclasses.fields(cls):
        if ROLE in f.metadata:
            roles[prefix + f.name] = f.metadata[ROLE]
        elif dataclasses.is_dataclass(hints.get(f.name)):
            roles.update(field_roles(hints[f.name], f"{prefix}{f.name}."))
    return roles


#: A field added after results were committed (``dataclasses.field(metadata={OMIT_DEFAULT: True})``)
#: is left out of :func:`to_plain` while it holds its default, so that the configs written
#: before it (resolved.yaml) and their fingerprints stay the same bytes.
OMIT_DEFAULT = "aspjax_omit_default"


def to_plain(value):
    """A config as plain YAML/JSON data: dataclasses -> dicts, tuples -> lists (a field
    marked :data:`OMIT_DEFAULT` left out while it holds its default)."""
    if dataclasses.is_dataclass(value):
        return {f.name: to_plain(getattr(value, f.name)) for f in dataclasses.fields(value)
                if not (f.metadata.get(OMIT_DEFAULT) and getattr(value, f.name) == f.default)}
    if isinstance(value, (tuple, list)):
        return [to_plain(v) for v in value]
    return value


def with_changes(config, changes: dict):
    """``config`` (a frozen config dataclass) with the dotted keys of ``changes``
    (``world.arena``) replaced: typed values on a decoded config, every section they pass
    through checked again by its own ``__post_init__``; :class:`ConfigError` for a key
    that is not a field."""
    for path, value in changes.items():
        config = _replace_path(config, path.split("."), value, path)
    return config


def _replace_path(node, parts: list[str], value, path: str):
    head, *rest = parts
    if not dataclasses.is_dataclass(node) or head not in {f.name for f in dataclasses.fields(node)}:
        raise ConfigError(f"key '{path}' is not a config field")
    return dataclasses.replace(node, **{head: _replace_path(getattr(node, head), rest, value, path) if rest else value})
