"""The conditioning phenomena battery (aspjax.paradigms, aspjax-paradigms; docs/paradigms.md)."""

from __future__ import annotations

import pathlib
import re
import shutil

import numpy as np
import pytest
import yaml

from aspjax.paradigms import PARADIGMS, schedule
from aspjax.reports.paradigms import read_csv, report_lines, effect_rows

ROOT = pathlib.Path(__file__).resolve().parents[1]
SMALL = {"name": "small", "networks": 3, "seeds": 2, "train_steps": 600,
         "rules": [{"kind": "rescorla_wagner"}, {"kind": "none", "rates": [0.0]}, {"kind": "asp", "rates": [0.1]}],
         "sensitivity": [{"jitter": 0.0}]}


@pytest.fixture(scope="module")
def small_battery(tmp_path_factory):
    """A small battery run through the command, in-process: every paradigm, three rules."""
    from aspjax.commands.paradigms import main

    folder = tmp_path_factory.mktemp("paradigms")
    config = folder / "small.yaml"
    config.write_text(yaml.safe_dump(SMALL))
    assert main([str(config), "--out", str(folder / "out"), "--quiet"]) == 0
    return config, folder / "out"


def _verdicts(folder: pathlib.Path) -> dict[tuple[str, float, str], dict]:
    return {(r["rule"], float(r["rate"]), r["paradigm"]): r for r in read_csv(folder / "effects.csv")}


@pytest.mark.xdist_group("paradigms")
def test_rescorla_wagner_shows_blocking_and_overexpectation_and_not_latent_inhibition(small_battery):
    """Known analytic results of the delta rule: a pretrained A leaves no error for B to learn
    (blocking); A and B each at the US's drive over-predict it together (overexpectation);
    A presented alone while it predicts nothing has no error (no latent inhibition)."""
    _, out = small_battery
    verdicts = _verdicts(out)
    for rate in (0.1, 0.3):
        assert verdicts["rescorla_wagner", rate, "blocking"]["verdict"] == "shown"
        assert verdicts["rescorla_wagner", rate, "overexpectation"]["verdict"] == "shown"
        assert verdicts["rescorla_wagner", rate, "latent_inhibition"]["verdict"] == "absent"
        assert float(verdicts["rescorla_wagner", rate, "blocking"]["effect"]) < -20  # B's CR well under the control's
    # ASP has no shared prediction error: B is not blocked (Eq. 8 moves each CS on its own)
    assert verdicts["asp", 0.1, "blocking"]["verdict"] == "absent"


@pytest.mark.xdist_group("paradigms")
def test_no_plasticity_shows_no_phenomenon(small_battery):
    _, out = small_battery
    rows = [r for r in read_csv(out / "results.csv") if r["rule"] == "none"]
    assert rows and {float(r["response"]) for r in rows} == {0.0}  # no weight moves: no CR at all
    verdicts = {r["paradigm"]: r["verdict"] for r in read_csv(out / "effects.csv") if r["rule"] == "none"}
    assert {v for p, v in verdicts.items() if PARADIGMS[p].requires is None} == {"absent"}
    assert {v for p, v in verdicts.items() if PARADIGMS[p].requires is not None} <= {"n/a (A not acquired)", "n/a (B not acquired)",
                                                                                     "n/a (no extinction)"}


