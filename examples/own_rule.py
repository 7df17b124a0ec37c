"""A plasticity rule of one's own, run through the engine from Python.

The rule is input-correlation (ICO) learning (Porr & Woergoetter 2006, Neural Computation
18: 1380-1412) as its authors write it, with the signed derivative of the reflex input: a
CS weight grows with the CS times the rise of the reflex's drive and shrinks with its fall.
(The built-in ``ico`` counts only the rise, docs/rules.md; this is the variant to compare
it with.) The rule is the 20 lines between the markers; registering it makes
``rule: {kind: ico_signed}`` a config like any other, run by ``aspjax.sweep.run`` as one
batched rollout.

    python examples/own_rule.py [--seeds 2] [--duration 4.8] [--out sweeps/ico_signed]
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


def ico_signed(rate) -> PlasticityRule:
    """dw_ij = rate c_j sum_k w_ik (u_k(t) - u_k(t-1)): the CS times the change of the
    reflex's drive of hidden unit i (a bump's onset adds, its release takes away)."""

    def init(synapses: Synapses) -> IcoState:
        return IcoState(w=synapses.w_init, touch=jnp.zeros(synapses.w_us.shape[1]))

    def update(state: IcoState, u, c, h, synapses: Synapses) -> IcoState:
        change = synapses.w_us @ (u - state.touch)  # (H,) the change of the reflex's drive
        return IcoState(w=state.w + rate * change[:, None] * c[None, :], touch=u)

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

    register_rule("ico_signed", ico_signed, rate_means="learning rate of ICO learning (signed derivative)")
    config = load_config(args.config, {"rule": {"kind": "ico_signed"}, "seeds": args.seeds, "duration": args.duration,
                                       "chunk_seconds": args.duration})
    results = run(config)
    print(f"rule ico_signed, {len(results.ids)} trials of {config.duration:g} s: mean collisions and conditioned weight per rate")
    for rate in config.rates:
        rows = results.ids.rate == rate
        print(f"  rate {rate:g}: collisions {results.metrics['collisions'][rows].mean():.1f}, "
              f"weight {results.metrics['mean_conditioned_weight'][rows].mean():+.4f}")
    if args.out:
        write_outputs(pathlib.Path(args.out), results)
        print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
