"""The search: ``search.searches`` independent runs of an evolution strategy of evosax over
the sensitivity matrix S (Eq. 5), side by side, each generation's K searches x population
candidates scored in ONE batched rollout of the one program factory
(:mod:`aspjax.rollout`): candidates x training geometries x starts x seeds, the
candidate's S and w'' (and, with ``search_rate``, its association rate) per-trial data.

Fitness, fixed before any run (docs/tune.md, :func:`aspjax.tune.fitness.log_cost`): the
mean over a candidate's training trials of log((1 + collisions + contact_weight x contact
seconds) / metres driven), lower is better; a trap weighs as a few ordinary trials.

Search k is a function of (config, k) alone, whatever else runs beside it: its streams are
``fold_in(key(base_seed), SEARCH_STREAM, k)`` (the strategy's initial state at a fixed
fold-in, generation g's ask and tell keys the two halves of the fold-in of g + 1); its
generation g's training starts are drawn anew (``training.starts`` per geometry, seeded by
base_seed, k and g), its trials' keys come from their identities (start, rate, seed
``TRAINING_SEED_BASE + g * seeds + s``) with k folded in, the same for every candidate of
the generation; and a trial's result does not depend on its batch (:mod:`aspjax.rollout`).
A checkpoint after every generation holds every search's state and history; a resumed
tune is bitwise the one that never stopped.
"""

from __future__ import annotations

import dataclasses
import pathlib
import time
from typing import Callable, NamedTuple, Sequence

import jax
import jax.numpy as jnp
import numpy as np

from aspjax.columns import RANDOM_POSE_BASE
from aspjax.metrics import trial_columns
from aspjax.numerics import jit_small
from aspjax.rollout import CompiledProgram
from aspjax.sim.arenas import random_start_poses
from aspjax.sweep.config import SweepConfig, default_block
from aspjax.sweep.identity import Identities
from aspjax.sweep.processes import TrialLayout, trial_sharding
from aspjax.sweep.program import Program, build_program, program_description
from aspjax.train.network import N_TOUCH
from aspjax.trial import trial_params
from aspjax.tune.config import MAX_SEARCHES, STRATEGIES, TRAINING_SEED_BASE, TuneConfig
from aspjax.tune.fitness import log_cost, trial_mean

CHECKPOINT = "checkpoint.npz"
#: fitness.csv's columns, per search and generation.
HISTORY = ("search", "generation", "best", "mean", "median", "worst", "step_size", "best_so_far")
#: The fold-in that separates the searches' streams from every other use of base_seed.
SEARCH_STREAM = 0x5EA2C4
#: Draw streams that no search uses (search indices are below MAX_SEARCHES): the final
#: matrices' check on fresh training draws, and the two draws of the rank-stability measure.
CHECK_STREAM, STABILITY_STREAM = MAX_SEARCHES + 1, MAX_SEARCHES + 2


def genes_to_matrices(genes: np.ndarray, q: int) -> np.ndarray:
    """(C, q * 5 [+ 1]) genes -> (C, q, 5) sensitivity matrices: each entry its gene clipped to [0, 1]."""
    return np.clip(np.asarray(genes, np.float32)[:, : q * N_TOUCH], 0.0, 1.0).reshape(-1, q, N_TOUCH)


def genes_to_rates(genes: np.ndarray, q: int, rate: float, search_rate: bool) -> np.ndarray:
    """(C,) association rates: 10 ** (the last gene clipped to [-3, 0]) with ``search_rate``, else ``rate``."""
    if not search_rate:
        return np.full(len(genes), rate, np.float32)
    return (10.0 ** np.clip(np.asarray(genes, np.float64)[:, q * N_TOUCH], -3.0, 0.0)).astype(np.float32)


@jit_small
def _fold_stream(key_data, stream):
    """Each trial's key with its draw stream (the search) folded in."""
    fold = lambda d, k: jax.random.key_data(jax.random.fold_in(jax.random.wrap_key_data(d), k))
    return jax.vmap(fold)(key_data, stream)


class Generation(NamedTuple):
    fitness: np.ndarray  # (C,) the tune's fitness (log_cost's mean over the candidate's trials)
    columns: dict  # trials.csv columns of every training trial, candidate-major
    candidate: np.ndarray  # (C * per_candidate,) each trial's candidate
    seconds: float  # wall time of the rollout
    env_steps: int


