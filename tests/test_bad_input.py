"""Malformed values at the edges: every numeric config key and flag, one at a time.

Each case must be refused in one line naming the key (or flag) and the value, with exit 2,
before anything is written (tests/test_sweep.py holds the non-numeric cases).
"""

import math

import pytest

from aspjax.commands.replay import main as replay_main
from aspjax.commands.sweep import main as sweep_main
from aspjax.commands.train import main as train_main

INF, NAN = math.inf, math.nan
BAD_FLOATS = (INF, -INF, NAN)

#: key path -> out-of-range values (non-finite ones are added for every float key)
NUMERIC_KEYS = {
    "seeds": (0, -1, 2**31, 10**12),
    "duration": (0, -1.0, 1e12),
    "chunk_seconds": (0, -1.0, 0.001),
    "record_every": (0, -5, 10**9),
    "block_trials": (0, -1, 10**6),
    "base_seed": (2**63, -(2**63) - 1),
    "blind_after": (-1.0, 1e9),
    "rule.dissociation_rate": (-0.1, 1.5),
    "train.hidden": (0, -1, 10**6),
    "train.seed": (2**63,),
    "train.steps": (0, 10**8),
    "train.learning_rate": (0, -1.0, 10.0),
    "train.tolerance": (0, 100.0),
    "world.control_dt": (0, -1.0, 10.0),
    "world.substeps": (0, 65, 10**6),
    "world.slip_noise": (-0.1, 1.0),
    "world.sonar_noise": (-0.1, 1.0),
    "world.max_wheel_speed": (0, -1.0, 1e6),
    "bell.phase_seconds": (0, -1.0),
    "bell.period": (0, -1.0),
    "bell.pressed": (-1.0, 11.0),
}
FLOAT_KEYS = {"duration", "chunk_seconds", "blind_after", "rule.dissociation_rate", "train.learning_rate", "train.tolerance",
              "world.control_dt", "world.slip_noise", "world.sonar_noise", "world.max_wheel_speed",
              "bell.phase_seconds", "bell.period", "bell.pressed"}
LIST_KEYS = {"rates": ([-0.1], [2.5], [INF], [NAN]), "start_poses": ([0], [4], [10**12]),
             "sensitivity": ([[INF] * 5] * 16, [[NAN] * 5] * 16, [[1e39] * 5] * 16)}

CONFIG_CASES = [(k, v) for k, values in NUMERIC_KEYS.items() for v in values + (BAD_FLOATS if k in FLOAT_KEYS else ())]
CONFIG_CASES += [(k, v) for k, values in LIST_KEYS.items() for v in values]


def _case_id(case):
    key, value = case
    return f"{key}={str(value)[:12]}"


def _nested(key: str, value):
    """{"train": {"hidden": 0}} for "train.hidden"."""
    head, _, tail = key.partition(".")
    return {head: {tail: value}} if tail else {head: value}


def _exit_code(main, argv) -> int:
    """A CLI's exit status, whether it returns it or argparse exits."""
    try:
        return main(argv)
    except SystemExit as stop:
        return stop.code


def _one_line_exit_2(code, capsys, *needles):
    err = capsys.readouterr().err.strip()
    assert code == 2, err
    assert len(err.splitlines()) == 1 and "Traceback" not in err, err
    for needle in needles:
        assert needle in err, (needle, err)
    return err


@pytest.mark.parametrize("case", CONFIG_CASES, ids=_case_id)
def test_every_numeric_key_has_a_range(tmp_path, capsys, write_config, case):
    key, value = case
    if key.startswith("bell."):  # a bell schedule is read only by a bell sweep
        cfg = write_config(conditioned="bell", sensitivity="uniform", **_nested(key, value))
    else:
        cfg = write_config(**_nested(key, value))
    out = tmp_path / "out"
    err = _one_line_exit_2(_exit_code(sweep_main, [str(cfg), "--out", str(out)]), capsys, str(cfg), f"'{key}'")
    if not isinstance(value, list):
        shown = {INF: "inf", -INF: "-inf"}.get(value, "nan" if value != value else repr(value))
        assert shown in err, (shown, err)
    assert not out.exists()


