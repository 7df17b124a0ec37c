"""Sweep configuration: YAML -> frozen dataclasses, with one-line errors for bad input.

Every error names the file, the key and the value, as ``ConfigError``; the CLI prints it
and exits with code 2 before anything is written.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import pathlib
from typing import Any

import numpy as np
import yaml

from aspjax.plasticity import TABLE_1_SENSITIVITY
from aspjax.sim.arenas import ARENAS, get_arena
from aspjax.sim.robot import CONTROL_DT, SLIP_NOISE, SONAR_NOISE
from aspjax.trial import BellSchedule

#: The bell's sensitivity row (docs/modelling.md): a collision on any bumper, split evenly.
BELL_UNIFORM_SENSITIVITY = np.full((1, 5), 0.2, np.float32)


class ConfigError(ValueError):
    """A user error in a sweep configuration (one line)."""


@dataclasses.dataclass(frozen=True)
class NoiseConfig:
    slip: float = SLIP_NOISE  # wheel slip, +- fraction of commanded speed
    sonar: float = SONAR_NOISE  # sonar lookup-table noise fraction at 0.5 m


@dataclasses.dataclass(frozen=True)
class TrainSection:
    """How to train the network on the fly when ``network`` is not given."""

    hidden: int = 10
    seed: int = 0
    steps: int = 4000


@dataclasses.dataclass(frozen=True)
class SweepConfig:
    """One sweep: start poses x association rates x seeds, each trial ``duration`` seconds."""

    name: str = "sweep"
    arena: str = "corridor"
    start_poses: tuple[int, ...] = (1, 2, 3)  # 1-based, as in the paper
    rates: tuple[float, ...] = (0.0, 0.001, 0.01, 0.1, 1.0)
    seeds: int = 30  # runs per (start pose, rate)
    duration: float = 300.0  # s per trial
    conditioned: str = "sonar"  # conditioned inputs: "sonar" (16 distance sensors) or "bell" (experiment 1)
    sensitivity: Any = "table1"  # sonar: "table1" or 16 x 5; bell: "uniform" or 1 x 5 (columns u1..u5)
    bell: BellSchedule = BellSchedule()  # key schedule when conditioned is "bell"
    blind_after: float | None = None  # s: from then on the distance sensors read 0
    dissociation_rate: float = 0.0  # beta of the opt-in CS-without-US term (0 = the paper's Eq. 8)
    clamp: bool = True  # Eq. 9
    network: str | None = None  # parameter file from aspjax-train; None: train on the fly
    train: TrainSection = TrainSection()
    noise: NoiseConfig = NoiseConfig()
    base_seed: int = 0  # root of every trial's key
    chunk_seconds: float = 12.0  # simulated seconds between checkpoints
    record_every: int = 5  # control steps between trace samples (pose, collisions, association)
    block_trials: int | None = None  # trials simulated together as one vmapped block; None: trials_per_block's rule

    # -- derived ----------------------------------------------------------------------
    @property
    def control_dt(self) -> float:
        return CONTROL_DT

    @property
    def total_steps(self) -> int:
        return int(round(self.duration / CONTROL_DT))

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

    def to_dict(self) -> dict:
        d = dataclasses.asdict(self)
        d["start_poses"] = list(self.start_poses)
        d["rates"] = list(self.rates)
        if not isinstance(self.sensitivity, str):
            d["sensitivity"] = [list(map(float, row)) for row in self.sensitivity]
        return d

    def fingerprint(self) -> str:
        """Hash of everything that changes the trials' results (not the name), with the
        aspjax version, so that a checkpoint of another version is not resumed."""
        from aspjax import __version__

        d = self.to_dict()
        d.pop("name")
        d["aspjax_version"] = __version__
        return hashlib.sha256(json.dumps(d, sort_keys=True).encode()).hexdigest()


_SECTIONS = {"train": TrainSection, "noise": NoiseConfig, "bell": BellSchedule}


def _check_type(where: str, key: str, value, want) -> Any:
    if want is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ConfigError(f"{where}: key '{key}' must be a number, got {value!r}")
        return float(value)
    if want is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ConfigError(f"{where}: key '{key}' must be an integer, got {value!r}")
        return value
    if want is bool:
        if not isinstance(value, bool):
            raise ConfigError(f"{where}: key '{key}' must be true or false, got {value!r}")
        return value
    if want is str:
        if not isinstance(value, str):
            raise ConfigError(f"{where}: key '{key}' must be a string, got {value!r}")
        return value
    return value


def _section(where: str, name: str, cls, raw) -> Any:
    if not isinstance(raw, dict):
        raise ConfigError(f"{where}: key '{name}' must be a mapping, got {raw!r}")
    fields = {f.name: f for f in dataclasses.fields(cls)}
    out = {}
    for key, value in raw.items():
        if key not in fields:
            raise ConfigError(f"{where}: unknown key '{name}.{key}' (value {value!r}); valid: {', '.join(fields)}")
        out[key] = _check_type(where, f"{name}.{key}", value, type(getattr(cls(), key)))
    return cls(**out)


def from_dict(raw: dict, where: str = "config", base_dir: pathlib.Path | None = None) -> SweepConfig:
    """Build and validate a :class:`SweepConfig` from a plain mapping."""
    if not isinstance(raw, dict):
        raise ConfigError(f"{where}: expected a mapping of sweep settings, got {type(raw).__name__}")
    fields = {f.name for f in dataclasses.fields(SweepConfig)}
    values: dict[str, Any] = {}
    defaults = SweepConfig()
    for key, value in raw.items():
        if key not in fields:
            raise ConfigError(f"{where}: unknown key '{key}' (value {value!r}); valid: {', '.join(sorted(fields))}")
        if key in _SECTIONS:
            values[key] = _section(where, key, _SECTIONS[key], value)
        elif key in ("start_poses", "rates"):
            if not isinstance(value, (list, tuple)) or not value:
                raise ConfigError(f"{where}: key '{key}' must be a non-empty list, got {value!r}")
            want = int if key == "start_poses" else float
            values[key] = tuple(_check_type(where, key, v, want) for v in value)
        elif key == "sensitivity":
            values[key] = value
        elif key == "blind_after":
            values[key] = None if value is None else _check_type(where, key, value, float)
        elif key == "block_trials":
            values[key] = None if value is None else _check_type(where, key, value, int)
        elif key == "network":
            if value is not None and not isinstance(value, str):
                raise ConfigError(f"{where}: key 'network' must be a file path or null, got {value!r}")
            values[key] = value
        else:
            values[key] = _check_type(where, key, value, type(getattr(defaults, key)))
    config = SweepConfig(**values)
    return validate(config, where, base_dir)


def validate(config: SweepConfig, where: str = "config", base_dir: pathlib.Path | None = None) -> SweepConfig:
    """Range checks; returns the config with the network path resolved."""
    if config.arena not in ARENAS:
        raise ConfigError(f"{where}: key 'arena' has unknown value {config.arena!r}; valid: {', '.join(sorted(ARENAS))}")
    n_poses = len(get_arena(config.arena).start_poses)
    for p in config.start_poses:
        if not 1 <= p <= n_poses:
            raise ConfigError(f"{where}: key 'start_poses' has unknown start pose {p!r}; {config.arena} has poses 1..{n_poses}")
    if len(set(config.start_poses)) != len(config.start_poses):
        raise ConfigError(f"{where}: key 'start_poses' repeats a pose: {list(config.start_poses)}")
    for r in config.rates:
        if not 0.0 <= r <= 1.0:
            raise ConfigError(f"{where}: key 'rates' has value {r!r} outside [0, 1]")
    if len(set(config.rates)) != len(config.rates):
        raise ConfigError(f"{where}: key 'rates' repeats a rate: {list(config.rates)}")
    if config.seeds < 1:
        raise ConfigError(f"{where}: key 'seeds' must be >= 1, got {config.seeds!r}")
    if not config.duration > 0:
        raise ConfigError(f"{where}: key 'duration' must be > 0 seconds, got {config.duration!r}")
    if config.total_steps < 1:
        raise ConfigError(f"{where}: key 'duration' is shorter than one control step ({CONTROL_DT} s): {config.duration!r}")
    if not config.chunk_seconds > 0:
        raise ConfigError(f"{where}: key 'chunk_seconds' must be > 0, got {config.chunk_seconds!r}")
    if config.block_trials is not None and config.block_trials < 1:
        raise ConfigError(f"{where}: key 'block_trials' must be >= 1 or null, got {config.block_trials!r}")
    if config.record_every < 1:
        raise ConfigError(f"{where}: key 'record_every' must be >= 1, got {config.record_every!r}")
    for key, value in (("noise.slip", config.noise.slip), ("noise.sonar", config.noise.sonar)):
        if not 0.0 <= value < 1.0:
            raise ConfigError(f"{where}: key '{key}' must be in [0, 1), got {value!r}")
    if config.train.hidden < 1 or config.train.steps < 1:
        raise ConfigError(f"{where}: key 'train' needs hidden >= 1 and steps >= 1, got {dataclasses.asdict(config.train)}")
    if config.conditioned not in ("sonar", "bell"):
        raise ConfigError(f"{where}: key 'conditioned' has unknown value {config.conditioned!r}; valid: sonar, bell")
    if not 0.0 <= config.dissociation_rate <= 1.0:
        raise ConfigError(f"{where}: key 'dissociation_rate' has value {config.dissociation_rate!r} outside [0, 1]")
    if config.blind_after is not None and config.blind_after < 0:
        raise ConfigError(f"{where}: key 'blind_after' must be >= 0 seconds or null, got {config.blind_after!r}")
    b = config.bell
    if not (b.phase_seconds > 0 and b.period > 0 and 0 <= b.pressed <= b.period):
        raise ConfigError(f"{where}: key 'bell' needs phase_seconds > 0, period > 0 and 0 <= pressed <= period, got {dataclasses.asdict(b)}")
    rows = 16 if config.conditioned == "sonar" else 1
    named = {"sonar": "table1", "bell": "uniform"}[config.conditioned]
    s = config.sensitivity
    if isinstance(s, str):
        if s != named:
            raise ConfigError(f"{where}: key 'sensitivity' has unknown value {s!r} for {config.conditioned}; use '{named}' or a {rows} x 5 matrix")
    else:
        try:
            m = np.asarray(s, dtype=np.float64)
        except (TypeError, ValueError):
            raise ConfigError(f"{where}: key 'sensitivity' must be a {rows} x 5 matrix of numbers, got {s!r}") from None
        if m.shape != (rows, 5):
            raise ConfigError(f"{where}: key 'sensitivity' must be {rows} x 5 (rows = conditioned inputs, columns u1..u5), got shape {m.shape}")
        if not np.all(np.isfinite(m)) or np.any(m < 0):
            raise ConfigError(f"{where}: key 'sensitivity' must be finite and non-negative, got min {np.nanmin(m)!r}")
        config = dataclasses.replace(config, sensitivity=tuple(tuple(float(v) for v in row) for row in m))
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
    try:
        text = path.read_text()
    except OSError as err:
        raise ConfigError(f"{path}: cannot read ({err.strerror})") from None
    try:
        raw = yaml.safe_load(text)
    except yaml.YAMLError as err:
        raise ConfigError(f"{path}: not valid YAML ({str(err).splitlines()[0]})") from None
    raw = {} if raw is None else raw
    if not isinstance(raw, dict):
        raise ConfigError(f"{path}: expected a mapping of sweep settings, got {type(raw).__name__}")
    raw.setdefault("name", path.stem)
    raw.update({k: v for k, v in (overrides or {}).items() if v is not None})
    return from_dict(raw, str(path), base_dir=path.parent)


def dump_config(config: SweepConfig) -> str:
    """The resolved config as YAML (what ``resolved.yaml`` holds)."""
    return yaml.safe_dump(config.to_dict(), sort_keys=False)
