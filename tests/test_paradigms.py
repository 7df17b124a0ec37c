"""The conditioning phenomena battery (aspjax.paradigms, aspjax-paradigms; docs/paradigms.md)."""

from __future__ import annotations

import pathlib
import re
import shutil

import numpy as np
import pytest
import yaml

from aspjax.paradigms import PARADIGMS, schedule
from aspjax.paradigms.schedules import phase_bounds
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
    assert {r["verdict"] for r in read_csv(out / "effects.csv") if r["rule"] == "none"} == {"absent"}


def test_each_paradigms_control_differs_from_its_experimental_group_only_where_it_says():
    """The groups have phases of equal length; the phases a paradigm does not declare as
    differing are the same trials and the same draws (common random numbers); the declared
    ones differ in what is given (the placebo: in its draws alone)."""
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
            (c_e, u_e), (c_c, u_c) = schedule(p, "experimental", network, seed), schedule(p, "control", network, seed)
            bounds = [0, *phase_bounds(exp), sum(n for phase in exp for n, _ in phase)]
            for i in range(len(exp)):
                steps = slice(2 * bounds[i], 2 * bounds[i + 1])
                same = np.array_equal(c_e[steps], c_c[steps]) and np.array_equal(u_e[steps], u_c[steps])
                assert same == (i not in p.differs), (name, i, network, seed)
        assert np.all(u_e[1::2] == 0) and np.all(c_e[1::2] == 0), f"{name}: every trial's second step is blank"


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
    from the committed results.csv, curves.csv and the robot analogues' trials.csv."""
    from aspjax.reports.paradigms import write_report

    committed = ROOT / "sweeps" / "paradigms"
    config = yaml.safe_load((committed / "resolved.yaml").read_text())
    for name in ("results.csv", "curves.csv", "sensitivity.csv"):
        shutil.copy(committed / name, tmp_path / name)
    write_report(tmp_path, config["base_seed"], config["margin"], config["report_rate"], config["networks"], config["seeds"],
                 str(ROOT / config["robot"]))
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