@pytest.mark.parametrize("rule, words", [
    ({"kind": "magic"}, "key 'rule.kind' has unknown value 'magic'; valid: asp, none, oracle, hebbian, rescorla_wagner"),
    ({"kind": "hebbian", "dissociation_rate": 0.1}, "key 'rule.dissociation_rate' is not a parameter of rule 'hebbian'"),
    ({"kind": "asp", "rate": 0.1}, "unknown key 'rule.rate'"),
    ("asp", "key 'rule' must be a mapping"),
], ids=["unknown kind", "parameter of another kind", "unknown parameter", "not a mapping"])
def test_a_bad_rule_is_one_line_exit_2(tmp_path, capsys, write_config, rule, words):
    out = tmp_path / "out"
    _one_line_exit_2(_exit_code(sweep_main, [str(write_config(rule=rule)), "--out", str(out)]), capsys, words)
    assert not out.exists()


def test_the_old_top_level_dissociation_rate_is_read_into_the_rule(write_config):
    from aspjax.sweep.config import load_config

    notes = []
    config = load_config(write_config(dissociation_rate=0.25), on_note=notes.append)
    assert config.rule.kind == "asp" and config.rule.parameters() == {"dissociation_rate": 0.25}
    assert len(notes) == 1 and "'rule.dissociation_rate'" in notes[0]


SWEEP_FLAGS = [
    ("--seeds", "0"), ("--seeds", "1e8"), ("--seeds", str(2**31)), ("--seeds", "many"),
    ("--duration", "inf"), ("--duration", "nan"), ("--duration", "-1"), ("--duration", "1e12"),
    ("--block-trials", "0"), ("--block-trials", "1000000"),
    ("--cpu-devices", "0"), ("--cpu-devices", "1000000"),
    ("--devices", "0"), ("--devices", "1000"),
]


@pytest.mark.parametrize("flag,value", SWEEP_FLAGS)
def test_sweep_flags_have_ranges(tmp_path, capsys, smoke, flag, value):
    out = tmp_path / "out"
    code = _exit_code(sweep_main, [str(smoke), "--out", str(out), flag, value])
    err = _one_line_exit_2(code, capsys)
    assert value in err or repr(float(value)) in err, err
    assert not out.exists()


@pytest.mark.parametrize("flags", [
    ["--coordinator", "localhost", "--num-processes", "2", "--process-id", "0"],
    ["--coordinator", "localhost:99999", "--num-processes", "2", "--process-id", "0"],
    ["--coordinator", "localhost:1234", "--num-processes", "0", "--process-id", "0"],
    ["--coordinator", "localhost:1234", "--num-processes", "100000", "--process-id", "0"],
    ["--coordinator", "localhost:1234", "--num-processes", "2", "--process-id", "2"],
    ["--coordinator", "localhost:1234", "--num-processes", "2"],
], ids=["no port", "port range", "no processes", "absurd processes", "process id", "incomplete"])
def test_multi_host_flags_are_checked_before_anything_starts(tmp_path, capsys, smoke, flags):
    out = tmp_path / "out"
    _one_line_exit_2(_exit_code(sweep_main, [str(smoke), "--out", str(out)] + flags), capsys)
    assert not out.exists()


@pytest.mark.parametrize("flag,value", [
    ("--hidden", "0"), ("--hidden", "1000000"), ("--steps", "0"), ("--steps", "1e9"), ("--seed", str(2**63)),
    ("--learning-rate", "nan"), ("--learning-rate", "inf"), ("--learning-rate", "0"), ("--learning-rate", "5"),
])
def test_train_flags_have_ranges(tmp_path, capsys, flag, value):
    out = tmp_path / "net.npz"
    _one_line_exit_2(_exit_code(train_main, [flag, value, "--out", str(out)]), capsys, value)
    assert not out.exists()


