"""The held-out test of a population of searches: every search's learned matrix, the same
matrix with its distractor rows set to zero, Table 1 and the uniform matrix, each at the
training rate on geometries never trained on, over the experiment's reflex networks x
random starts, and Table 1 at AR 0, as ONE study through the sweep's own run path
(:func:`aspjax.sweep.run`: matrices and geometries are per-trial data of one program,
and a (network, start, seed) draws the same noise under every matrix). What is judged
from it is :mod:`aspjax.tune.population`'s; this module makes the study's config and
reads its per-trial distractor measures from the traces.
"""

from __future__ import annotations

import csv
import pathlib

import numpy as np

from aspjax.columns import pose_label, rate_str
from aspjax.train.network import N_SONAR, N_TOUCH
from aspjax.tune.config import TuneConfig, experiment_keys

#: The matrix names of the held-out study, per search k: learned k and zeroed k (its distractor rows 0).
FIXED = ("table1", "uniform")
#: distractors.csv's measures, per trial (:func:`distractor_measures`).
DISTRACTOR_MEASURES = ("distractor_weight", "speed_change", "turn_change")


def matrix_names(searches: tuple[int, ...]) -> list[str]:
    """Every matrix of the held-out study: learned<k>, zeroed<k> per search, then Table 1 and uniform."""
    return [f"{kind}{k}" for kind in ("learned", "zeroed") for k in searches] + list(FIXED)


def zeroed(matrix: np.ndarray) -> np.ndarray:
    """The matrix with the distractors' rows (after the 16 sonars) set to zero."""
    out = np.array(matrix, np.float64)
    out[N_SONAR:] = 0.0
    return out


def heldout_raw(tune: TuneConfig, searches: tuple[int, ...], learned: np.ndarray) -> dict:
    """The held-out study as a sweep config mapping (written to ``heldout/config.yaml``, so
    ``aspjax-sweep`` reruns it): the experiment's keys and a named variant per matrix and
    held-out geometry at the experiment's non-zero rates, and ``ar0 <geometry>`` (Table 1 at
    rate 0, where no matrix acts) when 0 is one of them and one other is."""
    raw = experiment_keys(tune.experiment)
    base = tune.experiment
    raw["name"] = "heldout"
    rows = lambda m: [[round(float(v), 6) for v in row] for row in m]
    matrices = {f"learned{k}": rows(m) for k, m in zip(searches, learned)}
    matrices.update({f"zeroed{k}": rows(zeroed(m)) for k, m in zip(searches, learned)})
    matrices.update({m: m for m in FIXED})
    rates = [r for r in base.rates if r > 0]
    raw["rates"] = rates
    variants = [{"name": f"{m} {g.label(base)}", "sensitivity": matrices[m], **g.world()}
                for m in matrix_names(searches) for g in tune.heldout.geometries]
    if 0.0 in base.rates and len(rates) == 1:  # a study's variants run as many rates each
        variants += [{"name": f"ar0 {g.label(base)}", "sensitivity": "table1", "rates": [0.0], **g.world()} for g in tune.heldout.geometries]
    raw["variants"] = {"named": variants}
    return raw


def report_rate(tune: TuneConfig, learned_rates: np.ndarray) -> float:
    """The rate the verdict reads: the training rate, or with ``search_rate`` the experiment's
    rate nearest (in log) to the searches' median learned one."""
    rates = [r for r in tune.sweep().rates if r > 0]
    if not tune.search.search_rate:
        return tune.training.rate
    target = float(np.median(np.log10(learned_rates)))
    return min(rates, key=lambda r: abs(np.log10(r) - target))


def distractor_measures(res) -> dict[str, np.ndarray]:
    """Per trial, from the traces (every ``record_every``-th step): the distractors'
    conditioned weights at the end, per input, relative to a bumper's trained weights (1: a
    distractor drives the hidden units as a bumper does); and the change of the wheel-speed
    sum (``speed_change``) and of the turning rate |left - right| (``turn_change``, rad/s)
    while a distractor is on, no bumper touching, against while none is on (NaN where a
    trial has no such moment). Empty without distractors."""
    if "distractor" not in res.traces:
        return {}
    net = res.networks[0][0]
    n_d = res.configs[0].distractors.count
    bumper = np.linalg.norm(np.asarray(net.w1)[:, :N_TOUCH]) / np.sqrt(N_TOUCH)
    weight = np.asarray(res.traces["distractor_weight"][:, -1], np.float64) / np.sqrt(n_d) / bumper
    on = np.asarray(res.traces["distractor"]) > 0.5
    free = ~np.asarray(res.traces["touching"]).astype(bool)

    def change(x):
        mean_where = lambda m: np.where(m.sum(1) > 0, (x * m).sum(1) / np.maximum(m.sum(1), 1), np.nan)
        return mean_where(on & free) - mean_where(~on & free)

    return {"distractor_weight": weight, "speed_change": change(np.asarray(res.traces["speed_sum"], np.float64)),
            "turn_change": change(np.abs(np.asarray(res.traces["turn"], np.float64)))}


