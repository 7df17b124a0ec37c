"""Pavlov's bell and food with aspjax.plasticity's rules, in a network of one's own.

A tiny network is trained (optax, backprop) to salivate to food, the unconditioned
stimulus u. A bell, the conditioned stimulus c, is then added as a second input with
zero weight (w' = 0), as the paper does for its robot's distance sensors. The bell is
rung together with food for a number of trials (acquisition, Eqs. 3 and 6), then food
is given without the bell (extinction, Eqs. 4 and 7). The conditioned response is
the network's output to the bell alone, with the Eq. 9 clamp.

The plasticity rule is a plug-in (``aspjax.plasticity.rules``: ``init`` / ``update``),
built inside ``jax.vmap`` from each run's rate, so the three rates run as one jitted
program; ``--rule`` picks another of the built-in rules.

    python examples/pavlov.py [--rule asp] [--out pavlov.png]
"""

from __future__ import annotations

import argparse

import jax
import jax.numpy as jnp
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import optax

from aspjax.plasticity import RULES, Synapses, clamp_net, net_bounds, target_weights

HIDDEN = 4
ACQUISITION_TRIALS = 60
EXTINCTION_TRIALS = 60
RATES = (0.02, 0.1, 0.3)
SENSITIVITY = jnp.array([[1.0]])  # the bell is sensitive to food only


def train_reflex(key: jax.Array, steps: int = 1500):
    """Backprop on the unconditioned reflex: food 0 -> salivation 0, food 1 -> 1."""
    k1, k2 = jax.random.split(key)
    params = {
        "w_us": jax.random.normal(k1, (HIDDEN, 1)),
        "b": jnp.zeros(HIDDEN),
        "v": jax.random.normal(k2, (HIDDEN,)) * 0.5,
        "c": jnp.zeros(()),
    }
    food, saliva = jnp.array([[0.0], [1.0]]), jnp.array([0.0, 1.0])

    def loss(p):
        out = jnp.tanh(food @ p["w_us"].T + p["b"]) @ p["v"] + p["c"]
        return jnp.mean((out - saliva) ** 2)

    opt = optax.adam(0.02)

    def step(carry, _):
        p, s = carry
        g = jax.grad(loss)(p)
        upd, s = opt.update(g, s, p)
        return (optax.apply_updates(p, upd), s), None

    (params, _), _ = jax.lax.scan(step, (params, opt.init(params)), None, length=steps)
    return params


def run(params, rate, kind: str = "asp"):
    """Acquisition then extinction under the rule ``kind`` at ``rate``; returns the bell
    weights and the bell-alone response per trial."""
    w_init = jnp.zeros((HIDDEN, 1))  # the bell is appended with zero weight
    synapses = Synapses(w_us=params["w_us"], w_init=w_init, w_target=target_weights(params["w_us"], SENSITIVITY),  # Eq. 5
                        sensitivity=SENSITIVITY)
    lo, hi = net_bounds(jnp.concatenate([params["w_us"], w_init], axis=1), params["b"])  # Eq. 9
    rule = RULES[kind].build(rate)

    def response_to_bell(w):
        net = clamp_net(w[:, 0] * 1.0 + params["b"], lo, hi)
        return jnp.tanh(net) @ params["v"] + params["c"]

    schedule = jnp.concatenate([jnp.ones(ACQUISITION_TRIALS), jnp.zeros(EXTINCTION_TRIALS)])

    def trial(state, bell):
        food, bell = jnp.array([1.0]), jnp.array([bell])
        hidden = jnp.tanh(clamp_net(params["w_us"] @ food + state.w @ bell + params["b"], lo, hi))
        state = rule.update(state, food, bell, hidden, synapses)
        return state, (state.w[:, 0], response_to_bell(state.w))

    _, (weights, responses) = jax.lax.scan(trial, rule.init(synapses), schedule)
    return weights, responses


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="pavlov.png", help="PNG to write")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--rule", default="asp", choices=[k for k in RULES if k not in ("none", "oracle")], help="the plasticity rule")
    args = parser.parse_args()

    params = train_reflex(jax.random.key(args.seed))
    baseline = float(jnp.tanh(params["b"]) @ params["v"] + params["c"])
    fig, (ax_w, ax_r) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    trials = jnp.arange(1, ACQUISITION_TRIALS + EXTINCTION_TRIALS + 1)
    runs = jax.jit(jax.vmap(run, in_axes=(None, 0, None)), static_argnums=2)  # every rate in one program
    all_weights, all_responses = runs(params, jnp.asarray(RATES), args.rule)
    for rate, weights, responses in zip(RATES, all_weights, all_responses):
        line = ax_w.plot(trials, weights[:, 0], label=f"rate {rate}")[0]
        ax_w.plot(trials, weights[:, 1:], color=line.get_color(), alpha=0.35, lw=0.8)
        ax_r.plot(trials, responses, color=line.get_color(), label=f"rate {rate}")
    ax_w.axvspan(0.5, ACQUISITION_TRIALS + 0.5, color="tab:orange", alpha=0.08, label="bell + food")
    ax_w.set_ylabel("bell weights w_i,bell")
    ax_w.legend(fontsize=8)
    ax_r.axvspan(0.5, ACQUISITION_TRIALS + 0.5, color="tab:orange", alpha=0.08)
    ax_r.axhline(baseline, color="grey", ls=":", label="no stimulus")
    ax_r.axhline(1.0, color="k", ls="--", lw=0.8, label="response to food")
    ax_r.set_ylabel("salivation to the bell alone")
    ax_r.set_xlabel("trial (acquisition, then food without the bell)")
    ax_r.legend(fontsize=8)
    fig.suptitle("Pavlov's bell with ASP (Eq. 8, clamp of Eq. 9)" if args.rule == "asp" else f"Pavlov's bell with the rule {args.rule} (clamp of Eq. 9)")
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
