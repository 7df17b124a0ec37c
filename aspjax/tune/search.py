"""The search: an evolution strategy of evosax over the sensitivity matrix S (Eq. 5), each
generation's whole population scored in ONE batched rollout of the one program factory
(:mod:`aspjax.rollout`): candidates x training geometries x starts x seeds, the
candidate's S and w'' (and, with ``search_rate``, its association rate) per-trial data.

Fitness, fixed before any run (docs/tune.md): a candidate's collisions plus
``contact_weight`` x its seconds in contact, summed over its training trials, per metre
its robot drove in them (lower is better). Per metre, so that a matrix cannot score by
stopping the robot (the oracle rule does, docs/rules.md).

Deterministic from the experiment's ``base_seed``: generation g's ask and tell keys are
the two halves of ``fold_in(key(base_seed), g + 1)``; its training trials' keys come from their identities
(start, rate, seed ``TRAINING_SEED_BASE + g * seeds + s``), the same for every candidate.
A checkpoint after every generation holds the strategy's state and the history; a resumed
search is bitwise the one that never stopped.
"""

from __future__ import annotations

import dataclasses
import pathlib
import time
from typing import Callable, NamedTuple

import jax
import jax.numpy as jnp
import numpy as np

from aspjax.metrics import trial_columns
from aspjax.tune.fitness import per_metre_fitness
from aspjax.rollout import CompiledProgram
from aspjax.sweep.config import SweepConfig, default_block
from aspjax.sweep.identity import Identities
from aspjax.sweep.processes import TrialLayout, trial_sharding
from aspjax.sweep.program import Program, build_program, program_description
from aspjax.train.network import N_TOUCH
from aspjax.trial import trial_params
from aspjax.tune.config import STRATEGIES, TRAINING_SEED_BASE, TuneConfig

CHECKPOINT = "checkpoint.npz"
#: fitness.csv's columns, per generation.
HISTORY = ("generation", "best", "mean", "median", "worst", "step_size", "best_so_far")


def genes_to_matrices(genes: np.ndarray, q: int) -> np.ndarray:
    """(C, q * 5 [+ 1]) genes -> (C, q, 5) sensitivity matrices: each entry its gene clipped to [0, 1]."""
    return np.clip(np.asarray(genes, np.float32)[:, : q * N_TOUCH], 0.0, 1.0).reshape(-1, q, N_TOUCH)


def genes_to_rates(genes: np.ndarray, q: int, rate: float, search_rate: bool) -> np.ndarray:
    """(C,) association rates: 10 ** (the last gene clipped to [-3, 0]) with ``search_rate``, else ``rate``."""
    if not search_rate:
        return np.full(len(genes), rate, np.float32)
    return (10.0 ** np.clip(np.asarray(genes, np.float64)[:, q * N_TOUCH], -3.0, 0.0)).astype(np.float32)


def fitness_of(columns: dict, candidate: np.ndarray, n_candidates: int, contact_weight: float) -> np.ndarray:
    """(C,) each candidate's (collisions + contact_weight * contact s) per metre driven, over
    its trials (:mod:`aspjax.tune.fitness`, which the rules' calibration uses too)."""
    return per_metre_fitness(columns, candidate, n_candidates, contact_weight)


class Generation(NamedTuple):
    fitness: np.ndarray  # (C,)
    columns: dict  # trials.csv columns of every training trial, candidate-major
    seconds: float  # wall time of the rollout
    env_steps: int


class Evaluator:
    """Scores populations of sensitivity matrices on the training trials of ``tune``: one
    compiled program (traced and compiled once, kept in the compile cache), candidates x
    geometries x starts x seeds per call."""

    def __init__(self, tune: TuneConfig, devices: int | None = None):
        self.tune = tune
        tr = tune.training
        self.configs: list[SweepConfig] = [tune.sweep(**g.world(), name=g.label(tune.sweep()), duration=tr.duration, seeds=tr.seeds,
                                                      rates=(tr.rate,)) for g in tr.geometries]
        self.program: Program = build_program(self.configs)
        first = self.configs[0]
        self.q = first.stimulus.n_inputs
        self.steps = first.total_steps
        poses = len(first.pose_numbers)
        self.per_candidate = len(self.configs) * poses * tr.seeds
        grid = [(v, p, s) for v in range(len(self.configs)) for p in range(poses) for s in range(tr.seeds)]
        self.geometry, self.pose_index, self.seed = (np.array(x, np.int64) for x in zip(*grid))
        self.pose_number = np.asarray(first.pose_numbers, np.int64)[self.pose_index]
        self.sharding = trial_sharding(devices)
        self.compiled = None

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
        self.compiled = (layout, program)
        self.trace_s, self.compile_s = program.trace_s, program.compile_s
    def evaluate(self, genes: np.ndarray, generation: int) -> Generation:
        """Score every candidate of ``genes`` (C, n_genes) on generation ``generation``'s training trials."""
        tr, n_c = self.tune.training, len(genes)
        matrices = genes_to_matrices(genes, self.q)
        rates = genes_to_rates(genes, self.q, tr.rate, self.tune.search.search_rate)
        w_target, sensitivity = self._matrix_arrays(matrices)
        candidate = np.repeat(np.arange(n_c), self.per_candidate)
        geometry = np.tile(self.geometry, n_c)
        params = jax.tree_util.tree_map(lambda x: np.asarray(x)[geometry], self.program.params)
        params = dataclasses.replace(params, w_target=w_target[candidate], sensitivity=sensitivity[candidate])
        seed = TRAINING_SEED_BASE + generation * tr.seeds + np.tile(self.seed, n_c)
        ids = Identities(np.tile(self.pose_number, n_c).astype(np.int32), np.full(len(candidate), tr.rate, np.float32), seed.astype(np.int32),
                         geometry.astype(np.int32))
        keys = ids.key_data(self.configs[0].base_seed)  # the training rate's: the same noise for every candidate's trial
        poses = self.program.start_poses[geometry, np.tile(self.pose_index, n_c)]
        trial_rates = rates[candidate]
        if self.compiled is None:
            self._compile((poses, trial_rates, keys, params))
        layout, program = self.compiled
        t0 = time.perf_counter()
        put = lambda a: jax.tree_util.tree_map(layout.put, a)
        p, r = put(params), layout.put(trial_rates)
        carry, _ = program.chunk((0, self.steps), program.init(layout.put(poses), r, p), r, layout.put(keys), p)
        state, metrics = layout.gather(carry)
        seconds = time.perf_counter() - t0
        columns = trial_columns(metrics, state.w, params.w_init, params.w_target, params.hidden, self.configs[0].control_dt, tr.duration)
        fitness = fitness_of(columns, candidate, n_c, tr.contact_weight)
        return Generation(fitness, columns, seconds, len(candidate) * self.steps)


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


