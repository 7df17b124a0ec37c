"""The arithmetic of one env-step as XLA counts it: flops, transcendentals and bytes.

    python benchmarks/step_cost.py [--config configs/paper.yaml] [--block 45]

Compiles one block-step of the paper sweep (``vmap`` of ``aspjax.trial.measured_step`` over
``--block`` trials, as the chunk program runs it, with the engine's compiler options and
its unrolled small Cholesky), and the physics alone (``Env.step``), the kinematic drive's
closed form alone (aspjax/sim/closed_form.py) and ``mjx.step`` alone the same way, and prints XLA's own cost analysis of each optimized program per env-step:
floating-point operations, transcendental functions and bytes read and written; and the
sensors alone (``Env.sense``). Beside the
measured cost of a step (core-microseconds, benchmarks/profile_step.py and the sweep's
``done:`` line) this says how far the engine is from its arithmetic: at a few GFLOP/s per
core, one microsecond holds thousands of flops.
"""

from __future__ import annotations

import argparse
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1]))

import jax
import jax.numpy as jnp
import numpy as np


def cost(fn, *args) -> dict[str, float]:
    """XLA's cost analysis of ``fn`` compiled for ``args`` with the engine's options."""
    from aspjax import numerics
    from aspjax.sim import small_linalg

    with small_linalg.unrolled_cholesky():  # as Env.step traces mjx.step
        compiled = numerics.jit(fn).lower(*args).compile()
    analysis = compiled.cost_analysis()
    analysis = analysis[0] if isinstance(analysis, (list, tuple)) else analysis
    return {k: float(analysis.get(k, 0.0)) for k in ("flops", "transcendentals", "bytes accessed")}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--config", default="configs/paper.yaml")
    parser.add_argument("--block", type=int, default=45, help="trials per block-step")
    args = parser.parse_args()
    from mujoco import mjx

    from aspjax import numerics
    from aspjax.sim import closed_form
    from aspjax.processor import model_number, processor
    from aspjax.sweep import build, load_config
    from aspjax.sweep.identity import trial_identities
    from aspjax.trial import measured_step

    numerics.configure_process()
    config = load_config(args.config)
    built = build(config)
    env, trial = built.env, built.trial
    n = args.block
    ids = trial_identities(config).take(slice(0, n))
    keys = jax.vmap(jax.random.wrap_key_data)(jnp.asarray(ids.key_data(config.base_seed)))  # as the chunk program
    rates = jnp.asarray(ids.rate)
    poses = jnp.asarray(built.start_poses[np.searchsorted(np.asarray(config.pose_numbers), ids.pose_number)], jnp.float32)
    params = trial.params
    carry = jax.vmap(lambda p, r: (trial.init(p, r, params), trial.init_metrics(p)))(poses, rates)
    state = carry[0]
    programs = {
        "whole measured step (trial.step + metrics)": (lambda c: jax.vmap(lambda c, r, k: measured_step(trial, c, r, k)[0])(c, rates, keys), carry),
        "Env.step (drive, slip noise, physics)": (lambda s: jax.vmap(lambda s, k: env.step(s, jnp.full(2, 3.0), k))(s, keys), state.sim),
        "the kinematic step's closed form alone": (lambda d: jax.vmap(lambda d: closed_form.physics_step(env.mjx_model, d))(d), state.sim.data),
        "mjx.step alone": (lambda d: jax.vmap(lambda d: mjx.step(env.mjx_model, d))(d), state.sim.data),
        "Env.sense (16 sonar rays, 5 bumpers, noise)": (lambda s: jax.vmap(env.sense)(s, keys), state.sim),
    }
    print(f"{args.config}, blocks of {n} trials, on {processor()} (model {model_number()}); per env-step, XLA's cost analysis:")
    for name, (fn, arg) in programs.items():
        c = cost(fn, arg)
        print(f"  {name:<44} {c['flops'] / n:>9,.0f} flops  {c['transcendentals'] / n:>6,.0f} transcendentals  "
              f"{c['bytes accessed'] / n:>9,.0f} bytes")


if __name__ == "__main__":
    main()
