"""JAX's persistent compilation cache for the command-line tools (never switched on by the
library itself).

JAX keys each entry by the program, the jaxlib version, the XLA flags, the compile options
and the device kind, so another jax/jaxlib version never reads an entry of this one. For
the CPU the device kind is just "cpu": the key does not tell one processor from another,
and a program compiled for another instruction set could be loaded (and round differently,
or fail). So every cache lives in a subfolder named after this machine's processor (model
and instruction-set flags): a cache folder copied or shared across machines holds one
subfolder per kind of processor, and none is ever read on another.
"""

from __future__ import annotations

import hashlib
import os
import pathlib
import platform


def default_cache_dir() -> pathlib.Path:
    """``$XDG_CACHE_HOME/aspjax/jax`` (``~/.cache/aspjax/jax``)."""
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return pathlib.Path(base) / "aspjax" / "jax"


def processor_key() -> str:
    """A short name for this kind of processor: architecture + hash of model and flags."""
    model, flags = platform.processor(), ""
    try:
        for line in pathlib.Path("/proc/cpuinfo").read_text().splitlines():
            key, _, value = line.partition(":")
            if key.strip() in ("model name", "Processor", "CPU part") and not model:
                model = value.strip()
            elif key.strip() in ("flags", "Features") and not flags:
                flags = " ".join(sorted(value.split()))
    except OSError:
        pass
    digest = hashlib.sha256(f"{model}|{flags}".encode()).hexdigest()[:12]
    return f"{platform.machine()}-{digest}"


def enable(cache_dir: str | os.PathLike | None = None) -> pathlib.Path:
    """Switch JAX's persistent compilation cache on in ``cache_dir`` (default
    :func:`default_cache_dir`), in this processor's subfolder; returns that folder.
    Call before the first compilation."""
    import jax

    folder = pathlib.Path(cache_dir if cache_dir is not None else default_cache_dir()) / processor_key()
    folder.mkdir(parents=True, exist_ok=True)
    jax.config.update("jax_compilation_cache_dir", str(folder))
    jax.config.update("jax_persistent_cache_min_compile_time_secs", 0.5)  # skip the many tiny programs
    return folder


def add_arguments(parser) -> None:
    """The CLIs' flags: ``--compile-cache DIR`` and ``--no-compile-cache``."""
    group = parser.add_mutually_exclusive_group()
    group.add_argument("--compile-cache", metavar="DIR", help=f"persistent compilation cache (default: $JAX_COMPILATION_CACHE_DIR, else {default_cache_dir()})")
    group.add_argument("--no-compile-cache", action="store_true", help="compile everything afresh, write no cache")


def from_arguments(args) -> pathlib.Path | None:
    """Enable the cache as the CLI flags say; returns its folder (None when off)."""
    if args.no_compile_cache:
        import jax

        jax.config.update("jax_enable_compilation_cache", False)  # also over $JAX_COMPILATION_CACHE_DIR
        return None
    return enable(args.compile_cache or os.environ.get("JAX_COMPILATION_CACHE_DIR") or None)
