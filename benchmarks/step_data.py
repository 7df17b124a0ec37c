"""What a step costs when the world and the network are per-trial data, as in the sweep, and
the candidate cuts of issue 38 beside the engine, in one process, on one core.

    python benchmarks/step_data.py [--config configs/paper.yaml] [--block 45] [--steps 200] [--repeats 9] [--all-cores]

benchmarks/profile_step.py times the step with the trial's own :class:`TrialParams` closed
over, i.e. as constants of the program; the sweep passes them as per-trial data (one
compiled program serves every world and network). This times ``jit(scan(vmap(step)))`` over
one block of ``--block`` trials on ONE core (the process pins itself to core 0 before JAX
starts, so XLA's thread pool has one thread: a core-microsecond is a microsecond) from states
after a warm-up rollout, every variant compiled first and then timed in interleaved repeats
(the machine is shared: read the medians and the minima, not one run):

- the whole measured step with the params as data (the sweep's) and as constants; with only
  the walls, or only the network, as constants;
- the sonar rays against per-trial walls: today's formula, the one before 2026-12-20 (round
  ends in each wall's frame) and the walls on the major axis (a candidate not kept);
- the whole step with the network padded to 32 hidden units (before 2026-12-20) and to 16;
- the explored-area grid marked by a scatter (the engine) and by a comparison with every
  cell (a candidate not kept).

Prints microseconds per env-step (median and minimum of the repeats).
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import pathlib
import sys
import time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1]))


def _wall_frame_round_ends(origin, direction, walls, radius):
    """``geometry.ray_stadium_distance`` as it was before 2026-12-20: the round ends tested in
    each wall's frame (the same quadratic, other rounding)."""
    import jax.numpy as jnp

    a = walls[:, :2]
    seg = walls[:, 2:] - a
    length = jnp.sqrt(seg[:, 0] * seg[:, 0] + seg[:, 1] * seg[:, 1])
    ux, uy = seg[:, 0] / length, seg[:, 1] / length
    rel_x, rel_y = origin[..., :, None, 0] - a[:, 0], origin[..., :, None, 1] - a[:, 1]
    dx, dy = direction[..., :, None, 0], direction[..., :, None, 1]
    o_al, o_ac = rel_x * ux + rel_y * uy, rel_y * ux - rel_x * uy
    d_al, d_ac = dx * ux + dy * uy, dy * ux - dx * uy
    side = jnp.where(o_ac >= 0, radius, -radius)
    toward = d_ac * side < 0
    t_side = (side - o_ac) / jnp.where(toward, d_ac, 1.0)
    s = o_al + t_side * d_al
    best = jnp.where(toward & (t_side >= 0) & (s >= 0) & (s <= length), t_side, 1e6)
    inside = (jnp.abs(o_ac) < radius) & (o_al >= 0) & (o_al <= length)
    for offset in (0.0, length):
        half_b = (o_al - offset) * d_al + o_ac * d_ac
        c = (o_al - offset) ** 2 + o_ac * o_ac - radius * radius
        disc = half_b * half_b - c
        root = -half_b - jnp.sqrt(jnp.maximum(disc, 0.0))
        best = jnp.minimum(best, jnp.where((disc >= 0) & (root >= 0), root, 1e6))
        inside = inside | (c < 0)
    return jnp.min(jnp.where(inside, 0.0, best), axis=-1)


