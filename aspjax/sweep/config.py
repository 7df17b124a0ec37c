"""The sweep configuration: one frozen dataclass with its range checks, read from YAML by
the one decoder of :mod:`aspjax.decoding`. Its sections are the other packages' own config classes: ``train`` is
:class:`aspjax.train.TrainConfig`, ``world`` is :class:`aspjax.sim.EnvConfig` (the one
description of a world: geometry, noise, drive, bumpers), ``bell`` is
:class:`aspjax.stimulus.BellSchedule`, ``rule`` is :class:`aspjax.plasticity.config.RuleConfig`. Which keys a study may vary, as
per-trial data or as program structure, each field says itself (:func:`aspjax.decoding.field_roles`).
Every user error is a one-line :class:`ConfigError` naming the file and the key.
"""

from __future__ import annotations

import dataclasses
import hashlib
import itertools
import json
import pathlib
import weakref
from typing import Any, Callable, Literal

import numpy as np
import yaml

from aspjax.columns import RANDOM_POSE_BASE
from aspjax.sweep.upgrade import upgrade
from aspjax.decoding import DATA, OMIT_DEFAULT, ROLE, STRUCTURE, ConfigError, InvalidValue, data_field, decode, field_roles, read_yaml, require, to_plain
from aspjax.plasticity.config import RuleConfig
from aspjax.plasticity.rules import RULES, rule_code
from aspjax.sim.env import EnvConfig
from aspjax.stimulus import STIMULI, BellSchedule, Distractors, SonarPhases, Stimulus
from aspjax.train.reflex import TrainConfig

MAX_VARIANTS = 1000
#: Reflex networks one run may replicate over (``networks:``): each is a set of per-trial
#: arrays in every program, and a trial's key folds in its network's seed (a uint31).
MAX_NETWORKS = 256