def test_each_paradigms_control_differs_from_its_experimental_group_only_where_it_says():
    """The groups have phases of as many trials; the phases a paradigm does not declare as
    differing are the same steps, draws included; the declared ones differ in what is
    given (the placebo: in its draws alone), and where their trials line up one to one they
    share their draws too (common random numbers): a stimulus or US given to both groups at
    a step comes at the same intensity."""
    for name, p in PARADIGMS.items():
        exp, ctrl = p.experimental, p.control
        assert len(exp) == len(ctrl), name
        assert [sum(n for n, _ in phase) for phase in exp] == [sum(n for n, _ in phase) for phase in ctrl], name
        for i, (a, b) in enumerate(zip(exp, ctrl)):
            if i in p.differs:
                assert (sorted(a) != sorted(b)) == (name != "placebo"), (name, i)
            else:
                assert sorted(a) == sorted(b), (name, i)
        for network, seed in ((0, 0), (0, 1), (1, 0)):
            e, c = schedule(p, "experimental", network, seed), schedule(p, "control", network, seed)
            starts = lambda s: [0, *(s.phase_end[:-1] + 1)]
            for i in range(len(exp)):
                se, sc = (slice(starts(s)[i], s.phase_end[i] + 1) for s in (e, c))
                if i not in p.differs:
                    assert np.array_equal(e.cs[se], c.cs[sc]) and np.array_equal(e.us[se], c.us[sc]), (name, i)
                    continue
                assert not (np.array_equal(e.cs[se], c.cs[sc]) and np.array_equal(e.us[se], c.us[sc])), (name, i)
                if p.shares_draws(i):
                    both = (e.cs[se] > 0) & (c.cs[sc] > 0)
                    assert np.array_equal(e.cs[se][both], c.cs[sc][both]), (name, i)
                    us = (e.us[se] > 0) & (c.us[sc] > 0)
                    assert np.array_equal(e.us[se][us], c.us[sc][us]), (name, i)
                elif name == "placebo":
                    assert not np.array_equal(e.us[se], c.us[sc]), name  # its own draws
            for s in (e, c):
                assert np.all(s.cs[s.trial_end] == 0) and np.all(s.us[s.trial_end] == 0), f"{name}: every trial ends with a blank step"
                assert s.trial_end.sum() == sum(n for phase in (exp if s is e else ctrl) for n, _ in phase), name
    assert [PARADIGMS[n].shares_draws(0) for n in ("conditioned_inhibition", "acquisition", "placebo")] == [True, True, False]
    assert not PARADIGMS["second_order"].shares_draws(1)  # 5 B>A- and 5 blank against 5 B- and 5 A-: the trials do not line up


def test_a_trial_of_several_steps_puts_the_us_on_its_last_step():
    """The serial, delay and trace trials (schedules.parse_trial): in trace conditioning the
    CS has gone when the US comes, in delay conditioning it is still there."""
    from aspjax.paradigms.schedules import parse_trial

    assert parse_trial("A+") == (("A", True),) and parse_trial("-") == (("", False),)
    assert parse_trial("B>A-") == (("B", False), ("A", False))
    assert parse_trial("A>_+") == (("A", False), ("", True)) and parse_trial("A>A+") == (("A", False), ("A", True))
    for bad in ("A", "A>+", "C+", ">A+"):
        with pytest.raises(ValueError, match="a trial is steps"):
            parse_trial(bad)
    trace, delay = (schedule(PARADIGMS["trace"], group, 0, 0, jitter=0.0) for group in ("experimental", "control"))
    for s, cs_at_us in ((trace, 0.0), (delay, 1.0)):
        at_us = s.us > 0
        assert at_us.sum() == 30 and np.all(s.cs[at_us, 0] == cs_at_us) and np.all(s.cs[np.roll(at_us, -1), 0] == 1.0)


@pytest.mark.xdist_group("paradigms")
def test_a_weight_the_equations_leave_unchanged_gives_exactly_no_effect(small_battery):
    """ASP in conditioned inhibition: Eq. 8 moves no weight without the US, so AX- and X-
    trials change nothing, and the A+ and B+ trials are the same draws in both groups
    (common random numbers): every row's CR equals its control's, bit for bit, and the
    effect and its interval are exactly 0."""
    _, out = small_battery
    rows = [r for r in read_csv(out / "results.csv") if r["rule"] == "asp" and r["paradigm"] == "conditioned_inhibition"]
    pairs = {}
    for r in rows:
        pairs.setdefault((r["network"], r["seed"]), {})[r["group"]] = r["response"]
    assert len(pairs) == 6 and all(p["experimental"] == p["control"] for p in pairs.values())
    cell = _verdicts(out)["asp", 0.1, "conditioned_inhibition"]
    assert [float(cell[k]) for k in ("effect", "low", "high", "low99", "high99")] == [0.0] * 5 and cell["verdict"] == "absent"
    assert float(cell["requirement"]) > 20  # B is an excitor: the summation test can show inhibition


