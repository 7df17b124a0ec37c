"""The one program factory: a batch of trials as ONE rollout,
``jit(shard_map(vmap(scan(step + accumulate))))``, for every caller: the sweep's waves (a
trace sample every ``record_every`` steps), the tune's population (no records), the replay's
block (a record every step) and one trial alone (:func:`rollout_trial`).

:func:`program_functions` gives a batch's ``init`` and ``chunk`` functions;
:class:`CompiledProgram` traces (or reads the stored trace of) and compiles them once per
shape (:func:`aspjax.compile_cache.compile_traced`), with the seconds spent apart. The trial
axis is sharded over a 1-D device mesh, each device's share, a whole number of fixed-size
blocks, runs as one batch (:func:`blockwise`). A trial's arithmetic does not depend on how
many trials share its batch (portable math: no FMA; fixed-order sums, :mod:`aspjax.numerics`),
so results do not depend on the number of devices or processes, the chunking or resumes
(tests/test_distributed.py).
"""

from __future__ import annotations

import time
from typing import Any, Callable

import jax
import jax.numpy as jnp
import numpy as np

from aspjax import compile_cache, numerics
from aspjax.metrics import Metrics, degree_of_association
from aspjax.stimulus import Stimulus
from aspjax.trial import StepRecord, Trial, TrialParams, blank_record, make_trial, measured_step

#: ``sample(params, record, metrics, stimulus) -> pytree``: what a chunk keeps of a recorded step.
Sample = Callable[[TrialParams, StepRecord, Metrics, Stimulus], Any]


def trace_sample(params: TrialParams, record: StepRecord, metrics: Metrics, stimulus: Stimulus) -> dict[str, jax.Array]:
    """What a sweep keeps of every ``record_every``-th step (``Results.traces``), by name;
    the ``stimulus`` adds its own (the distractors': ``Sonar.trace_sample``)."""
    return {**stimulus.trace_sample(record.conditioned, record.weights),
            "xy": record.pose[:2],  # axle position
            "collisions": metrics.collisions,  # so far
            "association": degree_of_association(record.weights, params.w_init, params.w_target),
            "speed_sum": record.speeds[0] + record.speeds[1],  # left + right commanded (rad/s)
            "turn": record.speeds[0] - record.speeds[1],  # left - right commanded (rad/s)
            "conditioned": record.conditioned.mean(),  # the bell, or mean sonar / 1024
            "touching": jnp.any(record.touch > 0)}


def whole_record(params: TrialParams, record: StepRecord, metrics: Metrics, stimulus: Stimulus) -> StepRecord:
    """A :data:`Sample` that keeps the step's whole :class:`StepRecord` (:func:`rollout_trial`)."""
    return record


