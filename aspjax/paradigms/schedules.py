"""The canonical Pavlovian paradigms as schedules of trials (docs/paradigms.md).

Three conditioned stimuli, A, B and X, and one unconditioned stimulus, the US. A trial is
written as in the literature: ``A+`` is A with the US, ``AX-`` the compound AX without it,
``+`` the US alone, ``-`` a trial with nothing. A phase is a list of ``(count, trial)``
pairs, its trials in a random order drawn per seed; a group is a list of phases; a
paradigm is an experimental group, its control group, the test stimulus whose conditioned
response is measured after the last phase, and the direction of the effect (experimental
minus control) the literature reports in animals, with Rescorla and Wagner's prediction.

Every trial is one presentation step followed by one blank step (the inter-trial
interval), so a rule that learns from the US's onset (ICO) sees one onset per trial. Each
presentation's intensity varies from trial to trial: a stimulus of salience s is presented
at s x U(1 - jitter, 1), the US at U(1 - jitter, 1); with the trial order, this is what a
paradigm's noise seed varies. NumPy only: the schedules are data for
:mod:`aspjax.paradigms.battery`'s one program.
"""

from __future__ import annotations

import dataclasses
import zlib

import numpy as np

STIMULI = ("A", "B", "X")  # the conditioned inputs, in the network's input order after the US
SHOWN, ABSENT, OPPOSITE = "shown", "absent", "opposite"
Phase = tuple[tuple[int, str], ...]


@dataclasses.dataclass(frozen=True)
class Paradigm:
    """One paradigm: what its two groups are given, what is tested, what is expected."""

    name: str
    title: str
    experimental: tuple[Phase, ...]
    control: tuple[Phase, ...]
    test: str  # the test stimulus, e.g. "B" or the compound "BX" (a summation test)
    expected: int  # the sign of (experimental - control) in animals; 0: none (the placebo)
    rescorla_wagner: str  # what the Rescorla-Wagner model predicts: SHOWN, ABSENT or OPPOSITE
    source: str  # where the phenomenon and the prediction come from (docs/paradigms.md)
    salience: tuple[tuple[str, float], ...] = ()  # a stimulus's salience where it is not 1
    context: str = ""  # a stimulus present on every trial of both groups (the context cue)
    differs: tuple[int, ...] = (0,)  # the phases in which the groups differ; the others are given alike, draws included

    def groups(self) -> dict[str, tuple[Phase, ...]]:
        """The two groups' phases by name: experimental and control."""
        return {"experimental": self.experimental, "control": self.control}


N, SHORT = 30, 5  # trials of a phase's trial type, and of a short (test-of-learning-speed) phase