@pytest.mark.xdist_group("paradigms")
def test_savings_is_not_applicable_where_nothing_extinguished(small_battery):
    """Savings presupposes an extinction: ASP (Eq. 8 moves nothing without the US) leaves A
    where it was, so its savings is n/a; the delta rule extinguishes and is judged; the
    rule that learns nothing has no acquisition to extinguish or to block with."""
    _, out = small_battery
    verdicts = _verdicts(out)
    assert verdicts["asp", 0.1, "savings"]["verdict"] == "n/a (no extinction)"
    assert float(verdicts["asp", 0.1, "savings"]["requirement"]) == 0.0
    assert not verdicts["rescorla_wagner", 0.1, "savings"]["verdict"].startswith("n/a")
    assert float(verdicts["rescorla_wagner", 0.1, "savings"]["requirement_high99"]) < -20
    assert {verdicts["none", 0.0, p]["verdict"] for p in ("extinction", "blocking", "reversal")} == {"n/a (A not acquired)"}


@pytest.mark.xdist_group("paradigms")
def test_the_table_is_the_configs_output_and_bad_input_is_one_line(small_battery, tmp_path, capsys):
    from aspjax.commands.paradigms import main

    config, out = small_battery
    rows = effect_rows(read_csv(out / "results.csv"), 0, 5.0)
    varied = read_csv(out / "sensitivity.csv")
    assert {r["changes"] for r in varied} == {"jitter 0"} and len(varied) == len(rows)  # the sensitivity run: every verdict again
    assert (out / "paradigms.md").read_text() == "\n".join(report_lines(rows, 5.0, 1, 3, 2, varied=varied))
    assert "| jitter 0 | " in (out / "paradigms.md").read_text()
    written = {f: (out / f).read_bytes() for f in ("paradigms.md", "effects.csv", "results.csv")}
    assert main([str(config), "--out", str(out), "--report-only", "--quiet"]) == 0
    assert {f: (out / f).read_bytes() for f in written} == written
    assert {"resolved.yaml", "results.csv", "curves.csv", "effects.csv", "paradigms.md", "paradigms.png"} <= {p.name for p in out.iterdir()}
    from aspjax.sweep.lock import FolderLock

    with FolderLock(out, ".aspjax-paradigms.lock"):  # another run holds the folder: refused, nothing touched
        capsys.readouterr()
        assert main([str(config), "--out", str(out), "--quiet"]) == 2
        assert "in use by a running aspjax-paradigms" in capsys.readouterr().err
    assert {f: (out / f).read_bytes() for f in written} == written
    for bad, message in (({"rules": [{"kind": "nope"}]}, "unknown rule 'nope'"), ({"paradigms": ["blockin"]}, "unknown paradigm 'blockin'"),
                         ({"networks": 1}, "networks"), ({"sensitivity": [{"rules": []}]}, "key 'sensitivity' may change")):
        path = tmp_path / "bad.yaml"
        path.write_text(yaml.safe_dump({**SMALL, **bad}))
        capsys.readouterr()
        assert main([str(path), "--out", str(tmp_path / "bad"), "--quiet"]) == 2
        err = capsys.readouterr().err
        assert message in err and err.count("\n") == 1, err
        assert not (tmp_path / "bad").exists()


def test_the_committed_report_is_its_results_output(tmp_path):
    """sweeps/paradigms' paradigms.md, effects.csv and robot.csv are what the report writes
    from the committed results.csv, curves.csv and the arena studies' trials.csv."""
    from aspjax.reports.paradigms import write_report

    committed = ROOT / "sweeps" / "paradigms"
    config = yaml.safe_load((committed / "resolved.yaml").read_text())
    for name in ("results.csv", "curves.csv", "sensitivity.csv"):
        shutil.copy(committed / name, tmp_path / name)
    write_report(tmp_path, config["base_seed"], config["margin"], config["report_rate"], config["networks"], config["seeds"],
                 str(ROOT / config["robot"]), str(ROOT / config["reversal"]))
    for name in ("paradigms.md", "effects.csv", "robot.csv"):
        mine = (tmp_path / name).read_text().replace(str(ROOT) + "/", "")
        assert mine == (committed / name).read_text(), name


