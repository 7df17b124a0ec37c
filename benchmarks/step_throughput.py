"""Env-step throughput: the MJX path against MuJoCo C's ``mujoco.batch.Batch``, side by side.

Same ``Env.mj_model``, same closed-loop controller (a Braitenberg-style rule on the
sonar plus a touch reflex), 450 robots in ``corridor``. The MJX path is one
``jit(scan(vmap(sense -> controller -> step)))``; the C path steps 450 simulations on
2 threads and runs the controller in NumPy between steps, with distances from the
model's rangefinder sensors on the same sites.

    python benchmarks/step_throughput.py [--robots 450] [--steps 500] [--repeats 3] [--cpu-devices 2]
                                         [--drive kinematic|dynamic|both] [--with-lapack]

C's batch uses 2 threads (2 cores); XLA runs one jitted rollout on one core, so the MJX path
is also timed with the robots sharded over 2 CPU devices (``jax.sharding``), the
like-for-like use of this 2-core machine. ``--drive both`` times the kinematic and the
dynamic drive (aspjax.sim.drive) in the same run, each path against itself, and prints
``dynamic / kinematic env-steps/s ratio = X`` per path. ``--with-lapack`` also times the MJX
path as it was before aspjax/sim/small_linalg.py (plain ``mjx.step``, LAPACK's Cholesky
calls), side by side, and prints ``unrolled / LAPACK env-steps/s ratio = X``.
"""

from __future__ import annotations

import argparse
import contextlib
import os
import time
from unittest import mock

import jax
import jax.numpy as jnp
import mujoco
import mujoco.batch
import numpy as np

from aspjax import numerics
from aspjax.sim import EnvConfig, drive, env as env_module, geometry, robot
from aspjax.sweep import SweepConfig, build

GAIN = np.random.default_rng(0).normal(0.0, 1.0, (16, 2)) * 0.003  # sonar -> wheel speeds


def controller(touch, sonar, xp):
    """Shared by both paths: forward 5 rad/s, sonar steering, the authors' touch reflex."""
    return 5.0 + sonar @ xp.asarray(GAIN, sonar.dtype) + robot.REFLEX_UNIT * (-touch) @ xp.asarray(robot.REFLEX_MATRIX, sonar.dtype)


def mjx_path(env, poses, steps, devices=1, lapack=False):
    def rollout(poses, keys):
        states = jax.vmap(env.reset)(poses)

        def body(carry, _):
            states, keys = carry
            keys, k_sonar, k_slip = jnp.moveaxis(jax.vmap(lambda k: jax.random.split(k, 3))(keys), 1, 0)
            touch, sonar = jax.vmap(env.sense)(states, k_sonar)
            speeds = controller(touch, sonar, jnp)
            return (jax.vmap(env.step)(states, speeds, k_slip), keys), None

        (states, _), _ = jax.lax.scan(body, (states, keys), None, length=steps)
        return states.data.qpos

    keys = jax.random.split(jax.random.key(0), len(poses))
    poses = jnp.asarray(poses, jnp.float32)
    if devices > 1:
        mesh = jax.sharding.Mesh(np.array(jax.devices()[:devices]), ("robots",))
        shard = jax.sharding.NamedSharding(mesh, jax.sharding.PartitionSpec("robots"))
        poses, keys = jax.device_put(poses, shard), jax.device_put(keys, shard)
    t0 = time.perf_counter()
    # lapack: Env.step as it was before small_linalg.py, calling plain mjx.step
    with contextlib.ExitStack() as stack:
        for name in ("physics_step", "kinematic_physics_step") if lapack else ():
            stack.enter_context(mock.patch.object(env_module, name, env_module.mjx.step))
        compiled = numerics.jit(rollout).lower(poses, keys).compile()  # as the engine compiles
    compile_s = time.perf_counter() - t0

    def run():
        return np.asarray(compiled(poses, keys))

    return compile_s, run


