"""Artificial synaptic plasticity (Rizzi et al., Section 3) and the rules it is compared
with, as pure JAX functions: the ASP equations (:mod:`aspjax.plasticity.asp`), Table 1
(:mod:`aspjax.plasticity.sensitivity`) and the plug-in rules (:mod:`aspjax.plasticity.rules`:
``init(synapses) -> state``, ``update(state, u, c, h, synapses) -> state``)."""

from aspjax.plasticity.asp import (
    asp_update,
    association_drive,
    clamp_net,
    net_bounds,
    normalized_sensitivity,
    target_weights,
)
from aspjax.plasticity.rules import (
    RULES,
    PlasticityRule,
    RuleKind,
    Synapses,
    WeightState,
    asp,
    asp_touch_target,
    hebbian,
    ico,
    no_plasticity,
    oracle,
    register_rule,
    rescorla_wagner,
    rescorla_wagner_s,
    rescorla_wagner_touch,
    three_factor,
)
from aspjax.plasticity.sensitivity import PAPER_TABLE_1, TABLE_1_SENSITIVITY, table1_mirrored, table1_shuffled

__all__ = [
    "PAPER_TABLE_1",
    "RULES",
    "TABLE_1_SENSITIVITY",
    "PlasticityRule",
    "RuleKind",
    "Synapses",
    "WeightState",
    "asp",
    "asp_touch_target",
    "asp_update",
    "association_drive",
    "clamp_net",
    "hebbian",
    "ico",
    "net_bounds",
    "no_plasticity",
    "normalized_sensitivity",
    "oracle",
    "register_rule",
    "rescorla_wagner",
    "rescorla_wagner_s",
    "rescorla_wagner_touch",
    "table1_mirrored",
    "table1_shuffled",
    "target_weights",
    "three_factor",
]
