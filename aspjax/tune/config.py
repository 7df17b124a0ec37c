"""The tune configuration (``aspjax-tune CONFIG``): what is searched, on which trials, and
the held-out test, read by the one decoder of :mod:`aspjax.decoding`.

``experiment`` holds the sweep keys that training and the held-out test share (network,
noise, rule, stimulus and distractors, starts, the held-out rates, seeds and duration):
it is decoded once, when the tune config is read, into an
:class:`aspjax.sweep.config.SweepConfig`, without the keys the tune sets itself (the
geometry, the sensitivity, variants); the training and held-out sweeps are that config with
typed changes (:func:`aspjax.decoding.with_changes`). Every user error is one line
naming the file and the key; the CLI prints it and exits 2 before anything is written.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import pathlib
from typing import Literal

from aspjax.decoding import ConfigError, decode, read_yaml, require, to_plain, with_changes
from aspjax.sim.arenas import LAYOUTS
from aspjax.stimulus import STIMULI
from aspjax.sweep.config import SweepConfig, from_dict, set_path

#: The strategies of evosax the tune offers (``search.strategy``) -> their evosax class name.
STRATEGIES = {"sep_cma_es": "Sep_CMA_ES", "cma_es": "CMA_ES", "snes": "SNES"}
#: Sweep keys the tune sets itself, per trial or per variant.
TUNE_OWNS = ("sensitivity", "variants", "name")
#: ... and the world keys its geometries set (training.geometries, heldout.geometries).
GEOMETRY_KEYS = ("arena", "corridor_width", "dead_end_depth")
#: Built-in rules that never read the sensitivity matrix: tuning it would change nothing.
RULES_WITHOUT_S = ("none", "hebbian", "rescorla_wagner")
#: Independent searches one tune may run (search k's streams fold k into 12 bits: aspjax.tune.search).
MAX_SEARCHES = 4000
#: Training trials' seed numbers start here, so that they never draw the held-out trials'
#: noise (those have seeds 0 .. experiment.seeds - 1).
TRAINING_SEED_BASE = 1_000_000


@dataclasses.dataclass(frozen=True)
class Geometry:
    """One member of the arena family (docs/modelling.md): layout, corridor width and
    dead-end depth (null: the layout's default)."""

    arena: str = "bay"
    corridor_width: float | None = None
    dead_end_depth: float | None = None

    def __post_init__(self):
        require(self.arena in LAYOUTS, "arena", f"has unknown layout {self.arena!r}; the family's layouts: {', '.join(LAYOUTS)}")

    def world(self) -> dict:
        """The ``world.*`` keys of this geometry."""
        return {"world.arena": self.arena, "world.corridor_width": self.corridor_width, "world.dead_end_depth": self.dead_end_depth}

    def resolved(self, config: SweepConfig) -> tuple[str, float, float]:
        """(layout, width, depth) with the defaults filled in (two spellings of one arena compare equal)."""
        arena = dataclasses.replace(config.world, arena=self.arena, corridor_width=self.corridor_width,
                                    dead_end_depth=self.dead_end_depth).arena_geometry()
        return self.arena, float(arena.corridor_width), float(arena.dead_end_depth)

    def label(self, config: SweepConfig) -> str:
        """The geometry's name in the tables, e.g. ``bay w=0.9 d=0.3``."""
        arena, width, depth = self.resolved(config)
        return f"{arena} w={width:g} d={depth:g}"


@dataclasses.dataclass(frozen=True)
class Training:
    """The trials every candidate matrix is scored on, each generation: ``geometries`` x
    ``starts`` random starts x ``seeds``, ``duration`` s each, at association rate ``rate``;
    new starts and seeds every generation and for every search, the same for every
    candidate of a search's generation (common random numbers)."""

    geometries: tuple[Geometry, ...] = (Geometry("corridor", 0.55, 0.3), Geometry("corridor", 0.9, 0.1),
                                        Geometry("horseshoe", 0.55, 0.3), Geometry("horseshoe", 0.9, 0.1))
    starts: int = 3  # random starts per geometry, drawn anew every generation and for every search
    seeds: int = 1
    duration: float = 60.0
    rate: float = 0.1
    contact_weight: float = 1.0  # fitness: log((1 + collisions + contact_weight * contact s) / metres driven), per trial (aspjax.tune.fitness)

    def __post_init__(self):
        require(len(self.geometries) > 0, "geometries", "must be a non-empty list")
        require(1 <= self.starts <= 1000, "starts", f"must be in 1..1000, got {self.starts!r}")
        require(1 <= self.seeds <= 1000, "seeds", f"must be in 1..1000, got {self.seeds!r}")
        require(self.duration > 0, "duration", f"must be > 0 seconds, got {self.duration!r}")
        require(0.0 < self.rate <= 1.0, "rate", f"must be in (0, 1] (at 0 no matrix changes anything), got {self.rate!r}")
        require(self.contact_weight >= 0, "contact_weight", f"must be >= 0, got {self.contact_weight!r}")


@dataclasses.dataclass(frozen=True)
class Search:
    """``searches`` independent runs of the evolution strategy (evosax) over the sensitivity
    matrix's q x 5 entries, each the clip of its gene to [0, 1]; with ``search_rate`` one
    more gene, log10 of the association rate, clipped to [-3, 0]."""

    strategy: Literal["sep_cma_es", "cma_es", "snes"] = "sep_cma_es"
    searches: int = 8  # independent searches, run side by side (the units of the held-out verdict)
    population: int = 32
    generations: int = 40
    sigma: float = 0.2  # initial step size, in units of a sensitivity entry
    initial: float = 0.5  # every entry's initial mean: no entry favoured (Table 1 is what is tested)
    search_rate: bool = False

    def __post_init__(self):
        require(1 <= self.searches <= MAX_SEARCHES, "searches", f"must be in 1..{MAX_SEARCHES}, got {self.searches!r}")
        require(4 <= self.population <= 4096, "population", f"must be in 4..4096, got {self.population!r}")
        require(1 <= self.generations <= 100_000, "generations", f"must be in 1..100000, got {self.generations!r}")
        require(0 < self.sigma <= 10, "sigma", f"must be in (0, 10], got {self.sigma!r}")
        require(0 <= self.initial <= 1, "initial", f"must be in [0, 1], got {self.initial!r}")


@dataclasses.dataclass(frozen=True)
class HeldOut:
    """The test: the learned matrix, Table 1, the uniform matrix and AR 0 on ``geometries``
    (none of them trained on), with the experiment's starts, rates, seeds and duration."""

    geometries: tuple[Geometry, ...] = (Geometry("bay", 0.9, 0.3), Geometry("bay", 0.55, 0.1))

    def __post_init__(self):
        require(len(self.geometries) > 0, "geometries", "must be a non-empty list")


@dataclasses.dataclass(frozen=True)
class TuneConfig:
    """One tune: search the sensitivity matrix on ``training``, test it on ``heldout``."""

    name: str = "tune"
    experiment: SweepConfig = SweepConfig()  # shared by training and the held-out test (decoded once: load_tune_config)
    training: Training = Training()
    search: Search = Search()
    heldout: HeldOut = HeldOut()

    def sweep(self, **changes) -> SweepConfig:
        """The experiment (one geometry, Table 1) with ``changes`` (dotted keys, typed values)."""
        return with_changes(self.experiment, changes)

    @property
    def n_genes(self) -> int:
        """The search's genes: every entry of S (q x 5), and the rate's with ``search_rate``."""
        return self.experiment.stimulus.n_inputs * 5 + int(self.search.search_rate)

    def to_mapping(self) -> dict:
        """The tune as a plain mapping (what resolved.yaml holds, read back by
        :func:`load_tune_config`): the experiment without the keys the tune sets itself."""
        d = to_plain(self)
        d["experiment"] = experiment_keys(self.experiment)
        return d

    def fingerprint(self) -> str:
        """Hash of everything that changes the search's results: not the name, nor the number
        of generations (generation g is the same in a search of any length, so a search
        extends by resuming it with more)."""
        from aspjax import __version__

        d = self.to_mapping()
        d.pop("name")
        d["search"].pop("generations")
        d["experiment_fingerprint"] = self.experiment.fingerprint()
        d["aspjax_version"] = __version__
        return hashlib.sha256(json.dumps(d, sort_keys=True, default=str).encode()).hexdigest()


def experiment_keys(experiment: SweepConfig) -> dict:
    """The experiment's sweep keys as a plain mapping, without those the tune sets
    (:data:`TUNE_OWNS`, the world's :data:`GEOMETRY_KEYS`)."""
    d = to_plain(experiment)
    for key in TUNE_OWNS:
        d.pop(key)
    for key in GEOMETRY_KEYS:
        d["world"].pop(key)
    return d


def decode_experiment(raw, name: str, where: str) -> SweepConfig:
    """The ``experiment`` mapping of a tune config as a :class:`SweepConfig` named ``name``,
    decoded once; the keys the tune sets itself are refused in one line."""
    if raw is None:
        raw = {}
    if not isinstance(raw, dict):
        raise ConfigError(f"{where}: key 'experiment' must be a mapping of sweep keys, got {raw!r}")
    for key in TUNE_OWNS:
        if key in raw:
            raise ConfigError(f"{where}: key 'experiment.{key}' is set by the tune (the search, the held-out matrices); remove it")
    world = raw.get("world") or {}
    for key in GEOMETRY_KEYS:
        if isinstance(world, dict) and key in world:
            raise ConfigError(f"{where}: key 'experiment.world.{key}' is set by the geometries (training.geometries, heldout.geometries); remove it")
    conditioned = raw.get("conditioned", SweepConfig.conditioned)
    if conditioned not in STIMULI or "table1" not in STIMULI[conditioned].named_sensitivities:
        raise ConfigError(f"{where}: key 'experiment.conditioned' must be a stimulus with Table 1 (the sonars): the tune tests the "
                          f"learned matrix against it; got {conditioned!r}")
    try:
        return from_dict({**raw, "name": name}, f"{where} experiment")
    except ConfigError as err:
        raise ConfigError(f"{where}: " + _message(err).replace("key '", "key 'experiment.", 1)) from None


def _message(err: Exception) -> str:
    return str(err).split(": ", 1)[-1]


def validate(config: TuneConfig, where: str) -> TuneConfig:
    """The checks that need the decoded experiment: its rule, the geometries (known, and
    none both trained and tested on). :class:`ConfigError` in one line."""
    base = config.experiment
    labels = {}
    for section in ("training", "heldout"):
        for i, g in enumerate(getattr(config, section).geometries):
            try:
                labels.setdefault(g.resolved(base), []).append(section)
                config.sweep(**g.world())
            except (ConfigError, ValueError) as err:
                raise ConfigError(f"{where}: key '{section}.geometries' item {i + 1}: {_message(err)}") from None
    if base.rule.kind in RULES_WITHOUT_S:
        raise ConfigError(f"{where}: key 'experiment.rule.kind' is {base.rule.kind!r}, which never reads the sensitivity matrix; tune 'asp' or 'oracle'")
    both = [f"{a} w={w:g} d={d:g}" for (a, w, d), sections in labels.items() if len(set(sections)) > 1]
    if both:
        raise ConfigError(f"{where}: key 'heldout.geometries' repeats training geometries {both}; a held-out test uses arenas never trained on")
    repeated = [f"{a} w={w:g} d={d:g}" for (a, w, d), sections in labels.items() if len(sections) > len(set(sections))]
    if repeated:
        raise ConfigError(f"{where}: a geometry is listed twice: {repeated}")
    return config


def load_tune_config(path: str | pathlib.Path, overrides: dict | None = None) -> TuneConfig:
    """Read and validate a tune YAML; ``overrides`` (dotted keys, e.g. from the CLI:
    ``search.generations``) replace its values."""
    path = pathlib.Path(path)
    raw = read_yaml(path)
    raw.setdefault("name", path.stem)
    for key, value in (overrides or {}).items():
        if value is not None:
            set_path(raw, key, value, str(path))
    experiment = raw.pop("experiment", None)
    tune = decode(TuneConfig, raw, str(path))
    return validate(dataclasses.replace(tune, experiment=decode_experiment(experiment, tune.name, str(path))), str(path))