class Evaluator:
    """Scores populations of sensitivity matrices on training trials of ``tune``: one
    compiled program (traced and compiled once, kept in the compile cache), candidates x
    geometries x starts x seeds per call, each candidate on the draw of its (search,
    generation)."""

    def __init__(self, tune: TuneConfig, devices: int | None = None):
        self.tune = tune
        tr = tune.training
        # one network (the experiment's train:), no fixed starts: the draws are the tune's
        self.configs: list[SweepConfig] = [tune.sweep(**g.world(), name=g.label(tune.sweep()), duration=tr.duration, seeds=tr.seeds,
                                                      rates=(tr.rate,), networks=None, random_starts=1, start_poses=())
                                           for g in tr.geometries]
        self.program: Program = build_program(self.configs)
        first = self.configs[0]
        self.q = first.stimulus.n_inputs
        self.steps = first.total_steps
        self.arenas = [c.world.arena_geometry() for c in self.configs]
        self.per_candidate = len(self.configs) * tr.starts * tr.seeds
        grid = [(v, p, s) for v in range(len(self.configs)) for p in range(tr.starts) for s in range(tr.seeds)]
        self.geometry, self.start, self.seed = (np.array(x, np.int64) for x in zip(*grid))
        self.sharding = trial_sharding(devices)
        self.compiled = None

    def poses(self, search: int, generation: int) -> np.ndarray:
        """(geometries, starts, 3) the training starts of search ``search``'s generation ``generation``."""
        seed = self.configs[0].base_seed | (((search << 20) | generation) << 32)
        return np.stack([random_start_poses(a, self.tune.training.starts, seed) for a in self.arenas])

    def _matrix_arrays(self, matrices: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(C, q, 5) S -> their (C, H, q) w'' and S as the builder computes them (:func:`aspjax.trial.trial_params`)."""
        built = self.program.built[0]
        hidden = int(self.program.params.w_init.shape[1])
        rows = [trial_params(built.env, built.network, m, self.configs[0].stimulus, hidden) for m in matrices]
        return np.stack([np.asarray(r.w_target) for r in rows]), np.stack([np.asarray(r.sensitivity) for r in rows])

    def _compile(self, args) -> None:
        n = len(args[0])
        block = default_block(n)
        layout = TrialLayout(self.sharding, n, block)
        description = {**program_description(self.program, self.configs), "block": block, "tune": True}
        # no records (the fitness reads the final metrics); S and w'' are per-trial data, never constants
        program = CompiledProgram(self.program.trial, block, self.sharding, description, name="tune-")
        poses, rates, keys, params = (jax.tree_util.tree_map(layout.put, a) for a in args)
        program.prepare([(0, self.steps)], program.init(poses, rates, params), rates, keys, params)
        self.compiled = (n, layout, program)
        self.trace_s, self.compile_s = program.trace_s, program.compile_s

    def evaluate(self, genes: np.ndarray, draws: Sequence[tuple[int, int]]) -> Generation:
        """Score every candidate of ``genes`` (C, n_genes) on its draw ``draws[c]`` = (search,
        generation): that generation's starts and trial keys."""
        tr, n_c = self.tune.training, len(genes)
        matrices = genes_to_matrices(genes, self.q)
        rates = genes_to_rates(genes, self.q, tr.rate, self.tune.search.search_rate)
        w_target, sensitivity = self._matrix_arrays(matrices)
        candidate = np.repeat(np.arange(n_c), self.per_candidate)
        geometry, start = np.tile(self.geometry, n_c), np.tile(self.start, n_c)
        search = np.repeat(np.array([d[0] for d in draws], np.int64), self.per_candidate)
        generation = np.repeat(np.array([d[1] for d in draws], np.int64), self.per_candidate)
        params = jax.tree_util.tree_map(lambda x: np.asarray(x)[geometry], self.program.params)
        params = dataclasses.replace(params, w_target=w_target[candidate], sensitivity=sensitivity[candidate])
        seed = TRAINING_SEED_BASE + generation * tr.seeds + np.tile(self.seed, n_c)
        ids = Identities((RANDOM_POSE_BASE + 1 + start).astype(np.int32), np.full(len(candidate), tr.rate, np.float32),
                         seed.astype(np.int32), geometry.astype(np.int32))
        # the training rate's keys, the search folded in: the same noise for every candidate of a draw
        keys = np.asarray(_fold_stream(ids.key_data(self.configs[0].base_seed), jnp.asarray(search, jnp.uint32)))
        drawn = {d: self.poses(*d) for d in set(map(tuple, draws))}
        poses = np.stack([drawn[(int(k), int(g))][v, p] for k, g, v, p in zip(search, generation, geometry, start)]).astype(np.float32)
        trial_rates = rates[candidate]
        if self.compiled is None or self.compiled[0] != len(candidate):
            self._compile((poses, trial_rates, keys, params))
        _, layout, program = self.compiled
        t0 = time.perf_counter()
        put = lambda a: jax.tree_util.tree_map(layout.put, a)
        p, r = put(params), layout.put(trial_rates)
        carry, _ = program.chunk((0, self.steps), program.init(layout.put(poses), r, p), r, layout.put(keys), p)
        state, metrics = layout.gather(carry)
        seconds = time.perf_counter() - t0
        columns = trial_columns(metrics, state.w, params.w_init, params.w_target, params.hidden, self.configs[0].control_dt, tr.duration)
        fitness = trial_mean(log_cost(columns, tr.contact_weight), candidate, n_c)
        return Generation(fitness, columns, candidate, seconds, len(candidate) * self.steps)


def strategy(tune: TuneConfig):
    """The evosax strategy, its parameters and the initial mean (every entry ``search.initial``;
    the rate gene at log10 of the training rate)."""
    import evosax.algorithms

    s = tune.search
    n = tune.n_genes
    es = getattr(evosax.algorithms, STRATEGIES[s.strategy])(population_size=s.population, solution=jnp.zeros(n, jnp.float32))
    params = es.default_params.replace(std_init=jnp.float32(s.sigma))
    mean = np.full(n, s.initial, np.float32)
    if s.search_rate:
        mean[-1] = np.log10(tune.training.rate)
    return es, params, jnp.asarray(mean)


def search_indices(tune: TuneConfig, only: Sequence[int] | None = None) -> tuple[int, ...]:
    """The searches a tune runs: 0 .. searches - 1, or ``only`` (a search alone, for tests)."""
    indices = tuple(range(tune.search.searches)) if only is None else tuple(int(k) for k in only)
    if not indices or any(not 0 <= k < MAX_SEARCHES for k in indices) or len(set(indices)) != len(indices):
        raise ValueError(f"search indices must be distinct, in 0..{MAX_SEARCHES - 1}, got {indices}")
    return indices


def search_key(tune: TuneConfig, k: int) -> jax.Array:
    """Search ``k``'s root key: ``fold_in(fold_in(key(base_seed), SEARCH_STREAM), k)``."""
    return jax.random.fold_in(jax.random.fold_in(jax.random.key(tune.sweep().base_seed), SEARCH_STREAM), k)


class SearchResult(NamedTuple):
    """Finished (or stopped) searches: per search, the history (:data:`HISTORY` -> (G,)
    arrays) and the strategy's final mean; the timing of the generations run in this call."""

    indices: tuple[int, ...]
    histories: list  # per search: dict HISTORY -> (G,) array
    means: np.ndarray  # (K, n_genes) each strategy's mean after the last generation
    states: list  # each strategy's state after the last generation
    seconds: list  # per generation run here: rollout wall seconds
    env_steps_per_s: list
    trace_s: float
    compile_s: float


def run_search(tune: TuneConfig, out: pathlib.Path | None, on_generation: Callable[[dict], None] = lambda row: None,
               stop_after: int | None = None, devices: int | None = None, evaluator: Evaluator | None = None,
               only: Sequence[int] | None = None) -> SearchResult:
    """Run (or resume, from ``out``'s checkpoint of the same config and searches) the
    searches side by side, one checkpoint per generation; ``on_generation`` hears each
    generation's summary (best and mean over the searches, ``seconds``,
    ``env_steps_per_s``); ``stop_after`` stops after that many generations in this call
    (for tests of resuming); ``evaluator``: one built already; ``only``: these search
    indices instead of 0 .. searches - 1."""
    indices = search_indices(tune, only)
    es, params, mean = strategy(tune)
    ask, tell = es.ask, es.tell  # evosax jits each: one program, the same for a search alone or among K
    roots = [search_key(tune, k) for k in indices]
    states = [es.init(jax.random.fold_in(root, 0x7E5E), mean, params) for root in roots]
    histories = [{k: [] for k in HISTORY} for _ in indices]
    ckpt = None if out is None else pathlib.Path(out) / CHECKPOINT
    if ckpt is not None and ckpt.exists():
        saved = np.load(ckpt, allow_pickle=False)
        if str(saved["fingerprint"]) == tune.fingerprint() and tuple(saved["indices"]) == indices:
            leaves, tree = jax.tree_util.tree_flatten(states[0])
            states = [jax.tree_util.tree_unflatten(tree, [jnp.asarray(saved[f"state_{i}"][j]) for i in range(len(leaves))])
                      for j in range(len(indices))]
            histories = [{k: list(saved[f"history_{k}"][j]) for k in HISTORY} for j in range(len(indices))]
            if len(histories[0]["generation"]) > tune.search.generations:
                raise ValueError(f"{ckpt} holds {len(histories[0]['generation'])} generations, more than the {tune.search.generations} "
                                 "asked for; ask for at least as many, or start afresh")
    seconds, rates, run_here = [], [], 0
    while len(histories[0]["generation"]) < tune.search.generations and (stop_after is None or run_here < stop_after):
        g = len(histories[0]["generation"])
        evaluator = evaluator or Evaluator(tune, devices)
        asked = []
        for j, root in enumerate(roots):
            k_ask, k_tell = jax.random.split(jax.random.fold_in(root, g + 1))
            population, states[j] = ask(k_ask, states[j], params)
            asked.append((population, k_tell))
        genes = np.concatenate([np.asarray(p) for p, _ in asked])
        result = evaluator.evaluate(genes, [(k, g) for k in indices for _ in range(tune.search.population)])
        fitness = result.fitness.reshape(len(indices), -1)
        for j, ((population, k_tell), f) in enumerate(zip(asked, fitness)):
            states[j], _ = tell(k_tell, population, jnp.asarray(f, jnp.float32), states[j], params)
            h = histories[j]
            row = {"search": indices[j], "generation": g, "best": float(f.min()), "mean": float(f.mean()), "median": float(np.median(f)),
                   "worst": float(f.max()), "step_size": float(np.asarray(states[j].std).mean()), "best_so_far": float(min([f.min()] + h["best"]))}
            for k in HISTORY:
                h[k].append(row[k])
        run_here += 1
        seconds.append(result.seconds)
        rates.append(result.env_steps / result.seconds)
        if ckpt is not None:
            _save(ckpt, tune, indices, states, histories)
        on_generation({"generation": g, "best": float(fitness.min()), "mean": float(fitness.mean()),
                       "median_best": float(np.median(fitness.min(axis=1))), "seconds": result.seconds, "env_steps_per_s": rates[-1]})
    hists = [{k: np.asarray(v, np.int64 if k in ("search", "generation") else np.float64) for k, v in h.items()} for h in histories]
    trace_s, compile_s = (evaluator.trace_s, evaluator.compile_s) if evaluator is not None and evaluator.compiled else (0.0, 0.0)
    return SearchResult(indices, hists, np.stack([np.asarray(s.mean) for s in states]), states, seconds, rates, trace_s, compile_s)


def _save(path: pathlib.Path, tune: TuneConfig, indices, states, histories) -> None:
    """The checkpoint, written to a temporary file and renamed: a crash leaves the previous one."""
    per = [jax.tree_util.tree_leaves(s) for s in states]
    arrays = {f"state_{i}": np.stack([np.asarray(leaves[i]) for leaves in per]) for i in range(len(per[0]))}
    arrays.update({f"history_{k}": np.asarray([h[k] for h in histories]) for k in HISTORY})
    tmp = path.with_suffix(".tmp.npz")
    np.savez(tmp, fingerprint=np.asarray(tune.fingerprint()), indices=np.asarray(indices, np.int64), **arrays)
    tmp.replace(path)


def learned_matrices(tune: TuneConfig, means: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The searches' results: each strategy's final mean as a (q, 5) matrix in [0, 1] (the
    mean, not the best candidate: with new noise every generation the best one is partly
    luck), (K, q, 5), and their rates (K,)."""
    q = tune.sweep().stimulus.n_inputs
    means = np.atleast_2d(means)
    return genes_to_matrices(means, q), genes_to_rates(means, q, tune.training.rate, tune.search.search_rate).astype(np.float64)
