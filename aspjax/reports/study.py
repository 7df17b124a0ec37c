"""A study's report: each of the paper's claims judged in every variant of the details the
paper leaves open (arena layout, width, depth, network size, bumpers, noise, drive), as
variants.csv, claims.csv, claims.md, claims.png and, where the study varies the geometry
alone, baseline.csv (docs/modelling.md). A study runs like any sweep
(:func:`aspjax.sweep.run`: one program per structure); this module only judges and writes.
"""

from __future__ import annotations

import csv
import dataclasses
import hashlib

import numpy as np

from aspjax.columns import pose_label, rate_str
from aspjax.reports import figures, tables
from aspjax.reports import statistics as st
from aspjax.reports.claims import CLOSE_BOUND, HOLDS, comparisons, claims
from aspjax.reports.coverage import coverage_summary
from aspjax.reports.placebo import PLACEBO_SPLITS_STUDY, false_alarm_lines, study_placebo


#: docs/modelling.md, "The paper sweep's arena": the AR-0 criterion and its thresholds.
BASELINE_REACH = 0.5  # at least this fraction of AR-0 trials spend time in a dead end
BASELINE_TIE = 0.02  # free-time fractions this close are a tie, broken by the smaller explored area
GEOMETRY_KEYS = ("arena", "corridor_width", "dead_end_depth")  # of the world section


def baseline_table(res) -> list[dict]:
    """Per geometry-only variant (every setting but the geometry as in the study's base), its
    AR-0 numbers and the criterion of docs/modelling.md; exactly one row has ``chosen``.
    Reads AR-0 trials only: no ASP outcome enters the choice."""
    base = dataclasses.replace(res.config, variants=None, name="base")
    strip = lambda c: dataclasses.replace(c, name="base", variants=None,
                                          world=dataclasses.replace(c.world, **{k: getattr(base.world, k) for k in GEOMETRY_KEYS}))
    rows = []
    for v, (name, cfg) in enumerate(zip(res.names, res.configs)):
        if strip(cfg) != base:
            continue
        view = res.variant(v)
        at0 = (view.ids.rate == 0.0) & ~view.failed
        arena = cfg.world.arena_geometry()
        rows.append({"variant": name, "arena": cfg.world.arena, "corridor_width_m": arena.corridor_width, "dead_end_depth_m": arena.dead_end_depth,
                     "ar0_trials": int(at0.sum()),
                     "reaches_dead_end": float(np.mean(view.metrics["dead_end_time_s"][at0] > 0)),
                     "free_fraction": float(np.mean(view.metrics["free_time_s"][at0]) / cfg.duration),
                     "contact_fraction": float(np.mean(view.metrics["contact_time_s"][at0]) / cfg.duration),
                     "explored_area_m2": float(np.mean(view.metrics["explored_area_m2"][at0]))})
    eligible = [r for r in rows if r["reaches_dead_end"] >= BASELINE_REACH]
    for r in rows:
        r["meets_reach"] = r in eligible
        r["chosen"] = False
    if eligible:
        best = max(r["free_fraction"] for r in eligible)
        tied = [r for r in eligible if r["free_fraction"] >= best - BASELINE_TIE]
        min(tied, key=lambda r: r["explored_area_m2"])["chosen"] = True
    return rows


def varied_keys(config) -> list[str]:
    """The keys the study varies, in the order they first appear."""
    spec = config.variants or {}
    keys = list((spec.get("grid") or {}).keys())
    for v in spec.get("named") or []:
        keys += [k for k in v if k != "name" and k not in keys]
    return keys


def _value(cfg, key: str):
    """``cfg``'s value of a dotted key; the geometry keys resolved (null -> the layout's
    default), a whole rule section by its label."""
    if key in ("world.corridor_width", "world.dead_end_depth"):
        return getattr(cfg.world.arena_geometry(), key.split(".")[1])
    if key == "rule":
        return cfg.rule.label
    if key == "sensitivity" and not isinstance(cfg.sensitivity, str):  # a matrix by its shape and digest (the values: resolved.yaml)
        digest = hashlib.sha256(np.asarray(cfg.sensitivity_matrix()).tobytes()).hexdigest()[:8]
        return f"{len(cfg.sensitivity)}x5 matrix {digest}"
    node = cfg
    for part in key.split("."):
        node = getattr(node, part)
    return node


