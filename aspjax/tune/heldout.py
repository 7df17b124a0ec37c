"""The held-out test: the learned matrix, Table 1 and the uniform matrix, each at the
experiment's rates on geometries never trained on, as ONE study through the sweep's own
run path (:func:`aspjax.sweep.run`: the three matrices and the geometries are per-trial
data of one program), its claims judged by the study's report; AR 0 is the rate-0 trials,
which no matrix changes. Then what the tune adds: ``heldout.csv`` / ``heldout.md``, one
row per matrix (and ``ar0``), and the superstitions: how strongly each matrix associates
the distractors and how the robot's speed changes when one fires.
"""

from __future__ import annotations

import csv
import pathlib

import numpy as np

from aspjax.columns import rate_str
from aspjax.reports import statistics as st
from aspjax.reports.claims import HOLDS
from aspjax.train.network import N_SONAR, N_TOUCH
from aspjax.tune.config import TuneConfig, experiment_keys
from aspjax.tune.search import fitness_of

MATRICES = ("learned", "table1", "uniform")
ROWS = MATRICES + ("ar0",)
METRICS = ("collisions", "contact_time_s", "explored_area_m2", "path_length_m")


def heldout_raw(tune: TuneConfig, learned: np.ndarray) -> dict:
    """The held-out study as a sweep config mapping (written to ``heldout/config.yaml``, so
    ``aspjax-sweep`` reruns it): the experiment's keys (its traces and chunks included) and
    a named variant per matrix and held-out geometry."""
    raw = experiment_keys(tune.experiment)
    base = tune.experiment
    raw["name"] = "heldout"
    matrix = {"learned": [[round(float(v), 6) for v in row] for row in learned], "table1": "table1", "uniform": "uniform"}
    raw["variants"] = {"named": [{"name": f"{m} {g.label(base)}", "sensitivity": matrix[m], **g.world()}
                                 for m in MATRICES for g in tune.heldout.geometries]}
    return raw


def report_rate(tune: TuneConfig, learned_rate: float) -> float:
    """The rate heldout.csv reports: the training rate, or with ``search_rate`` the experiment's
    rate nearest (in log) to the learned one."""
    rates = [r for r in tune.sweep().rates if r > 0]
    if not tune.search.search_rate:
        return tune.training.rate
    return min(rates, key=lambda r: abs(np.log10(r) - np.log10(learned_rate)))


def _claims_held(claims_csv: pathlib.Path) -> dict[str, tuple[int, int]]:
    """variant -> (claims held, claims judged) from the study's claims.csv."""
    out = {}
    with open(claims_csv) as f:
        for row in csv.DictReader(f):
            held, n = out.get(row["variant"], (0, 0))
            out[row["variant"]] = (held + (row["verdict"] in HOLDS), n + 1)
    return out


def superstition(res, rows: np.ndarray) -> dict[str, float]:
    """Of trials ``rows``: the distractors' conditioned weights at the end, per input, relative
    to a bumper's trained weights (1: a distractor drives the hidden units as a bumper does),
    and the mean change of the wheel-speed sum (rad/s) while a distractor is on, neither
    bumper touching, against while none is on."""
    if "distractor" not in res.traces:
        return {}
    net = res.networks[0][0]
    n_d = res.configs[0].distractors.count
    bumper = np.linalg.norm(np.asarray(net.w1)[:, :N_TOUCH]) / np.sqrt(N_TOUCH)
    weight = np.asarray(res.traces["distractor_weight"][rows][:, -1], np.float64) / np.sqrt(n_d) / bumper
    on = np.asarray(res.traces["distractor"][rows]) > 0.5
    free = ~np.asarray(res.traces["touching"][rows]).astype(bool)
    speed = np.asarray(res.traces["speed_sum"][rows], np.float64)
    mean_where = lambda m: np.where(m.sum(1) > 0, (speed * m).sum(1) / np.maximum(m.sum(1), 1), np.nan)
    change = mean_where(on & free) - mean_where(~on & free)
    return {"distractor_weight": float(weight.mean()), "distractor_speed_change": float(np.nanmean(change))}


