"""Where an env-step of the paper sweep goes: each part of the per-step code timed alone.

Every part (an MJX stage, the sensors, the network, the ASP update, the metrics) runs as
``jit(scan(vmap(part)))`` over the paper's 450 trials on ONE CPU device, from states
taken after a warm-up rollout (robots spread over the arena, some against walls). The
scan carries each part's own output into its next call, so XLA cannot hoist the work out
of the loop. Parts are timed one after another in each repeat and the median is kept;
compile time is excluded. Every part is traced as ``Env.step`` traces ``mjx.step``: with
its small Cholesky factorisations unrolled (aspjax/sim/small_linalg.py). The parts' sum need not equal the whole step (fusion across
parts, the scan's own overhead), so the whole step is timed too.

    python benchmarks/profile_step.py [--config configs/paper.yaml] [--steps 200] [--repeats 5]

With a config of the dynamic drive (configs/paper_dynamic.yaml) the MJX stages are those
of its frictional model and the drive's traction law is timed too.

Prints microseconds per env-step (core-microseconds: one device) and each part's share
of the full measured step.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import time

import jax
import jax.numpy as jnp
import numpy as np

with contextlib.redirect_stdout(io.StringIO()):
    from mujoco import mjx
    from mujoco.mjx._src import collision_driver, constraint, smooth, solver
    from mujoco.mjx._src import forward as mjx_forward

from aspjax import numerics
from aspjax.plasticity import asp_update, clamp_net
from aspjax.sim import small_linalg
from aspjax.sim.drive import traction_force
from aspjax.sim.env import State
from aspjax.sweep.config import load_config
from aspjax.sweep import build
from aspjax.sweep.identity import rate_code, trial_identities, trial_key
from aspjax.train.network import N_TOUCH, readout
from aspjax.trial import measured_step


#: mjx.step (mujoco-mjx 3.17, forward.py) for this model, stage by stage: the stages that
#: are no-ops here (no tendons, cameras, actuators, sensors) are left out.
MJX_STAGES = (smooth.kinematics, smooth.com_pos, smooth.crb, smooth.factor_m, collision_driver.collision,
              constraint.make_constraint, smooth.transmission, mjx_forward.fwd_velocity, mjx_forward.fwd_actuation,
              mjx_forward.fwd_acceleration, solver.solve, mjx_forward.euler)


def timed(fn, carry, steps, repeats):
    """Median seconds of ``steps`` calls of ``fn`` over a carried value (compiled first)."""
    loop = numerics.jit(lambda c: jax.lax.scan(lambda c, _: (fn(c), None), c, None, length=steps)[0])
    with small_linalg.unrolled_cholesky():  # the stages' linear algebra as Env.step traces it
        compiled = loop.lower(carry).compile()
    jax.block_until_ready(compiled(carry))
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        jax.block_until_ready(compiled(carry))
        times.append(time.perf_counter() - t0)
    return float(np.median(times))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--config", default="configs/paper.yaml")
    parser.add_argument("--steps", type=int, default=200, help="scan length of each timed part")
    parser.add_argument("--warmup-steps", type=int, default=600, help="closed-loop steps before the states are taken")
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()

    config = load_config(args.config)
    built = build(config)
    env, trial = built.env, built.trial
    ids = trial_identities(config)
    n = len(ids)
    keys = jax.vmap(lambda p, r, s: trial_key(config.base_seed, p, r, s))(
        jnp.asarray(ids.pose_number, jnp.uint32), jnp.asarray([rate_code(r) for r in ids.rate], jnp.uint32), jnp.asarray(ids.seed, jnp.uint32))
    rates = jnp.asarray(ids.rate)
    poses = jnp.asarray(built.start_poses[np.searchsorted(np.asarray(config.pose_numbers), ids.pose_number)], jnp.float32)
    params = trial.params  # the network as the rollout runs it: padded to trial.HIDDEN_PAD units
    carry = jax.vmap(lambda p, r: (trial.init(p, r, params), trial.init_metrics(p)))(poses, rates)

    @jax.jit
    def warm(carry):
        step = jax.vmap(lambda c, r, k: measured_step(trial, c, r, k)[0])
        return jax.lax.scan(lambda c, _: (step(c, rates, keys), None), carry, None, length=args.warmup_steps)[0]

    carry = warm(carry)
    state, metrics = carry
    m, data = env.mjx_model, state.sim.data
    data0 = jax.tree_util.tree_map(lambda x: x[0], data)
    pose = data.qpos[:, :3]  # (n, 3); State.pose is for one trial

    # inputs the non-physics parts need, from the warmed-up states
    touch, sonar = jax.vmap(env.sense)(state.sim, keys)
    c = sonar / 1024.0
    net = params.net
    w_us = net.w1[:, :N_TOUCH]
    lo, hi = params.lo, params.hi
    _, record = jax.vmap(lambda s, r, k: trial.step(s, r, k, params))(state, rates, keys)

    def network(w, t, c):
        return readout(net, clamp_net(w_us @ t + w @ c + net.b1, lo, hi))

    v = jax.vmap
    nudge = lambda x, out: x + 1e-12 * jnp.sum(out, axis=tuple(range(1, out.ndim)), keepdims=True).reshape((-1,) + (1,) * (x.ndim - 1))
    drive = v(env.body_velocity)(pose, jnp.full((n, 2), 3.0))

    def mjx_prefix(k):
        """The first k stages of mjx.step (then euler, when k is all of them), on a pose
        moved by the drive each step, so no stage's input repeats."""
        def one(d, qvel):
            d = d.replace(qpos=d.qpos + 0.032 * qvel, qvel=qvel)
            for stage in MJX_STAGES[:k]:
                d = stage(m, d)
            return d
        return lambda d: v(one)(d, drive)

    parts = {
        "whole measured step (trial.step + metrics)": (lambda cm: v(lambda c, r, k: measured_step(trial, c, r, k)[0])(cm, rates, keys), carry),
        "trial.step (no metrics)": (lambda s: v(lambda s, r, k: trial.step(s, r, k, params)[0])(s, rates, keys), state),
        "env.step (drive, slip noise, mjx.step)": (lambda s: v(lambda s, k: env.step(s, jnp.full(2, 3.0), k))(s, keys), state.sim),
        "mjx.step alone": (lambda d: v(lambda d: mjx.step(m, d))(d), data),
        "no stage (pose update only)": (mjx_prefix(0), data),
    }
    for k, stage in enumerate(MJX_STAGES, 1):
        parts[f"  + {stage.__name__}"] = (mjx_prefix(k), data)
    if env.config.drive == "dynamic":
        dt = env.config.control_dt / env.config.substeps
        push = lambda d: traction_force(d.qpos, d.qvel, jnp.full(2, 3.0), dt, xp=jnp)
        parts["traction force (dynamic drive)"] = (lambda d: v(lambda d: d.replace(qvel=d.qvel + 1e-12 * jnp.sum(push(d))))(d), data)
    parts.update({
        "env.sense: sonar + bumpers + noise": (lambda p: nudge(p, jnp.concatenate(v(lambda p, k: env.sense(State(data=data0.replace(qpos=p)), k))(p, keys), -1)), pose),
        "  sonar distances (16 rays)": (lambda p: nudge(p, v(env.sonar_distances)(p)), pose),
        "  bumper clearance (5 spheres)": (lambda p: nudge(p, v(env.bumper_clearance)(p)), pose),
        "network (Eq. 1, Eq. 9 clamp, readout)": (lambda w: nudge(w, v(network)(w, touch, c)), state.w),
        "ASP update (Eq. 8)": (lambda w: v(lambda w, t, c, r: asp_update(w, params.w_init, params.w_target, t, c, config.sensitivity_matrix(), r))(w, touch, c, rates), state.w),
        "metrics (accumulate)": (lambda mt: v(lambda m, rec: trial.accumulate(m, rec, params))(mt, record), metrics),
    })
    print(f"{n} trials of {args.config} on 1 CPU device, {args.steps} steps per part, median of {args.repeats}; "
          f"jax {jax.__version__}")
    whole = None
    print(f"{'part':<46} {'us/env-step':>12} {'share':>7}")
    for name, (fn, init) in parts.items():
        seconds = timed(fn, init, args.steps, args.repeats)
        us = seconds / (args.steps * n) * 1e6
        whole = whole or us
        print(f"{name:<46} {us:>12.3f} {us / whole:>7.0%}", flush=True)


if __name__ == "__main__":
    main()
