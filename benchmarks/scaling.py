"""How an env-step's cost grows with the batch and with the walls, for the engine and for
MuJoCo C's batch rollout side by side, in one process.

    python benchmarks/scaling.py [--config configs/paper.yaml] [--steps 100] [--repeats 3] [--out docs/scaling.png]

Three series, each on the paper sweep's world:
- the engine's whole trial step (sense, network, wheels, MJX physics, ASP, metrics):
  ``jit(scan(vmap(measured_step)))`` over N trials on one CPU device;
- the engine's physics alone (``Env.step``: the drive law and ``mjx.step``);
- MuJoCo C (``mujoco.rollout.rollout``, one thread and two), the same MJCF model from the
  same poses, passive (no controller: the kinematic drive's velocities are the initial
  state), so it is the physics alone too.

For N in 1, 8, 64, 256, 1,024, 4,096 trials (``--sizes``), then for the walls padded to
25, 50, 100 and 200 at 256 trials. Each point: the median of ``--repeats`` timed runs of
``--steps`` steps after a compile that is reported apart; wall env-steps/s and the process's
CPU time per env-step (core-us: both cores count). Draws docs/scaling.png and says from
which batch the engine's cost per trial is flat (within 10 % of its best) and whether the
sweep's blocks (trials_per_block) sit there.
"""

from __future__ import annotations

import argparse
import contextlib
import dataclasses
import io
import os
import pathlib
import resource
import sys
import time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1]))

import jax
import jax.numpy as jnp
import numpy as np

with contextlib.redirect_stdout(io.StringIO()):
    import mujoco
    from mujoco import rollout as mj_rollout

from aspjax import numerics
from aspjax.processor import processor
from aspjax.sweep import build
from aspjax.sweep.config import load_config
from aspjax.trial import measured_step


def cpu_seconds() -> float:
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime


def timed(run, repeats: int) -> tuple[float, float]:
    """(median wall s, median CPU s) of ``run()``."""
    walls, cpus = [], []
    for _ in range(repeats):
        c0, t0 = cpu_seconds(), time.perf_counter()
        run()
        walls.append(time.perf_counter() - t0)
        cpus.append(cpu_seconds() - c0)
    return float(np.median(walls)), float(np.median(cpus))


def engine_point(config, n: int, steps: int, repeats: int, physics_only: bool, n_walls: int | None = None) -> dict:
    built = build(config, n_walls=n_walls)
    trial, env = built.trial, built.env
    poses = jnp.asarray(np.resize(np.asarray(built.start_poses, np.float32), (n, 3)))
    rates = jnp.full(n, 0.1, jnp.float32)
    keys = jax.vmap(lambda i: jax.random.fold_in(jax.random.key(0), i))(jnp.arange(n))
    carry = jax.vmap(lambda p, r: (trial.init(p, r, trial.params), trial.init_metrics(p)))(poses, rates)
    speeds = jnp.full((n, 2), 3.0)
    def step(c):
        if not physics_only:
            return jax.vmap(lambda c, r, k: measured_step(trial, c, r, k)[0])(c, rates, keys)
        state, metrics = c
        return dataclasses.replace(state, sim=jax.vmap(env.step)(state.sim, speeds, keys)), metrics

    loop = numerics.jit(lambda c: jax.lax.scan(lambda c, _: (step(c), None), c, None, length=steps)[0])
    t0 = time.perf_counter()
    compiled = loop.lower(carry).compile()
    compile_s = time.perf_counter() - t0
    jax.block_until_ready(compiled(carry))
    wall, cpu = timed(lambda: jax.block_until_ready(compiled(carry)), repeats)
    return {"n": n, "walls": env.n_walls, "compile_s": compile_s, "steps_per_s": n * steps / wall, "core_us": cpu / (n * steps) * 1e6}