def c_path(env, poses, steps, threads):
    n = len(poses)
    batch = mujoco.batch.Batch(env.mj_model, nsim=n, nthread=threads)
    qpos, qvel, sensordata = batch.bind("qpos"), batch.bind("qvel"), batch.bind("sensordata")
    qfrc = batch.bind("qfrc_applied")
    walls, rng = env.arena.walls, np.random.default_rng(0)
    cfg = env.config

    def run():
        qpos[:] = poses
        qvel[:] = 0.0
        qfrc[:] = 0.0
        batch.forward()
        for _ in range(steps):
            pose = np.array(qpos)
            # rangefinder: -1 for no hit; response and noise as Env.sense
            dist = np.where(sensordata < 0, np.inf, sensordata)
            frac = np.clip(dist / robot.SONAR_RANGE, 0.0, 1.0)
            response = robot.SONAR_MAX_RESPONSE * (1.0 - frac)
            sonar = np.clip(response + cfg.sonar_noise * frac * response * rng.standard_normal(response.shape), 0, 1024)
            centres = geometry.to_world(pose, robot.BUMPER_XY, xp=np)
            clearance = geometry.point_segment_distance(centres, walls, xp=np).min(-1) - env.arena.wall_radius - robot.BUMPER_RADIUS
            touch = (clearance < 0).astype(np.float64)
            speeds = np.clip(controller(touch, sonar, np), -cfg.max_wheel_speed, cfg.max_wheel_speed)
            speeds *= 1.0 + rng.uniform(-cfg.slip_noise, cfg.slip_noise, speeds.shape)
            if cfg.drive == "dynamic":  # drive.py's laws take (component, robot) arrays
                qfrc[:] = drive.traction_force(pose.T, np.array(qvel).T, speeds.T, cfg.control_dt).T
            else:
                qvel[:] = drive.kinematic_velocity(pose.T, speeds.T).T
            batch.step()
        return np.array(qpos)

    return run


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robots", type=int, default=450)
    parser.add_argument("--steps", type=int, default=500)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--cpu-devices", type=int, default=2, help="also time MJX sharded over this many CPU devices (1: skip)")
    parser.add_argument("--drive", choices=[*drive.DRIVES, "both"], default="kinematic",
                        help="the drive to time; both: each in the same run, and their ratio")
    parser.add_argument("--with-lapack", action="store_true",
                        help="also time plain mjx.step (LAPACK's Cholesky calls), the step before small_linalg.py")
    args = parser.parse_args()
    if args.cpu_devices > 1:  # before JAX starts its backend
        jax.config.update("jax_num_cpu_devices", args.cpu_devices)

    drives = list(drive.DRIVES) if args.drive == "both" else [args.drive]
    work = args.robots * args.steps
    paths = {}
    for name in drives:
        env = build(SweepConfig(world=EnvConfig(arena="corridor", drive=name))).env
        poses = np.repeat(env.start_poses, -(-args.robots // 3), axis=0)[: args.robots]
        layouts = {"MJX, 1 device": 1}
        if args.cpu_devices > 1:
            layouts[f"MJX, {args.cpu_devices} CPU devices"] = args.cpu_devices
        for path, devices in layouts.items():
            paths[(name, path)] = mjx_path(env, poses, args.steps, devices)
            if args.with_lapack:
                paths[(name, path + " LAPACK")] = mjx_path(env, poses, args.steps, devices, lapack=True)
        paths[(name, f"C batch ({args.threads} threads)")] = (0.0, c_path(env, poses, args.steps, args.threads))
    print(f"{args.robots} robots x {args.steps} control steps in corridor; jax {jax.__version__}, "
          f"mujoco {mujoco.__version__}, {os.cpu_count()} CPUs")
    for (name, path), (compile_s, _) in paths.items():
        if compile_s:
            print(f"{name} drive, {path}: compile {compile_s:.2f} s (not counted below)")
    for _, run in paths.values():
        run()  # warm-up
    rates = {key: [] for key in paths}
    for i in range(args.repeats):  # interleaved, so the machine's noise hits every path alike
        for key, (_, run) in paths.items():
            t0 = time.perf_counter(); run(); rates[key].append(work / (time.perf_counter() - t0))
        print(f"  run {i + 1}: " + "   ".join(f"{name} {path} {rates[(name, path)][-1]:>9,.0f}" for name, path in paths)
              + " env-steps/s")
    median = {key: float(np.median(r)) for key, r in rates.items()}
    for name in drives:
        c = median[(name, f"C batch ({args.threads} threads)")]
        print(f"{name} drive: median C batch ({args.threads} threads): {c:,.0f} env-steps/s")
        for (n, path), m in median.items():
            if n == name and path.startswith("MJX"):
                print(f"{name} drive: median {path}: {m:,.0f} env-steps/s, ratio MJX / C = {m / c:.2f}")
    if args.with_lapack:
        for (name, path), m in median.items():
            if path.startswith("MJX") and not path.endswith("LAPACK"):
                print(f"{name} drive, {path}: unrolled / LAPACK env-steps/s ratio = {m / median[(name, path + ' LAPACK')]:.2f}")
    if len(drives) == 2:
        for path in dict.fromkeys(p for _, p in paths):
            ratio = median[("dynamic", path)] / median[("kinematic", path)]
            print(f"{path}: dynamic / kinematic env-steps/s ratio = {ratio:.2f}")


if __name__ == "__main__":
    main()
