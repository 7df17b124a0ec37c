"""Shape and dtype checks of the public functions' arguments, made when a function is
traced (shapes and dtypes are static under jit: nothing is checked per step), each failure
one ``ValueError`` that names the function, the argument, the shape it must have (its
symbols bound by the arguments before it) and the one given."""

from __future__ import annotations

from typing import Sequence

import numpy as np

#: A shape spec: a tuple of sizes or symbols (``("H", "q")``); an argument may accept several.
Spec = tuple


def _shape(value) -> tuple:
    shape = getattr(value, "shape", None)
    return tuple(shape) if shape is not None else tuple(np.shape(value))


def _dtype(value) -> np.dtype:
    dtype = getattr(value, "dtype", None)
    return np.dtype(dtype) if dtype is not None else np.asarray(value).dtype


def _show(spec: Spec, sizes: dict) -> str:
    symbols = "(" + ", ".join(str(s) for s in spec) + ("," if len(spec) == 1 else "") + ")"
    concrete = tuple(sizes.get(s, s) if isinstance(s, str) else s for s in spec)
    if not any(isinstance(s, str) for s in spec) or any(isinstance(s, str) for s in concrete):
        return symbols
    return f"{symbols} = {concrete}"


def check_arguments(where: str, arguments: Sequence[tuple[str, object, Sequence[Spec], str]], sizes: dict | None = None) -> dict:
    """Check ``(name, value, specs, kind)`` in order: the value's shape matches one of
    ``specs`` (symbols bound at first use: later arguments must agree), and its dtype is
    ``kind`` ("float": floating point; "real": bool, integer or floating). Returns the bound
    sizes; ``ValueError`` in one line otherwise."""
    sizes = dict(sizes or {})
    for name, value, specs, kind in arguments:
        dtype = _dtype(value)
        ok_dtype = np.issubdtype(dtype, np.floating) or (kind == "real" and (np.issubdtype(dtype, np.integer) or dtype == np.bool_))
        if not ok_dtype:
            want = "floating-point" if kind == "float" else "real (bool, integer or floating-point)"
            raise ValueError(f"{where}: argument '{name}' must be a {want} array, got dtype {dtype}")
        shape = _shape(value)
        for spec in specs:
            if len(spec) == len(shape) and all(sizes.get(s, n) == n if isinstance(s, str) else s == n for s, n in zip(spec, shape)):
                sizes.update({s: n for s, n in zip(spec, shape) if isinstance(s, str)})
                break
        else:
            expected = " or ".join("a scalar" if spec == () else _show(spec, sizes) for spec in specs)
            raise ValueError(f"{where}: argument '{name}' must have shape {expected}, got {shape}")
    return sizes
