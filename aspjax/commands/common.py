"""What every command shares: the one-line argparse (:class:`CliParser`), the flags of
how programs are compiled (cache and math mode), the usable cores, the progress bar, the
memory checks, the one-line error exit, and the run's uncommitted ``run.txt``.

The commands themselves are the other modules of this package, one each: ``sweep``
(aspjax-sweep), ``train`` (aspjax-train), ``replay`` (aspjax-replay), ``tune``
(aspjax-tune), ``report`` (aspjax-report), ``closed_loop``, ``compare``, ``arenas``, ``calibrate``, ``contrast`` and ``paradigms`` (aspjax-paradigms)
(``python -m aspjax.commands.<name>``).
"""

from __future__ import annotations

import argparse
import contextlib
import os
import pathlib
import resource
import sys
from typing import Callable, Iterator

from aspjax import compile_cache
from aspjax.sweep.lock import FolderLock

#: The run's processor and timings (in .gitignore): the one output file that differs between processors.
RUN_FILE = "run.txt"


class CliParser(argparse.ArgumentParser):
    """``argparse`` for the command-line tools: a bad flag (``--seeds 1e8``, a missing
    value) is one line ``prog: error: ...`` and exit 2, like every other input error."""

    def error(self, message: str):
        self.exit(2, f"{self.prog}: error: {message} (see --help)\n")


def command_error(prog: str, message) -> int:
    """``prog: error: message`` on stderr; the exit code of bad input (2)."""
    print(f"{prog}: error: {message}", file=sys.stderr)
    return 2


class OutputTaken(ValueError):
    """An output folder that holds another config's results (one line)."""


def held_identity(path: pathlib.Path, read: Callable[[pathlib.Path], str]) -> str | None:
    """``read(path)`` (the identity of the run a folder's resolved.yaml describes), None when
    the file is missing, "" when it cannot be read."""
    if not path.exists():
        return None
    try:
        return read(path)
    except Exception:  # an unreadable or foreign resolved.yaml: a different config
        return ""


@contextlib.contextmanager
def claim_output(out: pathlib.Path, lock_name: str, held: str | None, mine: str, fresh: bool) -> Iterator[FolderLock]:
    """The output folder of a run, claimed for the block: refused (:class:`OutputTaken`) when
    it holds results of another config (``held``, from :func:`held_identity`, differs from this
    run's ``mine``) unless ``fresh``, or (:class:`aspjax.sweep.lock.FolderBusy`) when another
    live run holds its lock ``lock_name``; the lock is held until the block ends. The one claim
    of aspjax-sweep, aspjax-tune and aspjax-paradigms."""
    if held is not None and held != mine and not fresh:
        raise OutputTaken(f"{out} holds results of a different config; pass --fresh to replace them or choose --out")
    with FolderLock(out, lock_name) as lock:
        yield lock


def write_run_file(out: pathlib.Path, provenance: str, done: str) -> None:
    """The run's processor and timings: not committed (.gitignore), so that the committed
    files are the same bytes on every processor that computes the same results."""
    (out / RUN_FILE).write_text(f"{provenance}\n{done}\n")


def peak_memory_gib() -> float:
    """This process's peak resident memory so far, in GiB."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 2**20  # KiB on Linux


def available_memory() -> int:
    """Bytes this process may still allocate: the kernel's MemAvailable, or less under a
    cgroup (container) memory limit."""
    limits = []
    try:
        for line in open("/proc/meminfo"):
            if line.startswith("MemAvailable:"):
                limits.append(int(line.split()[1]) * 1024)
    except OSError:
        limits.append(os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE"))
    try:
        limit, used = (pathlib.Path("/sys/fs/cgroup", f).read_text().strip() for f in ("memory.max", "memory.current"))
        if limit != "max":
            limits.append(int(limit) - int(used))
    except (OSError, ValueError):
        pass
    return min(limits)


def out_of_memory(err: BaseException) -> bool:
    """A failed allocation: Python's MemoryError or XLA's RESOURCE_EXHAUSTED."""
    return isinstance(err, MemoryError) or "RESOURCE_EXHAUSTED" in str(err) or "Out of memory" in str(err)


class ProgressBar:
    """The run's progress on stderr (tqdm): simulated seconds, env-steps/s, time left."""

    def __init__(self, control_dt: float, quiet: bool):
        self.dt, self.quiet, self.bar = control_dt, quiet, None

    def update(self, p) -> None:
        """``aspjax.sweep.run``'s ``on_progress``: first call after compiling, then per chunk."""
        if self.quiet:
            return
        from tqdm import tqdm

        done = p.steps_done * self.dt
        if self.bar is None:
            self.bar = tqdm(total=p.total_steps * self.dt, initial=done, file=sys.stderr, dynamic_ncols=True, miniters=1,
                            bar_format="[{bar:30}] {n:6.1f}/{total:g} s simulated | {desc} | {remaining} left")
        rate = p.steps_this_run * p.n_trials / p.compute_s if p.compute_s > 0 else 0.0
        self.bar.set_description_str(f"{p.n_trials} trials | {rate:,.0f} env-steps/s", refresh=False)
        self.bar.update(done - self.bar.n)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def usable_cores() -> int:
    """The cores this process may run on."""
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)


def add_compile_arguments(parser) -> None:
    """The CLIs' flags of how programs are compiled: ``--compile-cache DIR``,
    ``--no-compile-cache`` and ``--native-math``."""
    group = parser.add_mutually_exclusive_group()
    group.add_argument("--compile-cache", metavar="DIR", help=f"persistent compilation cache (default: $JAX_COMPILATION_CACHE_DIR, else {compile_cache.default_cache_dir()})")
    group.add_argument("--no-compile-cache", action="store_true", help="compile everything afresh, write no cache")
    parser.add_argument("--native-math", action="store_true",
                        help="let XLA compile for this processor's full instruction set instead of AVX: results then differ between "
                             "processors (the outputs say 'math: native'; docs/reproducibility.md)")


def from_compile_arguments(args) -> pathlib.Path | None:
    """Set the math mode (:func:`aspjax.numerics.configure_process`) and enable the cache as
    the flags of :func:`add_compile_arguments` say; returns the cache folder (None when off). Call before the first
    computation."""
    from aspjax import numerics

    if args.native_math and not numerics.configure_process(native=True):
        print("note: --native-math ignored: JAX was already running", file=sys.stderr)
    if args.no_compile_cache:
        import jax

        jax.config.update("jax_enable_compilation_cache", False)  # also over $JAX_COMPILATION_CACHE_DIR
        return None
    return compile_cache.enable(args.compile_cache)  # None: $JAX_COMPILATION_CACHE_DIR, else the default folder