@dataclasses.dataclass(frozen=True)
class SweepConfig:
    """One sweep: start poses x association rates x seeds, each trial ``duration`` seconds."""

    name: str = "sweep"
    start_poses: tuple[int, ...] = (1, 2, 3)  # named start poses, 1-based, as in the paper
    random_starts: int = 0  # seeded random start poses in free space, added after the named ones
    rates: tuple[float, ...] = data_field((0.0, 0.001, 0.01, 0.1, 1.0))  # the rule's per-trial rate: ASP's association rate alpha (Eq. 2); a study's variant may have its own (as many)
    seeds: int = 30  # runs per (start pose, rate)
    placebo_seeds: int = dataclasses.field(default=0, metadata={OMIT_DEFAULT: True})  # fresh rate-0 runs per unit beyond `seeds`, for the placebo alone (aspjax/reports/placebo.py): seeds seeds .. seeds + placebo_seeds - 1
    duration: float = 300.0  # s per trial
    conditioned: Literal["sonar", "bell"] = "sonar"  # "sonar" (16 distance sensors) or "bell" (experiment 1)
    sensitivity: str | tuple[tuple[float, ...], ...] = data_field("table1")  # sonar: "table1", "uniform", "table1_mirrored", "table1_shuffled" or q x 5; bell: "uniform" or 1 x 5 (columns u1..u5)
    bell: BellSchedule = BellSchedule()  # key schedule when conditioned is "bell"
    blind_after: float | None = None  # s: from then on the distance sensors read 0
    distractors: Distractors = Distractors()  # sonar: conditioned inputs unrelated to collisions, after the 16 sonars
    phases: SonarPhases = dataclasses.field(default=SonarPhases(), metadata={OMIT_DEFAULT: True})  # sonar: a paradigm's robot analogue (docs/paradigms.md)
    rule: RuleConfig = RuleConfig()  # the plasticity rule (default: ASP, Eq. 8)
    clamp: bool = True  # Eq. 9
    network: str | None = data_field(None)  # parameter file from aspjax-train; None: train one with `train`
    train: TrainConfig = TrainConfig()
    networks: int | tuple[int, ...] | None = dataclasses.field(default=None, metadata={OMIT_DEFAULT: True})  # several reflex networks, a random factor crossed with the starts: N (training seeds train.seed .. train.seed + N - 1) or a list of training seeds; None: the one network of `train` (or `network`)
    world: EnvConfig = EnvConfig()  # the world: arena and its geometry, noise, control step, drive, bumpers
    base_seed: int = 0  # root of every trial's key
    chunk_seconds: float = 12.0  # simulated seconds between checkpoints
    record_every: int = 5  # control steps between trace samples (pose, collisions, association)
    block_trials: int | None = None  # trials simulated together as one vmapped block; None: trials_per_block's rule
    variants: Any = None  # a robustness study: {grid: {key: [values]}, named: [{name: ..., key: value}]} (variant_configs)

    def __post_init__(self):
        set_ = lambda k, v: object.__setattr__(self, k, v)  # normalise (frozen): lists and arrays from Python callers
        set_("start_poses", tuple(int(p) for p in self.start_poses))
        set_("rates", tuple(float(r) for r in self.rates))
        arena = self.world.arena_geometry()
        n_poses = len(arena.start_poses)
        require(0 <= self.random_starts <= 1000, "random_starts", f"must be in 0..1000, got {self.random_starts!r}")
        require(len(self.start_poses) + self.random_starts > 0, "start_poses", "must be a non-empty list, or random_starts > 0")
        for p in self.start_poses:
            require(1 <= p <= n_poses, "start_poses", f"has unknown start pose {p!r}; {arena.label} has "
                    + (f"named poses 1..{n_poses}" if n_poses else "no named poses (use random_starts)"))
        require(len(set(self.start_poses)) == len(self.start_poses), "start_poses", f"repeats a pose: {list(self.start_poses)}")
        require(len(self.rates) > 0, "rates", "must be a non-empty list")
        kind = RULES[self.rule.kind]  # each rule's admissible rates (docs/rules.md)
        for r in self.rates:
            require(0.0 <= r <= kind.max_rate, "rates", f"has value {r!r} outside rule {self.rule.kind!r}'s admissible [0, {kind.max_rate:g}] ({kind.max_rate_reason})")
        require(len(set(self.rates)) == len(self.rates), "rates", f"repeats a rate: {list(self.rates)}")
        self._check_networks()
        require(1 <= self.seeds < 2**31, "seeds", f"must be in 1..{2**31 - 1} (a uint32 part of each trial's key), got {self.seeds!r}")
        require(0 <= self.placebo_seeds <= 10_000, "placebo_seeds", f"must be in 0..10000 (fresh rate-0 runs per unit), got {self.placebo_seeds!r}")
        require(self.placebo_seeds == 0 or 0.0 in self.rates, "placebo_seeds", f"are rate-0 runs; rates {list(self.rates)} have no 0")
        require(self.duration > 0, "duration", f"must be > 0 seconds, got {self.duration!r}")
        require(self.total_steps >= 1, "duration", f"is shorter than one control step ({self.control_dt} s): {self.duration!r}")
        require(self.total_steps < 2**31, "duration", f"must be under {(2**31 - 1) * self.control_dt:.3g} s (the int32 step counter), got {self.duration!r}")
        require(self.chunk_seconds >= self.control_dt, "chunk_seconds", f"must be >= one control step ({self.control_dt:g} s), got {self.chunk_seconds!r}")
        require(self.block_trials is None or 1 <= self.block_trials <= self.n_trials, "block_trials",
                f"must be in 1..{self.n_trials} (the trial count) or null, got {self.block_trials!r}")
        require(1 <= self.record_every <= self.total_steps, "record_every",
                f"must be in 1..{self.total_steps} (the trial's control steps), got {self.record_every!r}")
        require(-2**63 <= self.base_seed < 2**63, "base_seed", f"must be a 64-bit integer (jax.random.key), got {self.base_seed!r}")
        require(self.blind_after is None or 0 <= self.blind_after <= self.duration, "blind_after",
                f"must be in [0, duration = {self.duration:g}] seconds or null (never), got {self.blind_after!r}")
        require(self.conditioned in STIMULI, "conditioned", f"has unknown value {self.conditioned!r}; valid: {', '.join(STIMULI)}")
        require(STIMULI[self.conditioned].takes_distractors or self.distractors.count == 0, "distractors",
                f"are inputs added to the sonars; conditioned is {self.conditioned!r} (use count: 0)")
        require(STIMULI[self.conditioned].takes_phases or not self.phases.active, "phases", f"are the sonars'; conditioned is {self.conditioned!r}")
        require(self.phases.first_seconds <= self.duration, "phases", f"first_seconds must be at most duration = {self.duration:g} s")
        rows, named = self.stimulus.n_inputs, self.stimulus.named_sensitivities
        s = self.sensitivity
        if isinstance(s, str):
            require(s in named, "sensitivity", f"has unknown value {s!r} for {self.conditioned}; use {' or '.join(repr(n) for n in named)} or a {rows} x 5 matrix")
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

    def _check_networks(self) -> None:
        n = self.networks
        if n is None:
            return
        if isinstance(n, int):
            require(1 <= n <= MAX_NETWORKS, "networks", f"must be in 1..{MAX_NETWORKS} networks (or a list of training seeds), got {n!r}")
            require(0 <= self.train.seed and self.train.seed + n <= 2**31, "networks",
                    f"seeds train.seed .. train.seed + {n - 1} must lie in 0..{2**31 - 1} (each folds into its trials' keys); train.seed is {self.train.seed!r}")
        else:
            seeds = tuple(int(s) for s in n)
            object.__setattr__(self, "networks", seeds)
            require(len(seeds) > 0, "networks", "must be a non-empty list of training seeds (or a count)")
            require(len(seeds) <= MAX_NETWORKS, "networks", f"names {len(seeds)} networks; at most {MAX_NETWORKS}")
            require(len(set(seeds)) == len(seeds), "networks", f"repeats a training seed: {sorted(s for s in set(seeds) if seeds.count(s) > 1)}")
            require(all(0 <= s < 2**31 for s in seeds), "networks", f"training seeds must lie in 0..{2**31 - 1} (each folds into its trials' keys), got {list(seeds)}")
        require(self.network is None, "networks", f"replicates over networks trained on the fly; 'network' names a file ({self.network!r}): use one or the other")

    # -- derived ----------------------------------------------------------------------
    @property
    def network_seeds(self) -> tuple[int, ...] | None:
        """The training seeds of the run's reflex networks (``networks:``), in order; None for
        a run of the one network of ``train`` (or ``network``), whose trials' identities and
        keys are those of a run before networks were a factor."""
        n = self.networks
        return n if n is None or not isinstance(n, int) else tuple(self.train.seed + i for i in range(n))

    @property
    def n_networks(self) -> int:
        """Reflex networks every variant runs (1 without ``networks:``)."""
        return 1 if self.networks is None else len(self.network_seeds)

    @property
    def control_dt(self) -> float:
        """Seconds per control step (the world's)."""
        return self.world.control_dt

    @property
    def total_steps(self) -> int:
        """Control steps per trial."""
        return int(round(self.duration / self.control_dt))

    @property
    def pose_numbers(self) -> tuple[int, ...]:
        """Every start's pose number: the named ones, then RANDOM_POSE_BASE + 1, + 2, ..."""
        return self.start_poses + tuple(RANDOM_POSE_BASE + i + 1 for i in range(self.random_starts))

    @property
    def n_trials(self) -> int:
        """Trials of one variant (the whole sweep without ``variants``), ``placebo_seeds`` included."""
        return self.n_networks * len(self.pose_numbers) * (len(self.rates) * self.seeds + (self.placebo_seeds if 0.0 in self.rates else 0))

    @property
    def trials_per_block(self) -> int:
        """Trials per block, the unit of the layout: every device's share is a whole number
        of blocks (padded with copies of trial 0), run as one batch, and waves are whole
        blocks too (docs/speed.md). ``block_trials`` when given; otherwise the largest divisor of the
        trial count in [16, 64] that makes an even number of blocks (1 or 2 devices then
        need no padding), else the largest divisor in [16, 64], else min(trials, 64)."""
        return self.block_trials if self.block_trials is not None else default_block(self.n_trials)

    @property
    def stimulus(self) -> Stimulus:
        """The conditioned stimulus these keys describe (:mod:`aspjax.stimulus`)."""
        return STIMULI[self.conditioned].configured(blind_after=self.blind_after, bell=self.bell, distractors=self.distractors, phases=self.phases)

    def sensitivity_matrix(self) -> np.ndarray:
        """S (q, 5) of Eq. 5: the stimulus's named matrix, or the one given."""
        if isinstance(self.sensitivity, str):
            return self.stimulus.named_matrix(self.sensitivity)
        return np.asarray(self.sensitivity, np.float32)

    def _content(self) -> dict:
        """The config as plain data without its name, with a rule of one's own's code (a
        built-in's is the version's)."""
        d = to_plain(self)
        d.pop("name")
        if rule_code(self.rule.kind):
            d["rule_code"] = rule_code(self.rule.kind)
        return d

    def fingerprint(self) -> str:
        """Hash of all that changes the trials' results (not the name) and the aspjax version."""
        from aspjax import __version__

        return hashlib.sha256(json.dumps({**self._content(), "aspjax_version": __version__}, sort_keys=True).encode()).hexdigest()

    def statistics_key(self) -> str:
        """What seeds a report's bootstrap (:func:`aspjax.reports.statistics.stream`): the
        fingerprint without the aspjax version or ``placebo_seeds``: a renamed config, a version
        whose trials are the same bytes, more placebo runs give the design the same intervals."""
        content = {k: v for k, v in self._content().items() if k != "placebo_seeds"}
        return hashlib.sha256(json.dumps(content, sort_keys=True).encode()).hexdigest()


