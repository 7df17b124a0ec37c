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
from typing import Callable, ClassVar

import jax
import jax.numpy as jnp
import numpy as np

from aspjax.config import require
from aspjax.metrics import rate_str
from aspjax.plasticity import TABLE_1_SENSITIVITY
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


@dataclasses.dataclass(frozen=True)
class Sonar:
    """The paper's CS: the 16 distance sensors, raw / 1024 (q = 16), conditioned from the
    network's own zero distance weights. From ``blind_after`` seconds on they read 0 (the
    sensor-loss experiment, docs/extinction.md). ``distractors`` appends inputs unrelated
    to collisions (q = 16 + their count), with zero rows in Table 1."""

    blind_after: float | None = None
    distractors: Distractors = Distractors()

    kind: ClassVar[str] = "sonar"
    takes_distractors: ClassVar[bool] = True
    named_sensitivities: ClassVar[tuple[str, ...]] = ("table1", "uniform")  # the paper's Table 1; every CS to every US

    @classmethod
    def configured(cls, blind_after: float | None = None, bell: BellSchedule | None = None,
                   distractors: Distractors | None = None) -> "Sonar":
        """The stimulus a sweep config's keys describe (``bell`` is not the sonar's)."""
        return cls(blind_after, distractors or Distractors())

    @property
    def n_inputs(self) -> int:
        """q: the 16 sonars and the distractors."""
        return N_SONAR + self.distractors.count

    def named_matrix(self, name: str = "table1") -> np.ndarray:
        """S (q, 5): Table 1 (the distractors' rows zero), or ``uniform`` (every row
        :data:`BELL_UNIFORM_SENSITIVITY`)."""
        if name == "uniform":
            return np.repeat(BELL_UNIFORM_SENSITIVITY, self.n_inputs, axis=0)
        return np.concatenate([np.asarray(TABLE_1_SENSITIVITY, np.float32), np.zeros((self.distractors.count, N_TOUCH), np.float32)])

    @property
    def is_paper_setup(self) -> bool:
        """The paper's own CS: the sonars, never blinded, nothing else."""
        return self.blind_after is None and self.distractors.count == 0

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
        if self.distractors.count:
            c = jnp.concatenate([c, self.distractors.read(step, control_dt, key)])
        return c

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
        on = np.flatnonzero(np.asarray(c)[N_SONAR:] > 0.5)
        return "".join(f"  D{j + 1}" for j in on)

    def report_lines(self, res) -> list[str]:
        """summary.md's section of this stimulus: collisions and association before and
        after the blinding (none without it)."""
        if self.blind_after is None:
            return []
        cfg, half = res.config, self.blind_after
        t = res.record_times()
        i_half = np.flatnonzero(t <= half)[-1]
        lines = ["", f"## Blinded from {half:g} s: association and collisions before and after", "",
                 "| AR | association at blinding | association at the end | collisions/min before | collisions/min after |", "|---|---|---|---|---|"]
        for rate in cfg.rates:
            sel = res.select(rate=rate)
            a = res.traces["association"][sel]
            c = res.traces["collisions"][sel].astype(np.float64)
            per_min_before = c[:, i_half] / (half / 60.0)
            per_min_after = (c[:, -1] - c[:, i_half]) / ((cfg.duration - half) / 60.0)
            lines.append(f"| {rate_str(rate)} | {a[:, i_half].mean():.2f} ± {a[:, i_half].std():.2f} | {a[:, -1].mean():.2f} ± {a[:, -1].std():.2f} | "
                         f"{per_min_before.mean():.1f} ± {per_min_before.std():.1f} | {per_min_after.mean():.1f} ± {per_min_after.std():.1f} |")
        return lines

    def figures(self) -> dict[str, Callable]:
        """This stimulus's figures of a sweep: file name -> ``plot(path, res)``."""
        return {"dissociation.png": self.plot_dissociation} if self.blind_after is not None else {}

    def plot_dissociation(self, path, res, window_s: float = 15.0) -> None:
        """Association and collisions per minute over time, the blinding marked."""
        from aspjax.figure import subplots

        cfg = res.config
        t = res.record_times()
        per = max(1, int(round(window_s / (cfg.record_every * cfg.control_dt))))
        fig, (ax_a, ax_c) = subplots(2, 1, figsize=(7, 6), sharex=True)
        for rate in cfg.rates:
            sel = res.select(rate=rate)
            line = ax_a.plot(t, res.traces["association"][sel].mean(0), label=f"AR {rate_str(rate)}")[0]
            c = res.traces["collisions"][sel].astype(np.float64).mean(0)
            edges = np.arange(0, len(t) + 1, per)
            cum = np.concatenate([[0.0], c])[np.minimum(edges, len(t))]
            rate_per_min = np.diff(cum) / (per * cfg.record_every * cfg.control_dt / 60.0)
            ax_c.step(t[np.minimum(edges[1:], len(t)) - 1], rate_per_min, where="pre", color=line.get_color())
        for a in (ax_a, ax_c):
            a.axvline(self.blind_after, color="k", ls="--", lw=0.8)
            a.grid(alpha=0.3)
        ax_a.annotate("sonars blinded", (self.blind_after, 0.95), xytext=(5, 0), textcoords="offset points", fontsize=8)
        ax_a.set_ylabel("degree of association")
        ax_a.set_ylim(-0.02, 1.02)
        ax_a.legend(fontsize=8)
        ax_c.set_ylabel(f"collisions / min ({window_s:g} s bins)")
        ax_c.set_yscale("symlog", linthresh=1)
        ax_c.set_ylim(bottom=0)
        ax_c.set_xlabel("time (s)")
        fig.suptitle("Dissociation: distance sensors read 0 after the blinding (mean over start poses and seeds)", fontsize=10)
        fig.tight_layout()
        fig.savefig(path, dpi=110)


