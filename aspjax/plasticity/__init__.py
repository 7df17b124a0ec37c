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
    hebbian,
    no_plasticity,
    oracle,
    register_rule,
    rescorla_wagner,
)
from aspjax.plasticity.sensitivity import PAPER_TABLE_1, TABLE_1_SENSITIVITY

__all__ = [
    "PAPER_TABLE_1",
    "RULES",
    "TABLE_1_SENSITIVITY",
    "PlasticityRule",
    "RuleKind",
    "Synapses",
    "WeightState",
    "asp",
    "asp_update",
    "association_drive",
    "clamp_net",
    "hebbian",
    "net_bounds",
    "no_plasticity",
    "normalized_sensitivity",
    "oracle",
    "register_rule",
    "rescorla_wagner",
    "target_weights",
]
