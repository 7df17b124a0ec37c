"""The objectives, stated before any run (docs/tune.md), lower is better. NumPy only.

- :func:`per_metre_fitness`, the rules' calibration's (:mod:`aspjax.tune.calibration`): a
  group of trials' ``(collisions + contact_weight x contact seconds) / metres driven``,
  sums over its trials. Per metre, so that a matrix or a rule cannot score by stopping the
  robot (the oracle rule does, docs/rules.md). A trapping start rules it: one trial with
  3,000 collisions outweighs a hundred ordinary ones.
- :func:`log_cost`, the tune's since issue 55: per trial
  ``log((1 + collisions + contact_weight x contact s) / max(metres, 0.1))``, and a
  candidate's fitness the mean over its trials (:func:`trial_mean`). The log turns a trap's
  factor of 100 into an addend of about 4.6, so the ranking follows the typical start; the
  1 keeps a trial without contact finite; still per metre, so that stopping does not pay
  (a stopped robot scores log 10, one driving 5 m cleanly log 0.2). Because the trials of a
  generation are common to its candidates, the ranking equals that of the mean log ratio to
  any fixed reference on the same trials (the reflex, Table 1): what the held-out verdict
  reports.
"""

from __future__ import annotations

import numpy as np

#: The weight of a second in contact against one collision (the tune's default, Training.contact_weight).
CONTACT_WEIGHT = 1.0
#: Metres below which a trial's path counts as this (a stopped robot is not free of cost).
MIN_PATH_M = 0.1


def per_metre_fitness(columns: dict, group: np.ndarray, n_groups: int, contact_weight: float = CONTACT_WEIGHT) -> np.ndarray:
    """(n_groups,) each group's (collisions + contact_weight * contact s) per metre driven,
    summed over its trials (``group``: each trial's group index)."""
    cost = np.asarray(columns["collisions"], np.float64) + contact_weight * np.asarray(columns["contact_time_s"], np.float64)
    total = lambda x: np.bincount(group, weights=np.asarray(x, np.float64), minlength=n_groups)
    return total(cost) / np.maximum(total(columns["path_length_m"]), 1e-3)


def log_cost(columns: dict, contact_weight: float = CONTACT_WEIGHT) -> np.ndarray:
    """(n,) each trial's log((1 + collisions + contact_weight * contact s) / max(metres, 0.1))."""
    cost = 1.0 + np.asarray(columns["collisions"], np.float64) + contact_weight * np.asarray(columns["contact_time_s"], np.float64)
    return np.log(cost / np.maximum(np.asarray(columns["path_length_m"], np.float64), MIN_PATH_M))


def trial_mean(values: np.ndarray, group: np.ndarray, n_groups: int) -> np.ndarray:
    """(n_groups,) the mean of ``values`` over each group's trials."""
    return np.bincount(group, weights=values, minlength=n_groups) / np.maximum(np.bincount(group, minlength=n_groups), 1)
