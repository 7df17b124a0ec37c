"""A plasticity rule of one's own, run through the engine from Python.

The rule is input-correlation (ICO) learning (Porr & Woergoetter 2006, Neural Computation
18: 1380-1412), the differential Hebbian rule of robot obstacle-avoidance conditioning: a
CS weight grows with the CS times the rise of the reflex input, so a distance reading
that comes just before a bump takes over the bump's drive of each hidden unit. The rule
is the 20 lines between the markers; registering it makes ``rule: {kind: ico}`` a config
like any other, run by ``aspjax.sweep.run`` as one batched rollout.

    python examples/own_rule.py [--seeds 2] [--duration 4.8] [--out sweeps/ico]
"""

from __future__ import annotations

import argparse
import pathlib
from typing import NamedTuple

import jax
import jax.numpy as jnp

from aspjax.plasticity import PlasticityRule, Synapses, register_rule


# --- the rule ------------------------------------------------------------------------
class IcoState(NamedTuple):
    w: jax.Array  # (H, q) conditioned weights (every rule's state has them as ``w``)
    touch: jax.Array  # (p,) last step's unconditioned inputs, for their rise


def ico(rate) -> PlasticityRule:
    """dw_ij = rate c_j sum_k w_ik max(0, u_k(t) - u_k(t-1)): the CS times the rise of the
    reflex's drive of hidden unit i (no decay: each bump onset adds to it)."""

    def init(synapses: Synapses) -> IcoState:
        return IcoState(w=synapses.w_init, touch=jnp.zeros(synapses.w_us.shape[1]))

    def update(state: IcoState, u, c, h, synapses: Synapses) -> IcoState:
        rise = synapses.w_us @ jnp.maximum(u - state.touch, 0.0)  # (H,) the reflex's new drive
        return IcoState(w=state.w + rate * rise[:, None] * c[None, :], touch=u)

    return PlasticityRule(init, update)
# --- end of the rule -----------------------------------------------------------------


def main(argv=None) -> None:
    from aspjax.sweep import load_config, run, write_outputs

    root = pathlib.Path(__file__).resolve().parents[1]
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--config", default=str(root / "configs" / "smoke.yaml"), help="the set-up (its rule is replaced)")
    parser.add_argument("--seeds", type=int, default=2)
    parser.add_argument("--duration", type=float, default=4.8, help="simulated seconds per trial")
    parser.add_argument("--out", help="also write the run's files (trials.csv, summary.md, figures) here")
    args = parser.parse_args(argv)

    register_rule("ico", ico, rate_means="learning rate of ICO learning")
    config = load_config(args.config, {"rule": {"kind": "ico"}, "seeds": args.seeds, "duration": args.duration,
                                       "chunk_seconds": args.duration})
    results = run(config)
    print(f"rule ico, {len(results.ids)} trials of {config.duration:g} s: mean collisions and conditioned weight per rate")
    for rate in config.rates:
        rows = results.ids.rate == rate
        print(f"  rate {rate:g}: collisions {results.metrics['collisions'][rows].mean():.1f}, "
              f"weight {results.metrics['mean_conditioned_weight'][rows].mean():+.4f}")
    if args.out:
        write_outputs(pathlib.Path(args.out), results)
        print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
