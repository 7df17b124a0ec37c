"""Whether XLA:CPU divides by a value shared by the batch as it divides by per-trial values.

    python benchmarks/shared_division.py

``x / (y * y + 1e-6)`` for 3,000 trials x 25 walls, compiled as the engine compiles its
rollouts (``numerics.jit``, portable math), three ways: ``y`` a constant of the program,
``y`` data shared by the batch (``vmap`` with ``in_axes=None``), ``y`` per trial. Prints how
many elements differ between them. A shared denominator is compiled as a multiplication by
its reciprocal, a per-trial one as a division, so they round differently: the cause of the
closed-form step's dependence on what shares its batch, before
``closed_form.deepest_contacts`` multiplied by the reciprocal itself (docs/speed.md).
"""

from __future__ import annotations

import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1]))


def main() -> None:
    import jax
    import jax.numpy as jnp
    import numpy as np

    from aspjax import numerics

    numerics.configure_process()
    rng = np.random.default_rng(0)
    x = jnp.asarray(rng.normal(size=(3000, 25)), jnp.float32)
    y = jnp.asarray(rng.uniform(0.5, 2.0, 25), jnp.float32)
    constant = np.asarray(numerics.jit(jax.vmap(lambda x: x / (y * y + 1e-6)))(x))
    shared = np.asarray(numerics.jit(jax.vmap(lambda x, y: x / (y * y + 1e-6), (0, None)))(x, y))
    per_trial = np.asarray(numerics.jit(jax.vmap(lambda x, y: x / (y * y + 1e-6)))(x, jnp.broadcast_to(y, x.shape)))
    reciprocal = np.asarray(numerics.jit(jax.vmap(lambda x, y: x * (1.0 / (y * y + 1e-6))))(x, jnp.broadcast_to(y, x.shape)))
    print(f"{x.size:,} elements; differing: constant vs shared data {int((constant != shared).sum()):,}, "
          f"shared vs per trial {int((shared != per_trial).sum()):,}, "
          f"shared vs per trial times the reciprocal {int((shared != reciprocal).sum()):,}")


if __name__ == "__main__":
    main()
