"""The dynamic drive's step, stage by stage, for comparing two instruction sets bit for bit.

    python benchmarks/isa_stages.py gen DIR                        # states to compare on (any mode)
    python benchmarks/isa_stages.py run DIR OUT_a.npz              # portable math: XLA capped at AVX2
    ASPJAX_NATIVE_MATH=1 python benchmarks/isa_stages.py run DIR OUT_b.npz   # XLA's own instruction set
    python benchmarks/isa_stages.py compare OUT_a.npz OUT_b.npz

``gen`` rolls 192 robots of configs/paper_dynamic.yaml for 400 steps with random wheel
speeds and keeps 1,920 states; ``run`` computes, from those states, the traction force,
each stage of ``mjx.step`` (kinematics, mass-matrix factor, collision, constraint rows,
bias forces, smooth acceleration, Newton solve, Euler step) and the env's physics step,
each compiled on its own; ``compare`` says which differ. On the Xeon model 167 of
2026-12-17 every stage agreed between AVX-512 and AVX2, while the whole sweep's chunk
program did not (docs/reproducibility.md). Run it on two processors (the same
DIR copied over) to find where they part.
"""

import pathlib
import pickle
import sys

import jax
import jax.numpy as jnp
import numpy as np
from mujoco.mjx._src import collision_driver, constraint, forward, smooth, solver

from aspjax import numerics
from aspjax.sim import drive, small_linalg
from aspjax.sim import env as env_module
from aspjax.sweep import build, load_config

ROOT = pathlib.Path(__file__).resolve().parents[1]


def compare(a_path: str, b_path: str) -> None:
    a, b = np.load(a_path), np.load(b_path)
    for k in a.files:
        x, y = a[k], b[k]
        diff = (x != y) & ~(np.isnan(x) & np.isnan(y))
        verdict = "same" if not diff.any() else f"DIFFERS in {diff.any(axis=tuple(range(1, x.ndim))).sum()} of {len(x)} states, max abs {np.nanmax(np.abs(x - y)):.3g}"
        print(f"{k:14s} {verdict}")


def main() -> None:
    mode = sys.argv[1]
    if mode == "compare":
        return compare(sys.argv[2], sys.argv[3])
    folder = pathlib.Path(sys.argv[2])
    folder.mkdir(parents=True, exist_ok=True)
    b = build(load_config(ROOT / "configs" / "paper_dynamic.yaml"))
    env = b.env
    model = env.mjx_model.replace(**env.world.model_fields)
    dt = env.config.control_dt / env.config.substeps
    if mode == "gen":
        rng = np.random.default_rng(0)
        n = 192
        poses = jnp.asarray(np.repeat(b.start_poses, n // 3, axis=0), jnp.float32)
        speeds = jnp.asarray(rng.uniform(-6, 6, (400, n, 2)), jnp.float32)

        @jax.jit
        def roll(states, sp):
            def body(s, v):
                s2 = jax.vmap(lambda st, vv: env.step(st, vv, None))(s, v)
                return s2, s2.data
            return jax.lax.scan(body, states, sp)[1]

        datas = roll(jax.vmap(env.reset)(poses), speeds)
        pick = jax.tree_util.tree_map(lambda x: x[::40].reshape((x[::40].shape[0] * x.shape[1],) + x.shape[2:]), datas)
        leaves, tree = jax.tree_util.tree_flatten(pick)
        np.savez(folder / "states.npz", *[np.asarray(x) for x in leaves])
        (folder / "tree.pkl").write_bytes(pickle.dumps(tree))
        np.save(folder / "speeds.npy", np.asarray(speeds[::40].reshape(-1, 2)))
        return
    tree = pickle.loads((folder / "tree.pkl").read_bytes())
    z = np.load(folder / "states.npz")
    data = jax.tree_util.tree_unflatten(tree, [jnp.asarray(z[f"arr_{i}"]) for i in range(len(z.files))])
    speeds = jnp.asarray(np.load(folder / "speeds.npy"))
    res = {"traction": numerics.jit(jax.vmap(lambda q, v, s: drive.traction_force(q, v, s, dt, xp=jnp)))(data.qpos, data.qvel, speeds)}
    d0 = data.replace(qfrc_applied=res["traction"])

    def stages(d):
        with small_linalg.unrolled_cholesky():
            out = {}
            d = smooth.kinematics(model, d)
            out["kinematics"] = d.xpos
            d = smooth.factor_m(model, smooth.crb(model, smooth.com_pos(model, d)))
            out["factor_m"] = d._impl.qLD
            d = collision_driver.collision(model, d)
            out["contact_dist"], out["contact_frame"] = d._impl.contact.dist, d._impl.contact.frame
            d = constraint.make_constraint(model, d)
            out["efc_J"], out["efc_aref"] = d._impl.efc_J, d._impl.efc_aref
            d = forward.fwd_velocity(model, smooth.transmission(model, d))
            out["qfrc_bias"] = d.qfrc_bias
            d = forward.fwd_acceleration(model, forward.fwd_actuation(model, d))
            out["qacc_smooth"] = d.qacc_smooth
            d = solver.solve(model, d)
            out["qacc"], out["efc_force"] = d.qacc, d._impl.efc_force
            d = forward.euler(model, d)
            out["qpos_next"], out["qvel_next"] = d.qpos, d.qvel
            return out

    res.update(numerics.jit(jax.vmap(stages))(d0))
    res["physics_step"] = numerics.jit(jax.vmap(lambda d: env_module.physics_step(model, d).qvel))(d0)
    np.savez(sys.argv[3], **{k: np.asarray(v) for k, v in res.items()})
    print(f"math: {numerics.math_mode()}; wrote {sys.argv[3]}")


if __name__ == "__main__":
    main()