@pytest.fixture(scope="module")
def sweep_folder(tmp_path_factory, smoke):
    """A folder that aspjax-replay accepts: the smoke config's resolved.yaml (no run needed
    for the flag checks, which all come before simulating)."""
    from aspjax.sweep.config import dump_config, load_config

    folder = tmp_path_factory.mktemp("sweep")
    (folder / "resolved.yaml").write_text(dump_config(load_config(smoke)))
    return folder


@pytest.mark.parametrize("flag,value", [
    ("--fps", "nan"), ("--fps", "inf"), ("--fps", "0"), ("--fps", "1000"),
    ("--from", "nan"), ("--from", "-1"), ("--from", "1e9"), ("--seconds", "inf"), ("--seconds", "0"),
    ("--size", "0"), ("--size", "100000"), ("--size", "100"),
    ("--rate", "nan"), ("--seed", "-1"), ("--start", "9"),
])
def test_replay_flags_have_ranges(tmp_path, capsys, sweep_folder, flag, value):
    args = {"--start": "1", "--rate": "0", "--seed": "0", flag: value}
    out = tmp_path / "t.gif"
    code = _exit_code(replay_main, [str(sweep_folder), "--out", str(out)] + [x for kv in args.items() for x in kv])
    _one_line_exit_2(code, capsys)
    assert not out.exists()


# --- memory ------------------------------------------------------------------------


def test_a_sweep_too_big_for_memory_is_refused_before_anything_is_written(tmp_path, smoke):
    """A real process: 1.5e9 trials pass every key's range but not the memory plan."""
    import os
    import subprocess
    import sys

    out = tmp_path / "out"
    res = subprocess.run([sys.executable, "-m", "aspjax.commands.sweep", str(smoke), "--seeds", "100000000", "--out", str(out)],
                         capture_output=True, text=True, timeout=300, env={**os.environ, "JAX_PLATFORMS": "cpu"})
    assert res.returncode == 2, res.stderr
    plan, error = res.stderr.strip().splitlines()
    assert "1,500,000,000 trials" in plan and "env-steps" in plan and "GiB available" in plan
    assert "needs about" in error and "--ignore-memory-estimate" in error and "Traceback" not in res.stderr
    assert not out.exists()


@pytest.mark.xdist_group("short")  # tests/shapes.py
def test_an_allocation_failure_is_one_line_exit_3_and_the_run_resumes(tmp_path, capsys, monkeypatch, write_config):
    """A failed allocation mid-run (injected after the first checkpoint, as MemoryError)
    ends in one line and exit 3; the same command then resumes to the same trials.csv."""
    from aspjax.sweep import checkpoints

    smoke = write_config(seeds=1, duration=0.64, chunk_seconds=0.32)  # 2 chunks of the short runs' shape
    assert sweep_main([str(smoke), "--out", str(tmp_path / "clean"), "--quiet"]) == 0
    original, calls = checkpoints.save_checkpoint, []

    def fail_on_the_second(*args, **kwargs):
        calls.append(1)
        if len(calls) == 2:
            raise MemoryError("injected")
        return original(*args, **kwargs)

    monkeypatch.setattr(checkpoints, "save_checkpoint", fail_on_the_second)
    out = tmp_path / "oom"
    capsys.readouterr()
    assert sweep_main([str(smoke), "--out", str(out), "--quiet"]) == 3
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "out of memory" in err and "resume" in err and "Traceback" not in err
    assert (out / "checkpoint.npz").exists() and not (out / "trials.csv").exists()
    monkeypatch.setattr(checkpoints, "save_checkpoint", original)
    assert sweep_main([str(smoke), "--out", str(out)]) == 0
    assert "(resuming)" in capsys.readouterr().err
    assert (out / "trials.csv").read_text() == (tmp_path / "clean" / "trials.csv").read_text()
