"""A run's figures: Fig. 2 and the explored area by rate (with their intervals), association
over time, one trajectory per rate, and a study's claims.png (verdicts and intervals per
variant). (A stimulus's own figures, the bell's and the blinding's time
courses, are the stimulus's: :mod:`aspjax.stimulus`.) Each reads back only the traces it
draws: one rate's, or one trial's."""

from __future__ import annotations

import numpy as np

from aspjax.draw import setup_axes
from aspjax.figure import subplots
from aspjax.columns import pose_label, rate_str
from aspjax.reports import statistics as st
from aspjax.reports import tables
from aspjax.reports.tables import find_row

#: Colours of the verdicts in claims.png (green holds, amber another size, blue no effect,
#: red the opposite, pale grey with a "?" inconclusive).
VERDICT_COLOURS = {st.AGREES: "#2e7d32", st.OTHER_SIZE: "#ffb300", st.NO_EFFECT: "#64b5f6", st.OPPOSITE: "#c62828",
                   st.INCONCLUSIVE: "#eeeeee", st.TOO_FEW_UNITS: "#d7ccc8", "n/a": "#9e9e9e"}


def _rate_axis(ax, rates):
    ax.set_xticks(range(len(rates)))
    ax.set_xticklabels([rate_str(r) for r in rates])
    ax.set_xlabel("association rate (AR)")


#: Start poses up to which a by-rate figure draws each start in colour (more: thin grey medians).
MAX_START_LINES = 6


def plot_metric_by_rate(path, res, rows, metric, ylabel, title, log=False):
    """``metric`` against the rate: per start its mean with the 95 % interval over its seeds
    (filled marker) and its median (open marker); pooled over the starts (black) the mean
    with its 95 % two-stage interval over the starts, and the median. With many starts,
    each start is a thin grey line of medians."""
    cfg = res.config
    fig, ax = subplots(figsize=(6.4, 4.4))
    xs = np.arange(len(cfg.rates))
    many = len(cfg.pose_numbers) > MAX_START_LINES
    err = lambda r: np.nan_to_num(np.abs(np.array([r[metric].ci_low, r[metric].ci_high]) - r[metric].mean))
    for j, p in enumerate(cfg.pose_numbers):
        group = [find_row(rows, r, p) for r in cfg.rates]
        medians = [g[metric].median for g in group]
        if many:
            ax.plot(xs, medians, color="0.6", lw=0.5, alpha=0.6, label="one start (median over seeds)" if j == 0 else None)
            continue
        x = xs - 0.06 + (j - (len(cfg.pose_numbers) - 1) / 2) * 0.07
        line = ax.errorbar(x, [g[metric].mean for g in group], yerr=np.stack([err(g) for g in group], axis=1), marker="o", ms=4,
                           capsize=3, lw=1, label=f"start {pose_label(p)}: mean, 95% CI over seeds")
        ax.plot(x, medians, ls="none", marker="o", ms=7, mfc="none", color=line[0].get_color())
    pooled = [find_row(rows, r, "all") for r in cfg.rates]
    x = xs + (0.0 if many else 0.2)
    ax.errorbar(x, [g[metric].mean for g in pooled], yerr=np.stack([err(g) for g in pooled], axis=1), color="black", marker="s", ms=5,
                capsize=4, lw=1.6, label=f"all {len(cfg.pose_numbers)} starts: mean, 95% CI over starts")
    ax.plot(x, [g[metric].median for g in pooled], ls="none", marker="s", ms=8, mfc="none", color="black", label="open markers: medians")
    _rate_axis(ax, cfg.rates)
    ax.set_ylabel(ylabel)
    if log:  # start poses can differ by 100x; symlog keeps 0 on the axis
        ax.set_yscale("symlog", linthresh=1)
        ax.set_ylim(bottom=0)
    ax.set_title(title, fontsize=10)
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def plot_association(path, res):
    """association.png: the degree of association over time, its mean per rate with its spread over the trials."""
    cfg = res.config
    t = res.record_times()
    fig, ax = subplots(figsize=(6.5, 4.2))
    for rate in cfg.rates:
        a = res.traces["association"][res.select(rate=rate)]
        mean, std = a.mean(0), a.std(0)
        line = ax.plot(t, mean, label=f"AR {rate_str(rate)}")[0]
        ax.fill_between(t, mean - std, mean + std, color=line.get_color(), alpha=0.15, lw=0)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("degree of association |w - w'| / |w'' - w'|")
    ax.set_ylim(-0.02, 1.02)
    ax.set_title("Association over time (mean ± std over start poses and seeds)", fontsize=10)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def plot_trajectories(path, res, pose_number=None, seed=0):
    """trajectories.png: one trial's path per rate, from start ``pose_number`` (default the first) and ``seed``."""
    cfg = res.config
    arena = cfg.world.arena_geometry()
    pose_number = pose_number or cfg.pose_numbers[0]
    n = len(cfg.rates)
    fig, axes = subplots(1, n, figsize=(3.6 * n, 3.9), squeeze=False)
    for ax, rate in zip(axes[0], cfg.rates):
        idx = np.flatnonzero(np.isclose(res.ids.rate, rate) & (res.ids.pose_number == pose_number) & (res.ids.seed == seed))[0]
        setup_axes(ax, arena)
        xy = np.concatenate([res.start_poses[idx][None, :2], res.traces["xy"][idx]])
        coll = np.diff(np.concatenate([[0], res.traces["collisions"][idx]])) > 0
        ax.plot(xy[:, 0], xy[:, 1], color="tab:green", lw=0.6)
        ax.scatter(xy[1:][coll, 0], xy[1:][coll, 1], marker="x", color="black", s=12, zorder=5)
        ax.set_title(f"AR {rate_str(rate)}: {int(res.metrics['collisions'][idx])} collisions", fontsize=9)
        ax.set_xlabel("")
        ax.set_ylabel("")
        ax.tick_params(labelsize=6)
    fig.suptitle(f"One trial per rate (start {pose_label(pose_number)}, seed {seed}); x = collision", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=100)