PARADIGMS: dict[str, Paradigm] = {p.name: p for p in (
    Paradigm("acquisition", "Acquisition", (((N, "A+"), (N, "-")),), (((N, "A-"), (N, "+")),), "A", +1, SHOWN,
             "Pavlov 1927; the explicitly unpaired control: Rescorla 1967"),
    Paradigm("extinction", "Extinction (A alone after A+)", (((N, "A+"),), ((N, "A-"),)), (((N, "A+"),), ((N, "-"),)), "A", -1, SHOWN,
             "Pavlov 1927; Rescorla & Wagner 1972", differs=(1,)),
    Paradigm("savings", "Reacquisition savings", (((N, "A+"),), ((N, "A-"),), ((SHORT, "A+"),)),
             (((N, "-"),), ((N, "-"),), ((SHORT, "A+"),)), "A", +1, ABSENT,
             "Napier, Macrae & Kehoe 1992; RW's failure: Miller, Barnet & Grahame 1995", differs=(0, 1)),
    Paradigm("blocking", "Blocking (A+ then AB+, test B)", (((N, "A+"),), ((N, "AB+"),)), (((N, "-"),), ((N, "AB+"),)), "B", -1, SHOWN,
             "Kamin 1969; Rescorla & Wagner 1972"),
    Paradigm("overshadowing", "Overshadowing (AB+, B weak, test B)", (((N, "AB+"),),), (((N, "B+"),),), "B", -1, SHOWN,
             "Pavlov 1927; Mackintosh 1976; Rescorla & Wagner 1972", salience=(("B", 0.4),)),
    Paradigm("overshadowing_salient", "Overshadowing, the salient one (AB+, test A)", (((N, "AB+"),),), (((N, "A+"),),), "A", -1, SHOWN,
             "reciprocal overshadowing, smaller for the salient stimulus: Mackintosh 1976; Rescorla & Wagner 1972", salience=(("B", 0.4),)),
    Paradigm("latent_inhibition", "Latent inhibition (A- pre-exposure)", (((N, "A-"),), ((SHORT, "A+"),)),
             (((N, "-"),), ((SHORT, "A+"),)), "A", -1, ABSENT, "Lubow & Moore 1959; RW's failure: Miller, Barnet & Grahame 1995"),
    Paradigm("conditioned_inhibition", "Conditioned inhibition (A+/AX-, test BX)", (((N, "A+"), (N, "AX-"), (N, "B+")),),
             (((N, "A+"), (N, "X-"), (N, "B+")),), "BX", -1, SHOWN, "Pavlov 1927; the summation test: Rescorla 1969"),
    Paradigm("contingency_degradation", "Contingency degradation (US alone added)", (((N, "A+"), (N, "+")),),
             (((N, "A+"), (N, "-")),), "A", -1, SHOWN, "Rescorla 1968; RW through the context cue X: Rescorla & Wagner 1972",
             salience=(("X", 0.5),), context="X"),
    Paradigm("second_order", "Second-order conditioning (A+ then BA-, test B)", (((N, "A+"),), ((N, "AB-"),)),
             (((N, "A+"),), ((N // 2, "A-"), (N // 2, "B-")),), "B", +1, ABSENT,
             "Rizley & Rescorla 1972; RW makes B an inhibitor, which B's own response, floored at the baseline by Eq. 9, "
             "shows as no response: Miller, Barnet & Grahame 1995", differs=(1,)),
    Paradigm("overexpectation", "Overexpectation (A+, B+ then AB+, test A)", (((N, "A+"), (N, "B+")), ((N, "AB+"),)),
             (((N, "A+"), (N, "B+")), ((N, "-"),)), "A", -1, SHOWN, "Rescorla 1970; Kremer 1978", differs=(1,)),
    Paradigm("partial_reinforcement", "Partial reinforcement (A+/A- against A+/-)", (((N, "A+"), (N, "A-")),),
             (((N, "A+"), (N, "-")),), "A", -1, SHOWN, "Gibbs, Latham & Gormezano 1978; Rescorla & Wagner 1972"),
    Paradigm("placebo", "Placebo (both groups alike)", (((N, "A+"), (N, "-")),), (((N, "A+"), (N, "-")),), "A", 0, ABSENT,
             "none: the verdict rule's false alarms (docs/paradigms.md); its groups differ in their draws alone"),
)}
PHENOMENA = tuple(name for name, p in PARADIGMS.items() if p.expected != 0)  # every paradigm but the placebo


def parse_trial(token: str) -> tuple[str, bool]:
    """``"AX-"`` -> (``"AX"``, False): the stimuli of a trial and whether the US comes."""
    if not token or token[-1] not in "+-" or any(s not in STIMULI for s in token[:-1]):
        raise ValueError(f"a trial is stimuli from {''.join(STIMULI)} then + or -, got {token!r}")
    return token[:-1], token[-1] == "+"


def stimulus_vector(stimuli: str, salience: dict[str, float] | None = None) -> np.ndarray:
    """(q,) the conditioned inputs of ``stimuli`` (``"BX"``), each at its salience."""
    salience = salience or {}
    return np.array([salience.get(s, 1.0) if s in stimuli else 0.0 for s in STIMULI], np.float32)


def trial_counts(paradigm: Paradigm) -> dict[str, int]:
    """Trials of each group (their steps are twice as many: each has its blank step)."""
    return {group: sum(n for phase in phases for n, _ in phase) for group, phases in paradigm.groups().items()}


def phase_bounds(phases: tuple[Phase, ...]) -> list[int]:
    """The trial index where each phase after the first begins."""
    return list(np.cumsum([sum(n for n, _ in phase) for phase in phases])[:-1])


def schedule(paradigm: Paradigm, group: str, network: int, seed: int, base_seed: int = 0, jitter: float = 0.2,
             phase_length: float = 1.0, blank_steps: bool = True) -> tuple[np.ndarray, np.ndarray]:
    """One group's steps for one network and noise seed: conditioned inputs (T, q) and the
    US (T,), T = 2 x its trials (its trials without ``blank_steps``). ``phase_length``
    scales every trial count (at least 1 each): the sensitivity runs' other phase lengths.

    A phase's draws (trial order, intensities) come from (``base_seed``, paradigm,
    ``network``, ``seed``, phase) alone, and the group too where the groups differ
    (``Paradigm.differs``): the phases given alike are the same steps in both groups
    (common random numbers); every network has draws of its own, so that the networks, the
    units of the intervals, are independent in their schedules too; and a run's schedule
    does not depend on what else is run."""
    salience = dict(paradigm.salience)
    context = stimulus_vector(paradigm.context, salience)
    steps_c, steps_u = [], []
    for index, phase in enumerate(paradigm.groups()[group]):
        own = zlib.crc32(group.encode()) if index in paradigm.differs else 0
        rng = np.random.default_rng([int(base_seed), zlib.crc32(paradigm.name.encode()), int(network), int(seed), index, own])
        tokens = [token for n, token in phase for _ in range(max(1, round(n * phase_length)))]
        for i in rng.permutation(len(tokens)):
            stimuli, us = parse_trial(tokens[i])
            c = np.maximum(stimulus_vector(stimuli, salience), context)
            steps_c += [c * rng.uniform(1.0 - jitter, 1.0, len(STIMULI)).astype(np.float32)] + [np.zeros(len(STIMULI), np.float32)] * blank_steps
            steps_u += [np.float32(rng.uniform(1.0 - jitter, 1.0)) if us else np.float32(0.0)] + [np.float32(0.0)] * blank_steps
    return np.stack(steps_c), np.asarray(steps_u, np.float32)
