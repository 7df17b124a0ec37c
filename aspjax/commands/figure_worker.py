"""A run's figures drawn in a second Python process while the run's own writes its tables.

matplotlib holds Python's lock while it draws, so in a thread beside the tables' bootstrap
the two take turns (docs/speed.md); a second interpreter draws on the machine's other core.
``aspjax-sweep`` starts the worker as it starts (:func:`start`), so that the worker's imports
(matplotlib, SciPy's statistics, and JAX, which the configs it unpickles import) overlap
the run's own, and hands it the variant's results when the run is done: the figures that
read no group statistics at once, the others once the run has computed them
(:func:`aspjax.reports.report.write_outputs`). The worker runs the same functions on the
same values, so the files are the same bytes (tests/test_figure_worker.py). Whatever goes
wrong there, the run's process draws what the worker did not report drawn: nothing is
lost, and a figure's own error is raised there. ``ASPJAX_FIGURE_WORKER=0`` draws every
figure in the run's process.

The traces travel as references to their memory-mapped files, not as copies, so the message
stays small however many trials a sweep has.

    python -m aspjax.commands.figure_worker   (its work comes on stdin: started by FigureWorker)
"""

from __future__ import annotations

import dataclasses
import io
import mmap
import os
import pathlib
import pickle
import resource
import signal
import subprocess
import sys

import numpy as np

#: Seconds the run waits for the worker's answer before drawing the figures itself.
ANSWER_TIMEOUT_S = 300.0
#: The environment variable that turns the worker off ("0").
SWITCH = "ASPJAX_FIGURE_WORKER"


def _reopened(filename: str, offset: int, dtype: str, shape: tuple) -> np.ndarray:
    return np.memmap(filename, np.dtype(dtype), "r", offset=offset, shape=shape)


class _Pickler(pickle.Pickler):
    """Pickles a C-contiguous view of a memory-mapped file as the file, the view's position
    in it, its dtype and shape (reopened read-only by the worker)."""

    def reducer_override(self, obj):
        if isinstance(obj, np.memmap) and obj.filename is not None and obj._mmap is not None and obj.flags.c_contiguous:
            mapped = np.frombuffer(obj._mmap, np.uint8).ctypes.data  # the mapping's first byte
            start = obj.offset - obj.offset % mmap.ALLOCATIONGRANULARITY  # the file position the mapping starts at
            return _reopened, (obj.filename, start + obj.ctypes.data - mapped, obj.dtype.str, obj.shape)
        return NotImplemented


def _without_networks(res):
    """``res`` (and its placebo's trials) without the reflex networks (JAX arrays), which no
    figure reads."""
    rate_zero = None if res.rate_zero is None else _without_networks(res.rate_zero)
    return dataclasses.replace(res, networks=[[None] * len(n) for n in res.networks], rate_zero=rate_zero)


class FigureWorker:
    """The run's side: :meth:`draw_traces`, then :meth:`draw_rates`, then :meth:`drawn`
    (after which :attr:`peak_gib` holds the worker's peak resident memory). A worker that
    failed is an empty answer, never an error; :meth:`close` ends it."""

    def __init__(self):
        root = str(pathlib.Path(__file__).resolve().parents[2])  # this aspjax, whatever the working folder
        path = os.pathsep.join([root] + ([os.environ["PYTHONPATH"]] if os.environ.get("PYTHONPATH") else []))
        self.proc = subprocess.Popen([sys.executable, "-m", "aspjax.commands.figure_worker"], stdin=subprocess.PIPE,
                                     stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=dict(os.environ, PYTHONPATH=path))
        self.peak_gib: float | None = None

    def _send(self, message) -> None:
        if self.proc.poll() is not None:
            return
        try:
            buffer = io.BytesIO()
            _Pickler(buffer, protocol=pickle.HIGHEST_PROTOCOL).dump(message)
            self.proc.stdin.write(buffer.getvalue())
            self.proc.stdin.flush()
        except (OSError, ValueError, pickle.PicklingError, TypeError, AttributeError):
            self.close()

    def draw_traces(self, out: pathlib.Path, res, names: list[str]) -> None:
        """Ask for the figures ``names`` of the variant ``res`` that read no group statistics."""
        self._send((pathlib.Path(out), _without_networks(res), names))

    def draw_rates(self, rows, names: list[str]) -> None:
        """Ask for the figures ``names`` that read the group statistics ``rows`` too."""
        self._send((rows, names))

    def drawn(self) -> list[str]:
        """The figures the worker wrote (it then exits); [] if it failed. Its warnings, if
        it succeeded, are printed here."""
        try:
            answer, warnings = self.proc.communicate(timeout=ANSWER_TIMEOUT_S)  # closes its stdin: no more work
            names, self.peak_gib = pickle.loads(answer) if self.proc.returncode == 0 else ([], None)
        except (OSError, ValueError, EOFError, pickle.UnpicklingError, subprocess.TimeoutExpired):
            names, warnings = [], b""
        self.close()
        if names and warnings:
            sys.stderr.write(warnings.decode(errors="replace"))
        return names

    def close(self) -> None:
        if self.proc.poll() is None:
            self.proc.kill()
            self.proc.wait()


def start() -> FigureWorker | None:
    """A worker started now, or None: turned off (``ASPJAX_FIGURE_WORKER=0``) or no process
    could be started (the figures are then drawn in the run's process)."""
    if os.environ.get(SWITCH, "1") == "0":
        return None
    try:
        return FigureWorker()
    except OSError:
        return None


def _first_draw() -> None:
    """A figure with text drawn to memory: matplotlib's fonts and renderer made ready."""
    from aspjax.figure import subplots

    fig, ax = subplots(figsize=(1, 1))
    ax.set_title("x")
    fig.savefig(io.BytesIO(), format="png")


def main() -> int:
    """The worker: the imports, the two messages, then the names it wrote and its peak memory."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # an interrupt is the run's to handle: it closes the worker
    answer = os.fdopen(os.dup(1), "wb")  # the answer's pipe: whatever else prints goes to stderr, not into it
    os.dup2(2, 1)
    sys.stdout = sys.stderr
    from aspjax.reports import report
    from aspjax.sweep import results  # noqa: F401 (what the message unpickles into: the configs, and with them JAX)

    _first_draw()
    stdin, drawn = sys.stdin.buffer, []

    def draw(writers, out, names):
        for name in names:
            try:
                writers[name](out / name)
                drawn.append(name)
            except Exception:  # noqa: BLE001 (not reported drawn: the run draws it again and raises there)
                pass

    try:
        out, res, names = pickle.load(stdin)
        draw(report.trace_figures(res), out, names)
        rows, names = pickle.load(stdin)
        draw(report.rate_figures(res, rows), out, names)
    except EOFError:  # the run sent no more work (it gave up on the worker, or failed)
        pass
    answer.write(pickle.dumps((drawn, resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 2**20)))
    answer.flush()
    sys.stderr.flush()
    os._exit(0)  # the answer is out: no interpreter teardown for the run to wait on


if __name__ == "__main__":
    sys.exit(main())