@pytest.mark.xdist_group("paradigms")
def test_a_rule_of_ones_own_runs_through_the_battery_as_the_docs_say(capsys):
    """docs/paradigms.md's example (the README points to it), as written."""
    text = (ROOT / "docs" / "paradigms.md").read_text()
    section = text[text.index("## A rule of one's own"):]
    code = re.search(r"```python\n(.*?)```", section, re.S).group(1)
    from aspjax.plasticity import RULES

    try:
        exec(compile(code, "docs/paradigms.md", "exec"), {})
    finally:
        RULES.pop("delta_summed", None)  # the registry is the process's: leave it as the other tests expect it
    printed = capsys.readouterr().out
    assert re.search(r"delta_summed\s+blocking\s+shown", printed), printed
    assert re.search(r"delta_summed\s+latent_inhibition\s+absent", printed), printed


@pytest.mark.slow
def test_the_committed_battery_reruns_byte_for_byte(tmp_path):
    """aspjax-paradigms configs/paradigms.yaml gives the committed results.csv and curves.csv."""
    from aspjax.commands.paradigms import main

    assert main([str(ROOT / "configs" / "paradigms.yaml"), "--out", str(tmp_path / "out"), "--quiet"]) == 0
    for name in ("results.csv", "curves.csv", "sensitivity.csv", "paradigms.md", "effects.csv"):
        mine = (tmp_path / "out" / name).read_text().replace(str(ROOT) + "/", "")
        assert mine == (ROOT / "sweeps" / "paradigms" / name).read_text(), name


def test_the_battery_config_round_trips_through_its_resolved_yaml(tmp_path):
    from aspjax.decoding import to_plain
    from aspjax.paradigms.battery import load_battery_config

    config = load_battery_config(ROOT / "configs" / "paradigms.yaml")
    (tmp_path / "r.yaml").write_text(yaml.safe_dump(to_plain(config), sort_keys=False))
    assert load_battery_config(tmp_path / "r.yaml") == config
    assert yaml.safe_load((ROOT / "sweeps" / "paradigms" / "resolved.yaml").read_text()) == {**to_plain(config), "rules": to_plain(config.entries)}


def test_every_paradigms_source_is_in_the_references_of_docs_paradigms():
    references = [line for line in (ROOT / "docs" / "paradigms.md").read_text().splitlines() if line.startswith("- ") and "(" in line]
    cited = {(author, year) for p in PARADIGMS.values()
             for author, year in re.findall(r"([A-Z][a-z]+)(?: & [A-Z][a-z]+|(?:, [A-Z][a-z]+)+ & [A-Z][a-z]+)? (\d{4})", p.source)}
    assert len(cited) >= 12
    missing = [c for c in cited if not any(line.startswith(f"- {c[0]},") and f"({c[1]})" in line for line in references)]
    assert not missing, missing


def test_the_readmes_table_is_the_committed_batterys():
    readme = (ROOT / "README.md").read_text()
    section = readme[readme.index("## The conditioning phenomena battery"):]
    section = section[:section.index("\n## ", 3)]
    table = [line for line in section.split("What it says about ASP")[0].splitlines() if line.startswith("|")]
    committed = (ROOT / "sweeps" / "paradigms" / "paradigms.md").read_text()
    glance = committed[committed.index("## At a glance"):committed.index("## The paradigms")]
    assert table == [line for line in glance.splitlines() if line.startswith("|")]