def heldout_rows(tune: TuneConfig, res, claims_csv: pathlib.Path, rate: float) -> list[dict]:
    """heldout.csv: per matrix (and ar0) and geometry ("all" pooled), the metrics at ``rate``
    (ar0: at 0) as mean, std, median, IQM and the mean's 95 % interval over the units (a
    geometry's start poses; pooled, the (geometry, start) pairs: the two-stage bootstrap),
    the tune's fitness on these trials with its interval, the claims held over the study
    and the superstition measures."""
    held = _claims_held(claims_csv)
    labels = [g.label(tune.sweep()) for g in tune.heldout.geometries]
    ids, metrics, ok = res.ids, res.metrics, ~res.failed
    base_seed = res.config.base_seed
    out = []
    for name in ROWS:
        matrix = "table1" if name == "ar0" else name
        at = 0.0 if name == "ar0" else rate
        for geometry in ["all", *labels]:
            variants = [i for i, v in enumerate(res.names) if v.split(" ", 1)[0] == matrix and (geometry == "all" or v.endswith(geometry))]
            rows = np.flatnonzero(np.isin(ids.variant, variants) & np.isclose(ids.rate, at) & ok)
            row = {"matrix": name, "geometry": geometry, "rate": at, "n": len(rows),
                   "interval_unit": "(geometry, start) pairs" if geometry == "all" else "start poses"}
            row["units"] = len({(int(ids.variant[i]), int(ids.pose_number[i])) for i in rows})
            # the units: every (variant, start) of the group, each with its trials' metrics
            units = []
            for v in variants:
                for pose in res.configs[v].pose_numbers:
                    sel = rows[(ids.variant[rows] == v) & (ids.pose_number[rows] == pose)]
                    units.append(np.stack([np.asarray(metrics[m], np.float64)[sel] for m in METRICS], axis=-1))
            reps = st.resample_arms([units], st.stream(base_seed, "heldout", name, geometry))[:, 0]
            for j, m in enumerate(METRICS):
                x = np.asarray(metrics[m], np.float64)[rows]
                row[f"{m}_mean"], row[f"{m}_std"] = float(x.mean()), float(x.std(ddof=1)) if len(x) > 1 else 0.0
                row[f"{m}_median"], row[f"{m}_iqm"] = float(np.median(x)), float(st.iqm(x))
                row[f"{m}_ci_low"], row[f"{m}_ci_high"] = st.percentile_interval(reps[:, j])
            row["fitness"] = float(fitness_of({m: metrics[m][rows] for m in METRICS}, np.zeros(len(rows), np.int64), 1,
                                              tune.training.contact_weight)[0])
            w = tune.training.contact_weight
            with np.errstate(all="ignore"):
                fit = (reps[:, 0] + w * reps[:, 1]) / np.maximum(reps[:, 3], 1e-3)
            row["fitness_ci_low"], row["fitness_ci_high"] = st.percentile_interval(fit)
            k = [held[res.names[v]] for v in variants] if name != "ar0" else []
            row["claims_held"] = f"{sum(a for a, _ in k)}/{sum(b for _, b in k)}" if k else ""
            row.update(superstition(res, rows))
            out.append(row)
    return out


def write_heldout_csv(path: pathlib.Path, rows: list[dict]) -> None:
    """heldout.csv: one row per (matrix, geometry), every key of the rows a column, floats to 6 digits."""
    keys = list(dict.fromkeys(k for r in rows for k in r))
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, keys, lineterminator="\n")
        w.writeheader()
        w.writerows([{k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()} for r in rows])


