"""JAX's persistent compilation cache for the command-line tools (never switched on by the
library itself).

JAX keys each entry by the program, the jaxlib version, the XLA flags, the compile options
and the device kind, so another jax/jaxlib version never reads an entry of this one. For
the CPU the device kind is just "cpu": the key does not tell one processor from another,
and a program compiled for another instruction set could be loaded (and round differently,
or fail). So every cache lives in a subfolder named after this machine's processor (model
and instruction-set flags): a cache folder copied or shared across machines holds one
subfolder per kind of processor, and none is ever read on another.

The cache skips compiling, never tracing: so :func:`compile_traced` also keeps each traced
program, exported with JAX's own serialization (``jax.export``), in ``traced/`` of the same
folder. A warm run then neither traces nor compiles what it ran before. An exported
program is looked up by a key of everything its trace depends on (:func:`trace_key`): the
package's source, the versions of Python, jax, jaxlib, MuJoCo, MJX and NumPy, the jax
settings that change tracing, the caller's description of the program (for a sweep: the
structure of every variant and a digest of the constants it closes over), the arguments'
shapes, dtypes and shardings, the static arguments, the device count and the compile
options. Anything else that changed is a new key, so a stale trace is never used
(tests/test_traced.py checks a run from the stored trace bit for bit against a fresh one).

Users share cache folders on clusters, so nothing read from one is executed as Python: the
stored results' and traces' tree structures are plain JSON (:mod:`aspjax.tree_codec`),
the arrays NumPy's without pickle, the programs ``jax.export``'s own serialization (a
program XLA runs, no Python), and a corrupted or foreign file reads as "not stored".
"""

from __future__ import annotations

import functools
import hashlib
import json
import os
import pathlib
import platform
import sys
from typing import Any, Callable

from aspjax import tree_codec
from aspjax.processor import processor_model_and_flags

_ENABLED: dict = {}  # "folder": the cache folder enable() switched on
#: A stored trace's first bytes: its output structure as plain data (aspjax.tree_codec), never a pickle.
TRACE_MAGIC = b"ASPJAX-TRACE-2\n"


def default_cache_dir() -> pathlib.Path:
    """``$XDG_CACHE_HOME/aspjax/jax`` (``~/.cache/aspjax/jax``)."""
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return pathlib.Path(base) / "aspjax" / "jax"


def processor_key() -> str:
    """A short name for this kind of processor: architecture + hash of model and flags."""
    model, flags = processor_model_and_flags()
    digest = hashlib.sha256(f"{model}|{' '.join(flags)}".encode()).hexdigest()[:12]
    return f"{platform.machine()}-{digest}"


def enable(cache_dir: str | os.PathLike | None = None) -> pathlib.Path:
    """Switch JAX's persistent compilation cache on in ``cache_dir`` (default
    ``$JAX_COMPILATION_CACHE_DIR``, else :func:`default_cache_dir`: as the CLIs), in this
    processor's subfolder; returns that folder. Call before the first compilation."""
    import jax

    cache_dir = cache_dir if cache_dir is not None else os.environ.get("JAX_COMPILATION_CACHE_DIR") or default_cache_dir()
    folder = pathlib.Path(cache_dir) / processor_key()
    folder.mkdir(parents=True, exist_ok=True)
    jax.config.update("jax_compilation_cache_dir", str(folder))
    # every program, the many small ones too: reading one back beats compiling it again
    # (a warm one-step sweep: 2.3-2.7 s against 3.5 s with a 0.5 s threshold)
    jax.config.update("jax_persistent_cache_min_compile_time_secs", 0.0)
    _ENABLED["folder"] = folder
    return folder


def traced_folder() -> pathlib.Path | None:
    """Where :func:`compile_traced` keeps exported traces: ``traced/`` in the folder of
    :func:`enable` (None while no cache is on: every program is traced)."""
    folder = _ENABLED.get("folder")
    return None if folder is None else folder / "traced"


_SOURCE: dict = {}


def source_digest() -> str:
    """sha256 of every ``.py`` file of the installed ``aspjax`` package (paths and bytes)."""
    if "digest" not in _SOURCE:
        package = pathlib.Path(__file__).resolve().parent
        h = hashlib.sha256()
        for path in sorted(package.rglob("*.py")):
            h.update(str(path.relative_to(package)).encode() + b"\0" + path.read_bytes() + b"\0")
        _SOURCE["digest"] = h.hexdigest()
    return _SOURCE["digest"]


@functools.cache  # importlib.metadata parses every installed package's METADATA: 0.2 s a warm run
def _versions() -> dict:
    from importlib import metadata

    out = {"python": sys.version}
    for dist in ("jax", "jaxlib", "mujoco", "mujoco-mjx", "numpy"):
        try:
            out[dist] = metadata.version(dist)
        except metadata.PackageNotFoundError:
            out[dist] = None
    return out