def study_files(res) -> dict:
    """A study's report files (file name -> writer): variants.csv, claims.csv, claims.md
    (with the AR-0 baseline criterion where the study varies the geometry alone),
    baseline.csv then, and claims.png."""
    keys = varied_keys(res.config)
    views = [res.variant(v) for v in range(len(res.names))]
    stats = [tables.group_stats(view) for view in views]
    verdicts = [claims(view, rows) for view, rows in zip(views, stats)]
    placebo = study_placebo(res, views, verdicts, varies_rule(keys))
    claim_keys = list(dict.fromkeys(c.key for vc in verdicts for c in vc))
    table = {(name, c.key): c for name, vc in zip(res.names, verdicts) for c in vc}
    # the arena criterion is the robustness study's, with ASP and Table 1
    baseline = [] if varies_rule(keys) or "sensitivity" in keys else baseline_table(res)
    files = {"variants.csv": lambda p: _write_variants_csv(p, res, keys, stats),
             "claims.csv": lambda p: _write_claims_csv(p, res.names, verdicts, res.configs),
             "claims.md": lambda p: p.write_text("\n".join(_claims_lines(res, views, keys, verdicts, claim_keys, table, baseline, placebo)) + "\n")}
    if baseline:
        files["baseline.csv"] = lambda p: _write_baseline_csv(p, baseline)
    bands = {spec.key: spec.band for spec in comparisons(res.config)} | {"starts_close": (0.0, CLOSE_BOUND)}
    if claim_keys:  # none in a study of one rate: the claims compare rates
        files["claims.png"] = lambda p: figures.plot_claims(p, res.names, claim_keys, table, bands)
    if varies_rule(keys):
        files["rules.png"] = lambda p: figures.plot_rules(p, res, [_rule_and_setting(c, keys) for c in res.configs], stats)
    return files


def _is_rule_key(key: str) -> bool:
    return key == "rule" or key.startswith("rule.")


def varies_rule(keys: list[str]) -> bool:
    """Whether a study with varied ``keys`` compares plasticity rules."""
    return any(map(_is_rule_key, keys))


#: Varied keys that belong to the rule in a rule study, not to its setting: a rule's own
#: rates, and its sensitivity matrix (Table 1's ablations are rules of their own).
RULE_PART_KEYS = ("rates", "sensitivity")


def _rule_and_setting(cfg, keys: list[str]) -> tuple[str, str]:
    """A variant's rule label (with a named sensitivity other than Table 1) and the rest of
    what the study varies in it (its geometry, ...)."""
    rest = " ".join(str(_value(cfg, k)) for k in keys if not _is_rule_key(k) and k not in RULE_PART_KEYS)
    matrix = cfg.sensitivity if "sensitivity" in keys else "table1"
    rule = cfg.rule.label + ("" if matrix == "table1" else f" {matrix}" if isinstance(matrix, str) else f" S of {cfg.name}")
    return rule, rest or "all"


def _describe(cfg, keys: list[str]) -> dict:
    return {"world.arena": cfg.world.arena, **{k: _value(cfg, k) for k in keys if k != "world.arena"}}


#: The statistics of each metric in variants.csv.
STATS = ("mean", "std", "median", "iqm", "ci_low", "ci_high")


def _write_variants_csv(path, res, keys, stats) -> None:
    metrics = tables.SUMMARY_METRICS
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        head = list(_describe(res.configs[0], keys))
        w.writerow(["variant", *head, "rate", "start_pose", "n", "interval_unit", *(f"{m}_{s}" for m in metrics for s in STATS)])
        for name, cfg, rows in zip(res.names, res.configs, stats):
            d = _describe(cfg, keys)
            for r in rows:
                start = pose_label(r.start_pose) if r.start_pose != "all" else "all"
                w.writerow([name, *(d[h] for h in head), rate_str(r.rate), start, r.n, r.interval_unit,
                            *(f"{getattr(r[m], s):.6g}" for m in metrics for s in STATS)])


def _write_claims_csv(path, names, verdicts, configs) -> None:
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["variant", "claim", "verdict", "effect", "ci_low", "ci_high", "interval_unit", "ours", "paper", "coverage_pct", "rule_verdict"])
        for name, vc, cfg in zip(names, verdicts, configs):
            for c in vc:
                unit = "seeds of the variant's starts" if c.key == "starts_close" else st.UNIT if cfg.network_seeds is None else st.CROSSED_UNIT
                w.writerow([name, c.key, c.verdict, *(f"{v:.4g}" for v in (c.effect, c.low, c.high)), unit, c.ours, c.paper,
                            "" if np.isnan(c.coverage) else f"{c.coverage:.1f}", c.judged])


def _write_baseline_csv(path, baseline) -> None:
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(baseline[0]))
        w.writeheader()
        for r in baseline:
            w.writerow({k: f"{v:.4g}" if isinstance(v, float) else v for k, v in r.items()})