def mujoco_point(config, n: int, steps: int, repeats: int, nthread: int, n_walls: int | None = None) -> dict:
    built = build(config, n_walls=n_walls)
    model = built.env.mj_model
    datas = [mujoco.MjData(model) for _ in range(nthread)]
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    states = []
    for pose in np.resize(np.asarray(built.start_poses, np.float64), (n, 3)):
        d = datas[0]
        mujoco.mj_resetData(model, d)
        d.qpos[:3] = pose
        d.qvel[:2] = 0.3 * np.array([np.cos(pose[2]), np.sin(pose[2])])  # driving forward, as the kinematic drive sets it
        state = np.empty(mujoco.mj_stateSize(model, spec))
        mujoco.mj_getState(model, d, state, spec)
        states.append(state)
    states = np.asarray(states)
    with mj_rollout.Rollout(nthread=nthread) as runner:
        go = lambda: runner.rollout([model] * n, datas, states, nstep=steps)
        go()
        wall, cpu = timed(go, repeats)
    return {"n": n, "walls": built.env.n_walls, "steps_per_s": n * steps / wall, "core_us": cpu / (n * steps) * 1e6}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--config", default="configs/paper.yaml")
    parser.add_argument("--steps", type=int, default=100)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--sizes", type=int, nargs="+", default=[1, 8, 64, 256, 1024, 4096])
    parser.add_argument("--walls", type=int, nargs="+", default=[25, 50, 100, 200])
    parser.add_argument("--out", default="docs/scaling.png")
    args = parser.parse_args()
    config = load_config(args.config)
    print(f"{processor()}, {os.cpu_count()} cores; {args.config}; {args.steps} steps per run, median of {args.repeats}; one JAX CPU device")
    series = {"engine: whole trial step": lambda n, w: engine_point(config, n, args.steps, args.repeats, False, w),
              "engine: physics (Env.step)": lambda n, w: engine_point(config, n, args.steps, args.repeats, True, w),
              "MuJoCo C rollout, 1 thread": lambda n, w: mujoco_point(config, n, args.steps, args.repeats, 1, w),
              "MuJoCo C rollout, 2 threads": lambda n, w: mujoco_point(config, n, args.steps, args.repeats, 2, w)}
    by_size, by_walls = {}, {}
    for name, point in series.items():
        print(f"\n{name}")
        print(f"  {'trials':>6} {'walls':>5} {'env-steps/s':>12} {'core-us/step':>13} {'compile s':>9}")
        for n in args.sizes:
            p = point(n, None)
            by_size.setdefault(name, []).append(p)
            print(f"  {n:>6} {p['walls']:>5} {p['steps_per_s']:>12,.0f} {p['core_us']:>13.2f} {p.get('compile_s', float('nan')):>9.1f}", flush=True)
        for w in args.walls:
            p = point(256, w)
            by_walls.setdefault(name, []).append(p)
            print(f"  {256:>6} {p['walls']:>5} {p['steps_per_s']:>12,.0f} {p['core_us']:>13.2f} {p.get('compile_s', float('nan')):>9.1f}", flush=True)
    engine = by_size["engine: whole trial step"]
    best = min(p["core_us"] for p in engine)
    flat = next(p["n"] for p in engine if p["core_us"] <= 1.1 * best)
    block = config.trials_per_block
    print(f"\nthe engine's cost per trial-step is within 10 % of its best ({best:.2f} core-us) from {flat} trials on; "
          f"the paper sweep's blocks hold {block} trials: {'on' if block >= flat else 'below'} the flat part")

    from aspjax.figure import subplots

    fig, (ax_n, ax_w) = subplots(1, 2, figsize=(11, 4))
    for name in series:
        ax_n.plot([p["n"] for p in by_size[name]], [p["core_us"] for p in by_size[name]], "o-", label=name)
        ax_w.plot([p["walls"] for p in by_walls[name]], [p["core_us"] for p in by_walls[name]], "o-", label=name)
    ax_n.axvline(block, color="grey", ls=":", label=f"the sweep's block ({block})")
    ax_n.set_xscale("log")
    ax_n.set_yscale("log")
    ax_n.set_xlabel("trials per device")
    ax_n.set_ylabel("core-us per env-step (CPU time)")
    ax_w.set_xlabel("walls (256 trials)")
    ax_w.set_yscale("log")
    ax_n.legend(fontsize=7)
    ax_n.set_title("cost against the batch", fontsize=9)
    ax_w.set_title("cost against the walls", fontsize=9)
    fig.suptitle(f"{processor()}: {args.config}", fontsize=9)
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
