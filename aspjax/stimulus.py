"""The conditioned stimulus (CS) of a trial, as one object per kind: the paper's 16 distance
sensors (:class:`Sonar`) or the authors' bell of experiment 1 (:class:`Bell`).

A stimulus owns everything that depends on which CS a trial conditions: its input count q,
its named sensitivity matrix (Eq. 5's S, q x 5), its initial conditioned weights w', how it
reads its inputs c each control step, and its section of a sweep's report (summary.md
lines and figures) and of a replay's frames. Nothing else compares the CS's kind: a
config's ``conditioned: sonar | bell`` names one of :data:`STIMULI`, once.
"""

from __future__ import annotations

import dataclasses
from typing import ClassVar

import jax
import jax.numpy as jnp
import numpy as np

from aspjax.decoding import require, structure_field
from aspjax.plasticity import TABLE_1_SENSITIVITY, table1_mirrored, table1_shuffled
from aspjax.sim import robot
from aspjax.train.network import N_SONAR, N_TOUCH, Params

#: The bell's sensitivity row (docs/modelling.md): a collision on any bumper, split evenly.
#: Every CS of the sonar's ``uniform`` matrix has this row: sensitive to every US, with
#: Table 1's row sum (1), so that w'' (Eq. 5) is the mean of the bumpers' weights.
BELL_UNIFORM_SENSITIVITY = np.full((1, N_TOUCH), 0.2, np.float32)
#: ``fold_in`` data of the distractors' key stream: never a control step (steps < 2**31).
DISTRACTOR_STREAM = 0xFFFFFFFF
BELL_PHASES = ("1 before association", "2 during association", "3 after association", "4 dissociation", "5 after dissociation")


@dataclasses.dataclass(frozen=True)
class BellSchedule:
    """The authors' experiment 1 (shared/FACTS.md): five phases of ``phase_seconds`` each.

    1 before association: the key is pressed ``pressed`` s every ``period`` s;
    2 during association: pressed whenever a collision happens (a bumper touches);
    3 after association: both; 4 dissociation: never pressed; 5 after dissociation:
    pressed ``pressed`` s every ``period`` s, only while there is no collision.
    Time past the fifth phase stays in phase 5.
    """

    phase_seconds: float = 60.0
    period: float = 10.0
    pressed: float = 3.0

    def __post_init__(self):
        require(self.phase_seconds > 0, "phase_seconds", f"must be > 0 seconds, got {self.phase_seconds!r}")
        require(self.period > 0, "period", f"must be > 0 seconds, got {self.period!r}")
        require(0 <= self.pressed <= self.period, "pressed", f"must be in [0, period = {self.period!r}] seconds, got {self.pressed!r}")

    def phase(self, seconds, xp=jnp):
        """Phase index 0..4 at time ``seconds`` (``xp=numpy`` for host arrays)."""
        return xp.clip(xp.floor(seconds / self.phase_seconds), 0, 4).astype(xp.int32)

    def bell(self, seconds: jax.Array, touching: jax.Array) -> jax.Array:
        """1.0 while the key is pressed at ``seconds`` given the current touch state."""
        periodic = jnp.mod(seconds, self.period) < self.pressed
        choices = jnp.stack([periodic, touching, periodic | touching, jnp.bool_(False), periodic & ~touching])
        return choices[self.phase(seconds)].astype(jnp.float32)