def test_a_sonar_phase_shows_its_group_and_withholds_the_touch_only_in_the_first_phase():
    """The robot analogues' mechanics (SonarPhases): during the first phase only the named
    sonars read and, where touch does not teach, the rule is given none; after it, the
    stimulus reads as without phases; and trials.csv's association is the test sonars'."""
    import jax.numpy as jnp

    from aspjax.stimulus import SONAR_GROUPS, Sonar, SonarPhases

    dt, sonar, touch = 0.032, jnp.full(16, 512.0), jnp.ones(5)
    plain = Sonar()
    phased = Sonar(phases=SonarPhases(first_seconds=3.2, first_sonars="even", first_touch_teaches=False, test_sonars="odd"))
    first, later = jnp.int32(99), jnp.int32(100)  # 3.2 s = 100 control steps
    c = np.asarray(phased.read(first, dt, touch, sonar, None))
    assert np.all(c[list(SONAR_GROUPS["even"])] == 0.5) and np.all(c[list(SONAR_GROUPS["odd"])] == 0.0)
    assert np.array_equal(phased.read(later, dt, touch, sonar, None), plain.read(later, dt, touch, sonar, None))
    assert np.all(np.asarray(phased.taught_touch(first, dt, touch)) == 0) and np.all(np.asarray(phased.taught_touch(later, dt, touch)) == 1)
    assert plain.taught_touch(first, dt, touch) is touch and plain.measured_target(None, "w''") == "w''"  # no phases: nothing changes
    w_init, w_target = np.zeros((2, 16)), np.ones((2, 16))
    measured = phased.measured_target(w_init, w_target)
    assert np.all(measured[:, 1::2] == 1) and np.all(measured[:, ::2] == 0)  # only the odd sonars keep a span to measure


def test_the_swap_mirrors_the_sonars_and_a_blind_network_sees_nothing_of_the_first_phase():
    """Reversal's swap (SonarPhases.swap_after): from its step on, ds_j reads what ds_(15-j)
    senses; blocking_matched's blind network (first_network_blind): in the first phase the
    network is given 0 while the rule reads the sonars, after it both read them."""
    import jax.numpy as jnp

    from aspjax.decoding import ConfigError
    from aspjax.stimulus import Sonar, SonarPhases

    dt, touch, sonar = 0.032, jnp.zeros(5), jnp.arange(16.0) * 64.0
    swapped = Sonar(phases=SonarPhases(first_seconds=3.2, swap_after=3.2))
    before, after = jnp.int32(99), jnp.int32(100)
    assert np.array_equal(swapped.read(before, dt, touch, sonar, None), np.arange(16.0) / 16.0)
    assert np.array_equal(swapped.read(after, dt, touch, sonar, None), np.arange(15.0, -1.0, -1.0) / 16.0)
    assert swapped.boundary_step(dt) == 100 and Sonar().boundary_step(dt) == 0
    blind = Sonar(phases=SonarPhases(first_seconds=3.2, first_sonars="even", first_network_blind=True))
    c = blind.read(before, dt, touch, sonar, None)
    assert np.any(np.asarray(c) > 0) and np.all(np.asarray(blind.network_view(before, dt, c)) == 0)
    assert np.array_equal(blind.network_view(after, dt, c), c) and Sonar().network_view(before, dt, c) is c
    for bad, message in (({"first_network_blind": True}, "needs a first phase"), ({"first_seconds": 10.0, "swap_after": 5.0}, "one boundary"),
                         ({"swap_after": 0.0}, "must be > 0")):
        with pytest.raises(ConfigError, match=message):
            SonarPhases(**bad)