#: jax settings that change what a function traces to.
TRACE_SETTINGS = ("jax_enable_x64", "jax_default_matmul_precision", "jax_default_prng_impl", "jax_threefry_partitionable",
                  "jax_numpy_dtype_promotion", "jax_numpy_rank_promotion", "jax_enable_checks", "jax_debug_nans")


def trace_key(name: str, description: Any, args: tuple, static: dict, compiler_options: dict | None) -> str:
    """The key of a traced program (module docstring): a sha256 over its name, the caller's
    ``description`` (JSON), the arguments' tree, shapes, dtypes and shardings, the static
    arguments, the compile options, the source, the versions, the jax settings and devices."""
    import jax

    leaves, tree = jax.tree_util.tree_flatten(args)
    parts = {
        "name": name, "description": description, "tree": _tree_text(tree),
        "leaves": [(tuple(x.shape), str(x.dtype), repr(getattr(x, "sharding", None))) for x in leaves],
        "static": sorted((k, repr(v)) for k, v in static.items()), "compiler_options": sorted((compiler_options or {}).items()),
        "source": source_digest(), "versions": _versions(), "settings": [repr(getattr(jax.config, k)) for k in TRACE_SETTINGS],
        "devices": [jax.device_count(), jax.local_device_count(), jax.process_count(), jax.default_backend()],
    }
    return hashlib.sha256(json.dumps(parts, sort_keys=True, default=_stable).encode()).hexdigest()


def stored_result(name: str, description: Any, compute: Callable[[], Any]):
    """``compute()`` (a pytree of arrays that is a pure function of ``description``, the
    package's source, the versions and ``XLA_FLAGS``: :func:`trace_key`), stored in ``results/`` of the
    cache folder and read back, bit for bit, by later runs; computed every time while no
    cache is on. For the touch reflex, whose 4,000 training steps cost every run ~1 s."""
    import jax
    import numpy as np

    folder = _ENABLED.get("folder")
    if folder is None:
        return compute()
    # XLA_FLAGS too: unlike a trace, a result depends on how it was compiled (e.g. the instruction set)
    key = trace_key(name, {"description": description, "XLA_FLAGS": os.environ.get("XLA_FLAGS", "")}, (), {}, None)
    path = folder / "results" / f"{name}-{key[:40]}.npz"
    try:
        with np.load(path, allow_pickle=False) as stored:
            tree = tree_codec.decode(stored["tree_json"].tobytes())
            return jax.tree_util.tree_unflatten(tree, [jax.numpy.asarray(stored[f"leaf{i}"]) for i in range(tree.num_leaves)])
    except Exception:  # not stored yet, unreadable or foreign (never executed): computed and stored again
        pass
    result = compute()
    leaves, tree = jax.tree_util.tree_flatten(result)
    try:
        tree_json = tree_codec.encode(tree)
    except (TypeError, ValueError):
        return result  # a structure without a plain form: not stored
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(f".tmp{os.getpid()}.npz")
    np.savez(tmp, tree_json=np.frombuffer(tree_json, np.uint8), **{f"leaf{i}": np.asarray(x) for i, x in enumerate(leaves)})
    os.replace(tmp, path)
    return result


def stored_numbers(name: str, description: Any, compute: Callable[[], list]) -> list:
    """``compute()`` (a list of plain numbers that is a pure function of ``description``,
    plain data, the package's source and NumPy's version), stored as JSON in ``numbers/``
    of the cache folder and read back by later runs (floats round-trip exactly); computed
    every time while no cache is on. Imports no JAX: for the reports' measured coverages,
    the same 1.8 s of bootstrap on every run of the same design."""
    import numpy as np

    folder = _ENABLED.get("folder")
    if folder is None:
        return compute()
    parts = {"name": name, "description": description, "source": source_digest(), "numpy": np.__version__}
    key = hashlib.sha256(json.dumps(parts, sort_keys=True, default=_stable).encode()).hexdigest()
    path = folder / "numbers" / f"{name}-{key[:40]}.json"
    try:
        stored = json.loads(path.read_text())
        if isinstance(stored, list) and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in stored):
            return stored
    except (OSError, ValueError):  # not stored yet, or unreadable: computed and stored again
        pass
    result = compute()
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(f".tmp{os.getpid()}")
    tmp.write_text(json.dumps(result))
    os.replace(tmp, path)
    return result