def plot_claims(path, names, claim_keys, table, bands) -> None:
    """claims.png: the verdict of every claim (rows) in every variant (columns), inconclusive
    cells marked "?"; below it one panel per claim with each variant's effect and its 99 %
    interval over the starts (coloured by verdict), the paper's band shaded."""
    from matplotlib.colors import ListedColormap
    from matplotlib.patches import Patch

    from aspjax.figure import figure

    order = list(VERDICT_COLOURS)
    grid = np.array([[order.index(table[(n, k)].verdict if (n, k) in table else "n/a") for n in names] for k in claim_keys])
    cols = 4
    rows = -(-len(claim_keys) // cols)
    width = max(12, 0.38 * len(names) + 3)
    map_h, panel_h = 0.5 * len(claim_keys) + 2.8, max(2.5, 0.11 * len(names) + 1.0)
    fig = figure(figsize=(width, map_h + rows * panel_h))
    outer = fig.add_gridspec(2, 1, height_ratios=[map_h, rows * panel_h], hspace=0.25)
    ax = fig.add_subplot(outer[0])
    ax.imshow(grid, cmap=ListedColormap(list(VERDICT_COLOURS.values())), vmin=-0.5, vmax=len(order) - 0.5, aspect="auto")
    ax.set_xticks(range(len(names)))
    ax.set_xticklabels(names, rotation=70, ha="right", fontsize=7)
    ax.set_yticks(range(len(claim_keys)))
    ax.set_yticklabels(claim_keys, fontsize=8)
    for (i, j), code in np.ndenumerate(grid):
        if order[code] == st.INCONCLUSIVE:
            ax.text(j, i, "?", ha="center", va="center", fontsize=7, color="#616161")
    ax.set_title("The paper's claims (rows) in each variant (columns): verdicts from 99% intervals over the starts; ? = inconclusive", fontsize=10)
    ax.legend(handles=[Patch(facecolor=c, edgecolor="#9e9e9e", label=v + (" (?)" if v == st.INCONCLUSIVE else "")) for v, c in VERDICT_COLOURS.items()],
              fontsize=7, loc="upper left", bbox_to_anchor=(1.0, 1.0))
    panels = outer[1].subgridspec(rows, cols, hspace=0.45, wspace=0.08)
    y = np.arange(len(names))
    for k, key in enumerate(claim_keys):
        pa = fig.add_subplot(panels[k // cols, k % cols])
        band = bands.get(key)
        if band is not None:
            pa.axvspan(*band, color=VERDICT_COLOURS[st.AGREES], alpha=0.15, lw=0)
        pa.axvline(0.0, color="0.4", lw=0.6)
        for j, n in enumerate(names):
            c = table.get((n, key))
            if c is None or not np.isfinite(c.effect):
                continue
            colour = VERDICT_COLOURS[c.verdict] if c.verdict != st.INCONCLUSIVE else "0.55"
            pa.plot([c.low, c.high], [j, j], color=colour, lw=1.6, solid_capstyle="butt")
            pa.plot([c.effect], [j], "o", color=colour, ms=2.5)
        pa.set_xscale("symlog", linthresh=100)
        pa.set_ylim(len(names) - 0.5, -0.5)
        pa.set_yticks(y if k % cols == 0 else [])
        if k % cols == 0:
            pa.set_yticklabels(names, fontsize=4.5)
        pa.tick_params(axis="x", labelsize=6)
        pa.set_title(key + ("" if band is None else f" (band {band[0]:g} to {band[1]:g})"), fontsize=7)
        pa.grid(axis="x", alpha=0.3)
    fig.savefig(path, dpi=110, bbox_inches="tight")


def plot_cells(path, res, base_rate: float = 0.0, rate: float = 1.0):
    """Each (network, start) cell's mean collisions at ``base_rate`` against ``rate`` (log
    axes, 1 added), a colour per network, the diagonal where the rule changes nothing:
    the cells below it are rescued, those above it made worse."""
    from aspjax.reports.tables import crossing, unit_values

    n_net, n_start = crossing(res)
    base = np.array([c.mean() if len(c) else np.nan for c in unit_values(res, "collisions", base_rate)]) + 1
    at = np.array([c.mean() if len(c) else np.nan for c in unit_values(res, "collisions", rate)]) + 1
    fig, ax = subplots(figsize=(5.6, 5.2))
    colours = [f"C{i % 10}" for i in range(n_net)]
    for i, seed in enumerate(res.config.network_seeds):
        cells = slice(i * n_start, (i + 1) * n_start)
        ax.scatter(base[cells], at[cells], s=18, color=colours[i], alpha=0.8, label=f"network {seed}" if n_net <= 10 else None)
    top = np.nanmax(np.concatenate([base, at])) * 1.5
    ax.plot([1, top], [1, top], color="0.4", lw=1, ls="--", label="no change")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlim(0.8, top)
    ax.set_ylim(0.8, top)
    ax.set_xlabel(f"mean collisions + 1 at AR {rate_str(base_rate)}")
    ax.set_ylabel(f"mean collisions + 1 at AR {rate_str(rate)}")
    ax.set_title(f"Each (network, start) cell: {n_net} networks x {n_start} starts\nbelow the diagonal ASP lowers collisions, above it raises them", fontsize=9)
    ax.legend(fontsize=7, ncol=2, loc="upper left")
    fig.tight_layout()
    fig.savefig(path, dpi=110)


#: The metrics of rules.png and of claims.md's per-rule tables, with their labels (path length
#: beside the issue's three: a rule can avoid contact by not moving).
RULE_FIGURE_METRICS = (("collisions", "collisions per run"), ("contact_time_s", "time in contact (s)"), ("explored_area_m2", "explored area (m²)"),
                       ("confined", "share of trials confined"), ("dead_end_time_s", "time in dead ends (s)"),
                       ("path_length_m", "path length (m)"), ("rest_time_s", "time at rest (s)"))


def plot_rules(path, res, labels: list[tuple[str, str]], stats) -> None:
    """rules.png: the metrics of :data:`RULE_FIGURE_METRICS` (rows) against the rule's rate,
    one line per rule, one column per setting (``labels``: each variant's (rule, setting));
    below them the contact-exploration plane, each rule at each rate (rate 0 black), with
    both 95 % intervals over the units; pooled over starts."""
    import matplotlib

    rules = list(dict.fromkeys(r for r, _ in labels))
    settings = list(dict.fromkeys(s for _, s in labels))
    rates = list(res.config.rates)
    shared = all(tuple(c.rates) == tuple(rates) for c in res.configs)  # else each rule's own grid, by position
    x = np.arange(len(rates))
    n_rows = len(RULE_FIGURE_METRICS)
    fig, axes = subplots(n_rows + 1, len(settings), figsize=(max(9.0, 4.2 * len(settings) + 1.6), 3.0 * (n_rows + 1.6)), squeeze=False,
                         gridspec_kw={"height_ratios": [1] * n_rows + [2.2]})
    colours = matplotlib.colormaps["tab10" if len(rules) <= 10 else "tab20"]
    for (rule, setting), rows, cfg in zip(labels, stats, res.configs):
        col, colour = settings.index(setting), colours(rules.index(rule) % colours.N)
        pooled = [tables.find_row(rows, r, "all") for r in cfg.rates]
        for row, (metric, words) in enumerate(RULE_FIGURE_METRICS):
            mean = np.array([p[metric].mean for p in pooled])
            err = np.abs(np.array([[p[metric].ci_low for p in pooled], [p[metric].ci_high for p in pooled]]) - mean)
            ax = axes[row, col]
            ax.errorbar(x + 0.06 * (rules.index(rule) - len(rules) / 2), mean, yerr=np.nan_to_num(err), color=colour, marker="o", ms=3.5, lw=1.2,
                        capsize=2, label=rule)
            ax.set_xticks(x)
            ax.set_xticklabels([] if row < n_rows - 1 else [rate_str(r) for r in rates] if shared else [str(k + 1) for k in x])
            ax.set_ylabel(words if col == 0 else "")
            if metric == "collisions":
                ax.set_yscale("symlog", linthresh=10)
            if row == 0:
                ax.set_title(setting, fontsize=10)
        plane = axes[n_rows, col]
        at = {m: (np.array([p[m].mean for p in pooled]), np.array([[p[m].ci_low for p in pooled], [p[m].ci_high for p in pooled]]))
              for m in ("contact_time_s", "explored_area_m2")}
        (cx, cerr), (ay, aerr) = at["contact_time_s"], at["explored_area_m2"]
        plane.errorbar(cx, ay, xerr=np.nan_to_num(np.abs(cerr - cx)), yerr=np.nan_to_num(np.abs(aerr - ay)), color=colour, marker="o", ms=3.5,
                       lw=0.8, capsize=1.5)
        if 0.0 in cfg.rates:
            k = list(cfg.rates).index(0.0)
            plane.plot([cx[k]], [ay[k]], marker="s", ms=6, color="k", zorder=5)
    for ax in axes[n_rows - 1]:
        ax.set_xlabel("the rule's rate (ASP: AR)" if shared else "the rule's rate: position in its own grid (claims.md, variants.csv)")
    for ax in axes[n_rows]:
        ax.set_xlabel("time in contact (s)  <- less contact")
        ax.set_ylabel("explored area (m²)  more exploration ->")
        ax.set_title("contact and exploration (black square: rate 0, the reflex)", fontsize=9)
    for ax in axes.flat:
        ax.grid(alpha=0.3)
    axes[0, -1].legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.02, 1.0))
    nets = res.config.n_networks
    fig.suptitle(f"Plasticity rules on the paper's set-up, {f'{nets} networks x ' if nets > 1 else ''}{len(res.config.pose_numbers)} starts x "
                 f"{res.config.seeds} seeds per point\n(mean, 95% interval over the "
                 + ("networks and starts: pigeonhole bootstrap)" if nets > 1 else "starts: two-stage bootstrap)"), fontsize=11)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
