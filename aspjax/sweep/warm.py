"""The next program compiled into the caches while a run's current program runs.

A study of many programs (one per structure: aspjax/sweep/program.py) spends most of a cold
run tracing and compiling them one after another on one core, while the other core waits.
With the CLIs' caches on (:func:`aspjax.compile_cache.traced_folder`), :class:`Ahead` traces
and compiles the next programs in background threads while program k runs; each of them
then reads its stored trace and compiled program (well under a second) instead of making
them. What is compiled is the same program either way, so no result depends on it; a
warm-up that fails is only work lost (the run compiles what it needs and raises its own
errors). One process only: a multi-process run keeps its processes in step.
"""

from __future__ import annotations

from concurrent.futures import Future, ThreadPoolExecutor
from typing import Callable

import jax

from aspjax import compile_cache


#: Programs prepared at once: XLA compiles one program on one core, so two keep a 2-core
#: machine's cores busy; each compile holds about 0.5 GiB while it runs.
AHEAD = 2


class Ahead:
    """``prepare(j)`` of the next :data:`AHEAD` programs in background threads while program
    k runs (:meth:`starting`); :meth:`close` waits for what is running and drops the rest."""

    def __init__(self, n_programs: int, prepare: Callable[[int], None]):
        self.n, self.prepare = n_programs, prepare
        self.on = n_programs > 1 and jax.process_count() == 1 and compile_cache.traced_folder() is not None
        self.pool = ThreadPoolExecutor(AHEAD, thread_name_prefix="aspjax-ahead") if self.on else None
        self.pending: dict[int, Future] = {}

    def starting(self, k: int) -> None:
        """Program ``k`` starts: first its own warm-up is waited for (the run would compile
        the same program; a failed one loses only its work), then the next ones' begin."""
        if not self.on:
            return
        if k in self.pending:
            self.pending.pop(k).exception()
        for j in range(k + 1, min(self.n, k + 1 + AHEAD)):
            if j not in self.pending:
                self.pending[j] = self.pool.submit(self.prepare, j)

    def close(self) -> None:
        if self.pool is not None:
            self.pool.shutdown(wait=True, cancel_futures=True)