def _claims_lines(res, views, keys, verdicts, claim_keys, table, baseline, placebo) -> list[str]:
    cfg, names = res.config, res.names
    paper_text = {c.key: c.paper for vc in verdicts for c in vc}
    title = (f"# Rule study `{cfg.name}`: the paper's claims under each plasticity rule (docs/rules.md)" if varies_rule(keys) else
             f"# Sensitivity study `{cfg.name}`: the paper's claims under each sensitivity matrix (docs/tune.md)" if "sensitivity" in keys else
             f"# Robustness study `{cfg.name}`: which of the paper's claims survive the details it leaves open")
    k = len(cfg.pose_numbers)
    units, method = ((f"{cfg.n_networks} networks x {k} start poses", "pigeonhole bootstrap: networks and starts, crossed, then seeds") if cfg.n_networks > 1
                     else (f"{k} start poses", "two-stage bootstrap: starts, then seeds"))
    placebo_runs = f" + {cfg.placebo_seeds} placebo seeds at AR 0" if cfg.placebo_seeds else ""
    lines = [title, "",
             f"{len(names)} variants x {cfg.n_trials} trials ({f'{cfg.n_networks} networks x ' if cfg.n_networks > 1 else ''}{k} starts x "
             f"{len(cfg.rates)} ARs x {cfg.seeds} seeds{placebo_runs}, {cfg.duration:g} s each) = {len(res.ids):,} trials in {res.timing.programs} compiled "
             f"program(s). In each variant a claim's verdict reads its effect's 99 % interval over that variant's {units} "
             f"({method}; docs/metrics.md, where the effects, bands and the rule are defined); a claim "
             f"*holds* when it {' or '.join(HOLDS)}. With few units an interval is wide, and 'inconclusive' is an honest "
             "answer; where the interval's coverage, measured for the variant's design (docs/metrics.md, \"Coverage, measured\"), is not within "
             "2 points of 99 %, the verdict is `too few units` (the rule's own verdict in claims.csv). Written by `aspjax-sweep`; per-variant effects and intervals in claims.csv, numbers in variants.csv.", "",
             "| claim | " + " | ".join(st.REPORTED_VERDICTS) + " |", "|---|" + "---|" * len(st.REPORTED_VERDICTS)]
    coverage: dict = {}
    for n, c in zip(names, res.configs):
        measured = [x.coverage for x in verdicts[names.index(n)] if np.isfinite(x.coverage)]
        if measured:
            coverage.setdefault(f"{c.n_networks} network{'s' if c.n_networks > 1 else ''} x {len(c.pose_numbers)} starts x {c.seeds} seeds", []).append(measured[0])
    if coverage:
        lines[-2:-2] = ["Coverage of the verdicts' 99 % intervals, measured for each variant's design (the lower of the two reductions'; over "
                        "two or more networks on the variant's own cells, a double bootstrap): "
                        + "; ".join(coverage_summary(design, values) for design, values in coverage.items()) + ".", ""]
    for key in claim_keys:
        got = [table[(n, key)].verdict for n in names if (n, key) in table]
        lines.append(f"| {paper_text[key]} | " + " | ".join((f"**{sum(v == x for v in got)} of {len(got)}**" if x in HOLDS else str(sum(v == x for v in got)))
                                                          for x in st.REPORTED_VERDICTS) + " |")
    extra = f"; at most {PLACEBO_SPLITS_STUDY} replications per variant" + ("; and the `none` rule's own verdicts at every rate" if varies_rule(keys) else "")
    lines += false_alarm_lines(placebo, paper_text, extra)
    if varies_rule(keys):
        lines += _rule_lines(res, views, keys)
    for key in claim_keys:
        lines += ["", f"## {paper_text[key]}", ""]
        for k in keys:
            by_value: dict = {}
            for n, c in zip(names, res.configs):
                if (n, key) in table:
                    by_value.setdefault(str(_value(c, k)), []).append(table[(n, key)].verdict in HOLDS)
            if len(by_value) > 1:
                lines.append(f"- by `{k}`: " + ", ".join(f"{v}: {sum(h)}/{len(h)}" for v, h in by_value.items()))
        failing = [n for n in names if (n, key) in table and table[(n, key)].verdict not in HOLDS]
        if failing:
            lines.append(f"- does not hold in: {', '.join(failing)}")
            first = table[(failing[0], key)]
            lines.append(f"- e.g. `{failing[0]}`: {first.ours}. Likely reason: {first.reason}")
    if baseline:
        chosen = [r for r in baseline if r["chosen"]]
        lines += ["", "## The paper sweep's arena, by the AR-0 baseline alone", "",
                  f"Criterion (docs/modelling.md): at AR 0 at least {BASELINE_REACH:.0%} of trials reach a dead end; then the most time moving "
                  f"freely; ties within {BASELINE_TIE} go to the smaller explored area. AR-0 trials only (baseline.csv).", "",
                  "| variant | reaches a dead end | moving freely | in contact | explored (m²) |", "|---|---|---|---|---|"]
        for r in sorted(baseline, key=lambda r: -r["free_fraction"]):
            mark = " **(chosen)**" if r["chosen"] else "" if r["meets_reach"] else " (fails 1)"
            lines.append(f"| {r['variant']}{mark} | {r['reaches_dead_end']:.2f} | {r['free_fraction']:.2f} | {r['contact_fraction']:.2f} | {r['explored_area_m2']:.2f} |")
        if not chosen:
            lines.append("\nNo geometry meets criterion 1.")
    return lines


