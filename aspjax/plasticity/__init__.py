"""Artificial synaptic plasticity (Rizzi et al., Section 3) as pure JAX functions."""

from aspjax.plasticity.asp import (
    asp_update,
    association_drive,
    clamp_net,
    net_bounds,
    normalized_sensitivity,
    target_weights,
)
from aspjax.plasticity.sensitivity import PAPER_TABLE_1, TABLE_1_SENSITIVITY

__all__ = [
    "PAPER_TABLE_1",
    "TABLE_1_SENSITIVITY",
    "asp_update",
    "association_drive",
    "clamp_net",
    "net_bounds",
    "normalized_sensitivity",
    "target_weights",
]