@dataclasses.dataclass(frozen=True)
class Distractors:
    """Conditioned inputs unrelated to collisions (the ``distractors:`` section; issue 28's
    superstitions): ``count`` binary inputs appended to the sonars' 16, each on (1) during
    bursts of ``burst`` seconds, a burst on with probability ``probability``, drawn from the
    trial's key alone, independently of the robot and of each other. The network starts
    with zero weights to them (w' = 0), so they change nothing until a rule associates them.
    Nothing about them predicts a collision: a rule that associates them learns a
    superstition (the paper's Section 3)."""

    count: int = 0
    burst: float = 2.0
    probability: float = 0.25

    def __post_init__(self):
        require(0 <= self.count <= 64, "count", f"must be in 0..64, got {self.count!r}")
        require(self.burst > 0, "burst", f"must be > 0 seconds, got {self.burst!r}")
        require(0.0 <= self.probability <= 1.0, "probability", f"must be in [0, 1], got {self.probability!r}")

    def read(self, step: jax.Array, control_dt: float, key: jax.Array) -> jax.Array:
        """(count,) 1.0 while distractor j's burst is on at control step ``step``."""
        burst_steps = max(1, int(round(self.burst / control_dt)))
        key = jax.random.fold_in(jax.random.fold_in(key, DISTRACTOR_STREAM), step // burst_steps)
        return jax.random.bernoulli(key, self.probability, (self.count,)).astype(jnp.float32)


#: The sonar groups a :class:`SonarPhases` names: interleaved halves, so each covers the whole ring.
SONAR_GROUPS = {"all": tuple(range(N_SONAR)), "none": (), "even": tuple(range(0, N_SONAR, 2)), "odd": tuple(range(1, N_SONAR, 2))}


@dataclasses.dataclass(frozen=True)
class SonarPhases:
    """The robot analogues of the conditioning paradigms (the ``phases:`` section;
    docs/paradigms.md): a first phase of ``first_seconds`` in which only the sonars of
    ``first_sonars`` read (the others read 0, to the network and the rule alike) and, with
    ``first_touch_teaches`` false, the rule is given no touch (the reflex still is: a CS
    pre-exposure); after it, every sonar reads and touch teaches. trials.csv's
    ``degree_of_association`` is taken over the sonars of ``test_sonars`` (the test
    stimulus). From ``swap_after`` seconds on, the sonars' wiring is swapped left/right:
    sonar ds_j's input reads what its mirror image ds_(15-j) senses (aspjax.sim.robot's
    layout), so that what was learned is now wrong (reversal learning). With
    ``first_network_blind`` the network's conditioned input reads 0 in the first phase
    while the rule still reads the sonars: the first phase's behaviour, and so its touch,
    is the reflex's alone whatever is learned (blocking with the exposure matched to a
    control without sonars). The phases'
    boundary (``first_seconds``, or ``swap_after``) splits the trial for trials.csv's
    second-phase columns (:data:`aspjax.columns.PHASE_COLUMNS`). Each field changes the
    compiled program."""

    first_seconds: float = structure_field(0.0)  # 0: no first phase
    first_sonars: str = structure_field("all")
    first_touch_teaches: bool = structure_field(True)
    test_sonars: str = structure_field("all")
    swap_after: float | None = structure_field(None)  # None: the wiring is never swapped
    first_network_blind: bool = structure_field(False)  # True: the network's conditioned input is 0 in the first phase

    def __post_init__(self):
        require(self.first_seconds >= 0, "first_seconds", f"must be >= 0 seconds, got {self.first_seconds!r}")
        for key in ("first_sonars", "test_sonars"):
            require(getattr(self, key) in SONAR_GROUPS, key, f"has unknown group {getattr(self, key)!r}; known: {', '.join(SONAR_GROUPS)}")
        require(self.test_sonars != "none", "test_sonars", "must name some sonars (their association is the test)")
        require(self.swap_after is None or self.swap_after > 0, "swap_after", f"must be > 0 seconds (or absent), got {self.swap_after!r}")
        require(not self.first_network_blind or self.first_seconds > 0, "first_network_blind", "needs a first phase (first_seconds > 0)")
        require(self.swap_after is None or self.first_seconds in (0, self.swap_after), "swap_after",
                f"must be first_seconds ({self.first_seconds:g}) where both are set: the phases have one boundary")

    @property
    def active(self) -> bool:
        """Whether the phases change anything: a first phase, a swap, or only some sonars tested."""
        return self.first_seconds > 0 or self.test_sonars != "all" or self.swap_after is not None

    @property
    def boundary_seconds(self) -> float:
        """Where the second phase begins (0: no phases)."""
        return self.swap_after if self.swap_after is not None else self.first_seconds

    def in_first(self, step: jax.Array, control_dt: float) -> jax.Array:
        """True while ``step`` lies in the first phase."""
        return step < int(round(self.first_seconds / control_dt))


@dataclasses.dataclass(frozen=True)
class Sonar:
    """The paper's CS: the 16 distance sensors, raw / 1024 (q = 16), conditioned from the
    network's own zero distance weights. From ``blind_after`` seconds on they read 0 (the
    sensor-loss experiment, docs/extinction.md). ``distractors`` appends inputs unrelated
    to collisions (q = 16 + their count), with zero rows in Table 1."""

    blind_after: float | None = None
    distractors: Distractors = Distractors()
    phases: SonarPhases = SonarPhases()

    kind: ClassVar[str] = "sonar"
    takes_distractors: ClassVar[bool] = True
    takes_phases: ClassVar[bool] = True
    # the paper's Table 1; every CS to every US; Table 1's rows mirrored or shuffled across the sonars (ablations)
    named_sensitivities: ClassVar[tuple[str, ...]] = ("table1", "uniform", "table1_mirrored", "table1_shuffled")

    @classmethod
    def configured(cls, blind_after: float | None = None, bell: BellSchedule | None = None,
                   distractors: Distractors | None = None, phases: SonarPhases | None = None) -> "Sonar":
        """The stimulus a sweep config's keys describe (``bell`` is not the sonar's)."""
        return cls(blind_after, distractors or Distractors(), phases or SonarPhases())

    @property
    def n_inputs(self) -> int:
        """q: the 16 sonars and the distractors."""
        return N_SONAR + self.distractors.count

    def named_matrix(self, name: str = "table1") -> np.ndarray:
        """S (q, 5): Table 1 (the distractors' rows zero), ``uniform`` (every row
        :data:`BELL_UNIFORM_SENSITIVITY`), or Table 1 ``table1_mirrored`` / ``table1_shuffled``
        (:mod:`aspjax.plasticity.sensitivity`)."""
        if name == "uniform":
            return np.repeat(BELL_UNIFORM_SENSITIVITY, self.n_inputs, axis=0)
        sonars = {"table1": TABLE_1_SENSITIVITY, "table1_mirrored": table1_mirrored(), "table1_shuffled": table1_shuffled()}[name]
        return np.concatenate([np.asarray(sonars, np.float32), np.zeros((self.distractors.count, N_TOUCH), np.float32)])

    @property
    def is_paper_setup(self) -> bool:
        """The paper's own CS: the sonars, never blinded, nothing else."""
        return self.blind_after is None and self.distractors.count == 0 and not self.phases.active

    def initial_weights(self, net: Params) -> jax.Array:
        """w' (H, q): the trained network's distance weights (zero after touch training), and
        zeros for the distractors."""
        w = net.w1[:, N_TOUCH:]
        if self.distractors.count:
            w = jnp.concatenate([w, jnp.zeros((w.shape[0], self.distractors.count), w.dtype)], axis=1)
        return w

    def read(self, step: jax.Array, control_dt: float, touch: jax.Array, sonar: jax.Array, key: jax.Array) -> jax.Array:
        """The inputs c (q,) at control step ``step``: the sonar readings / 1024, 0 once
        blind, then the distractors (drawn from the trial's ``key``)."""
        c = sonar / robot.SONAR_MAX_RESPONSE
        if self.blind_after is not None:
            c = jnp.where(step >= int(round(self.blind_after / control_dt)), 0.0, c)
        if self.phases.swap_after is not None:  # ds_j <- ds_(15 - j): the left and right sonars' wiring swapped
            c = jnp.where(step >= int(round(self.phases.swap_after / control_dt)), c[::-1], c)
        if self.phases.first_seconds > 0 and self.phases.first_sonars != "all":
            seen = np.isin(np.arange(N_SONAR), SONAR_GROUPS[self.phases.first_sonars]).astype(np.float32)
            c = jnp.where(self.phases.in_first(step, control_dt), c * seen, c)
        if self.distractors.count:
            c = jnp.concatenate([c, self.distractors.read(step, control_dt, key)])
        return c

    def boundary_step(self, control_dt: float) -> int:
        """The control step at which the phases' second phase begins (0: no phases)."""
        return int(round(self.phases.boundary_seconds / control_dt))

    def network_view(self, step: jax.Array, control_dt: float, c: jax.Array) -> jax.Array:
        """The conditioned inputs the network is given at ``step`` (Eq. 1): ``c``, or 0 in a
        first phase the network is blind to (:attr:`SonarPhases.first_network_blind`)."""
        if self.phases.first_seconds > 0 and self.phases.first_network_blind:
            return jnp.where(self.phases.in_first(step, control_dt), 0.0, c)
        return c

    def taught_touch(self, step: jax.Array, control_dt: float, touch: jax.Array) -> jax.Array:
        """The touch the plasticity rule is given at ``step``: none in a first phase where
        touch does not teach (:class:`SonarPhases`), else the bumpers as read."""
        if self.phases.first_seconds > 0 and not self.phases.first_touch_teaches:
            return jnp.where(self.phases.in_first(step, control_dt), 0.0, touch)
        return touch

    def measured_target(self, w_init: np.ndarray, w_target: np.ndarray) -> np.ndarray:
        """w'' as ``degree_of_association`` reads it: equal to w' outside the test sonars
        (:attr:`SonarPhases.test_sonars`), so that only they are measured."""
        if self.phases.test_sonars == "all":
            return w_target
        tested = np.isin(np.arange(self.n_inputs), SONAR_GROUPS[self.phases.test_sonars])
        return np.where(tested, np.asarray(w_target), np.asarray(w_init))

    def trace_sample(self, conditioned: jax.Array, weights: jax.Array) -> dict[str, jax.Array]:
        """What a sweep keeps of the distractors every ``record_every``-th step: whether any
        is on, and the norm of their conditioned weights (none without distractors)."""
        if not self.distractors.count:
            return {}
        w = weights[:, N_SONAR:]
        return {"distractor": conditioned[N_SONAR:].max(), "distractor_weight": jnp.sqrt(jnp.sum(w * w))}

    def ray_levels(self, c: np.ndarray) -> np.ndarray:
        """(16,) what each drawn sonar ray shows, in [0, 1]."""
        return np.asarray(c)[:N_SONAR]

    def caption(self, c: np.ndarray) -> str:
        """The replay caption's part for this stimulus: the distractors that fire."""
        on = np.flatnonzero(np.asarray(c)[N_SONAR:] > 0.5)
        return "".join(f"  D{j + 1}" for j in on)


@dataclasses.dataclass(frozen=True)
class Bell:
    """The authors' experiment-1 CS: one binary input, the key press, following ``schedule``
    (q = 1), appended to the network with w' = 0."""

    schedule: BellSchedule = BellSchedule()

    kind: ClassVar[str] = "bell"
    takes_distractors: ClassVar[bool] = False
    takes_phases: ClassVar[bool] = False
    n_inputs: ClassVar[int] = 1
    named_sensitivities: ClassVar[tuple[str, ...]] = ("uniform",)  # BELL_UNIFORM_SENSITIVITY
    is_paper_setup: ClassVar[bool] = False  # the paper's Section 4 conditions the sonars
    phase_names: ClassVar[tuple[str, ...]] = BELL_PHASES

    @classmethod
    def configured(cls, blind_after: float | None = None, bell: BellSchedule | None = None,
                   distractors: Distractors | None = None, phases: SonarPhases | None = None) -> "Bell":
        """The stimulus a sweep config's keys describe (``blind_after``, ``distractors`` and
        ``phases`` are the sonars')."""
        return cls(bell or BellSchedule())

    def named_matrix(self, name: str = "uniform") -> np.ndarray:
        """S (1, 5): the bell's one row, every bumper alike (:data:`BELL_UNIFORM_SENSITIVITY`)."""
        return BELL_UNIFORM_SENSITIVITY

    def initial_weights(self, net: Params) -> jax.Array:
        """w' (H, 1): zero, the bell is a new input."""
        return jnp.zeros((net.w1.shape[0], 1), net.w1.dtype)

    def read(self, step: jax.Array, control_dt: float, touch: jax.Array, sonar: jax.Array, key: jax.Array) -> jax.Array:
        """c (1,): 1 while the key is pressed."""
        return self.schedule.bell(step * control_dt, jnp.any(touch > 0))[None]

    def boundary_step(self, control_dt: float) -> int:
        """0: the bell has no phases."""
        return 0

    def network_view(self, step: jax.Array, control_dt: float, c: jax.Array) -> jax.Array:
        """The network is given the bell as read."""
        return c

    def taught_touch(self, step: jax.Array, control_dt: float, touch: jax.Array) -> jax.Array:
        """The touch the rule is taught: the touch itself (no pre-exposure phase)."""
        return touch

    def measured_target(self, w_init: np.ndarray, w_target: np.ndarray) -> np.ndarray:
        """The targets trials.csv's degree of association is measured against: w'' itself."""
        return w_target

    def trace_sample(self, conditioned: jax.Array, weights: jax.Array) -> dict[str, jax.Array]:
        """Nothing of its own in a sweep's traces."""
        return {}

    def ray_levels(self, c: np.ndarray) -> np.ndarray:
        """The replay's sonar rays: all dark, the sonars are not this trial's CS."""
        return np.zeros(N_SONAR, np.float32)  # the sonars are not this trial's CS

    def caption(self, c: np.ndarray) -> str:
        """The replay caption's part: BELL while the key is pressed."""
        return "  BELL" if c[0] > 0.5 else "      "


#: Either kind (what :func:`aspjax.trial.make_trial` takes).
Stimulus = Sonar | Bell
#: A config's ``conditioned`` value -> its stimulus class.
STIMULI = {cls.kind: cls for cls in (Sonar, Bell)}

__all__ = ["BELL_UNIFORM_SENSITIVITY", "SONAR_GROUPS", "STIMULI", "Bell", "BellSchedule", "Distractors", "Sonar", "SonarPhases", "Stimulus"]
