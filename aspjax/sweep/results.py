"""What a run produced: :class:`Results` (every variant's trials in one order, with a view
per variant), and :class:`TraceStore`, where a run's per-step traces live (``.npy`` files,
read back memory-mapped)."""

from __future__ import annotations

import dataclasses
import pathlib
from collections.abc import Mapping
from typing import NamedTuple

import numpy as np

from aspjax.sweep.config import SweepConfig
from aspjax.sweep.identity import Identities
from aspjax.sweep.program import trace_records


class _RowTraces(Mapping):
    """Traces gathered from rows of other traces, read on access: a variant's rows of its
    run's, or a run's rows from its programs' files."""

    def __init__(self, n: int, parts: list[tuple[Mapping, np.ndarray, np.ndarray]]):
        self.n, self.parts = n, parts  # (traces, positions here, their rows there)
        self.names = list(parts[0][0]) if parts else []

    def __getitem__(self, name):
        if len(self.parts) == 1 and np.array_equal(self.parts[0][1], np.arange(self.n)):
            traces, _, rows = self.parts[0]
            return traces[name][rows]
        first = self.parts[0][0][name]
        out = np.empty((self.n,) + first.shape[1:], first.dtype)
        for traces, positions, rows in self.parts:
            out[positions] = traces[name][rows]
        return out

    def __iter__(self):
        return iter(self.names)

    def __len__(self):
        return len(self.names)


class RunTiming(NamedTuple):
    """Where a run's time went, and its layout (``Results.timing``; zeros for a report
    rewritten from its files)."""

    devices: int = 0
    block_trials: int = 0
    waves: int = 0
    padded_trials: int = 0
    wave_trials: int = 0
    programs: int = 0
    trace_s: float = 0.0
    compile_s: float = 0.0
    compute_s: float = 0.0  # seconds simulating
    wall_s: float = 0.0
    trials: int = 0  # finished
    steps_this_run: float = 0.0  # control steps per trial simulated in this run, over every trial of the run
    steps_done: float = 0.0  # the same, resumed ones included
    env_steps_per_s: float = 0.0

    @classmethod
    def of(cls, programs: list, planned: int, n_programs: int, n_trials: int, wall_s: float) -> "RunTiming":
        """The programs' :class:`aspjax.sweep.driver.ProgramTiming` summed, with their layout;
        the step counts per trial are over every trial of the run (``planned``), finished or not."""
        total = lambda field: sum(getattr(t, field) for t in programs)
        compute_s, steps = total("compute_s"), total("steps_this_run")
        return cls(devices=programs[-1].devices, block_trials=programs[-1].block_trials, waves=total("waves"),
                   padded_trials=total("padded_trials"), wave_trials=max(t.wave_trials for t in programs), programs=n_programs,
                   trace_s=total("trace_s"), compile_s=total("compile_s"), compute_s=compute_s, wall_s=wall_s, trials=n_trials,
                   steps_this_run=steps / planned, steps_done=total("steps_done") / planned,
                   env_steps_per_s=steps / compute_s if compute_s else 0.0)


@dataclasses.dataclass
class Results:
    """What a run produced, every variant's trials in one order (variant, start pose, rate,
    seed). Arrays are per trial (n,) unless noted."""

    config: SweepConfig  # the run's config (with its ``variants:`` section for a study)
    names: list[str]  # variant names, in order (the config's name for a plain sweep)
    configs: list[SweepConfig]  # each variant's config
    ids: Identities  # ``ids.variant`` indexes ``names``
    metrics: dict[str, np.ndarray]  # trials.csv column -> (n,)
    traces: Mapping[str, np.ndarray]  # trace_sample name -> (n, records, ...), read on access
    failed: np.ndarray  # (n,) bool
    failed_step: np.ndarray  # (n,) int, -1 if not failed
    timing: RunTiming
    networks: list  # each variant's reflex networks, a list (in its network_seeds order)
    start_poses: np.ndarray | None  # (n, 3) each trial's start pose (None: a report from trials.csv alone)
    provenance: str | None = None  # the math mode the trials were made with (numerics.math_line; None: this process's)
    rate_zero: "Results | None" = None  # every rate-0 trial, the placebo's fresh ones included (:meth:`design`; None: not yet split)

    @property
    def is_study(self) -> bool:
        """A run of a config with a ``variants:`` section (its trials.csv names the variant)."""
        return self.config.variants is not None

    def variant(self, v: int) -> "Results":
        """The trials of variant ``v`` as the Results of its own config (what the tables,
        claims and figures of one variant read); for a run of one variant the same trials
        with that variant's config (a one-variant study's without its ``variants:``)."""
        if len(self.names) == 1:
            return self if self.config is self.configs[0] else dataclasses.replace(self, config=self.configs[0])
        out = self._take(np.flatnonzero(self.ids.variant == v), self.configs[v])
        return dataclasses.replace(out, ids=dataclasses.replace(out.ids, variant=np.zeros_like(out.ids.variant)), names=[self.names[v]],
                                   configs=[self.configs[v]], networks=[self.networks[v]],
                                   rate_zero=None if self.rate_zero is None else self.rate_zero.variant(v))

    def design(self) -> "Results":
        """The design's own trials (seeds below ``seeds``: what every table, claim and figure
        reads), with every rate-0 trial, the placebo's fresh ones (``placebo_seeds``)
        included, kept as :attr:`rate_zero` for the placebo (aspjax/reports/placebo.py)."""
        if self.rate_zero is not None:
            return self
        own = self.ids.seed < self.config.seeds
        at0 = np.isclose(self.ids.rate, 0.0)
        main = self if own.all() else self._take(np.flatnonzero(own), self.config)
        return dataclasses.replace(main, rate_zero=self._take(np.flatnonzero(at0), self.config))

    def _take(self, rows: np.ndarray, config: SweepConfig) -> "Results":
        return Results(config, self.names, self.configs, self.ids.take(rows), {m: x[rows] for m, x in self.metrics.items()},
                       _RowTraces(len(rows), [(self.traces, np.arange(len(rows)), rows)]), self.failed[rows], self.failed_step[rows], self.timing,
                       self.networks, None if self.start_poses is None else self.start_poses[rows], self.provenance)

    def select(self, rate=None, pose=None) -> np.ndarray:
        """Mask of the finished (not failed) trials of ``rate`` and/or start ``pose`` (a pose number)."""
        sel = ~self.failed
        if rate is not None:
            sel = sel & np.isclose(self.ids.rate, rate)
        if pose is not None:
            sel = sel & (self.ids.pose_number == pose)
        return sel

    def record_times(self) -> np.ndarray:
        """Simulated time (s) at the end of each trace record."""
        cfg = self.config
        return (np.arange(trace_records(cfg)) + 1) * cfg.record_every * cfg.control_dt


