"""MJX's generic step against the kinematic drive's closed form (aspjax/sim/closed_form.py),
alternately, in fresh processes: the physics alone, and the whole paper sweep.

    python benchmarks/closed_form.py [--rounds 3] [--sweep] [--config configs/paper.yaml]

- **step** (always): 450 robots x 200 physics steps, a scan over a vmap over blocks of 45 as
  the engine runs them, each engine in a process of its own per round: XLA's compile time
  and the best of 3 runs, in core-us per env-step (2 cores here).
- **sweep** (``--sweep``): the ``aspjax-sweep`` command as it is (the closed form), and with
  ``env.physics_step`` (``mjx.step``) swapped in for the kinematic drive's step
  (``mock.patch``: the engine's code is otherwise the same),
  each with its own compilation cache (their stored traces share a key: the source is the
  same), warm (a first unmeasured round fills the caches). Prints the medians of the done
  lines' seconds and, for each engine's folder against the committed ``sweeps/`` copy, the
  rows and verdicts that differ (``aspjax.commands.changes``).

The closed form agrees with ``mjx.step`` to float32 rounding per step (tests/test_closed_form.py);
over a 9,375-step trial those last bits grow, as any change of rounding does, so its trials
are other samples of the same model, not the committed bytes.
"""

from __future__ import annotations

import argparse
import os
import pathlib
import re
import statistics
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

STEP_SCRIPT = r"""
import sys, time, numpy as np, jax, jax.numpy as jnp
from aspjax import numerics
numerics.configure_process()
from aspjax.sim import make_env, closed_form, env as env_module
which = sys.argv[1]
env = make_env("bay", corridor_width=0.9, dead_end_depth=0.3)
physics = env_module.physics_step if which == "mjx" else closed_form.physics_step
n, blocks, steps = 450, 10, 200
rng = np.random.default_rng(0)
poses = jnp.asarray(env.arena.open_point + (0.0,) + rng.normal(0, 0.01, (n, 3)) * [1, 1, 100], jnp.float32)
speeds = jnp.asarray(rng.uniform(2, 8, (n, 2)), jnp.float32)
model = env.mjx_model.replace(**{k: jnp.asarray(v) for k, v in env.world.model_fields.items()})

def trial(pose, wheels):
    def one(data, t):
        turn = wheels * (1 + 0.5 * jnp.sin(0.05 * t + data.qpos[2]))  # wander into the walls and off them
        return physics(model, data.replace(qvel=env.body_velocity(data.qpos, turn))), None
    return jax.lax.scan(one, env.reset(pose).data, jnp.arange(steps, dtype=jnp.float32))[0].qpos

run = jax.jit(lambda p, s: jax.lax.map(lambda b: jax.vmap(trial)(*b), (p.reshape(blocks, -1, 3), s.reshape(blocks, -1, 2))))
t0 = time.perf_counter(); compiled = run.lower(poses, speeds).compile(); compile_s = time.perf_counter() - t0
times = []
for _ in range(3):
    t0 = time.perf_counter(); np.asarray(compiled(poses, speeds)); times.append(time.perf_counter() - t0)
print(f"RESULT {compile_s:.3f} {min(times) * 2 / (n * steps) * 1e6:.3f}")
"""

SWEEP_RUNNER = r"""
import sys
from unittest import mock
from aspjax.sim import env as env_module
if sys.argv.pop(1) == "mjx":  # the kinematic drive's step as mjx.step (lean stages, unrolled Cholesky)
    mock.patch.object(env_module, "kinematic_physics_step", env_module.physics_step).start()
from aspjax.commands.sweep import main
sys.exit(main(sys.argv[1:]))
"""
ENGINES = ("mjx", "closed_form")
PARTS = ("wall", "trace", "compile", "simulate")


