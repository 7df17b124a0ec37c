"""The ``rule:`` section of a sweep config: which plasticity rule every trial runs
(:data:`aspjax.plasticity.RULES`) and its parameters, validated like every config section
(:mod:`aspjax.decoding`). Not imported by ``aspjax.plasticity`` itself, which stays JAX only."""

from __future__ import annotations

import dataclasses

from aspjax.decoding import data_field, require, structure_field
from aspjax.plasticity.rules import RULES, resolve_parameters


@dataclasses.dataclass(frozen=True)
class RuleConfig:
    """The plasticity rule of every trial (:data:`aspjax.plasticity.RULES`, docs/rules.md):
    its kind, and its parameters besides the rate (the sweep's ``rates`` are each trial's
    rate, in the rule's own meaning). A parameter left null takes its kind's default; one
    the kind does not have is an error."""

    kind: str = structure_field("asp")  # a kind of aspjax.plasticity.RULES (docs/rules.md), or one registered from Python
    dissociation_rate: float | None = data_field(None)  # asp only: beta of the CS-without-US term; null: 0 (Eq. 8 as published)

    def __post_init__(self):
        require(self.kind in RULES, "kind", f"has unknown value {self.kind!r}; valid: {', '.join(RULES)}")
        allowed = RULES[self.kind].parameters
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            if f.name == "kind" or value is None:
                continue
            require(f.name in allowed, f.name, f"is not a parameter of rule {self.kind!r} (its parameters: {', '.join(allowed) or 'none'})")
            _, low, high = allowed[f.name]
            require(low <= value <= high, f.name, f"has value {value!r} outside [{low:g}, {high:g}]")

    def parameters(self) -> dict[str, float]:
        """The kind's parameters with their values: given, else the kind's defaults."""
        given = {f.name: getattr(self, f.name) for f in dataclasses.fields(self) if f.name != "kind" and getattr(self, f.name) is not None}
        return resolve_parameters(self.kind, given)

    @property
    def label(self) -> str:
        """``asp``, ``asp beta=0.01``, ``hebbian``: how files and figures name the rule."""
        beta = "" if self.dissociation_rate is None else f" beta={self.dissociation_rate:g}"
        return self.kind + beta

    @property
    def is_eq8(self) -> bool:
        """ASP as the paper publishes it (Eq. 8, no dissociation term)."""
        return self.kind == "asp" and self.parameters()["dissociation_rate"] == 0.0

    @property
    def rate_means(self) -> str:
        """What a sweep's rate means for this kind (the rule's ``rate_means``, docs/rules.md)."""
        return RULES[self.kind].rate_means