def heldout_lines(tune: TuneConfig, rows: list[dict], rate: float, training: list[dict]) -> list[str]:
    """heldout.md: the pooled table, per geometry, the training arenas' check, the superstitions."""
    base = tune.sweep()
    fmt = lambda r, m, f="{:.1f}": (f + " ± " + f + "; " + f + "; " + f + "; [" + f + ", " + f + "]").format(
        *(r[f"{m}_{s}"] for s in ("mean", "std", "median", "iqm", "ci_low", "ci_high")))
    lines = [f"# Held-out test of the learned sensitivity matrix ({tune.name})", "",
             f"Held-out geometries (never trained on): {', '.join(g.label(base) for g in tune.heldout.geometries)}; "
             f"{len(base.pose_numbers)} starts x {base.seeds} seeds x {base.duration:g} s per rate. Rows at AR {rate_str(rate)} "
             "(the training rate); `ar0`: the same trials at AR 0, which no matrix changes. Fitness: the search's, "
             f"(collisions + {tune.training.contact_weight:g} x contact s) per metre driven, lower is better. Claims held: the study's "
             "verdicts (heldout/claims.md) over every rate and geometry.", "",
             "Each cell: mean ± std; median; IQM (interquartile mean); [95% interval of the mean over the units]. The units are the start poses "
             "of a geometry (its rows), and the (geometry, start) pairs for `all` (two-stage bootstrap: units, then seeds); the seeds of one start "
             "are nearly repeats, so the interval is over the units, never over trials.", "",
             "| matrix | geometry | units | collisions | contact (s) | explored area (m²) | path (m) | fitness [95% CI] | claims held |",
             "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['matrix']} | {r['geometry']} | {r['units']} | {fmt(r, 'collisions')} | {fmt(r, 'contact_time_s')} | {fmt(r, 'explored_area_m2', '{:.2f}')} | "
                     f"{fmt(r, 'path_length_m')} | {r['fitness']:.2f} [{r['fitness_ci_low']:.2f}, {r['fitness_ci_high']:.2f}] | {r['claims_held'] or '-'} |")
    if training:
        lines += ["", "## On the training arenas (fresh seeds, the search's own fitness)", "",
                  "| matrix | fitness | trials |", "|---|---|---|"]
        lines += [f"| {t['matrix']} | {t['fitness']:.2f} | {t['trials']} |" for t in training]
    if base.distractors.count:
        d = base.distractors
        lines += ["", "## Superstitions", "",
                  f"{d.count} distractor input(s) after the 16 sonars, each on in {d.burst:g}-s bursts with probability {d.probability:g}, "
                  "unrelated to collisions. Distractor weight: the distractors' conditioned weights at the end, per input, relative to "
                  "a bumper's trained weights (1: a distractor moves the network as a bumper does). Speed change: the mean wheel-speed "
                  "sum (rad/s) while a distractor is on, against while none is, with no bumper touching (pooled geometries).", "",
                  "| matrix | AR | distractor weight | speed change when it fires (rad/s) |", "|---|---|---|---|"]
        lines += [f"| {r['matrix']} | {rate_str(r['rate'])} | {r['distractor_weight']:.3f} | {r['distractor_speed_change']:+.3f} |"
                  for r in rows if r["geometry"] == "all"]
    return lines


def read_training_lines(path: pathlib.Path) -> list[dict]:
    """The training-arena rows of a previous heldout.md (its "On the training arenas" table),
    for a report rewritten without rerunning the search's check."""
    out, inside = [], False
    for line in path.read_text().splitlines() if path.exists() else []:
        if line.startswith("## "):
            inside = line.startswith("## On the training arenas")
        elif inside and line.startswith("| ") and not line.startswith("| matrix"):
            matrix, fitness, trials = (c.strip() for c in line.strip("|").split("|"))
            out.append({"matrix": matrix, "fitness": float(fitness), "trials": int(trials)})
    return out


def plot_matrices(path: pathlib.Path, learned: np.ndarray, table1: np.ndarray) -> None:
    """The learned matrix beside Table 1, as the paper prints it (rows u1..u5, columns c1..)."""
    from aspjax.figure import subplots

    q = learned.shape[0]
    fig, axes = subplots(2, 1, figsize=(max(7, 0.45 * q + 2), 4.8), sharex=True)
    for ax, m, title in zip(axes, (learned, table1), ("learned (aspjax-tune)", "Table 1 (the paper)")):
        im = ax.imshow(m.T, vmin=0, vmax=1, cmap="viridis", aspect="auto")
        ax.set_yticks(range(N_TOUCH), [f"u{k + 1}" for k in range(N_TOUCH)])
        ax.set_title(title, fontsize=9, loc="left")
        for (j, k), v in np.ndenumerate(m):
            ax.text(j, k, f"{v:.1f}".lstrip("0") if v > 0.05 else "", ha="center", va="center", fontsize=6, color="w" if v < 0.6 else "k")
    labels = [f"c{j + 1}" if j < N_SONAR else f"D{j - N_SONAR + 1}" for j in range(q)]
    axes[-1].set_xticks(range(q), labels, fontsize=7)
    fig.colorbar(im, ax=list(axes), shrink=0.8, label="sensitivity s_jk")
    fig.suptitle("Sensitivity matrix S (Eq. 5): rows touch sensors, columns distance sensors (D: distractors)", fontsize=10)
    fig.savefig(path, dpi=110)


def plot_fitness(path: pathlib.Path, history: dict, training: list[dict]) -> None:
    """fitness.png: best, median and mean fitness per generation; the final matrices on fresh training seeds."""
    from aspjax.figure import subplots

    fig, ax = subplots(figsize=(7, 4))
    g = history["generation"]
    ax.plot(g, history["mean"], label="population mean")
    ax.plot(g, history["median"], label="population median", lw=0.8)
    ax.plot(g, history["best"], label="population best")
    for t, style in zip(training, ("-", "--", ":")):
        ax.axhline(t["fitness"], color="k", ls=style, lw=0.8, label=f"{t['matrix']}, fresh training seeds")
    ax.set_xlabel("generation")
    ax.set_ylabel("(collisions + contact s) per metre")
    ax.set_yscale("log")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