def _rule_lines(res, views, keys) -> list[str]:
    """claims.md's per-rule tables: for each rule in each setting, the change of every
    metric of rules.png at each positive rate against the same variant's rate 0 with its
    95 % interval over the starts, and pooled over the settings (units: the (arena, start)
    pairs)."""
    labels = [_rule_and_setting(c, keys) for c in res.configs]
    settings = list(dict.fromkeys(s for _, s in labels))
    rules = list(dict.fromkeys(r for r, _ in labels))
    own = {rule: [r for r in res.configs[[r_ for r_, _ in labels].index(rule)].rates if r > 0] for rule in rules}
    rates = [r for r in res.config.rates if r > 0]
    shared = all([r for r in c.rates if r > 0] == rates and 0.0 in c.rates for c in res.configs)
    pooled = "all settings" if len(settings) > 1 else None
    head = ["| rule | " + " | ".join(settings + ([pooled] if pooled else [])) + " |", "|---|" + "---|" * (len(settings) + bool(pooled))]
    which = (f"the rule's rates ({', '.join(rate_str(r) for r in rates)})" if shared else "the rule's own positive rates ("
             + "; ".join(f"{rule}: {', '.join(rate_str(r) for r in own[rule])}" for rule in rules) + ")")
    lines = ["", "## Per rule and setting", "",
             f"The change in the mean at each of {which} against the same variant's rate 0, "
             "where every rule is the network as trained (the same trials, bit for bit), with its 95 % interval over the units: a setting's "
             + ("(network, start) cells, networks and starts drawn independently" if res.config.n_networks > 1 else "start poses")
             + (", and for 'all settings' the (arena, start) pairs of every setting" if pooled else "")
             + (" (pigeonhole bootstrap). " if res.config.n_networks > 1 else " (two-stage bootstrap). ") +
             "The `none` rule's changes are chance alone: other trial keys, the same network."]
    change = lambda a: 100.0 * (a[..., 1] / a[..., 0] - 1.0)
    for metric, words in figures.RULE_FIGURE_METRICS:
        cells = {}
        for rule in rules:
            members = [v for v, (r_, _) in enumerate(labels) if r_ == rule]
            groups = [(labels[v][1], [v]) for v in members] + ([(pooled, members)] if pooled else [])
            for setting, vs in groups:
                if any(0.0 not in res.configs[v].rates or [r for r in res.configs[v].rates if r > 0] != own[rule] for v in vs):
                    cells[(rule, setting)] = "- (needs rate 0 and one grid for the rule)"
                    continue
                base, cross = tables.pooled_units([views[v] for v in vs], metric, 0.0)
                parts = []
                for r in own[rule]:
                    at, _ = tables.pooled_units([views[v] for v in vs], metric, r)
                    point, lo, hi = st.cluster_bootstrap([base, at], change, st.stream(res.config.base_seed, rule, setting, metric, r, "rule change"),
                                                         crossed=cross)
                    parts.append(st.format_interval(point, lo, hi, "{:+.0f}", "%"))
                cells[(rule, setting)] = " / ".join(parts) + f" (rate 0: {np.concatenate(base).mean():.3g})"
        lines += ["", f"**{words}**", "", *head]
        lines += [f"| {rule} | " + " | ".join(cells.get((rule, s), "") for s in settings + ([pooled] if pooled else [])) + " |" for rule in rules]
    # no count of the claims that agree: it would score a rule for reproducing the paper's failures too
    return lines


__all__ = ["baseline_table", "study_files", "varied_keys", "varies_rule"]
