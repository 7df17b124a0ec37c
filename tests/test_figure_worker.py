"""The sweep's figures drawn in a second process (aspjax/commands/figure_worker.py): the same
bytes as drawn in the run's own process, nothing lost when the worker fails, and the traces
sent as references to their files, not as copies."""

import io
import pickle

import numpy as np
import pytest

from aspjax.commands import figure_worker
from aspjax.commands.sweep import main as sweep_main

FIGURES = ["fig2.png", "explored_area.png", "association.png", "trajectories.png"]
FILES = ["resolved.yaml", "trials.csv", "summary.csv", "summary.md", *FIGURES]


class _Dead(figure_worker.FigureWorker):
    """A worker that dies before it is given any work."""

    def __init__(self):
        super().__init__()
        self.proc.kill()
        self.proc.wait()


@pytest.mark.xdist_group("smoke")  # tests/shapes.py
def test_the_figures_are_the_same_bytes_drawn_by_the_worker_by_a_dead_one_or_by_the_run(tmp_path, smoke, monkeypatch, capsys):
    answers = []
    answer = figure_worker.FigureWorker.drawn

    def drawn(self):
        answers.append(answer(self))
        return answers[-1]

    monkeypatch.setattr(figure_worker.FigureWorker, "drawn", drawn)
    assert sweep_main([str(smoke), "--out", str(tmp_path / "worker"), "--quiet"]) == 0
    assert sorted(answers.pop()) == sorted(FIGURES)  # the worker drew every figure
    assert "(the figures' process " in capsys.readouterr().out  # its memory is named beside the run's

    monkeypatch.setattr(figure_worker, "FigureWorker", _Dead)
    assert sweep_main([str(smoke), "--out", str(tmp_path / "dead"), "--quiet"]) == 0
    assert answers.pop() == []  # nothing drawn there: the run drew them all

    monkeypatch.setenv(figure_worker.SWITCH, "0")
    assert figure_worker.start() is None
    assert sweep_main([str(smoke), "--out", str(tmp_path / "here"), "--quiet"]) == 0
    assert answers == []  # no worker asked
    for name in FILES:
        here = (tmp_path / "here" / name).read_bytes()
        assert (tmp_path / "worker" / name).read_bytes() == here, name
        assert (tmp_path / "dead" / name).read_bytes() == here, name


def test_traces_travel_as_references_to_their_files(tmp_path):
    path = tmp_path / "xy.npy"
    values = np.arange(2000 * 50 * 2, dtype=np.float32).reshape(2000, 50, 2)
    np.lib.format.open_memmap(path, mode="w+", dtype=values.dtype, shape=values.shape)[:] = values
    mapped = np.load(path, mmap_mode="r")
    for rows in (slice(None), slice(0, 700), slice(333, 1999)):  # the whole file, a prefix, a view from mid-file
        buffer = io.BytesIO()
        figure_worker._Pickler(buffer).dump({"xy": mapped[rows]})
        assert len(buffer.getvalue()) < 1000  # a reference, not 800 kB of values
        back = pickle.loads(buffer.getvalue())["xy"]
        assert isinstance(back, np.memmap) and back.shape == values[rows].shape
        np.testing.assert_array_equal(back, values[rows])
    buffer = io.BytesIO()
    figure_worker._Pickler(buffer).dump(mapped[::2])  # not contiguous: sent as values
    np.testing.assert_array_equal(pickle.loads(buffer.getvalue()), values[::2])


def test_what_the_worker_prints_does_not_spoil_its_answer():
    """The answer has the worker's stdout to itself: a print while it draws goes to stderr."""
    import subprocess
    import sys

    code = ("import pickle, sys; from aspjax.commands import figure_worker as w; "
            "w._first_draw = lambda: print('a stray line'); sys.exit(w.main())")
    proc = subprocess.run([sys.executable, "-c", code], input=b"", capture_output=True, timeout=120)
    assert pickle.loads(proc.stdout)[0] == []  # no work sent: nothing drawn, and the answer unpickles
    assert b"a stray line" in proc.stderr


def test_the_runs_process_loads_matplotlib_only_to_draw_and_optax_only_to_train():
    """While the worker draws, the run's own report needs no matplotlib (aspjax/figure.py
    imports it with the first figure), and a run whose networks are cached no optax: the
    imports of the reports and the sweep load neither."""
    import subprocess
    import sys

    code = ("import sys, aspjax.reports.report, aspjax.reports.figures, aspjax.sweep.driver, aspjax.commands.sweep; "
            "print(sorted(m for m in ('matplotlib', 'optax') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, timeout=120).stdout.strip()
    assert out == "[]", out
