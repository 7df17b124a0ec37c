"""The canonical Pavlovian paradigms as schedules of trials (docs/paradigms.md).

Three conditioned stimuli, A, B and X, and one unconditioned stimulus, the US. A trial is
written as in the literature: ``A+`` is A with the US, ``AX-`` the compound AX without it,
``+`` the US alone, ``-`` a trial with nothing. A trial of several presentation steps
chains them with ``>``, ``_`` for a step with nothing, the US (``+``) on the last step:
``B>A-`` is B then A (a serial compound), ``A>A+`` A with the US at its second step (delay
conditioning), ``A>_+`` A, then the US after it has gone (trace conditioning). A phase is
a list of ``(count, trial)`` pairs, its trials in a random order drawn per seed; a group
is a list of phases; a paradigm is an experimental group, its control group, the test
stimulus whose conditioned response is measured after the last phase, the direction of
the effect (experimental minus control) the literature reports in animals, with Rescorla
and Wagner's prediction, and what its measure presupposes of an earlier phase
(:class:`Requirement`).

Every trial's steps are followed by one blank step (the inter-trial interval), so a rule
that learns from the US's onset (ICO) sees one onset per trial. Each presentation's
intensity varies from step to step: a stimulus of salience s is presented at
s x U(1 - jitter, 1), the US at U(1 - jitter, 1); with the trial order, this is what a
paradigm's noise seed varies. NumPy only: the schedules are data for
:mod:`aspjax.paradigms.battery`'s one program.
"""

from __future__ import annotations

import dataclasses
import zlib
from typing import NamedTuple

import numpy as np

STIMULI = ("A", "B", "X")  # the conditioned inputs, in the network's input order after the US
SHOWN, ABSENT, OPPOSITE = "shown", "absent", "opposite"
NOT_MODELLED = "not modelled"  # Rescorla and Wagner's trial-level model says nothing of time within a trial
ACQUIRED, LOWERED = "acquired", "lowered"
Phase = tuple[tuple[int, str], ...]


@dataclasses.dataclass(frozen=True)
class Requirement:
    """What a paradigm's measure presupposes of an earlier phase, in the experimental group:
    the CR to ``stimulus`` at the end of phase ``phase`` at least the margin (``acquired``),
    or that phase lowering it by at least the margin (``lowered``: the CR at its end minus
    the CR at the end of the phase before). Where it does not hold (the 99 % interval read
    as a verdict's), the paradigm's verdict is ``n/a (missing)``: savings without an
    extinction measures the absence of extinction, not savings."""

    stimulus: str
    phase: int
    change: str  # ACQUIRED or LOWERED
    missing: str  # why the verdict is n/a, e.g. "no extinction"


@dataclasses.dataclass(frozen=True)
class Paradigm:
    """One paradigm: what its two groups are given, what is tested, what is expected."""

    name: str
    title: str
    experimental: tuple[Phase, ...]
    control: tuple[Phase, ...]
    test: str  # the test stimulus, e.g. "B" or the compound "BX" (a summation test)
    expected: int  # the sign of (experimental - control) in animals; 0: none (the placebo)
    rescorla_wagner: str  # what the Rescorla-Wagner model predicts: SHOWN, ABSENT, OPPOSITE or NOT_MODELLED
    source: str  # where the phenomenon and the prediction come from (docs/paradigms.md)
    salience: tuple[tuple[str, float], ...] = ()  # a stimulus's salience where it is not 1
    context: str = ""  # a stimulus present on every trial of both groups (the context cue)
    differs: tuple[int, ...] = (0,)  # the phases in which the groups differ; the others are given alike, draws included
    requires: Requirement | None = None  # what the measure presupposes of an earlier phase
    common_draws: bool = True  # False: the groups' draws differ in the differing phases even where their trials line up (the placebo)

    def groups(self) -> dict[str, tuple[Phase, ...]]:
        """The two groups' phases by name: experimental and control."""
        return {"experimental": self.experimental, "control": self.control}

    def shares_draws(self, index: int) -> bool:
        """Whether phase ``index`` is given with the same draws in both groups: where the
        groups do not differ in it, and where they do but their trials line up one to one
        (the same count of trials of the same number of steps, in the same order of trial
        types), so that trial i of one group is trial i of the other (common random numbers:
        only what the schedules differ in differs)."""
        if index not in self.differs:
            return True
        shape = lambda phase: [len(parse_trial(token)) for n, token in phase for _ in range(n)]
        return self.common_draws and shape(self.experimental[index]) == shape(self.control[index])