class SearchResult(NamedTuple):
    """A finished (or stopped) search: the history (:data:`HISTORY` -> (G,) arrays), the
    strategy's final mean, and the timing of the generations run in this call."""

    history: dict
    mean: np.ndarray  # (n_genes,) the strategy's mean after the last generation
    seconds: list  # per generation run here: rollout wall seconds
    env_steps_per_s: list
    trace_s: float
    compile_s: float


def run_search(tune: TuneConfig, out: pathlib.Path | None, on_generation: Callable[[dict], None] = lambda row: None,
               stop_after: int | None = None, devices: int | None = None, evaluator: Evaluator | None = None) -> SearchResult:
    """Run (or resume, from ``out``'s checkpoint of the same config) the search, one
    checkpoint per generation; ``on_generation`` hears each generation's row (with its
    ``seconds`` and ``env_steps_per_s``); ``stop_after`` stops after that many generations
    in this call (for tests of resuming); ``evaluator``: one built already (built when
    first needed otherwise)."""
    es, params, mean = strategy(tune)
    root = jax.random.key(tune.sweep().base_seed)
    state = es.init(jax.random.fold_in(root, 0x7E5E), mean, params)
    history = {k: [] for k in HISTORY}
    ckpt = None if out is None else pathlib.Path(out) / CHECKPOINT
    if ckpt is not None and ckpt.exists():
        saved = np.load(ckpt, allow_pickle=False)
        if str(saved["fingerprint"]) == tune.fingerprint():
            leaves, tree = jax.tree_util.tree_flatten(state)
            state = jax.tree_util.tree_unflatten(tree, [jnp.asarray(saved[f"state_{i}"]) for i in range(len(leaves))])
            history = {k: list(saved[f"history_{k}"]) for k in HISTORY}
            if len(history["generation"]) > tune.search.generations:
                raise ValueError(f"{ckpt} holds {len(history['generation'])} generations, more than the {tune.search.generations} asked for; "
                                 "ask for at least as many, or start afresh")
    seconds, rates, run_here = [], [], 0
    while len(history["generation"]) < tune.search.generations and (stop_after is None or run_here < stop_after):
        g = len(history["generation"])
        evaluator = evaluator or Evaluator(tune, devices)
        key = jax.random.fold_in(root, g + 1)
        k_ask, k_tell = jax.random.split(key)
        population, state = es.ask(k_ask, state, params)
        genes = np.asarray(population)
        result = evaluator.evaluate(genes, g)
        state, _ = es.tell(k_tell, population, jnp.asarray(result.fitness, jnp.float32), state, params)
        f = result.fitness
        row = {"generation": g, "best": float(f.min()), "mean": float(f.mean()), "median": float(np.median(f)), "worst": float(f.max()),
               "step_size": float(np.asarray(state.std).mean()), "best_so_far": float(min([f.min()] + history["best"]))}
        for k in HISTORY:
            history[k].append(row[k])
        run_here += 1
        seconds.append(result.seconds)
        rates.append(result.env_steps / result.seconds)
        if ckpt is not None:
            _save(ckpt, tune, state, history)
        on_generation({**row, "seconds": result.seconds, "env_steps_per_s": rates[-1]})
    hist = {k: np.asarray(v, np.int64 if k == "generation" else np.float64) for k, v in history.items()}
    trace_s, compile_s = (evaluator.trace_s, evaluator.compile_s) if evaluator is not None and evaluator.compiled else (0.0, 0.0)
    return SearchResult(hist, np.asarray(state.mean), seconds, rates, trace_s, compile_s)


def _save(path: pathlib.Path, tune: TuneConfig, state, history: dict) -> None:
    """The checkpoint, written to a temporary file and renamed: a crash leaves the previous one."""
    leaves = jax.tree_util.tree_leaves(state)
    arrays = {f"state_{i}": np.asarray(x) for i, x in enumerate(leaves)}
    arrays.update({f"history_{k}": np.asarray(v) for k, v in history.items()})
    tmp = path.with_suffix(".tmp.npz")
    np.savez(tmp, fingerprint=np.asarray(tune.fingerprint()), **arrays)
    tmp.replace(path)


def learned_matrix(tune: TuneConfig, mean: np.ndarray) -> tuple[np.ndarray, float]:
    """The search's result: the strategy's final mean as a (q, 5) matrix in [0, 1] (the mean,
    not the best candidate: with new noise every generation the best one is partly luck),
    and its rate."""
    q = tune.sweep().stimulus.n_inputs
    return genes_to_matrices(mean[None], q)[0], float(genes_to_rates(mean[None], q, tune.training.rate, tune.search.search_rate)[0])