@dataclasses.dataclass(frozen=True)
class Bell:
    """The authors' experiment-1 CS: one binary input, the key press, following ``schedule``
    (q = 1), appended to the network with w' = 0."""

    schedule: BellSchedule = BellSchedule()

    kind: ClassVar[str] = "bell"
    takes_distractors: ClassVar[bool] = False
    n_inputs: ClassVar[int] = 1
    named_sensitivities: ClassVar[tuple[str, ...]] = ("uniform",)  # BELL_UNIFORM_SENSITIVITY
    is_paper_setup: ClassVar[bool] = False  # the paper's Section 4 conditions the sonars

    @classmethod
    def configured(cls, blind_after: float | None = None, bell: BellSchedule | None = None,
                   distractors: Distractors | None = None) -> "Bell":
        """The stimulus a sweep config's keys describe (``blind_after`` and ``distractors``
        are the sonars')."""
        return cls(bell or BellSchedule())

    def named_matrix(self, name: str = "uniform") -> np.ndarray:
        return BELL_UNIFORM_SENSITIVITY

    def initial_weights(self, net: Params) -> jax.Array:
        return jnp.zeros((net.w1.shape[0], 1), net.w1.dtype)

    def read(self, step: jax.Array, control_dt: float, touch: jax.Array, sonar: jax.Array, key: jax.Array) -> jax.Array:
        """c (1,): 1 while the key is pressed."""
        return self.schedule.bell(step * control_dt, jnp.any(touch > 0))[None]

    def trace_sample(self, conditioned: jax.Array, weights: jax.Array) -> dict[str, jax.Array]:
        return {}

    def ray_levels(self, c: np.ndarray) -> np.ndarray:
        return np.zeros(N_SONAR, np.float32)  # the sonars are not this trial's CS

    def caption(self, c: np.ndarray) -> str:
        return "  BELL" if c[0] > 0.5 else "      "

    def record_phase(self, res) -> np.ndarray:
        """The schedule's phase of each trace record (its own step's time)."""
        cfg = res.config
        return self.schedule.phase(res.record_times() - cfg.record_every * cfg.control_dt, xp=np)

    def report_lines(self, res) -> list[str]:
        """Per phase of experiment 1: mean speed sum with and without the bell."""
        cfg = res.config
        phase = self.record_phase(res)
        lines = ["", "## Experiment 1 (bell), per phase", "",
                 "Mean sum of the wheel speeds (rad/s) while the bell rings without a collision, and while nothing happens; degree of association at the end of the phase.", "",
                 "| AR | phase | bell, no collision | no bell, no collision | association |", "|---|---|---|---|---|"]
        for rate in cfg.rates:
            sel = res.select(rate=rate)
            for k, name in enumerate(BELL_PHASES):
                m = phase == k
                if not m.any():
                    continue
                spd, bell, touch = res.traces["speed_sum"][sel][:, m], res.traces["conditioned"][sel][:, m] > 0.5, res.traces["touching"][sel][:, m]
                with_bell = spd[bell & ~touch]
                quiet = spd[~bell & ~touch]
                assoc = res.traces["association"][sel][:, np.flatnonzero(m)[-1]].mean()
                fmt = lambda v: f"{v.mean():.2f}" if v.size else "-"
                lines.append(f"| {rate_str(rate)} | {name} | {fmt(with_bell)} | {fmt(quiet)} | {assoc:.2f} |")
        return lines

    def figures(self) -> dict[str, Callable]:
        return {"bell.png": self.plot_bell}

    def plot_bell(self, path, res, seed: int = 0) -> None:
        """Like the authors' figure: sum of wheel speeds, key presses and collisions shaded,
        phases labelled; below, the bell's conditioned weights. One trial per rate."""
        from aspjax.figure import subplots

        cfg = res.config
        seconds = self.schedule.phase_seconds
        t = res.record_times() - cfg.record_every * cfg.control_dt
        n = len(cfg.rates)
        fig, axes = subplots(2 * n, 1, figsize=(12, 3.2 * n), sharex=True, gridspec_kw={"height_ratios": [2, 1] * n})
        for k, rate in enumerate(cfg.rates):
            idx = np.flatnonzero(np.isclose(res.ids.rate, rate) & (res.ids.seed == seed))[0]
            ax, axw = axes[2 * k], axes[2 * k + 1]
            bell = res.traces["conditioned"][idx] > 0.5
            touch = res.traces["touching"][idx].astype(bool)
            ax.fill_between(t, -6, 8, where=bell, color="tab:red", alpha=0.3, lw=0, step="post", label="key pressed (bell)")
            ax.fill_between(t, -6, 8, where=touch, facecolor="none", edgecolor="k", hatch="////", lw=0, step="post", label="collision detected")
            ax.step(t, res.traces["speed_sum"][idx], where="post", color="tab:blue", lw=0.8, label="left + right wheel speed")
            ax.set_ylim(-6, 8)
            ax.set_ylabel("rad/s")
            ax.set_title(f"AR {rate_str(rate)}, seed {seed}", fontsize=9, loc="left")
            axw.plot(t, res.traces["association"][idx], color="tab:purple")
            axw.set_ylabel("assoc.")
            axw.set_ylim(-0.05, 1.05)
            for a in (ax, axw):
                for p in range(1, 5):
                    a.axvline(p * seconds, color="grey", lw=0.8, ls="--")
            if k == 0:
                for p, name in enumerate(["before assoc.", "during assoc.", "after assoc.", "dissociation", "after dissoc."]):
                    ax.annotate(name, ((p + 0.5) * seconds, 7.2), ha="center", fontsize=8)
                ax.legend(loc="lower left", fontsize=7, ncol=3)
        axes[-1].set_xlabel("time (s)")
        fig.suptitle("Experiment 1 (bell), as in the authors' figure; lower panels: degree of association of the bell's weights", fontsize=10)
        fig.tight_layout()
        fig.savefig(path, dpi=100)


#: Either kind (what :func:`aspjax.trial.make_trial` takes).
Stimulus = Sonar | Bell
#: A config's ``conditioned`` value -> its stimulus class.
STIMULI = {cls.kind: cls for cls in (Sonar, Bell)}

__all__ = ["BELL_UNIFORM_SENSITIVITY", "STIMULI", "Bell", "BellSchedule", "Distractors", "Sonar", "Stimulus"]
