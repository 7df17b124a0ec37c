"""Experiment 1 (bell): the key schedule, acquisition and extinction in closed loop; the
dissociation config; the opt-in term's config."""

import jax.numpy as jnp
import numpy as np
import pytest
import yaml

from aspjax.stimulus import BellSchedule
from aspjax.sweep import load_config, run
from aspjax.commands.sweep import main as sweep_main
from aspjax.sweep.config import from_dict


def test_bell_schedule_follows_the_authors_phases():
    s = BellSchedule(phase_seconds=60.0, period=10.0, pressed=3.0)
    bell = lambda t, touching: float(s.bell(jnp.float32(t), jnp.bool_(touching)))
    # 1: 3 s every 10 s, collisions irrelevant
    assert bell(1.0, False) == 1 and bell(2.9, True) == 1 and bell(5.0, True) == 0 and bell(12.0, False) == 1
    # 2: exactly while colliding
    assert bell(61.0, False) == 0 and bell(65.0, True) == 1 and bell(71.0, False) == 0
    # 3: both
    assert bell(121.0, False) == 1 and bell(125.0, True) == 1 and bell(125.0, False) == 0
    # 4: never
    assert bell(181.0, False) == 0 and bell(185.0, True) == 0
    # 5: periodic, only without a collision; and it stays in phase 5 afterwards
    assert bell(241.0, False) == 1 and bell(241.0, True) == 0 and bell(245.0, False) == 0
    assert bell(301.0, False) == 1 and bell(301.0, True) == 0


@pytest.mark.slow  # its own program (the bell input); the bell schedule is checked above by default
def test_bell_config_associates_then_extinguishes(root):
    raw = yaml.safe_load((root / "configs" / "bell.yaml").read_text())
    raw.update(rates=[0.1], seeds=2, duration=150.0, bell={"phase_seconds": 30.0, "period": 10.0, "pressed": 3.0}, record_every=5)
    res = run(from_dict(raw))
    t = (np.arange(res.traces["association"].shape[1]) + 1) * 5 * 0.032
    end_of = lambda phase: np.flatnonzero(t <= 30.0 * phase)[-1]
    assoc = res.traces["association"]
    assert np.all(assoc[:, end_of(3)] > 0.5)  # learned during phases 2-3
    assert np.all(assoc[:, end_of(4)] < 0.05)  # back within 5 % of w' after dissociation
    assert np.all(res.metrics["collisions"] > 0)


def test_bell_and_dissociation_configs_load(root):
    bell = load_config(root / "configs" / "bell.yaml")
    assert bell.conditioned == "bell" and bell.sensitivity_matrix().shape == (1, 5) and bell.world.arena == "openbox"
    np.testing.assert_allclose(bell.sensitivity_matrix().sum(), 1.0)
    dis = load_config(root / "configs" / "dissociation.yaml")
    assert dis.blind_after == dis.duration / 2 and dis.conditioned == "sonar"
    assert load_config(root / "configs" / "paper_unpaired.yaml").rule.parameters()["dissociation_rate"] > 0
    assert load_config(root / "configs" / "paper.yaml").rule.is_eq8
    assert load_config(root / "configs" / "paper_corridor.yaml").rule.is_eq8


def test_blinding_dissociates_in_closed_loop(smoke):
    raw = yaml.safe_load(smoke.read_text())
    raw.update(start_poses=[3], rates=[1.0], seeds=2, duration=60.0, blind_after=30.0, chunk_seconds=6.0)
    res = run(from_dict(raw))
    t = (np.arange(res.traces["association"].shape[1]) + 1) * 5 * 0.032
    at_blind = res.traces["association"][:, np.flatnonzero(t <= 30.0)[-1]]
    assert np.all(at_blind > 0.1)
    assert np.all(res.traces["association"][:, -1] < at_blind)  # returning toward w'
    before = res.traces["collisions"][:, np.flatnonzero(t <= 30.0)[-1]]
    after = res.traces["collisions"][:, -1] - before
    assert after.sum() > before.sum()  # collisions rise again without the distance sensors


@pytest.mark.parametrize(
    "changes, value",
    [
        ({"conditioned": "smell"}, "smell"),
        ({"conditioned": "bell", "sensitivity": "table1"}, "table1"),
        ({"conditioned": "bell", "sensitivity": [[0.2] * 5] * 2}, "1 x 5"),
        ({"rule": {"kind": "asp", "dissociation_rate": 1.5}}, "1.5"),
        ({"blind_after": -3}, "-3"),
    ],
)
def test_new_keys_are_validated(tmp_path, capsys, changes, value, write_config):
    cfg = write_config(**changes)
    assert sweep_main([str(cfg), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert value in err and str(cfg) in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "out").exists()


def test_the_bell_report_has_a_row_per_rate_and_phase_and_its_figure(root, tmp_path):
    """The bell's summary.md section and bell.png (aspjax/reports/stimuli.py) from a run's
    traces, here made up: one row per rate and phase present, for every rate."""
    from aspjax.reports.stimuli import stimulus_figures, stimulus_lines
    from aspjax.sweep.identity import trial_identities
    from aspjax.sweep.program import trace_records
    from aspjax.sweep.results import Results

    config = load_config(root / "configs" / "bell.yaml", {"seeds": 2, "duration": 130.0, "rates": [0.1, 1.0]})
    ids = trial_identities(config, (0,))
    n, records = len(ids), trace_records(config)
    rng = np.random.default_rng(0)
    traces = {"speed_sum": rng.normal(size=(n, records)).astype(np.float32), "conditioned": (rng.random((n, records)) < 0.3).astype(np.float32),
              "touching": rng.random((n, records)) < 0.2, "association": rng.random((n, records)).astype(np.float32)}
    res = Results(config, [config.name], [config], ids, {}, traces, np.zeros(n, bool), np.full(n, -1), {}, [None], None, "math: portable")
    lines = stimulus_lines(config.stimulus, res)
    assert "## Experiment 1 (bell), per phase" in lines
    rows = [line for line in lines if line.startswith("| 0.1 |") or line.startswith("| 1 |")]
    assert len(rows) == 2 * 3  # two rates x the three phases 130 s of 60-s phases reach
    figures = stimulus_figures(config.stimulus)
    assert list(figures) == ["bell.png"]
    figures["bell.png"](tmp_path / "bell.png", res)
    assert (tmp_path / "bell.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
