"""What the tune's held-out study says, with the search as the unit: the contrasts of
:mod:`aspjax.tune.population` on the held-out trials, ``searches.csv`` (one row per
search) and ``heldout.md``. NumPy only: the command and ``aspjax-report`` (a rewrite from
trials.csv and distractors.csv) share it.

The family, fixed before any run, judged at a family-wise 95 % (Bonferroni: each at
1 - 0.05 / 4), the margins of ``equivalent`` beside each:

1. learned against Table 1: the mean log cost (:func:`aspjax.tune.fitness.log_cost`),
   margin log 1.2 (a 20 % change of the cost per metre);
2. the learned matrix with its distractor rows zeroed against Table 1: the same;
3. the superstition on contact: learned minus zeroed, contact seconds per trial, margin 2 s;
4. the superstition on turning: learned minus zeroed, the change of the turning rate
   |left - right| while a distractor fires (:func:`aspjax.tune.heldout.distractor_measures`),
   margin 0.05 rad/s.
"""

from __future__ import annotations

import csv
import pathlib

import numpy as np

from aspjax.columns import rate_str
from aspjax.tune.config import TuneConfig
from aspjax.tune.fitness import log_cost
from aspjax.tune.population import BETTER, WORSE, population_verdict

#: (name, what, per-trial value, the other matrix, margin, how it prints)
CONTRASTS = (("learned_vs_table1", "learned against Table 1 (cost ratio)", "log_cost", "table1", float(np.log(1.2)), "ratio"),
             ("zeroed_vs_table1", "learned, distractor rows zeroed, against Table 1 (cost ratio)", "log_cost", "table1", float(np.log(1.2)), "ratio"),
             ("superstition_contact", "superstition: learned minus zeroed, contact (s)", "contact_time_s", "zeroed", 2.0, "difference"),
             ("superstition_turning", "superstition: learned minus zeroed, turning change when a distractor fires (rad/s)", "turn_change", "zeroed",
              0.05, "difference"))
FAMILY_LEVEL = 1 - 0.05 / len(CONTRASTS)
DESCRIBED = ("collisions", "contact_time_s", "path_length_m", "explored_area_m2")


def trial_values(tune: TuneConfig, res, distractors: dict) -> dict[str, np.ndarray]:
    """Per trial: the log cost, the metrics, the distractor measures."""
    out = {m: np.asarray(res.metrics[m], np.float64) for m in DESCRIBED}
    out["log_cost"] = log_cost(res.metrics, tune.training.contact_weight)
    out.update(distractors)
    return out


def cells(res, value: np.ndarray, matrix: str, rate: float) -> np.ndarray:
    """(networks, (geometry, start) pairs) the mean of ``value`` over each cell's trials of
    ``matrix`` at ``rate`` (NaN: no trial, or all failed)."""
    ids = res.ids
    matrix_of = np.array([n.split(" ", 1)[0] for n in res.names])[ids.variant]
    geometry = np.array([n.split(" ", 1)[1] for n in res.names])[ids.variant]
    networks = np.zeros(len(ids), np.int64) if ids.network is None else np.asarray(ids.network)
    net_index = {n: i for i, n in enumerate(sorted(set(networks.tolist())))}
    pairs = sorted(set(zip(geometry.tolist(), ids.pose_number.tolist())))
    col_index = {p: i for i, p in enumerate(pairs)}
    out = np.full((len(net_index), len(pairs)), np.nan)
    rows = np.flatnonzero((matrix_of == matrix) & np.isclose(ids.rate, rate) & ~res.failed & np.isfinite(value))
    sums, counts = np.zeros_like(out), np.zeros_like(out)
    for i in rows:
        r, c = net_index[int(networks[i])], col_index[(geometry[i], int(ids.pose_number[i]))]
        sums[r, c] += value[i]
        counts[r, c] += 1
    np.divide(sums, counts, out=out, where=counts > 0)
    return out


def contrast_values(res, values: dict, searches: tuple[int, ...], rate: float, row: tuple) -> np.ndarray:
    """(searches, networks, starts) the contrast ``row`` of :data:`CONTRASTS`: each cell's
    value under search k's matrix minus under the reference (Table 1, or search k's zeroed matrix)."""
    name, _, value, other, _, _ = row
    first = "zeroed" if name.startswith("zeroed") else "learned"
    return np.stack([cells(res, values[value], f"{first}{k}", rate) - cells(res, values[value], other if other != "zeroed" else f"zeroed{k}", rate)
                     for k in searches])


