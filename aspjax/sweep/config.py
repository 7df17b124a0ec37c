"""The sweep configuration: one frozen dataclass with its range checks, read from YAML by
the one decoder of :mod:`aspjax.config`.

Its sections are the other packages' own config classes: ``train`` is
:class:`aspjax.train.TrainConfig`, ``world`` is :class:`aspjax.sim.EnvConfig`, ``bell`` is
:class:`aspjax.trial.BellSchedule`. Every user error is a one-line :class:`ConfigError`
naming the file and the key; the CLI prints it and exits 2 before anything is written.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import pathlib
from typing import Literal

import numpy as np
import yaml

from aspjax.config import ConfigError, InvalidValue, decode, read_yaml, require, to_plain
from aspjax.plasticity import TABLE_1_SENSITIVITY
from aspjax.sim.arenas import ARENAS, get_arena
from aspjax.sim.env import EnvConfig
from aspjax.train.reflex import TrainConfig
from aspjax.trial import BellSchedule

#: The bell's sensitivity row (docs/modelling.md): a collision on any bumper, split evenly.
BELL_UNIFORM_SENSITIVITY = np.full((1, 5), 0.2, np.float32)
#: Named sensitivity matrices, per kind of conditioned input.
NAMED_SENSITIVITY = {"sonar": "table1", "bell": "uniform"}


@dataclasses.dataclass(frozen=True)
class SweepConfig:
    """One sweep: start poses x association rates x seeds, each trial ``duration`` seconds."""

    name: str = "sweep"
    arena: str = "corridor"
    start_poses: tuple[int, ...] = (1, 2, 3)  # 1-based, as in the paper
    rates: tuple[float, ...] = (0.0, 0.001, 0.01, 0.1, 1.0)
    seeds: int = 30  # runs per (start pose, rate)
    duration: float = 300.0  # s per trial
    conditioned: Literal["sonar", "bell"] = "sonar"  # "sonar" (16 distance sensors) or "bell" (experiment 1)
    sensitivity: str | tuple[tuple[float, ...], ...] = "table1"  # sonar: "table1" or 16 x 5; bell: "uniform" or 1 x 5 (columns u1..u5)
    bell: BellSchedule = BellSchedule()  # key schedule when conditioned is "bell"
    blind_after: float | None = None  # s: from then on the distance sensors read 0
    dissociation_rate: float = 0.0  # beta of the opt-in CS-without-US term (0 = the paper's Eq. 8)
    clamp: bool = True  # Eq. 9
    network: str | None = None  # parameter file from aspjax-train; None: train one with `train`
    train: TrainConfig = TrainConfig()
    world: EnvConfig = EnvConfig()  # noise, control step, substeps
    base_seed: int = 0  # root of every trial's key
    chunk_seconds: float = 12.0  # simulated seconds between checkpoints
    record_every: int = 5  # control steps between trace samples (pose, collisions, association)
    block_trials: int | None = None  # trials simulated together as one vmapped block; None: trials_per_block's rule

    def __post_init__(self):
        set_ = lambda k, v: object.__setattr__(self, k, v)  # normalise (frozen): lists and arrays from Python callers
        set_("start_poses", tuple(int(p) for p in self.start_poses))
        set_("rates", tuple(float(r) for r in self.rates))
        require(self.arena in ARENAS, "arena", f"has unknown value {self.arena!r}; valid: {', '.join(sorted(ARENAS))}")
        n_poses = len(get_arena(self.arena).start_poses)
        require(len(self.start_poses) > 0, "start_poses", "must be a non-empty list")
        for p in self.start_poses:
            require(1 <= p <= n_poses, "start_poses", f"has unknown start pose {p!r}; {self.arena} has poses 1..{n_poses}")
        require(len(set(self.start_poses)) == len(self.start_poses), "start_poses", f"repeats a pose: {list(self.start_poses)}")
        require(len(self.rates) > 0, "rates", "must be a non-empty list")
        for r in self.rates:
            require(0.0 <= r <= 1.0, "rates", f"has value {r!r} outside [0, 1]")
        require(len(set(self.rates)) == len(self.rates), "rates", f"repeats a rate: {list(self.rates)}")
        require(1 <= self.seeds < 2**31, "seeds", f"must be in 1..{2**31 - 1} (a uint32 part of each trial's key), got {self.seeds!r}")
        require(self.duration > 0, "duration", f"must be > 0 seconds, got {self.duration!r}")
        require(self.total_steps >= 1, "duration", f"is shorter than one control step ({self.control_dt} s): {self.duration!r}")
        require(self.total_steps < 2**31, "duration", f"must be under {(2**31 - 1) * self.control_dt:.3g} s (the int32 step counter), got {self.duration!r}")
        require(self.chunk_seconds >= self.control_dt, "chunk_seconds", f"must be >= one control step ({self.control_dt:g} s), got {self.chunk_seconds!r}")
        require(self.block_trials is None or 1 <= self.block_trials <= self.n_trials, "block_trials",
                f"must be in 1..{self.n_trials} (the trial count) or null, got {self.block_trials!r}")
        require(1 <= self.record_every <= self.total_steps, "record_every",
                f"must be in 1..{self.total_steps} (the trial's control steps), got {self.record_every!r}")
        require(-2**63 <= self.base_seed < 2**63, "base_seed", f"must be a 64-bit integer (jax.random.key), got {self.base_seed!r}")
        require(0.0 <= self.dissociation_rate <= 1.0, "dissociation_rate", f"has value {self.dissociation_rate!r} outside [0, 1]")
        require(self.blind_after is None or 0 <= self.blind_after <= self.duration, "blind_after",
                f"must be in [0, duration = {self.duration:g}] seconds or null (never), got {self.blind_after!r}")
        require(self.conditioned in NAMED_SENSITIVITY, "conditioned", f"has unknown value {self.conditioned!r}; valid: sonar, bell")
        rows, named = (16 if self.conditioned == "sonar" else 1), NAMED_SENSITIVITY[self.conditioned]
        s = self.sensitivity
        if isinstance(s, str):
            require(s == named, "sensitivity", f"has unknown value {s!r} for {self.conditioned}; use '{named}' or a {rows} x 5 matrix")
        else:
            try:
                m = np.asarray(s, dtype=np.float64)
            except (TypeError, ValueError):
                raise InvalidValue("sensitivity", f"must be a {rows} x 5 matrix of numbers, got {s!r}") from None
            require(m.shape == (rows, 5), "sensitivity", f"must be {rows} x 5 (rows = conditioned inputs, columns u1..u5), got shape {m.shape}")
            require(bool(np.all(np.isfinite(m)) and np.all(m >= 0)), "sensitivity", f"must be finite and non-negative, got min {np.nanmin(m)!r}")
            f32 = float(np.finfo(np.float32).max)
            require(bool(np.all(m <= f32)), "sensitivity", f"must be at most {f32:.4g} (float32), got max {m.max()!r}")
            set_("sensitivity", tuple(tuple(float(v) for v in row) for row in m))

    # -- derived ----------------------------------------------------------------------
    @property
    def control_dt(self) -> float:
        return self.world.control_dt

    @property
    def total_steps(self) -> int:
        return int(round(self.duration / self.control_dt))

    @property
    def n_trials(self) -> int:
        return len(self.start_poses) * len(self.rates) * self.seeds

    @property
    def trials_per_block(self) -> int:
        """Trials per block: every device runs its share of the batch block by block, so
        each trial's arithmetic is the same whatever the number of devices or processes
        (docs/metrics.md). ``block_trials`` when given; otherwise the largest divisor of the
        trial count in [16, 64] that makes an even number of blocks (1 or 2 devices then
        need no padding), else the largest divisor in [16, 64], else min(trials, 64)."""
        if self.block_trials is not None:
            return self.block_trials
        n = self.n_trials
        divisors = [b for b in range(16, 65) if n % b == 0]
        even = [b for b in divisors if (n // b) % 2 == 0]
        return max(even or divisors or [min(n, 64)])

    def sensitivity_matrix(self) -> np.ndarray:
        if self.sensitivity == "table1":
            return np.asarray(TABLE_1_SENSITIVITY, np.float32)
        if self.sensitivity == "uniform":
            return BELL_UNIFORM_SENSITIVITY
        return np.asarray(self.sensitivity, np.float32)

    def fingerprint(self) -> str:
        """Hash of everything that changes the trials' results (not the name), with the
        aspjax version, so that a checkpoint of another version is not resumed."""
        from aspjax import __version__

        d = to_plain(self)
        d.pop("name")
        d["aspjax_version"] = __version__
        return hashlib.sha256(json.dumps(d, sort_keys=True).encode()).hexdigest()


def from_dict(raw: dict, where: str = "config", base_dir: pathlib.Path | None = None) -> SweepConfig:
    """A validated :class:`SweepConfig` from a plain mapping; a relative ``network`` path is
    looked up in the working directory, then in ``base_dir`` (the config's folder)."""
    config = decode(SweepConfig, raw, where)
    if config.network is not None:
        path = pathlib.Path(config.network)
        if not path.is_absolute() and base_dir is not None and not path.exists():
            path = base_dir / path
        if not path.is_file():
            raise ConfigError(f"{where}: key 'network' names an unreadable network file {config.network!r}")
        config = dataclasses.replace(config, network=str(path))
    return config


def load_config(path: str | pathlib.Path, overrides: dict | None = None) -> SweepConfig:
    """Read a YAML sweep config; ``overrides`` (e.g. from the CLI) replace top-level keys."""
    path = pathlib.Path(path)
    raw = read_yaml(path)
    raw.setdefault("name", path.stem)
    raw.update({k: v for k, v in (overrides or {}).items() if v is not None})
    return from_dict(raw, str(path), base_dir=path.parent)


def dump_config(config: SweepConfig) -> str:
    """The resolved config as YAML (what ``resolved.yaml`` holds)."""
    return yaml.safe_dump(to_plain(config), sort_keys=False)