def test_the_second_phase_columns_count_only_after_the_boundary():
    """trials.csv's collisions and contact over a paradigm's second phase: a contact before
    the boundary counts in the whole trial's columns alone, one after it in both."""
    import jax.numpy as jnp

    from aspjax.metrics import accumulate, init_metrics, trial_columns
    from aspjax.trial import StepRecord

    m = init_metrics(jnp.zeros(3))
    touches = [0, 1, 1, 0, 0, 1, 0]  # an onset at step 2 (before the boundary at 4), one at step 6
    for t, on in enumerate(touches, start=1):
        record = StepRecord(step=jnp.int32(t), pose=jnp.zeros(3), moved=jnp.float32(0.0), turned=jnp.float32(0.0),
                            touch=jnp.full(5, float(on)), speeds=jnp.zeros(2), conditioned=jnp.zeros(16), weights=jnp.zeros((2, 16)))
        m = accumulate(m, record, jnp.zeros((0, 4)), 1.0, boundary_step=4)
    batched = jax_tree_batch(m)
    columns = trial_columns(batched, np.zeros((1, 2, 16)), np.zeros((1, 2, 16)), np.ones((1, 2, 16)), np.array([2]), 1.0, 7.0, phases=True)
    assert int(columns["collisions"][0]) == 2 and int(columns["collisions_second_phase"][0]) == 1
    assert float(columns["contact_time_s"][0]) == 3.0 and float(columns["contact_time_second_phase_s"][0]) == 1.0
    assert "collisions_second_phase" not in trial_columns(batched, np.zeros((1, 2, 16)), np.zeros((1, 2, 16)), np.ones((1, 2, 16)),
                                                          np.array([2]), 1.0, 7.0)


def jax_tree_batch(tree):
    """A pytree with a leading axis of one (one trial)."""
    import jax

    return jax.tree_util.tree_map(lambda x: np.asarray(x)[None], tree)


def test_the_committed_robot_columns_are_tests_or_say_they_are_not():
    """The committed arena analogues: the touch-gated rules' latent-inhibition groups are the
    same trials (identical by construction), Oja's are not; blocking_matched's first phase
    is the control's, touch for touch; the reversal study holds every rule of its config."""
    from aspjax.reports.robot_paradigms import IDENTICAL

    rows = read_csv(ROOT / "sweeps" / "paradigms" / "robot.csv")
    verdict = {(r["rule"], r["paradigm"], r["metric"]): r["verdict"] for r in rows}
    assert verdict["asp", "latent_inhibition", "degree_of_association"] == IDENTICAL
    assert verdict["rescorla_wagner_touch", "latent_inhibition", "degree_of_association"] == IDENTICAL
    assert verdict["hebbian", "latent_inhibition", "degree_of_association"] != IDENTICAL
    for r in rows:
        if r["paradigm"] == "blocking_matched":
            assert r["contact_first_experimental"] == r["contact_first_control"], r
    reversal = yaml.safe_load((ROOT / "configs" / "reversal_robot.yaml").read_text())
    rules = {v["name"].split(" ")[0] for v in reversal["variants"]["named"]}
    assert {r["rule"] for r in rows if r["paradigm"] == "reversal"} == rules and len(rules) == 6


def test_the_rules_said_identical_by_construction_learn_nothing_without_touch_from_w_prime_zero():
    """docs/paradigms.md's claim behind the arena's latent-inhibition verdicts: with no touch
    and w = w' = 0 (the trained network's distance weights), ASP, the touch-gated and the
    ungated delta rule leave every weight exactly where it is, whatever the sonars read;
    Oja's rule does not (it is the test)."""
    import jax.numpy as jnp

    from aspjax.plasticity import RULES, TABLE_1_SENSITIVITY, Synapses

    w_us = jnp.asarray(np.random.default_rng(0).normal(size=(10, 5)), jnp.float32)
    zeros = jnp.zeros((10, 16))
    synapses = Synapses(w_us=w_us, w_init=zeros, w_target=zeros + 0.3, sensitivity=jnp.asarray(TABLE_1_SENSITIVITY))
    c, h, no_touch = jnp.linspace(0.1, 1.0, 16), jnp.tanh(jnp.linspace(-1.0, 1.0, 10)), jnp.zeros(5)
    for kind, rate in (("asp", 2.0), ("rescorla_wagner_touch", 1.0), ("rescorla_wagner", 1.0), ("hebbian", 0.03)):
        rule = RULES[kind].build(rate)
        moved = rule.update(rule.init(synapses), no_touch, c, h, synapses).w
        assert np.array_equal(np.asarray(moved), np.zeros((10, 16))) == (kind != "hebbian"), kind