def step_round(which: str) -> tuple[float, float]:
    proc = subprocess.run([sys.executable, "-c", STEP_SCRIPT, which], cwd=ROOT, capture_output=True, text=True,
                          env={**os.environ, "PYTHONPATH": str(ROOT)})
    line = [x for x in proc.stdout.splitlines() if x.startswith("RESULT")]
    if proc.returncode or not line:
        raise SystemExit(f"the step benchmark failed ({which}):\n{proc.stderr[-2000:]}")
    compile_s, us = map(float, line[0].split()[1:])
    return compile_s, us


def sweep_round(which: str, config: str, out: pathlib.Path, cache: pathlib.Path) -> dict[str, float]:
    cmd = [sys.executable, "-c", SWEEP_RUNNER, which, config, "--out", str(out), "--fresh", "--quiet", "--compile-cache", str(cache)]
    proc = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, env={**os.environ, "PYTHONPATH": str(ROOT)})
    done = [line for line in proc.stdout.splitlines() if line.startswith("done:")]
    if proc.returncode or not done:
        raise SystemExit(f"the sweep failed ({which}):\n{proc.stdout[-1500:]}\n{proc.stderr[-1500:]}")
    print(f"  {which:12s} {done[0]}", flush=True)
    seconds = dict(zip(PARTS, map(float, re.search(r"in ([\d.]+) s wall \(trace ([\d.]+) s, compile ([\d.]+) s, simulate ([\d.]+) s",
                                                     done[0]).groups())))
    return seconds


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--sweep", action="store_true", help="also the whole sweep, warm, and what the closed form moves")
    parser.add_argument("--config", default="configs/paper.yaml", help="the sweep's config (a kinematic drive's)")
    args = parser.parse_args()

    print(f"step: 450 robots x 200 physics steps, {args.rounds} rounds (compile s, core-us per env-step)", flush=True)
    step = {e: [] for e in ENGINES}
    for r in range(args.rounds):
        for which in ENGINES:
            step[which].append(step_round(which))
        (cm, um), (cc, uc) = step["mjx"][-1], step["closed_form"][-1]
        print(f"  round {r + 1}: mjx {cm:.2f} s, {um:.2f} us; closed form {cc:.2f} s, {uc:.2f} us; ratio {um / uc:.2f}x", flush=True)
    med = {e: [statistics.median(x[i] for x in step[e]) for i in (0, 1)] for e in ENGINES}
    print(f"step medians: compile {med['mjx'][0]:.2f} against {med['closed_form'][0]:.2f} s ({med['mjx'][0] / med['closed_form'][0]:.2f}x); "
          f"{med['mjx'][1]:.2f} against {med['closed_form'][1]:.2f} core-us per env-step ({med['mjx'][1] / med['closed_form'][1]:.2f}x)")
    if not args.sweep:
        return

    from aspjax.commands.changes import folder_changes

    name = pathlib.Path(args.config).stem  # the committed folder of configs/NAME.yaml
    work = pathlib.Path(tempfile.mkdtemp(prefix="closed-form-"))
    print(f"sweep: {args.config}, warm, {args.rounds} rounds (a first round fills each engine's caches)", flush=True)
    runs = {e: [] for e in ENGINES}
    for r in range(args.rounds + 1):
        for which in ENGINES:
            seconds = sweep_round(which, args.config, work / which, work / f"cache-{which}")
            if r:
                runs[which].append(seconds)
    for part in PARTS:
        a, b = (statistics.median(x[part] for x in runs[e]) for e in ENGINES)
        print(f"  {part:9s} mjx {a:6.1f} s, closed form {b:6.1f} s ({a / b:.2f}x)")
    committed = ROOT / "sweeps" / name
    if committed.is_dir():
        print(f"the mjx engine's folder against sweeps/{name}: {folder_changes(name, committed, work / 'mjx').line()}")
        print(f"the closed form's folder against sweeps/{name}: {folder_changes(name, committed, work / 'closed_form').line()}")


if __name__ == "__main__":
    main()