N, SHORT = 30, 5  # trials of a phase's trial type, and of a short (test-of-learning-speed) phase
_A_LEARNED = Requirement("A", 0, ACQUIRED, "A not acquired")

PARADIGMS: dict[str, Paradigm] = {p.name: p for p in (
    Paradigm("acquisition", "Acquisition", (((N, "A+"), (N, "-")),), (((N, "A-"), (N, "+")),), "A", +1, SHOWN,
             "Pavlov 1927; the explicitly unpaired control: Rescorla 1967"),
    Paradigm("extinction", "Extinction (A alone after A+)", (((N, "A+"),), ((N, "A-"),)), (((N, "A+"),), ((N, "-"),)), "A", -1, SHOWN,
             "Pavlov 1927; Rescorla & Wagner 1972", differs=(1,), requires=_A_LEARNED),
    Paradigm("savings", "Reacquisition savings", (((N, "A+"),), ((N, "A-"),), ((SHORT, "A+"),)),
             (((N, "-"),), ((N, "-"),), ((SHORT, "A+"),)), "A", +1, ABSENT,
             "Napier, Macrae & Kehoe 1992; RW's failure: Miller, Barnet & Grahame 1995", differs=(0, 1),
             requires=Requirement("A", 1, LOWERED, "no extinction")),
    Paradigm("blocking", "Blocking (A+ then AB+, test B)", (((N, "A+"),), ((N, "AB+"),)), (((N, "-"),), ((N, "AB+"),)), "B", -1, SHOWN,
             "Kamin 1969; Rescorla & Wagner 1972", requires=_A_LEARNED),
    Paradigm("overshadowing", "Overshadowing (AB+, B weak, test B)", (((N, "AB+"),),), (((N, "B+"),),), "B", -1, SHOWN,
             "Pavlov 1927; Mackintosh 1976; Rescorla & Wagner 1972", salience=(("B", 0.4),)),
    Paradigm("overshadowing_salient", "Overshadowing, the salient one (AB+, test A)", (((N, "AB+"),),), (((N, "A+"),),), "A", -1, SHOWN,
             "reciprocal overshadowing, smaller for the salient stimulus: Mackintosh 1976; Rescorla & Wagner 1972", salience=(("B", 0.4),)),
    Paradigm("latent_inhibition", "Latent inhibition (A- pre-exposure)", (((N, "A-"),), ((SHORT, "A+"),)),
             (((N, "-"),), ((SHORT, "A+"),)), "A", -1, ABSENT, "Lubow & Moore 1959; RW's failure: Miller, Barnet & Grahame 1995"),
    Paradigm("conditioned_inhibition", "Conditioned inhibition (A+/AX-, test BX)", (((N, "A+"), (N, "AX-"), (N, "B+")),),
             (((N, "A+"), (N, "X-"), (N, "B+")),), "BX", -1, SHOWN, "Pavlov 1927; the summation test: Rescorla 1969",
             requires=Requirement("B", 0, ACQUIRED, "B not acquired")),
    Paradigm("contingency_degradation", "Contingency degradation (US alone added)", (((N, "A+"), (N, "+")),),
             (((N, "A+"), (N, "-")),), "A", -1, SHOWN, "Rescorla 1968; RW through the context cue X: Rescorla & Wagner 1972",
             salience=(("X", 0.5),), context="X"),
    Paradigm("second_order", "Second-order conditioning, serial (A+ then few B>A-, test B)", (((N, "A+"),), ((SHORT, "B>A-"), (SHORT, "-"))),
             (((N, "A+"),), ((SHORT, "B-"), (SHORT, "A-"))), "B", +1, ABSENT,
             "Rizley & Rescorla 1972 (serial pairings, unpaired control); RW has no second-order conditioning: Miller, Barnet & Grahame 1995",
             differs=(1,), requires=_A_LEARNED),
    Paradigm("simultaneous_pairing", "Conditioned inhibition by simultaneous pairing (A+, X+ then AB-, test BX)",
             (((N, "A+"), (N, "X+")), ((N, "AB-"),)), (((N, "A+"), (N, "X+")), ((N // 2, "A-"), (N // 2, "B-"))), "BX", -1, SHOWN,
             "many simultaneous pairings make B an inhibitor, few a second-order excitor: Yin, Barnet & Miller 1994; Rescorla & Wagner 1972",
             differs=(1,), requires=_A_LEARNED),
    Paradigm("trace", "Trace against delay conditioning (a gap between A and the US)", (((N, "A>_+"),),), (((N, "A>A+"),),), "A", -1,
             NOT_MODELLED, "weaker CRs with a trace interval: Pavlov 1927; Ellison 1964"),
    Paradigm("overexpectation", "Overexpectation, intermixed (A+ / B+ then AB+, test A)", (((N, "A+"), (N, "B+")), ((N, "AB+"),)),
             (((N, "A+"), (N, "B+")), ((N, "-"),)), "A", -1, SHOWN, "Rescorla 1970; Kremer 1978", differs=(1,), requires=_A_LEARNED),
    Paradigm("overexpectation_blocked", "Overexpectation, blocked (B+ then A+ then AB+, test A)", (((N, "B+"),), ((N, "A+"),), ((N, "AB+"),)),
             (((N, "B+"),), ((N, "A+"),), ((N, "-"),)), "A", -1, SHOWN, "each element trained to asymptote alone: Kremer 1978; Rescorla 1970",
             differs=(2,), requires=Requirement("A", 1, ACQUIRED, "A not acquired")),
    Paradigm("partial_reinforcement", "Partial reinforcement (A+/A- against A+/-)", (((N, "A+"), (N, "A-")),),
             (((N, "A+"), (N, "-")),), "A", -1, SHOWN, "Gibbs, Latham & Gormezano 1978; Rescorla & Wagner 1972"),
    Paradigm("reversal", "Reversal (A+ / B- then A- / B+, test A)", (((N, "A+"), (N, "B-")), ((N, "A-"), (N, "B+"))),
             (((N, "A+"), (N, "B-")), ((N, "A+"), (N, "B-"))), "A", -1, SHOWN,
             "discrimination reversal: Pavlov 1927; Mackintosh 1974; Rescorla & Wagner 1972", differs=(1,), requires=_A_LEARNED),
    Paradigm("placebo", "Placebo (both groups alike)", (((N, "A+"), (N, "-")),), (((N, "A+"), (N, "-")),), "A", 0, ABSENT,
             "none: the verdict rule's false alarms (docs/paradigms.md); its groups differ in their draws alone", common_draws=False),
)}
PHENOMENA = tuple(name for name, p in PARADIGMS.items() if p.expected != 0)  # every paradigm but the placebo


def parse_trial(token: str) -> tuple[tuple[str, bool], ...]:
    """``"AX-"`` -> ((``"AX"``, False),), ``"A>_+"`` -> ((``"A"``, False), (``""``, True)):
    a trial's presentation steps, each its stimuli and whether the US comes (the last only)."""
    steps = token[:-1].split(">") if token else []
    if (not token or token[-1] not in "+-" or (len(steps) > 1 and not all(steps))
            or any(s not in STIMULI for step in steps for s in step.replace("_", ""))):
        raise ValueError(f"a trial is steps of stimuli from {''.join(STIMULI)} (or _ for none) joined by >, then + or -, got {token!r}")
    return tuple((step.replace("_", ""), i == len(steps) - 1 and token[-1] == "+") for i, step in enumerate(steps))


def stimulus_vector(stimuli: str, salience: dict[str, float] | None = None) -> np.ndarray:
    """(q,) the conditioned inputs of ``stimuli`` (``"BX"``), each at its salience."""
    salience = salience or {}
    return np.array([salience.get(s, 1.0) if s in stimuli else 0.0 for s in STIMULI], np.float32)


def trial_counts(paradigm: Paradigm) -> dict[str, int]:
    """Trials of each group."""
    return {group: sum(n for phase in phases for n, _ in phase) for group, phases in paradigm.groups().items()}


def phase_bounds(phases: tuple[Phase, ...]) -> list[int]:
    """The trial index where each phase after the first begins."""
    return list(np.cumsum([sum(n for n, _ in phase) for phase in phases])[:-1])


class Steps(NamedTuple):
    """One group's schedule: conditioned inputs ``cs`` (T, q), the US ``us`` (T,),
    ``trial_end`` (T,) True at each trial's last step (its blank step), and ``phase_end``
    (phases,) the index of each phase's last step."""

    cs: np.ndarray
    us: np.ndarray
    trial_end: np.ndarray
    phase_end: np.ndarray


def schedule(paradigm: Paradigm, group: str, network: int, seed: int, base_seed: int = 0, jitter: float = 0.2,
             phase_length: float = 1.0, blank_steps: bool = True) -> Steps:
    """One group's :class:`Steps` for one network and noise seed: each trial's presentation
    steps, then its blank step (none without ``blank_steps``). ``phase_length`` scales every
    trial count (at least 1 each): the sensitivity runs' other phase lengths.

    A phase's draws (trial order, then per step the intensities of the three stimuli and of
    the US, drawn whether presented or not) come from (``base_seed``, paradigm, ``network``,
    ``seed``, phase) alone, and the group too where the groups' draws differ
    (:meth:`Paradigm.shares_draws`): the phases given alike, and the differing phases whose
    trials line up, are the same draws in both groups (common random numbers); every network
    has draws of its own, so that the networks, the units of the intervals, are independent
    in their schedules too; and a run's schedule does not depend on what else is run."""
    salience = dict(paradigm.salience)
    context = stimulus_vector(paradigm.context, salience)
    blank = np.zeros(len(STIMULI), np.float32)
    steps_c, steps_u, ends, phase_end = [], [], [], []
    for index, phase in enumerate(paradigm.groups()[group]):
        own = 0 if paradigm.shares_draws(index) else zlib.crc32(group.encode())
        rng = np.random.default_rng([int(base_seed), zlib.crc32(paradigm.name.encode()), int(network), int(seed), index, own])
        tokens = [token for n, token in phase for _ in range(max(1, round(n * phase_length)))]
        for i in rng.permutation(len(tokens)):
            for stimuli, us in parse_trial(tokens[i]):
                c = np.maximum(stimulus_vector(stimuli, salience), context)
                noise = rng.uniform(1.0 - jitter, 1.0, len(STIMULI) + 1).astype(np.float32)
                steps_c.append(c * noise[:-1])
                steps_u.append(noise[-1] if us else np.float32(0.0))
                ends.append(False)
            if blank_steps:
                steps_c.append(blank)
                steps_u.append(np.float32(0.0))
                ends.append(False)
            ends[-1] = True
        phase_end.append(len(steps_u) - 1)
    return Steps(np.stack(steps_c), np.asarray(steps_u, np.float32), np.asarray(ends), np.asarray(phase_end, np.int64))