def contrasts(tune: TuneConfig, res, distractors: dict, searches: tuple[int, ...], rate: float) -> dict:
    """name -> (PopulationVerdict, the CONTRASTS row) of every contrast whose values exist."""
    values = trial_values(tune, res, distractors)
    rng = np.random.default_rng([tune.sweep().base_seed, 0x7E55])
    return {row[0]: (population_verdict(contrast_values(res, values, searches, rate, row), rng, row[4], FAMILY_LEVEL), row)
            for row in CONTRASTS if row[2] in values}


def described(tune: TuneConfig, res, distractors: dict, searches: tuple[int, ...], rate: float) -> list[dict]:
    """Per matrix kind (learned and zeroed pooled over searches, Table 1, uniform, ar0): the
    geometric-mean cost, each metric's mean and median over trials, the distractor weight."""
    values = trial_values(tune, res, distractors)
    matrix_of = np.array([n.split(" ", 1)[0] for n in res.names])[res.ids.variant]
    kinds = {"learned": [f"learned{k}" for k in searches], "zeroed": [f"zeroed{k}" for k in searches], "table1": ["table1"],
             "uniform": ["uniform"], "ar0": ["ar0"]}
    out = []
    for kind, names in kinds.items():
        at = 0.0 if kind == "ar0" else rate
        rows = np.isin(matrix_of, names) & np.isclose(res.ids.rate, at) & ~res.failed
        if not rows.any():
            continue
        row = {"matrix": kind, "rate": at, "trials": int(rows.sum()), "cost_geometric_mean": float(np.exp(values["log_cost"][rows].mean()))}
        for m in DESCRIBED + tuple(k for k in ("distractor_weight",) if k in values):
            row[f"{m}_mean"], row[f"{m}_median"] = float(np.nanmean(values[m][rows])), float(np.nanmedian(values[m][rows]))
        out.append(row)
    return out