def _walls_major(origin, direction, walls, radius):
    """Today's formula with the walls on the major axis and the rays on the minor one."""
    import jax
    import jax.numpy as jnp

    from aspjax.sim import geometry

    per_wall = jax.vmap(lambda w: geometry.ray_stadium_distance(origin, direction, w[None], radius))(walls)  # (N, R)
    return jnp.min(per_wall, axis=0)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--config", default="configs/paper.yaml")
    parser.add_argument("--block", type=int, default=45, help="trials in the timed block (the paper sweep's blocks hold 45)")
    parser.add_argument("--steps", type=int, default=200)
    parser.add_argument("--repeats", type=int, default=9)
    parser.add_argument("--all-cores", action="store_true", help="do not pin the process to one core")
    args = parser.parse_args()
    if not args.all_cores:
        os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]})  # before JAX sizes its thread pool

    import jax
    import jax.numpy as jnp
    import numpy as np

    from aspjax import numerics, trial as trial_module
    from aspjax import metrics as metrics_module
    from aspjax.processor import processor
    from aspjax.sim import geometry, robot, small_linalg
    from aspjax.sim.arenas import WALL_RADIUS
    from aspjax.sweep import build
    from aspjax.sweep.config import load_config
    from aspjax.sweep.identity import trial_identities
    from aspjax.trial import measured_step

    config = load_config(args.config)
    ids = trial_identities(config).take(np.arange(args.block))
    keys = jax.vmap(jax.random.wrap_key_data)(jnp.asarray(ids.key_data(config.base_seed)))
    rates = jnp.asarray(ids.rate, jnp.float32)
    v, n = jax.vmap, args.block
    batch = lambda tree: jax.tree_util.tree_map(lambda x: jnp.broadcast_to(jnp.asarray(x), (n,) + jnp.shape(x)), tree)

    def setup(hidden_pad: int):
        trial_module.HIDDEN_PAD = hidden_pad
        built = build(config)
        trial, params = built.trial, built.trial.params
        poses = jnp.asarray(built.start_poses[np.searchsorted(np.asarray(config.pose_numbers), ids.pose_number)], jnp.float32)
        carry = v(lambda p, r: (trial.init(p, r, params), trial.init_metrics(p)))(poses, rates)
        warm = jax.jit(lambda c: jax.lax.scan(lambda c, _: (v(lambda c, r, k: measured_step(trial, c, r, k)[0])(c, rates, keys), None),
                                              c, None, length=600)[0])
        return trial, params, warm(carry)

    padded = trial_module.HIDDEN_PAD
    trial32, params32, carry32 = setup(32)
    trial, params, carry = setup(padded)
    data = batch(params)
    world = params.world
    poses = carry[0].sim.data.qpos[:, :3]
    walls = batch(world.walls)
    nudge = lambda x, out: x + 1e-12 * out.sum(axis=-1, keepdims=True)
    steps = lambda trial, mk: (lambda cp: (v(lambda c, r, k, p: measured_step(trial, c, r, k, mk(p))[0])(cp[0], rates, keys, cp[1]), cp[1]))
    origins = lambda pose: (geometry.to_world(pose, jnp.asarray(robot.SONAR_XY, jnp.float32)),
                            geometry.directions(pose, jnp.asarray(robot.SONAR_ANGLE, jnp.float32)))
    sonar = lambda fn: (lambda pw: (nudge(pw[0], v(lambda p, w: fn(*origins(p), w, WALL_RADIUS))(pw[0], pw[1])), pw[1]))

    scatter_accumulate = metrics_module.accumulate

    def compare_accumulate(m, record, zones, dt):
        out = scatter_accumulate(m, record, zones, dt)
        cell = metrics_module.grid_index(metrics_module.body_centre(record.pose))
        return dataclasses.replace(out, visited=m.visited | (jnp.arange(metrics_module.GRID_N ** 2) == cell))

    variants = {
        "whole step, params as data (the sweep)": (steps(trial, lambda p: p), (carry, data)),
        "whole step, params as constants": (steps(trial, lambda p: params), (carry, data)),
        "  walls constant, the rest data": (steps(trial, lambda p: dataclasses.replace(p, world=dataclasses.replace(p.world, walls=world.walls))), (carry, data)),
        "  network constant, the world data": (steps(trial, lambda p: dataclasses.replace(params, world=p.world)), (carry, data)),
        "whole step, hidden padded to 32 (data)": (steps(trial32, lambda p: p), (carry32, batch(params32))),
        "sonar, walls as data: today's formula": (sonar(geometry.ray_stadium_distance), (poses, walls)),
        "sonar, walls as data: round ends in the wall's frame": (sonar(_wall_frame_round_ends), (poses, walls)),
        "sonar, walls as data: walls on the major axis": (sonar(_walls_major), (poses, walls)),
        "sonar, walls as constants: today's formula": (lambda pw: (nudge(pw[0], v(lambda p: geometry.ray_stadium_distance(*origins(p), world.walls, WALL_RADIUS))(pw[0])), pw[1]), (poses, walls)),
    }
    compiled = {}
    for name, (fn, init) in variants.items():
        loop = numerics.jit(lambda c, fn=fn: jax.lax.scan(lambda c, _: (fn(c), None), c, None, length=args.steps)[0])
        with small_linalg.unrolled_cholesky():
            compiled[name] = (loop.lower(init).compile(), init)
    trial_module.accumulate = compare_accumulate  # measured_step reads it at trace time
    name = "whole step, explored area by comparison (data)"
    loop = numerics.jit(lambda c: jax.lax.scan(lambda c, _: (steps(trial, lambda p: p)(c), None), c, None, length=args.steps)[0])
    with small_linalg.unrolled_cholesky():
        compiled[name] = (loop.lower((carry, data)).compile(), (carry, data))
    trial_module.accumulate = scatter_accumulate

    times = {name: [] for name in compiled}
    for _ in range(args.repeats):
        for name, (program, init) in compiled.items():
            jax.block_until_ready(program(init))  # a warm run, then the timed one
            t0 = time.perf_counter()
            jax.block_until_ready(program(init))
            times[name].append((time.perf_counter() - t0) / (args.steps * n) * 1e6)
    cores = "all cores" if args.all_cores else "one core"
    print(f"{processor()}; {args.config}, blocks of {n} trials on {cores}, hidden padded to {padded}; {args.steps} steps, "
          f"{args.repeats} interleaved repeats; jax {jax.__version__}")
    print(f"{'':<56} {'median':>8} {'min':>8}  us per env-step")
    for name, values in times.items():
        print(f"{name:<56} {np.median(values):8.3f} {min(values):8.3f}")


if __name__ == "__main__":
    main()