def _stable(value) -> str:
    """A text of ``value`` that is the same in every process: arrays (also those MJX keeps
    as static pytree data) by their bytes, never an object's address."""
    import numpy as np

    array = getattr(value, "array", value)  # MJX wraps its static NumPy arrays
    if isinstance(array, np.ndarray):
        return f"array{array.shape}{array.dtype}:{hashlib.sha256(np.ascontiguousarray(array).tobytes()).hexdigest()}"
    if isinstance(value, (tuple, list)):
        return "(" + ",".join(_stable(v) for v in value) + ")"
    if isinstance(value, dict):
        return "{" + ",".join(f"{_stable(k)}:{_stable(v)}" for k, v in sorted(value.items(), key=lambda kv: repr(kv[0]))) + "}"
    if isinstance(value, type):
        return f"{value.__module__}.{value.__qualname__}"
    text = repr(value)
    if " at 0x" in text:
        raise TypeError(f"no stable key for {type(value).__qualname__} in a traced program's arguments")
    return text


def _tree_text(tree) -> str:
    """:func:`_stable` of a pytree's structure: node types and their static data, recursively."""
    if tree.num_nodes == 1 and tree.num_leaves == 1:
        return "*"
    node_type, data = tree.node_data()
    return f"{_stable(node_type)}[{_stable(data)}](" + ",".join(_tree_text(c) for c in tree.children()) + ")"


def compile_traced(fn: Callable, args: tuple, static: dict | None = None, *, name: str, description: Any,
                   out_shardings=None, compiler_options: dict | None = None,
                   before_compile: Callable[[], None] | None = None) -> tuple[Callable, float, float]:
    """``fn`` (a Python function, or a jitted one: its Python function is traced) compiled
    for ``args`` and the ``static`` keyword arguments, traced at most once per key
    (:func:`trace_key`): with a cache on (:func:`enable`), the trace is exported to
    :func:`traced_folder` and later runs compile the stored one (JAX's compilation cache
    then skips compiling too). Without a cache the program is traced and exported all the
    same, not stored: what XLA compiles is the exported program either way, so results do
    not depend on whether a cache is on. ``out_shardings`` and ``compiler_options``: how
    the exported program is compiled. ``before_compile()`` is called just before XLA
    compiles a program traced in this call (not one of a stored trace, which the
    compilation cache almost surely holds too). Returns ``(call, trace_s, compile_s)``:
    ``call(*args)`` runs the compiled program (same pytrees in and out), and the seconds
    spent tracing (about 0 when the stored trace was used) and compiling."""
    import time

    import jax
    from jax import export

    static = static or {}
    folder = traced_folder()
    t0 = time.perf_counter()
    leaves, in_tree = jax.tree_util.tree_flatten(args)
    path = None if folder is None else folder / f"{name}-{trace_key(name, description, args, static, compiler_options)[:40]}.jaxexport"
    exported, out_tree = None, None
    if path is not None:
        try:
            blob = path.read_bytes()
            if not blob.startswith(TRACE_MAGIC):
                raise ValueError("not a stored trace of this format")
            size = int.from_bytes(blob[len(TRACE_MAGIC):len(TRACE_MAGIC) + 8], "little")
            start = len(TRACE_MAGIC) + 8
            out_tree, exported = tree_codec.decode(blob[start:start + size]), export.deserialize(bytearray(blob[start + size:]))
        except FileNotFoundError:
            pass
        except Exception:  # unreadable (truncated, another format, foreign): never executed, traced again and replaced
            exported = None
    traced_now = exported is None
    if traced_now:
        box, raw = {}, getattr(fn, "__wrapped__", fn)

        def flat(*xs):
            out = raw(*jax.tree_util.tree_unflatten(in_tree, xs), **static)
            flat_out, box["tree"] = jax.tree_util.tree_flatten(out)
            return flat_out

        exported = export.export(jax.jit(flat))(*leaves)
        out_tree = box["tree"]
        try:
            tree_bytes = None if path is None else tree_codec.encode(out_tree)
        except (TypeError, ValueError):
            tree_bytes = None  # a structure without a plain form: traced every time
        if tree_bytes is not None:
            folder.mkdir(parents=True, exist_ok=True)
            tmp = path.with_suffix(f".tmp{os.getpid()}")
            tmp.write_bytes(TRACE_MAGIC + len(tree_bytes).to_bytes(8, "little") + tree_bytes + bytes(exported.serialize()))
            os.replace(tmp, path)  # atomic: a reader sees the old file or the whole new one
    n_out = out_tree.num_leaves
    shardings = out_shardings if out_shardings is None or not isinstance(out_shardings, jax.sharding.Sharding) else [out_shardings] * n_out
    lowered = jax.jit(exported.call, out_shardings=shardings, compiler_options=compiler_options).lower(*leaves)
    if before_compile is not None and traced_now:
        before_compile()
    t1 = time.perf_counter()
    compiled = lowered.compile()
    call = lambda *xs: jax.tree_util.tree_unflatten(out_tree, compiled(*jax.tree_util.tree_leaves(xs)))
    return call, t1 - t0, time.perf_counter() - t1
