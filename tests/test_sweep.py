"""The sweep: smoke run end to end, batch independence, resume, bad configs, failed trials."""

import dataclasses
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
import yaml

from aspjax import compile_cache
from aspjax.sweep import checkpoints, load_config, run
from aspjax.reports.claims import VERDICTS, claims
from aspjax.reports.statistics import REPORTED_VERDICTS
from aspjax.commands.sweep import main as sweep_main
from aspjax.sweep.config import from_dict
from aspjax.commands.report import load_results
from aspjax.commands.report import main as report_main
from aspjax.sweep.results import differing_results

TRIAL_COLUMNS = ["trial", "start_pose", "rate", "seed", "collisions", "contact_time_s", "explored_area_m2", "path_length_m", "dead_end_time_s",
                 "dead_end_turning_time_s", "confined", "confined_at_s", "mean_conditioned_weight", "degree_of_association", "trapped", "trapped_at_s",
                 "collisions_refractory", "rest_time_s", "free_time_s", "failed", "failed_step"]
OUTPUTS = ["resolved.yaml", "trials.csv", "summary.csv", "summary.md", "fig2.png", "explored_area.png", "association.png", "trajectories.png"]


@pytest.mark.xdist_group("smoke")  # tests/shapes.py
def test_smoke_end_to_end(tmp_path, capsys, smoke, read_csv):
    out = tmp_path / "smoke"
    assert sweep_main([str(smoke), "--out", str(out)]) == 0
    captured = capsys.readouterr()
    assert "env-steps/s" in captured.err and "simulated" in captured.err  # progress on stderr
    assert "peak memory" in captured.out and "wall" in captured.out
    for name in OUTPUTS:
        assert (out / name).stat().st_size > 0, name
    for name in OUTPUTS:
        if name.endswith(".png"):
            assert (out / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    rows = read_csv(out / "trials.csv")
    assert list(rows[0].keys()) == TRIAL_COLUMNS
    assert len(rows) == 3 * 5 * 2
    assert {(r["start_pose"], r["rate"], r["seed"]) for r in rows} == {(str(p), f"{a:g}", str(s)) for p in (1, 2, 3) for a in (0, 0.001, 0.01, 0.1, 1) for s in (0, 1)}
    assert all(r["failed"] == "0" for r in rows)
    summary = read_csv(out / "summary.csv")
    assert len(summary) == 5 * 4 and "collisions_change_pct" in summary[0]
    # the claims table holds every claim with the verdict its trials give (the paper's six,
    # the trapping clause, then the two reductions under each other definition of a collision)
    md = (out / "summary.md").read_text()
    table = md.split("## The paper's claims, point by point")[1].split("**False alarms")[0]
    shown = [line.split(" | ")[2].strip("*") for line in table.splitlines() if line.startswith("| ") and " | **" in line]
    found = claims(load_results(out))
    expected = [c.shown for c in found]
    assert len(expected) == 11 and {c.verdict for c in found} <= set(REPORTED_VERDICTS) and {c.judged for c in found} <= set(VERDICTS)
    assert shown == expected
    assert "False alarms, measured" in md and "99% CI" in md
    # the report rewritten from trials.csv alone is the run's, byte for byte
    before = {name: (out / name).read_bytes() for name in OUTPUTS}
    assert report_main([str(out)]) == 0
    assert {name: (out / name).read_bytes() for name in OUTPUTS} == before
    assert load_config(out / "resolved.yaml").fingerprint() == load_config(smoke).fingerprint()


@pytest.mark.xdist_group("short")  # tests/shapes.py
def test_quiet_silences_progress(tmp_path, capsys, smoke):
    assert sweep_main([str(smoke), "--out", str(tmp_path / "q"), "--quiet", "--seeds", "1", "--duration", "0.32"]) == 0
    assert capsys.readouterr().err == ""


def _single(config_dict):
    return run(from_dict(config_dict))


@pytest.mark.slow  # layout independence is checked bit for bit in the default run (test_distributed.py)
def test_batch_independence_over_30_seconds(smoke):
    """A trial run alone agrees with the same trial inside a 30-trial batch over 30 s.

    The keys, hence every noise sample, are the same by construction; XLA may still round
    the last bit differently for another batch size (docs/reproducibility.md), so positions are
    compared to 10 um and event counts exactly.
    """
    base = yaml.safe_load(smoke.read_text())
    base.update(duration=30.08, chunk_seconds=4.8)
    big = _single(dict(base, seeds=2))
    for pose, rate in [(3, 0.1), (2, 1.0)]:
        alone = _single(dict(base, seeds=1, start_poses=[pose], rates=[rate]))
        idx = np.flatnonzero((big.ids.pose_number == pose) & np.isclose(big.ids.rate, rate) & (big.ids.seed == 0))[0]
        assert big.metrics["collisions"][idx] > 0  # the trial does something worth comparing
        for name in ("collisions", "trapped"):
            assert alone.metrics[name][0] == big.metrics[name][idx], name
        for name in ("contact_time_s", "dead_end_time_s"):
            assert abs(alone.metrics[name][0] - big.metrics[name][idx]) <= 2 * 0.032, name
        np.testing.assert_allclose(alone.traces["xy"][0], big.traces["xy"][idx], atol=1e-5)
        np.testing.assert_allclose(alone.traces["association"][0], big.traces["association"][idx], atol=1e-5)
        np.testing.assert_allclose(alone.metrics["path_length_m"][0], big.metrics["path_length_m"][idx], rtol=1e-5)


@pytest.mark.xdist_group("short")  # tests/shapes.py
def test_resume_after_stop_equals_uninterrupted(tmp_path, smoke, monkeypatch):
    config = from_dict(dict(yaml.safe_load(smoke.read_text()), seeds=1, duration=0.96, chunk_seconds=0.32))  # 3 chunks
    monkeypatch.setattr(compile_cache, "traced_folder", lambda: tmp_path / "traced")  # no trace stored yet
    told = []
    full = run(config, tmp_path / "full", before_compile=lambda: told.append(1))
    assert told == [1]  # 3 chunks of one shape: one program traced anew, told once before it compiles
    run(config, tmp_path / "again", before_compile=lambda: told.append(2))
    assert told == [1]  # its stored trace read back: the compilation cache has it, nothing to wait for
    part = run(config, tmp_path / "resumed", stop_after_chunks=1)
    assert part.timing.steps_done < config.total_steps
    resumed = run(config, tmp_path / "resumed")
    assert resumed.timing.steps_this_run == config.total_steps - part.timing.steps_done
    for name in full.metrics:
        np.testing.assert_array_equal(full.metrics[name], resumed.metrics[name], err_msg=name)
    assert differing_results(full, resumed) == []


@pytest.mark.xdist_group("smoke")  # tests/shapes.py
def test_waves_give_the_same_results_and_resume_across_wave_boundaries(tmp_path, smoke):
    """60 trials in blocks of 30 as 2 waves of one block (and as 1 wave): bit-identical,
    also when stopped inside the first wave and again inside the second, and resumed."""
    config = load_config(smoke, {"seeds": 4, "duration": 3.2})  # 2 chunks per wave
    whole = run(config, tmp_path / "one")
    assert whole.timing.waves == 1
    waves = run(config, tmp_path / "two", wave_trials=30)
    assert waves.timing.waves == 2 and waves.timing.wave_trials == 30
    assert differing_results(whole, waves) == []
    assert (tmp_path / "two" / "traces" / "xy.npy").exists()
    first = run(config, tmp_path / "stopped", wave_trials=30, stop_after_chunks=1)
    assert len(first.ids) == 0  # no wave finished yet
    second = run(config, tmp_path / "stopped", wave_trials=30, stop_after_chunks=2)
    assert len(second.ids) == 30  # the first wave finished, the second started
    rest = run(config, tmp_path / "stopped", wave_trials=3000)  # the checkpoint's waves win
    assert rest.timing.waves == 2 and differing_results(whole, rest) == []
    for name in whole.metrics:
        np.testing.assert_array_equal(whole.metrics[name], rest.metrics[name], err_msg=name)


@pytest.mark.slow  # resuming is checked in process by default (test_resume_after_stop_equals_uninterrupted)
def test_resume_after_sigkill_gives_identical_results(tmp_path, write_config):
    cfg = write_config("kill", duration=16.0, chunk_seconds=1.6, seeds=1)
    env = dict(os.environ, PYTHONUNBUFFERED="1")
    cmd = [sys.executable, "-m", "aspjax.commands.sweep", str(cfg), "--quiet"]
    assert subprocess.run(cmd + ["--out", str(tmp_path / "ref")], env=env, capture_output=True).returncode == 0
    proc = subprocess.Popen(cmd + ["--out", str(tmp_path / "killed")], env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    ckpt = tmp_path / "killed" / checkpoints.CHECKPOINT
    deadline = time.time() + 120
    while not ckpt.exists() and time.time() < deadline and proc.poll() is None:
        time.sleep(0.05)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    assert ckpt.exists() and not (tmp_path / "killed" / "trials.csv").exists()  # killed mid-run
    res = subprocess.run(cmd + ["--out", str(tmp_path / "killed")], env=env, capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    assert (tmp_path / "killed" / "trials.csv").read_text() == (tmp_path / "ref" / "trials.csv").read_text()


@pytest.mark.xdist_group("short")  # tests/shapes.py
def test_unreadable_checkpoint_is_moved_aside_and_the_run_starts_over(tmp_path, capsys, write_config):
    cfg = write_config(seeds=1, duration=0.32)
    out = tmp_path / "o"
    argv = [str(cfg), "--out", str(out), "--quiet"]
    assert sweep_main(argv) == 0
    reference = (out / "trials.csv").read_text()
    (out / "trials.csv").unlink()
    (out / checkpoints.CHECKPOINT).write_bytes(b"PK\x03\x04 truncated")
    capsys.readouterr()
    assert sweep_main(argv) == 0
    notes = [line for line in capsys.readouterr().err.splitlines() if "cannot be read" in line]
    assert len(notes) == 1 and "starting over" in notes[0]
    assert (out / "checkpoint.npz.unreadable").read_bytes() == b"PK\x03\x04 truncated"
    assert (out / "trials.csv").read_text() == reference


@pytest.mark.xdist_group("short")  # tests/shapes.py
def test_other_config_in_same_folder_refused_unless_fresh(tmp_path, capsys, smoke, write_config, read_csv):
    out = tmp_path / "o"
    assert sweep_main([str(smoke), "--out", str(out), "--quiet", "--seeds", "1", "--duration", "0.32"]) == 0
    before = (out / "trials.csv").read_text()
    other = write_config(seeds=1, duration=0.32, base_seed=7)  # other noise, same compiled program
    assert sweep_main([str(other), "--out", str(out), "--quiet"]) == 2
    assert "different config" in capsys.readouterr().err
    assert (out / "trials.csv").read_text() == before
    assert sweep_main([str(other), "--out", str(out), "--quiet", "--fresh"]) == 0
    assert len(read_csv(out / "trials.csv")) == 15 and (out / "trials.csv").read_text() != before
    assert load_config(out / "resolved.yaml").base_seed == 7


BAD = {
    "unknown key": ({"colour": "red"}, "colour"),
    "wrong type": ({"seeds": "many"}, "seeds"),
    "rate above the rule's range": ({"rates": [0.0, 2.5]}, "admissible [0, 2]"),
    "negative rate": ({"rates": [-0.1]}, "-0.1"),
    "sensitivity shape": ({"sensitivity": [[0.2, 0.4]]}, "sensitivity"),
    "negative sensitivity": ({"sensitivity": [[-1.0] * 5] * 16}, "sensitivity"),
    "seeds < 1": ({"seeds": 0}, "seeds"),
    "duration <= 0": ({"duration": 0}, "duration"),
    "unknown arena": ({"world": {"arena": "maze"}}, "maze"),
    "corridor too narrow": ({"world": {"corridor_width": 0.3}}, "world.corridor_width"),
    "old and new place of a key": ({"arena": "bay", "world": {"arena": "corridor"}}, "twice"),
    "unknown start pose": ({"start_poses": [1, 4]}, "4"),
    "unreadable network": ({"network": "no/such/net.npz"}, "no/such/net.npz"),
    "block_trials < 1": ({"block_trials": 0}, "block_trials"),
    "block_trials not an integer": ({"block_trials": 2.5}, "block_trials"),
    "unknown train key": ({"train": {"hiden": 4}}, "train.hiden"),
    "train hidden < 1": ({"train": {"hidden": 0}}, "train.hidden"),
    "noise out of range": ({"world": {"slip_noise": 1.5}}, "world.slip_noise"),
    "unknown drive": ({"world": {"drive": "hover"}}, "hover"),
    "world not a mapping": ({"world": 3}, "world"),
    "old noise section": ({"noise": {"slip": 0.1}}, "noise"),
    "bell pressed > period": ({"bell": {"period": 2.0, "pressed": 3.0}}, "bell.pressed"),
    "unknown conditioned": ({"conditioned": "smell"}, "smell"),
    "infinite duration": ({"duration": float("inf")}, "inf"),
    "NaN chunk_seconds": ({"chunk_seconds": float("nan")}, "nan"),
    "duration past the step counter": ({"duration": 1e12}, "int32"),
}


@pytest.mark.parametrize("case", list(BAD))
def test_bad_config_is_one_line_exit_2_nothing_written(tmp_path, capsys, case, write_config):
    changes, value = BAD[case]
    cfg = write_config(**changes)
    out = tmp_path / "out"
    assert sweep_main([str(cfg), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "Traceback" not in err
    assert str(cfg) in err and value in err
    key = next(iter(changes))
    assert key in err
    assert not out.exists()


def test_a_key_given_twice_is_refused(tmp_path, capsys, smoke):
    cfg = tmp_path / "twice.yaml"
    cfg.write_text(smoke.read_text() + "seeds: 3\n")
    assert sweep_main([str(cfg), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "'seeds' appears twice" in err and str(cfg) in err
    assert not (tmp_path / "out").exists()


def test_bad_network_file_contents_exit_2(tmp_path, capsys, write_config):
    net = tmp_path / "broken.npz"
    net.write_bytes(b"not a zip")
    cfg = write_config(network=str(net))
    assert sweep_main([str(cfg), "--out", str(tmp_path / "out"), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "broken.npz" in err and "truncated" in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "out" / "trials.csv").exists()


def test_block_size_rule(root, smoke):
    assert load_config(root / "configs" / "paper.yaml").trials_per_block == 45  # 10 blocks: 1, 2, 5 or 10 devices need no padding
    assert load_config(smoke).trials_per_block == 30  # 30 trials: no divisor in [16, 64] with an even block count
    assert load_config(smoke, {"seeds": 1}).trials_per_block == 15  # fewer trials than 16: one block
    assert load_config(smoke, {"seeds": 97}).trials_per_block == 64  # 1455 = 3 x 5 x 97: no divisor in [16, 64], padded
    assert load_config(smoke, {"block_trials": 8}).trials_per_block == 8


def test_blocks_that_do_not_divide_the_trials_are_padded(smoke):
    config = load_config(smoke, {"block_trials": 8, "duration": 0.32})
    res = run(config)
    assert res.timing.padded_trials == 32 and len(res.ids) == 30
    assert res.traces["xy"].shape[0] == 30 and np.all(np.isfinite(res.traces["xy"]))


def test_resolved_config_round_trips(root, tmp_path):
    from aspjax.sweep import dump_config

    for path in sorted((root / "configs").glob("*.yaml")):
        if path.name.startswith(("tune_", "rules_contrasts")) or path.name == "paradigms.yaml":  # aspjax-tune's (tests/test_tune.py), aspjax-paradigms' (tests/test_paradigms.py), aspjax-contrast's families (tests/test_contest.py)
            continue
        config = load_config(path)
        (tmp_path / "r.yaml").write_text(dump_config(config))
        again = load_config(tmp_path / "r.yaml", {"name": config.name})
        assert again == config and again.fingerprint() == config.fingerprint(), path.name


def test_cli_overrides(tmp_path, capsys, smoke):
    config = load_config(smoke, {"seeds": 3, "duration": 1.6})
    assert config.seeds == 3 and config.total_steps == 50
    assert sweep_main([str(smoke), "--out", str(tmp_path / "out"), "--block-trials", "0"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "block_trials" in err and not (tmp_path / "out").exists()


@pytest.mark.xdist_group("smoke")  # tests/shapes.py
def test_non_finite_trials_marked_failed_others_finish(tmp_path, capsys, monkeypatch, smoke, read_csv):
    import aspjax.sim.arenas as arenas

    original = arenas._corridor

    def corridor_with_a_broken_pose(width=None, depth=None):
        a = original(width, depth)
        poses = a.start_poses.copy()
        poses[1] = np.nan  # start pose 2 cannot be simulated
        return dataclasses.replace(a, start_poses=poses)

    monkeypatch.setitem(arenas.ARENAS, "corridor", corridor_with_a_broken_pose)
    out = tmp_path / "f"
    assert sweep_main([str(smoke), "--out", str(out), "--quiet"]) == 3
    assert "marked failed" in capsys.readouterr().err
    rows = read_csv(out / "trials.csv")
    for r in rows:
        if r["start_pose"] == "2":
            assert r["failed"] == "1" and r["failed_step"] == "1"
        else:
            assert r["failed"] == "0" and r["failed_step"] == "-1" and int(r["collisions"]) >= 0