def write_distractors_csv(path: pathlib.Path, res, measures: dict[str, np.ndarray]) -> None:
    """heldout/distractors.csv: per trial (trials.csv's order and identity) the distractor measures."""
    ids = res.ids
    with open(path, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(["variant", "trial", "network", "start_pose", "rate", "seed", *DISTRACTOR_MEASURES])
        for i in range(len(ids)):
            net = "" if ids.network is None else int(ids.network[i])
            w.writerow([res.names[ids.variant[i]], i, net, pose_label(int(ids.pose_number[i])), rate_str(ids.rate[i]), int(ids.seed[i]),
                        *(("" if not np.isfinite(measures[m][i]) else f"{measures[m][i]:.6g}") for m in DISTRACTOR_MEASURES)])


def read_distractors_csv(path: pathlib.Path) -> dict[str, np.ndarray]:
    """distractors.csv's measures, per trial in trials.csv's order (NaN where empty); {} if absent."""
    if not path.exists():
        return {}
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return {m: np.array([float(r[m]) if r[m] != "" else np.nan for r in rows]) for m in DISTRACTOR_MEASURES}


def plot_matrices(path: pathlib.Path, learned: np.ndarray, table1: np.ndarray) -> None:
    """The K learned matrices' mean and spread (std over searches) of each entry beside Table
    1, as the paper prints it (rows u1..u5, columns c1.. then the distractors D1..)."""
    from aspjax.figure import subplots

    q = learned.shape[1]
    panels = [(learned.mean(0), f"mean of the {len(learned)} searches' learned matrices", 1.0),
              (learned.std(0), "spread: std of each entry over the searches", 0.5), (table1, "Table 1 (the paper)", 1.0)]
    fig, axes = subplots(3, 1, figsize=(max(7, 0.45 * q + 2), 6.6), sharex=True)
    for ax, (m, title, top) in zip(axes, panels):
        im = ax.imshow(m.T, vmin=0, vmax=top, cmap="viridis", aspect="auto")
        ax.set_yticks(range(N_TOUCH), [f"u{k + 1}" for k in range(N_TOUCH)])
        ax.set_title(title, fontsize=9, loc="left")
        for (j, k), v in np.ndenumerate(m):
            ax.text(j, k, f"{v:.1f}".lstrip("0") if v > 0.05 else "", ha="center", va="center", fontsize=6, color="w" if v < 0.6 * top else "k")
        fig.colorbar(im, ax=ax, shrink=0.8)
    labels = [f"c{j + 1}" if j < N_SONAR else f"D{j - N_SONAR + 1}" for j in range(q)]
    axes[-1].set_xticks(range(q), labels, fontsize=7)
    fig.suptitle("Sensitivity matrix S (Eq. 5): rows touch sensors, columns distance sensors (D: distractors)", fontsize=10)
    fig.savefig(path, dpi=110)


def plot_fitness(path: pathlib.Path, histories: list[dict], training: list[dict]) -> None:
    """fitness.png: each search's population mean and best per generation; the final matrices on fresh training draws."""
    from aspjax.figure import subplots

    fig, ax = subplots(figsize=(7, 4))
    for i, h in enumerate(histories):
        ax.plot(h["generation"], h["mean"], color="C0", lw=0.8, alpha=0.7, label="population mean, each search" if i == 0 else None)
        ax.plot(h["generation"], h["best"], color="C1", lw=0.8, alpha=0.7, label="population best, each search" if i == 0 else None)
    for t, style in zip([t for t in training if t["matrix"] in FIXED], ("--", ":")):
        ax.axhline(t["fitness"], color="k", ls=style, lw=0.8, label=f"{t['matrix']}, fresh training draws")
    learned = [t["fitness"] for t in training if t["matrix"].startswith("learned")]
    if learned:
        ax.axhline(float(np.median(learned)), color="k", lw=0.8, label="learned (median search), fresh training draws")
    ax.set_xlabel("generation")
    ax.set_ylabel("mean over trials of log((1 + collisions + contact s) / m)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