def differing_results(a: Results, b: Results) -> list[str]:
    """The traces and metrics in which two runs' results are not bit-identical (NaN equal)."""
    bad = [f"trace {k}" for k in a.traces if not np.array_equal(a.traces[k], b.traces[k])]
    return bad + [k for k in a.metrics if not np.array_equal(a.metrics[k], b.metrics[k], equal_nan=True)]


class TraceStore:
    """The traces of every trial, ``(n_trials, records, ...)`` per name, preallocated and
    filled chunk by chunk, each chunk into its slice: ``.npy`` files under ``folder``,
    written with plain file writes and read back memory-mapped (``arrays``), so a sweep's
    traces never need to fit in memory and a checkpoint need not hold them; or host arrays
    when ``folder`` is None. The folder names the run whose records it holds
    (:meth:`claim`, :meth:`owner`), so a resume never trusts another run's records."""

    OWNER = "fingerprint.txt"

    def __init__(self, folder: pathlib.Path | None, n_trials: int, records: int):
        self.folder, self.n, self.records, self.arrays = folder, n_trials, records, {}

    def claim(self, fingerprint: str) -> None:
        """Mark the folder's records as this run's (before the first is written)."""
        if self.folder is not None:
            self.folder.mkdir(parents=True, exist_ok=True)
            (self.folder / self.OWNER).write_text(fingerprint + "\n")

    def owner(self) -> str | None:
        """The fingerprint of the run whose records the folder holds (None: no folder or none)."""
        path = None if self.folder is None else self.folder / self.OWNER
        return path.read_text().strip() if path is not None and path.exists() else None

    def _array(self, name: str, sample: np.ndarray) -> np.ndarray:
        shape, dtype = (self.n, self.records) + sample.shape[2:], sample.dtype
        if name not in self.arrays:
            if self.folder is None:
                self.arrays[name] = np.zeros(shape, dtype)
            else:
                path = self.folder / f"{name}.npy"
                self.folder.mkdir(parents=True, exist_ok=True)
                old = np.load(path, mmap_mode="r") if path.exists() else None
                if old is None or old.shape != shape or old.dtype != dtype:
                    del old
                    np.lib.format.open_memmap(path, mode="w+", dtype=dtype, shape=shape).flush()  # header + sparse file
                self.arrays[name] = np.load(path, mmap_mode="r")
        return self.arrays[name]

    def write(self, start: int, traces: dict[str, np.ndarray], record: int = 0) -> None:
        """Rows ``start ..`` and records ``record ..`` of every trace (a chunk's, or whole
        rows when ``record`` is 0 and they hold every record)."""
        for name, values in traces.items():
            array = self._array(name, values)
            if self.folder is None:
                array[start:start + len(values), record:record + values.shape[1]] = values
                continue
            per_record = int(np.prod(array.shape[2:], dtype=np.int64)) * array.dtype.itemsize
            row, span = self.records * per_record, values.shape[1] * per_record
            data = np.ascontiguousarray(values).tobytes()
            with open(self.folder / f"{name}.npy", "r+b") as f:  # not through the mapping: written pages never count as this process's memory
                if span == row:
                    f.seek(array.offset + start * row)
                    f.write(data)
                    continue
                for i in range(len(values)):
                    f.seek(array.offset + (start + i) * row + record * per_record)
                    f.write(data[i * span:(i + 1) * span])
