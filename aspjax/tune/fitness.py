"""The tune's objective, stated before any search or calibration run (docs/tune.md): a
group of trials' ``(collisions + contact_weight x contact seconds) / metres driven``, the
sums over its trials; lower is better. Per metre, so that a matrix or a rule cannot score by
stopping the robot (the oracle rule does, docs/rules.md). NumPy only: the search
(:mod:`aspjax.tune.search`) and the rules' calibration (:mod:`aspjax.tune.calibration`) use it.
"""

from __future__ import annotations

import numpy as np

#: The weight of a second in contact against one collision (the tune's default, Training.contact_weight).
CONTACT_WEIGHT = 1.0


def per_metre_fitness(columns: dict, group: np.ndarray, n_groups: int, contact_weight: float = CONTACT_WEIGHT) -> np.ndarray:
    """(n_groups,) each group's (collisions + contact_weight * contact s) per metre driven,
    summed over its trials (``group``: each trial's group index)."""
    cost = np.asarray(columns["collisions"], np.float64) + contact_weight * np.asarray(columns["contact_time_s"], np.float64)
    total = lambda x: np.bincount(group, weights=np.asarray(x, np.float64), minlength=n_groups)
    return total(cost) / np.maximum(total(columns["path_length_m"]), 1e-3)
