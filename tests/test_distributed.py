"""Sharding over devices and processes: the same trials.csv whatever the layout, and
per-process resume (subprocesses: the device count is fixed when JAX starts)."""

import os
import signal
import socket
import subprocess
import sys
import time

from test_sweep import SMOKE, write_config

CLI = [sys.executable, "-m", "aspjax.sweep.cli"]
ENV = dict(os.environ, PYTHONUNBUFFERED="1")


def sweep(*args, check=True):
    res = subprocess.run(CLI + [str(a) for a in args] + ["--quiet"], env=ENV, capture_output=True, text=True, timeout=600)
    if check:
        assert res.returncode == 0, res.stderr[-2000:]
    return res


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def start_two_processes(config, out):
    port = free_port()
    return [
        subprocess.Popen(CLI + [str(config), "--out", str(out), "--quiet", "--cpu-devices", "1", "--coordinator", f"127.0.0.1:{port}",
                          "--num-processes", "2", "--process-id", str(i)], env=ENV, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        for i in range(2)
    ]


def test_one_and_two_devices_give_identical_trials(tmp_path):
    # 15 trials: two devices need one padding trial, dropped from the results
    cfg = write_config(tmp_path, seeds=1)
    sweep(cfg, "--out", tmp_path / "one", "--cpu-devices", "2", "--devices", "1")
    sweep(cfg, "--out", tmp_path / "two", "--cpu-devices", "2")
    one, two = (tmp_path / d / "trials.csv" for d in ("one", "two"))
    assert len(one.read_text().splitlines()) == 16
    assert one.read_text() == two.read_text()


def test_devices_out_of_range_is_a_user_error(tmp_path):
    res = sweep(SMOKE, "--out", tmp_path / "x", "--devices", "3", check=False)
    assert res.returncode == 2 and "--devices" in res.stderr and "Traceback" not in res.stderr


def test_two_processes_on_localhost_match_one_and_resume(tmp_path):
    cfg = write_config(tmp_path, duration=16.0, chunk_seconds=1.6)
    sweep(cfg, "--out", tmp_path / "single")
    # a two-process run, killed after both wrote a checkpoint, then started again
    out = tmp_path / "multi"
    procs = start_two_processes(cfg, out)
    deadline = time.time() + 300
    ckpts = [out / f"checkpoint-{i}-of-2.npz" for i in range(2)]
    while not all(c.exists() for c in ckpts) and time.time() < deadline and all(p.poll() is None for p in procs):
        time.sleep(0.05)
    for p in procs:
        p.send_signal(signal.SIGKILL)
        p.wait()
    assert all(c.exists() for c in ckpts) and not (out / "trials.csv").exists()
    procs = start_two_processes(cfg, out)
    for p in procs:
        _, err = p.communicate(timeout=600)
        assert p.returncode == 0, err[-2000:]
    assert (out / "trials.csv").read_text() == (tmp_path / "single" / "trials.csv").read_text()