def blockwise(fn: Callable, block: int, sharding: jax.sharding.NamedSharding) -> Callable:
    """``fn`` (a batched function of ``block`` trials) over a trial axis sharded on ``sharding``'s
    mesh: each device runs its share, a whole number of blocks, as ``vmap`` over its blocks,
    so that each of XLA's kernels works on the device's whole share at once.

    The block is the unit of the layout (padding, waves); the batch a kernel sees is the
    device's share, so it changes with the device count. A trial's rounding does not: the
    rollouts compile without FMA (:data:`aspjax.processor.PORTABLE_ISA`) and sum the small
    axes in a fixed order (:mod:`aspjax.numerics`), so every element is the same sequence
    of IEEE operations in a vector lane or in a loop's remainder. Checked on every test run
    (tests/test_distributed.py: batches of 15 and 10), for the paper batch over 12 s (its
    slow test: 450 and 225) and by ``aspjax-regenerate --check`` for every committed folder.
    Each device's share must be a multiple of ``block``; every argument and result has the
    trial axis first.
    """
    spec = jax.sharding.PartitionSpec(sharding.spec[0])

    def local(*args):
        n = jax.tree_util.tree_leaves(args)[0].shape[0]
        split = lambda x: x.reshape((n // block, block) + x.shape[1:])
        out = jax.vmap(fn)(*jax.tree_util.tree_map(split, args))
        return jax.tree_util.tree_map(lambda x: x.reshape((n,) + x.shape[2:]), out)

    # check_vma off: MJX's solver has lax.cond branches the varying-axis check rejects
    return jax.shard_map(local, mesh=sharding.mesh, in_specs=spec, out_specs=spec, check_vma=False)


def shared_params(params: TrialParams) -> TrialParams | None:
    """The one :class:`TrialParams` of a program whose variants' stacked params (host
    arrays, variant axis first) are all equal, else None (:func:`make_chunk_fn`)."""
    leaves = jax.tree_util.tree_leaves(params)
    if not all(np.array_equal(x, np.broadcast_to(x[:1], x.shape)) for x in leaves):
        return None
    return jax.tree_util.tree_map(lambda x: x[0], params)


def make_chunk_fn(trial: Trial, record_every: int, block: int, sharding, shared: TrialParams | None = None,
                  sample: Sample = trace_sample) -> Callable:
    """``chunk(carry, rates, raw_keys, params, records, tail) -> (carry, samples)``: every
    trial runs ``records * record_every + tail`` steps with its own :class:`TrialParams`,
    keeping ``sample`` of every ``record_every``-th step (``samples``: (trials, records, ...));
    ``carry`` is (TrialState, Metrics) per trial.

    ``shared``: the one :class:`TrialParams` every trial of the program has (one world, one
    network: :func:`shared_params`). The step then reads it as constants of the program
    instead of per-trial data, and XLA folds what depends on it alone (docs/speed.md). The
    bits are those of the params as data: the rollouts compile without FMA
    (:data:`aspjax.processor.PORTABLE_ISA`), so that folding ``1 * x`` to ``x`` does not move
    a rounding (tests/test_replay.py, tests/test_study.py). ``params`` is still passed, and
    read only by the samples.

    The chunk's random numbers are drawn ahead, every step's at once per block
    (``Trial.draw`` vmapped over the chunk's steps), and fed to the steps: the same bits as
    each step drawing its own, without four small threefry loops a step (docs/speed.md).

    The chunk is ONE scan over its steps, with the block's step in it once: a step that ends
    a record writes its sample under ``lax.cond``. Two loops (the unrecorded steps, then the
    record's own) held two copies of the step, which XLA compiled each on its own (one
    compiles in 0.73-0.78x the time, to the same bits: docs/speed.md). The loop runs over
    the block's vmapped step (scan of vmap), not over one trial's step under vmap: the same
    program after batching, but vmap of a scan batches the scan's body again, and tracing
    the chunk took ~2 s longer."""
    def chunk(carry, rates, raw_keys, params, records: int, tail: int):
        def run_block(c, r, k, p):
            keys = jax.vmap(jax.random.wrap_key_data)(k)
            if shared is None:
                step_block = jax.vmap(lambda c, r, k, p, d: measured_step(trial, c, r, k, p, d))
                draw_block = jax.vmap(lambda k, s, p: jax.vmap(lambda s: trial.draw(k, s, p))(s))
            else:
                step_block = lambda c, r, k, _, d: jax.vmap(lambda c, r, k, d: measured_step(trial, c, r, k, shared, d))(c, r, k, d)
                draw_block = lambda k, s, _: jax.vmap(lambda k, s: jax.vmap(lambda s: trial.draw(k, s, shared))(s))(k, s)
            # the chunk's random numbers in one batch (block, steps, ...), then time-major: the
            # same bits as each step drawing its own, without a step's four small threefry loops
            n_steps = records * record_every + tail
            steps = c[0].step[:, None] + jnp.arange(n_steps, dtype=c[0].step.dtype)
            draws = jax.tree_util.tree_map(lambda x: jnp.moveaxis(x, 1, 0), draw_block(keys, steps, p))
            sample_of = lambda c, last: jax.vmap(lambda p, r, m: sample(p, r, m, trial.stimulus))(p, last, c[1])
            # the samples' shapes from a blank record: tracing the step for them costs ~1 s of MJX tracing
            shapes = jax.eval_shape(lambda c: sample_of(c, jax.vmap(blank_record)(c[0])), c)
            samples = jax.tree_util.tree_map(lambda s: jnp.zeros((records,) + s.shape, s.dtype), shapes)

            def body(state, xs):
                # ONE copy of the step: a record's sample is written under lax.cond where a step
                # ends one (XLA compiles each copy of the step on its own, docs/speed.md)
                (c, samples), (i, d) = state, xs
                c, last = step_block(c, r, keys, p, d)
                if records:
                    write = lambda t: jax.tree_util.tree_map(lambda t, x: jax.lax.dynamic_update_index_in_dim(t, x, i // record_every, 0),
                                                             t, sample_of(c, last))
                    ends_record = (i % record_every == record_every - 1) & (i < records * record_every)
                    samples = jax.lax.cond(ends_record, write, lambda t: t, samples)
                return (c, samples), None

            (c, samples), _ = jax.lax.scan(body, (c, samples), (jnp.arange(n_steps), draws))
            return c, jax.tree_util.tree_map(lambda x: jnp.moveaxis(x, 0, 1), samples)  # (block, records, ...)

        return blockwise(run_block, block, sharding)(carry, rates, raw_keys, params)

    return chunk


def program_functions(trial: Trial, block: int, sharding, *, record_every: int = 1, params: TrialParams | None = None,
                      sample: Sample = trace_sample) -> tuple[Callable, Callable]:
    """A batch's ``init(poses, rates, params) -> carry`` and ``chunk`` (:func:`make_chunk_fn`)
    functions, as plain Python functions, for blocks of ``block`` trials on ``sharding``'s
    mesh. ``params``: the program's stacked :class:`TrialParams` (host arrays, variant axis
    first), read as constants where they are all equal (:func:`shared_params`); None: always
    as per-trial data."""
    init = blockwise(jax.vmap(lambda pose, rate, p: (trial.init(pose, rate, p), trial.init_metrics(pose))), block, sharding)
    shared = None if params is None else shared_params(params)
    return init, make_chunk_fn(trial, record_every, block, sharding, shared, sample)


def single_device() -> jax.sharding.NamedSharding:
    """A trial axis on one device of this process: a batch that runs where the caller is."""
    mesh = jax.sharding.Mesh(np.array(jax.local_devices()[:1]), ("trials",))
    return jax.sharding.NamedSharding(mesh, jax.sharding.PartitionSpec("trials"))


class CompiledProgram:
    """:func:`program_functions` traced (or read from its stored trace) and compiled once per
    argument shape (:func:`aspjax.compile_cache.compile_traced`), every result sharded on
    the trial axis, so chunk i's output is exactly the input chunk i + 1 was compiled for.

    ``description``: what the program's trace depends on besides its arguments' shapes and
    the code (``Trial.description`` and more); None: traced and compiled every time, never
    stored. ``name``: the stored traces' prefix. ``trace_s`` and ``compile_s`` add up the
    seconds spent tracing and compiling. ``before_compile()``: called before each chunk
    program traced anew (not read from a stored trace) is compiled: XLA compiles for
    seconds without Python's lock, on one core, and a caller's own work can run meanwhile."""

    def __init__(self, trial: Trial, block: int, sharding, description: dict | None, *, name: str = "", record_every: int = 1,
                 params: TrialParams | None = None, sample: Sample = trace_sample, before_compile: Callable[[], None] | None = None):
        self.sharding, self.description, self.name, self.before_compile = sharding, description, name, before_compile
        self.init_fn, self.chunk_fn = program_functions(trial, block, sharding, record_every=record_every, params=params, sample=sample)
        self.inits, self.chunks = {}, {}
        self.trace_s = self.compile_s = 0.0

    def _compile(self, fn, args, static, what: str, options: dict, before_compile=None):
        if self.description is None:
            t0 = time.perf_counter()
            lowered = jax.jit(fn, static_argnames=tuple(static), out_shardings=self.sharding, compiler_options=options).lower(*args, **static)
            if before_compile is not None:
                before_compile()
            call = lowered.compile()
            self.compile_s += time.perf_counter() - t0
            return lambda *a: call(*a)
        call, t_trace, t_compile = compile_cache.compile_traced(fn, args, static, name=f"{self.name}{what}", description=self.description,
                                                                out_shardings=self.sharding, compiler_options=options,
                                                                before_compile=before_compile)
        self.trace_s, self.compile_s = self.trace_s + t_trace, self.compile_s + t_compile
        return call

    def init(self, poses, rates, params):
        """Every trial's first (TrialState, Metrics)."""
        key = jax.tree_util.tree_structure((poses, rates, params)), tuple(np.shape(x) for x in jax.tree_util.tree_leaves((poses, rates, params)))
        if key not in self.inits:
            self.inits[key] = self._compile(self.init_fn, (poses, rates, params), {}, "init", numerics.COMPILER_OPTIONS)
        return self.inits[key](poses, rates, params)

    def prepare(self, shapes, carry, rates, keys, params) -> None:
        """Compile the chunks of ``shapes`` ((records, tail) pairs) ahead, for these arguments' shapes."""
        for shape in shapes:
            self._chunk(shape, (carry, rates, keys, params))

    def _chunk(self, shape: tuple[int, int], args):
        key = shape, tuple(np.shape(x) for x in jax.tree_util.tree_leaves(args))
        if key not in self.chunks:
            self.chunks[key] = self._compile(self.chunk_fn, args, {"records": shape[0], "tail": shape[1]}, "chunk",
                                             numerics.rollout_options(self.sharding), self.before_compile)
        return self.chunks[key]

    def chunk(self, shape: tuple[int, int], carry, rates, keys, params):
        """``records * record_every + tail`` more steps of every trial (``shape`` = (records, tail)):
        ``(carry, samples)``."""
        return self._chunk(shape, (carry, rates, keys, params))(carry, rates, keys, params)


def rollout_trial(trial: Trial, pose, rate: float, key: jax.Array, steps: int):
    """One trial of ``trial`` (its own :class:`TrialParams`) with its full per-step record:
    ``(final TrialState, final Metrics, StepRecord of (steps, ...))``, through the same
    program factory as a sweep's trials (a batch of one on one device)."""
    sharding = single_device()
    stacked = jax.tree_util.tree_map(lambda x: np.asarray(x)[None], trial.params)
    description = None if trial.description is None else {**trial.description, "steps": steps}
    program = CompiledProgram(trial, 1, sharding, description, name="rollout-", params=stacked, sample=whole_record)
    put = lambda x: jax.device_put(x, sharding)
    poses, rates, keys = put(np.asarray(pose, np.float32)[None]), put(np.asarray([rate], np.float32)), put(jax.random.key_data(key)[None])
    params = jax.tree_util.tree_map(put, stacked)
    carry, records = program.chunk((steps, 0), program.init(poses, rates, params), rates, keys, params)
    state, metrics = jax.tree_util.tree_map(lambda x: x[0], carry)
    return state, metrics, jax.tree_util.tree_map(lambda x: x[0], records)


def run_single(env, net, sensitivity, pose, rate: float, key: jax.Array, steps: int, clamp: bool = True, **trial_options):
    """:func:`rollout_trial` of the trial that ``make_trial(env, net, sensitivity, clamp,
    **trial_options)`` (:func:`aspjax.trial.make_trial`) binds."""
    return rollout_trial(make_trial(env, net, sensitivity, clamp, **trial_options), pose, rate, key, steps)
