"""The blocked chunk program: every trial of a program as ONE batched rollout,
``jit(shard_map(vmap(scan(step + accumulate))))``.

The trial axis is sharded over the devices (:mod:`aspjax.sweep.processes`), each device's
share, a whole number of fixed-size blocks, runs as one batch (:func:`blockwise`), and a
trial's time is cut into chunks (:func:`chunk_plan`) between which the driver checkpoints.
A trial's arithmetic does not depend on how many trials share its batch (portable math:
no FMA; fixed-order sums, :mod:`aspjax.numerics`), so results do not depend on the number
of devices or processes, the chunking or resumes (tests/test_distributed.py).
"""

from __future__ import annotations

from typing import Callable

import jax
import jax.numpy as jnp
import numpy as np

from aspjax.metrics import Metrics, degree_of_association
from aspjax.plasticity.rules import rule_code
from aspjax.sweep.config import SweepConfig, structure
from aspjax.stimulus import Stimulus
from aspjax.trial import StepRecord, Trial, TrialParams, measured_step


def chunk_plan(config: SweepConfig) -> list[tuple[int, int]]:
    """Chunks as (records, tail steps): each chunk runs records * record_every + tail steps.

    Prefers a chunk length that divides the trial evenly (one compile); otherwise the last
    chunk is shorter (a second compile).
    """
    total, every = config.total_steps, config.record_every
    target = max(every, int(round(config.chunk_seconds / config.control_dt / every)) * every)
    candidates = [c for c in range(every, total + 1, every) if total % c == 0 and 0.5 * target <= c <= 1.5 * target]
    chunk = min(candidates, key=lambda c: abs(c - target)) if candidates else min(target, total)
    plan, done = [], 0
    while done < total:
        n = min(chunk, total - done)
        plan.append((n // every, n % every))
        done += n
    return plan


def trace_records(config: SweepConfig) -> int:
    """Trace records of one trial: one per ``record_every`` control steps (:func:`chunk_plan`)."""
    return sum(records for records, _ in chunk_plan(config))


def trace_sample(params: TrialParams, record: StepRecord, metrics: Metrics, stimulus: Stimulus) -> dict[str, jax.Array]:
    """What a sweep keeps of every ``record_every``-th step (``Results.traces``), by name;
    the ``stimulus`` adds its own (the distractors': ``Sonar.trace_sample``)."""
    return {**stimulus.trace_sample(record.conditioned, record.weights),
        "xy": record.pose[:2],  # axle position
        "collisions": metrics.collisions,  # so far
        "association": degree_of_association(record.weights, params.w_init, params.w_target),
        "speed_sum": record.speeds[0] + record.speeds[1],  # left + right commanded (rad/s)
        "conditioned": record.conditioned.mean(),  # the bell, or mean sonar / 1024
        "touching": jnp.any(record.touch > 0),
    }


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
    slow test: 450 and 225) and for every committed sweep (docs/metrics.md). Until 2026-12-22 the
    devices ran their blocks one at a time (``lax.map``), when the rounding did depend on
    the batch; that cost launching every kernel once per block (docs/metrics.md, Speed).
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


def make_chunk_fn(trial: Trial, record_every: int, block: int, sharding, shared_params: TrialParams | None = None) -> Callable:
    """``chunk(carry, rates, raw_keys, params, records, tail) -> (carry, traces)``: every
    trial runs ``records * record_every + tail`` steps with its own :class:`TrialParams`;
    ``carry`` is (TrialState, Metrics) per trial.

    ``shared_params``: the one :class:`TrialParams` every trial of the program has (one
    world, one network: :func:`shared_params`). The step then reads it as constants of the
    program instead of per-trial data, and XLA folds what depends on it alone
    (docs/metrics.md, Speed). The bits are those of the params as data: the rollouts
    compile without FMA (:data:`aspjax.processor.PORTABLE_ISA`), so that folding ``1 * x``
    to ``x`` does not move a rounding (tests/test_replay.py, tests/test_study.py). ``params`` is still passed,
    and read only by the trace samples.

    The chunk's random numbers are drawn ahead, every step's at once per block
    (``Trial.draw`` vmapped over the chunk's steps), and fed to the steps: the same bits as
    each step drawing its own, without four small threefry loops a step (docs/metrics.md,
    Speed).

    The time loops run over the block's vmapped step (scan of vmap), not over one trial's
    step under vmap: the same program after batching, but vmap of a scan batches the
    scan's body again at every nesting level, and tracing the chunk took ~2 s longer
    (docs/metrics.md, Speed)."""
    def chunk(carry, rates, raw_keys, params, records: int, tail: int):
        def run_block(c, r, k, p):
            keys = jax.vmap(jax.random.wrap_key_data)(k)
            if shared_params is None:
                step_block = jax.vmap(lambda c, r, k, p, d: measured_step(trial, c, r, k, p, d))
                draw_block = jax.vmap(lambda k, s, p: jax.vmap(lambda s: trial.draw(k, s, p))(s))
            else:
                step_block = lambda c, r, k, _, d: jax.vmap(lambda c, r, k, d: measured_step(trial, c, r, k, shared_params, d))(c, r, k, d)
                draw_block = lambda k, s, _: jax.vmap(lambda k, s: jax.vmap(lambda s: trial.draw(k, s, shared_params))(s))(k, s)
            # the chunk's random numbers in one batch (block, steps, ...), then time-major: the
            # same bits as each step drawing its own, without a step's four small threefry loops
            steps = c[0].step[:, None] + jnp.arange(records * record_every + tail, dtype=c[0].step.dtype)
            draws = jax.tree_util.tree_map(lambda x: jnp.moveaxis(x, 1, 0), draw_block(keys, steps, p))
            recorded = jax.tree_util.tree_map(lambda x: x[:records * record_every].reshape(records, record_every, *x.shape[1:]), draws)
            advance = lambda c, d: (step_block(c, r, keys, p, d)[0], None)

            def sample(c, d):
                # only the last step's record is kept: the others are never stacked (a scan's
                # stacked outputs are not pruned; for long record_every they cost GiBs)
                if record_every > 1:
                    c = jax.lax.scan(advance, c, jax.tree_util.tree_map(lambda x: x[:-1], d))[0]
                c, last = step_block(c, r, keys, p, jax.tree_util.tree_map(lambda x: x[-1], d))
                return c, jax.vmap(lambda p, r, m: trace_sample(p, r, m, trial.stimulus))(p, last, c[1])

            c, traces = jax.lax.scan(sample, c, recorded, length=records)
            if tail:
                c = jax.lax.scan(advance, c, jax.tree_util.tree_map(lambda x: x[records * record_every:], draws))[0]
            return c, jax.tree_util.tree_map(lambda x: jnp.moveaxis(x, 0, 1), traces)  # (block, records, ...)

        return blockwise(run_block, block, sharding)(carry, rates, raw_keys, params)

    return chunk


#: Trials simulated together before their results are written out and the next wave
#: starts: memory is bounded by the wave, not the sweep (docs/metrics.md). About the
#: paper sweep's 450, so that a sweep of any size peaks where the paper's does.
WAVE_TRIALS = 512


def wave_blocks(n_trials: int, block: int, wave_trials: int = WAVE_TRIALS) -> int:
    """Blocks per wave: the largest divisor of the sweep's block count that holds at most
    ``wave_trials`` trials (at least one block). A divisor, so every wave has the same
    padded shape and one compiled chunk serves them all; the waves are consecutive runs
    of blocks, the same whatever the device layout."""
    n_blocks = -(-n_trials // block)
    return max(b for b in range(1, n_blocks + 1) if n_blocks % b == 0 and (b == 1 or b * block <= wave_trials))


def wave_count(n_trials: int, block: int, wave_trials: int = WAVE_TRIALS) -> int:
    """How many waves of :func:`wave_blocks` blocks the sweep runs in."""
    return -(-n_trials // (wave_blocks(n_trials, block, wave_trials) * block))


def program_description(program, configs: list[SweepConfig]) -> dict:
    """What a program's trace depends on besides its arguments' shapes and the code
    (:func:`aspjax.compile_cache.trace_key`): every variant's structure (all of its config but
    the per-trial data) and the digest of the arrays the trial closes over (its first
    variant's MJX model and trial params: ``Trial.description``) and the code of a rule of one's own
    (:func:`aspjax.plasticity.rules.rule_code`), so that a stored trace is never used for
    a program that would trace differently; and whether its variants share one
    :class:`TrialParams`, which its chunk then holds as constants (:func:`shared_params`:
    the digest is of the first variant's)."""
    return {"structures": [structure(c) for c in configs], "constants": program.trial.description["constants"], "record_every": configs[0].record_every,
            "block": configs[0].trials_per_block, "rule_code": rule_code(configs[0].rule.kind),
            "shared_params": shared_params(program.params) is not None}


def shared_params(params: TrialParams) -> TrialParams | None:
    """The one :class:`TrialParams` of a program whose variants' stacked params (host
    arrays, variant axis first) are all equal, else None (:func:`make_chunk_fn`)."""
    leaves = jax.tree_util.tree_leaves(params)
    if not all(np.array_equal(x, np.broadcast_to(x[:1], x.shape)) for x in leaves):
        return None
    return jax.tree_util.tree_map(lambda x: x[0], params)


def program_functions(trial: Trial, config: SweepConfig, sharding, params: TrialParams | None = None) -> tuple[Callable, Callable]:
    """The ``init(poses, rates, params) -> carry`` and chunk (:func:`make_chunk_fn`) functions of a
    run, as plain Python functions: :func:`aspjax.compile_cache.compile_traced` traces (or
    reads the stored trace of) and compiles them, with every result leaf (zero-size ones
    too) sharded on the trial axis, so chunk i's output is exactly the input chunk i + 1 was
    compiled for."""
    block = config.trials_per_block
    init = blockwise(jax.vmap(lambda pose, rate, p: (trial.init(pose, rate, p), trial.init_metrics(pose))), block, sharding)
    return init, make_chunk_fn(trial, config.record_every, block, sharding, None if params is None else shared_params(params))