def default_block(n_trials: int) -> int:
    """Trials per block for a batch of ``n_trials`` (:attr:`SweepConfig.trials_per_block`)."""
    divisors = [b for b in range(16, 65) if n_trials % b == 0]
    even = [b for b in divisors if (n_trials // b) % 2 == 0]
    return max(even or divisors or [min(n_trials, 64)])


#: Dotted key -> ``data`` or ``structure``: the keys a study may vary, as each field declares
#: (:func:`aspjax.decoding.field_roles`); every other key is fixed for a whole run.
ROLES = field_roles(SweepConfig)
#: Keys a ``variants:`` section may vary as data (one compiled program for all their values) ...
DATA_KEYS = tuple(k for k, role in ROLES.items() if role == DATA)
#: ... and those that change the compiled program (one program per value).
STRUCTURE_KEYS = tuple(k for k, role in ROLES.items() if role == STRUCTURE)
#: Sections a study may also vary whole (``grid: {rule: [{kind: hebbian}, ...]}``): the rule,
#: whose kind and parameters go together (a parameter belongs to one kind).
SECTION_KEYS = ("rule",)
assert all(ROLE in f.metadata for f in dataclasses.fields(RuleConfig)), "every key of a section varied whole has a role"


def set_path(raw: dict, path: str, value, where: str = "variants") -> None:
    """Set the dotted key ``path`` (``world.arena``) of the plain mapping ``raw`` to ``value``,
    making the sections on the way; :class:`ConfigError` (naming ``where``) if one is not a mapping."""
    *parents, leaf = path.split(".")
    for key in parents:
        raw = raw.setdefault(key, {})
        if not isinstance(raw, dict):
            raise ConfigError(f"{where}: key '{path}': '{key}' is not a section")
    raw[leaf] = value




#: id(config) -> a study's variants as :func:`from_dict` decoded them (dropped with the config).
_DECODED: dict[int, tuple] = {}


def variant_configs(config: SweepConfig, where: str = "config", base_dir: pathlib.Path | None = None) -> list[tuple[str, SweepConfig]]:
    """The variants of a run, as (name, config): every combination of the ``variants.grid``
    values, then each of ``variants.named``, each on top of ``config``'s other settings and
    validated like any config. Without ``variants`` (a plain sweep): ``[(name, config)]``,
    a study of one variant."""
    spec = config.variants
    if spec is None:
        return [(config.name, config)]
    if id(config) in _DECODED:  # expanded and validated when the config was read (from_dict)
        return list(_DECODED[id(config)])
    if not isinstance(spec, dict) or not set(spec) <= {"grid", "named"} or not spec:
        raise ConfigError(f"{where}: key 'variants' must be a mapping with 'grid' (key -> list of values) and/or 'named' (a list of mappings)")
    grid, named = spec.get("grid") or {}, spec.get("named") or []
    if not isinstance(grid, dict) or not all(isinstance(v, list) and v for v in grid.values()):
        raise ConfigError(f"{where}: key 'variants.grid' must map each key to a non-empty list of values")
    if not isinstance(named, list) or not all(isinstance(v, dict) and isinstance(v.get("name"), str) for v in named):
        raise ConfigError(f"{where}: key 'variants.named' must be a list of mappings, each with a 'name'")
    for key in [*grid, *(k for v in named for k in v if k != "name")]:
        if key not in ROLES and key not in SECTION_KEYS:
            raise ConfigError(f"{where}: key 'variants' cannot vary '{key}'; it may vary: {', '.join((*ROLES, *SECTION_KEYS))}")
    for key in SECTION_KEYS:
        values = list(grid.get(key, [])) + [v[key] for v in named if key in v]
        if not all(isinstance(v, dict) for v in values):
            raise ConfigError(f"{where}: key 'variants' varies the section '{key}': each of its values must be a mapping of its keys, e.g. {{kind: ...}}")
    base = to_plain(config)
    base.pop("variants")
    n_grid = int(np.prod([len(v) for v in grid.values()])) if grid else 0
    if n_grid + len(named) > MAX_VARIANTS:
        raise ConfigError(f"{where}: key 'variants' declares {n_grid + len(named):,} variants; at most {MAX_VARIANTS} (each is validated and padded into its program)")
    combos = [dict(zip(grid, values)) for values in itertools.product(*grid.values())] if grid else []
    # names like "bay w=0.9 d=0.3" (world.* leaves) and "asp beta=0.01" (rule.* leaves, or a whole rule section)
    short = {"arena": "", "corridor_width": "w=", "dead_end_depth": "d=", "kind": "", "dissociation_rate": "beta="}
    leaf = lambda k, v: f"{short.get(k.split('.')[-1], k.split('.')[-1] + '=')}{v}"
    whole = lambda k, v: " ".join([str(v.get("kind", getattr(getattr(config, k), "kind", k)))]
                                  + [leaf(x, y) for x, y in v.items() if x != "kind" and y is not None])
    label = lambda k, v: whole(k, v) if k in SECTION_KEYS else leaf(k, v)
    choices = [(" ".join(label(k, v) for k, v in combo.items()), combo) for combo in combos]
    choices += [(v["name"], {k: x for k, x in v.items() if k != "name"}) for v in named]
    names = [n for n, _ in choices]
    if len(set(names)) != len(names):
        raise ConfigError(f"{where}: key 'variants' names a variant twice: {sorted(n for n in set(names) if names.count(n) > 1)}")
    out = []
    for name, overrides in choices:
        raw = json.loads(json.dumps(base))  # a deep copy
        for key, value in overrides.items():
            set_path(raw, key, value)
        raw["name"] = name
        variant = from_dict(raw, f"{where} (variant {name})", base_dir)
        if len(variant.rates) != len(config.rates):  # every variant's trial grid has the study's shape
            raise ConfigError(f"{where}: variant {name!r} has {len(variant.rates)} rates; each variant of a study runs as many as the "
                              f"study's 'rates' ({len(config.rates)}), its own values if it sets them")
        out.append((name, variant))
    return out


def structure(config: SweepConfig) -> str:
    """Everything of ``config`` that variants in one compiled program must share (all but
    the :data:`DATA_KEYS`, the name and the variants), as a canonical string."""
    d = to_plain(config)
    for key in ("name", "variants") + DATA_KEYS:
        *parents, leaf = key.split(".")
        node = d
        for p in parents:
            node = node[p]
        node.pop(leaf)
    return json.dumps(d, sort_keys=True)


def from_dict(raw: dict, where: str = "config", base_dir: pathlib.Path | None = None, on_note: Callable[[str], None] | None = None) -> SweepConfig:
    """A validated :class:`SweepConfig` from a plain mapping (the old form, too: :func:`upgrade`);
    a relative ``network`` path is looked up in the working directory, then in ``base_dir``
    (the config's folder). A ``variants`` section is expanded and every variant validated too."""
    config = decode(SweepConfig, upgrade(raw, where, on_note), where)
    variants = variant_configs(config, where, base_dir) if config.variants is not None else None
    if config.network is not None:
        path = pathlib.Path(config.network)
        if not path.is_absolute() and base_dir is not None and not path.exists():
            path = base_dir / path
        if not path.is_file():
            raise ConfigError(f"{where}: key 'network' names an unreadable network file {config.network!r}")
        config = dataclasses.replace(config, network=str(path))
    if variants is not None:  # decoded once: the run's plan reads them back (variant_configs), the config itself stays as read
        _DECODED[id(config)] = tuple(variants)
        weakref.finalize(config, _DECODED.pop, id(config), None)
    return config


def load_config(path: str | pathlib.Path, overrides: dict | None = None, on_note: Callable[[str], None] | None = None) -> SweepConfig:
    """Read a YAML sweep config; ``overrides`` (e.g. from the CLI) replace top-level keys;
    ``on_note`` hears of a config in the old form (:func:`upgrade`)."""
    path = pathlib.Path(path)
    raw = read_yaml(path)
    raw.setdefault("name", path.stem)
    raw.update({k: v for k, v in (overrides or {}).items() if v is not None})
    return from_dict(raw, str(path), base_dir=path.parent, on_note=on_note)


def dump_config(config: SweepConfig) -> str:
    """The resolved config as YAML (what ``resolved.yaml`` holds)."""
    return yaml.safe_dump(to_plain(config), sort_keys=False)
