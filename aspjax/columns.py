"""The names every table and figure shares, with no JAX: trials.csv's metric columns
(docs/metrics.md), how an association rate is printed, and the start poses' labels
(``1, 2, 3`` named, ``r1, r2, ...`` random). The engine and the reports import them from
here."""

from __future__ import annotations

#: The per-trial columns of trials.csv, in order (docs/metrics.md).
METRIC_COLUMNS = (
    "collisions",
    "contact_time_s",
    "explored_area_m2",
    "path_length_m",
    "dead_end_time_s",
    "dead_end_turning_time_s",
    "confined",
    "confined_at_s",
    "mean_conditioned_weight",
    "degree_of_association",
    "trapped",
    "trapped_at_s",
    "collisions_refractory",
    "rest_time_s",
    "free_time_s",
)

#: trials.csv's columns over a paradigm's second phase (after ``phases``' boundary:
#: ``first_seconds`` or ``swap_after``), written only where the sonar's phases have one.
PHASE_COLUMNS = ("collisions_second_phase", "contact_time_second_phase_s")

#: Random start pose i (1-based) has pose number RANDOM_POSE_BASE + i (named poses are 1..k);
#: the number is part of the trial's key, its label (``r1``) is what every file and flag shows.
RANDOM_POSE_BASE = 100


def rate_str(rate) -> str:
    """An association rate as printed everywhere (tables, figures, reports): ``0.001``, ``1``."""
    return f"{float(rate):g}"


def pose_label(pose_number: int) -> str:
    """``1`` for a named start pose, ``r1`` for random start pose 1."""
    return f"r{pose_number - RANDOM_POSE_BASE}" if pose_number > RANDOM_POSE_BASE else str(pose_number)


def parse_pose_label(text: str) -> int:
    """The pose number of a label: ``3`` -> 3, ``r1`` -> RANDOM_POSE_BASE + 1 (argparse type)."""
    import argparse

    try:
        return RANDOM_POSE_BASE + int(text[1:]) if text.startswith("r") else int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"a start pose is a number (1, 2, ...) or r1, r2, ... for random starts, got {text!r}") from None