def write_searches_csv(path: pathlib.Path, searches, verdicts: dict, training: list[dict], stability: list[dict]) -> None:
    """searches.csv: per search, every contrast's mean and interval, its training check and rank stability."""
    check = {t["matrix"]: t["fitness"] for t in training}
    rho = {s["search"]: s["rank_correlation"] for s in stability}
    with open(path, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(["search"] + [f"{n}{s}" for n in verdicts for s in ("", "_low", "_high")] + ["training_fitness", "rank_correlation"])
        for j, k in enumerate(searches):
            cells_ = [f"{x:.6g}" for v, _ in verdicts.values() for x in (v.per_search[j], v.per_search_low[j], v.per_search_high[j])]
            w.writerow([k] + cells_ + [f"{check.get(f'learned{k}', np.nan):.6g}", f"{rho.get(k, np.nan):.6g}"])


def verdict_word(verdict: str, kind: str) -> str:
    """A verdict as its contrast reads: a ratio's below/above 1 is better/worse, a
    difference's (a superstition's) below/above 0 is lower/higher."""
    return {BETTER: "lower", WORSE: "higher"}.get(verdict, verdict) if kind == "difference" else verdict


def _shown(value: float, kind: str) -> str:
    return f"{np.exp(value):.3f}" if kind == "ratio" else f"{value:+.3f}"


def heldout_lines(tune: TuneConfig, searches, verdicts: dict, table: list[dict], rate: float, training: list[dict],
                  stability: list[dict], networks: int, starts: int) -> list[str]:
    """heldout.md: the verdicts over searches, the descriptive table, the per-search rows,
    the training check and the rank stability."""
    base = tune.sweep()
    lines = [f"# Held-out test of {len(searches)} independent searches ({tune.name})", "",
             f"Held-out geometries (never trained on): {', '.join(g.label(base) for g in tune.heldout.geometries)}; {networks} reflex networks "
             f"x {starts} (geometry, start) pairs x {base.seeds} seed(s) x {base.duration:g} s, at AR {rate_str(rate)} (the training rate); "
             "`ar0`: Table 1 at AR 0. Every matrix runs the same trials' noise (common random numbers).", "",
             "## Verdicts, the search as the unit", "",
             f"Each contrast's median search, with its {100 * FAMILY_LEVEL:g} % interval (family-wise 95 % over the {len(verdicts)} contrasts) "
             "over searches, then networks and starts (each drawn with replacement, crossed); then how many searches' own intervals "
             "(over networks and starts) lie below or above no difference. Cost ratios are exp of mean log-cost differences "
             "(below 1: the first matrix collides less per metre). Verdict: the interval below no difference `better` (a ratio) or "
             "`lower` (a difference), above `worse` or `higher`, within the margin `equivalent`, else `unclear`.", "",
             "| contrast | median search [interval] | searches below / across / above | margin | verdict |", "|---|---|---|---|---|"]
    for v, (name, what, _, _, margin, kind) in verdicts.values():
        across = len(searches) - v.below - v.above
        m = f"x{np.exp(margin):.2f}" if kind == "ratio" else f"±{margin:g}"
        lines.append(f"| {what} | {_shown(v.median, kind)} [{_shown(v.low, kind)}, {_shown(v.high, kind)}] | {v.below} / {across} / {v.above} "
                     f"| {m} | {verdict_word(v.verdict, kind)} |")
    lines += ["", "## The matrices on the held-out trials", "",
              "Pooled over trials (the searches' matrices together); cost: the geometric mean of (1 + collisions + contact s) / m.", "",
              "| matrix | AR | trials | cost | collisions mean (median) | contact s mean (median) | path m | area m² | distractor weight |",
              "|---|---|---|---|---|---|---|---|---|"]
    for r in table:
        dw = f"{r['distractor_weight_mean']:.3f}" if "distractor_weight_mean" in r else "-"
        lines.append(f"| {r['matrix']} | {rate_str(r['rate'])} | {r['trials']} | {r['cost_geometric_mean']:.3f} | {r['collisions_mean']:.1f} "
                     f"({r['collisions_median']:.1f}) | {r['contact_time_s_mean']:.1f} ({r['contact_time_s_median']:.1f}) | "
                     f"{r['path_length_m_mean']:.1f} | {r['explored_area_m2_mean']:.2f} | {dw} |")
    lines += ["", "## Each search", "", "Each contrast's mean over the units with its interval over networks and starts.", "",
              "| search | " + " | ".join(name for _, (name, *_rest) in verdicts.values()) + " | training fitness | rank correlation |",
              "|---" * (len(verdicts) + 3) + "|"]
    check = {t["matrix"]: t["fitness"] for t in training}
    rho = {s["search"]: s["rank_correlation"] for s in stability}
    for j, k in enumerate(searches):
        cells_ = [f"{_shown(v.per_search[j], row[5])} [{_shown(v.per_search_low[j], row[5])}, {_shown(v.per_search_high[j], row[5])}]"
                  for v, row in verdicts.values()]
        lines.append(f"| {k} | " + " | ".join(cells_) + f" | {check.get(f'learned{k}', np.nan):.3f} | {rho.get(k, np.nan):.2f} |")
    if training:
        lines += ["", "## On the training arenas (fresh draws, the search's own fitness)", "", "| matrix | fitness | trials |", "|---|---|---|"]
        lines += [f"| {t['matrix']} | {t['fitness']:.3f} | {t['trials']} |" for t in training]
    if stability:
        r = np.array([s["rank_correlation"] for s in stability])
        lines += ["", "## Rank stability", "",
                  f"Each search's last population scored on two independent training draws (new starts and seeds, {stability[0]['trials']} "
                  f"trials per candidate): Spearman's rank correlation of the two scorings, median {np.median(r):.2f} "
                  f"(range {r.min():.2f} to {r.max():.2f}) with this fitness; with the per-metre sums of the earlier tune, median "
                  f"{np.median([s['rank_correlation_per_metre'] for s in stability]):.2f}."]
    return lines


def read_rows(path: pathlib.Path) -> list[dict]:
    """A CSV's rows with numbers as floats (training.csv, stability.csv)."""
    if not path.exists():
        return []
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    def conv(key, v):
        try:
            return int(v) if key in ("search", "trials") else float(v)
        except ValueError:
            return v

    return [{k: conv(k, v) for k, v in r.items()} for r in rows]


def write_rows(path: pathlib.Path, rows: list[dict]) -> None:
    """``rows`` as a CSV, floats to 6 significant digits."""
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, list(rows[0]), lineterminator="\n")
        w.writeheader()
        w.writerows([{k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()} for r in rows])
