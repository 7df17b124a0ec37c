"""Sharding over devices and processes: the same trials.csv whatever the layout, and
per-process resume (subprocesses: the device count is fixed when JAX starts)."""

import os
import signal
import socket
import subprocess
import sys
import time

import numpy as np
import pytest

from aspjax.sweep import checkpoints
from shapes import SHORT

CLI = [sys.executable, "-m", "aspjax.commands.sweep"]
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


def start_two_processes(config, out, cpu_devices=(1, 1)):
    port = free_port()
    return [
        subprocess.Popen(CLI + [str(config), "--out", str(out), "--quiet", "--cpu-devices", str(cpu_devices[i]), "--coordinator", f"127.0.0.1:{port}",
                          "--num-processes", "2", "--process-id", str(i)], env=ENV, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        for i in range(2)
    ]


@pytest.mark.xdist_group("short")  # tests/shapes.py
def test_one_and_two_devices_and_any_batch_give_identical_trials(tmp_path, write_config):
    """15 trials (the short shape, tests/shapes.py: the one-device process finds its program
    in the session's cache; JAX's cache key names every device of the process, so a 1-device
    run inside a 2-device process would compile it again): on one device one batch of 15;
    on two devices in blocks of 15, one of them padding, dropped from the results; on two
    devices in blocks of 5, two batches of 10, a padding block among them. Each device runs
    its whole share as one batch (aspjax.rollout.blockwise), so the batches' sizes differ and
    a trial's bits must not."""
    cfg = write_config(**SHORT)
    sweep(cfg, "--out", tmp_path / "one", "--cpu-devices", "1")
    sweep(cfg, "--out", tmp_path / "two", "--cpu-devices", "2")
    sweep(cfg, "--out", tmp_path / "two_small", "--cpu-devices", "2", "--block-trials", "5")
    one, two, two_small = ((tmp_path / d / "trials.csv").read_text() for d in ("one", "two", "two_small"))
    assert len(one.splitlines()) == 16
    assert one == two and one == two_small


# The paper's 450 trials for 12 s on 1 and on 2 devices in one process: batches of 450
# against 2 x 225 (aspjax.rollout.blockwise). Before the portable math and the fixed-order sums,
# XLA's CPU backend rounded some vectorised operations differently for the two, and this
# check failed within these 12 s: the traces of 2 trials differed in the last bits.
LAYOUTS = """
import dataclasses, jax
jax.config.update("jax_num_cpu_devices", 2)
from aspjax.sweep import load_config, run
from aspjax.sweep.results import differing_results
cfg = dataclasses.replace(load_config("configs/paper.yaml"), duration=12.0)
one, two = (run(cfg, devices=d) for d in (1, 2))
assert (one.timing.devices, two.timing.devices) == (1, 2)
print("differing:", differing_results(one, two))
"""


@pytest.mark.slow
def test_paper_batch_is_bit_identical_on_one_and_two_devices(root):
    res = subprocess.run([sys.executable, "-c", LAYOUTS], env=ENV, capture_output=True, text=True, timeout=600, cwd=root)
    assert res.returncode == 0, res.stderr[-2000:]
    assert res.stdout.strip().splitlines()[-1] == "differing: []"


def test_default_cpu_devices_follow_cores_and_blocks(root, smoke):
    from aspjax.sweep import load_config
    from aspjax.commands.sweep import default_cpu_devices

    cores = len(os.sched_getaffinity(0))
    assert default_cpu_devices(load_config(root / "configs" / "paper.yaml")) == min(cores, 10)  # 10 blocks of 45
    assert default_cpu_devices(load_config(smoke)) == 1  # 30 trials: one block


def test_devices_out_of_range_is_a_user_error(tmp_path, smoke):
    res = sweep(smoke, "--out", tmp_path / "x", "--devices", "3", check=False)
    assert res.returncode == 2 and "--devices" in res.stderr and "Traceback" not in res.stderr
    assert len(res.stderr.strip().splitlines()) == 1 and not (tmp_path / "x").exists()


@pytest.mark.slow
def test_two_processes_on_localhost_match_one_and_resume(tmp_path, write_config):
    cfg = write_config(duration=16.0, chunk_seconds=1.6)
    sweep(cfg, "--out", tmp_path / "single")
    # a two-process run, killed after both wrote two checkpoints, then started again
    out = tmp_path / "multi"
    procs = start_two_processes(cfg, out)
    deadline = time.time() + 300
    ckpts = [out / f"checkpoint-{i}-of-2.npz" for i in range(2)]
    prevs = [checkpoints.previous_checkpoint(c) for c in ckpts]
    while not all(c.exists() for c in prevs) and time.time() < deadline and all(p.poll() is None for p in procs):
        time.sleep(0.05)
    for p in procs:
        p.send_signal(signal.SIGKILL)
        p.wait()
    assert all(c.exists() for c in ckpts + prevs) and not (out / "trials.csv").exists()
    # a kill can leave the processes one chunk apart (each chunk ends in a gather): make it
    # so, by dropping the latest checkpoint of the one ahead (or of process 0 if level)
    done = [checkpoints.checkpoint_meta(c)["chunks_done"] for c in ckpts]
    ahead = int(done[1] > done[0])
    ckpts[ahead].unlink()
    checkpoints.previous_checkpoint(ckpts[ahead]).rename(ckpts[ahead])
    # restarted with 2 CPU devices in process 0: every process uses as many devices as the
    # one with the fewest (1), so the trials stay where the checkpoints hold them
    procs = start_two_processes(cfg, out, cpu_devices=(2, 1))
    errs = [p.communicate(timeout=600)[1] for p in procs]
    assert [p.returncode for p in procs] == [0, 0], "\n".join(f"process {i}: {e[-1500:]}" for i, e in enumerate(errs))
    assert (out / "trials.csv").read_text() == (tmp_path / "single" / "trials.csv").read_text()


def test_checkpoint_of_another_process_layout_is_refused_in_one_line(tmp_path):
    states = {"pose": np.arange(90, dtype=np.float32).reshape(30, 3)}
    traces = {"xy": np.ones((30, 4, 2), np.float32)}
    path = tmp_path / "checkpoint-0-of-2.npz"
    finished = {"collisions": np.arange(60)}
    checkpoints.save_checkpoint(path, 1, "f", [0, 30], states, traces, finished, wave_blocks=3)
    meta, loaded, loaded_traces, loaded_rows = checkpoints.load_checkpoint(path, [0, 30], {"pose": np.zeros((30, 3), np.float32)})
    assert meta["chunks_done"] == 1 and meta["wave_blocks"] == 3 and np.array_equal(loaded["pose"], states["pose"])
    assert np.array_equal(loaded_traces["xy"], traces["xy"]) and np.array_equal(loaded_rows["collisions"], finished["collisions"])
    with pytest.raises(ValueError, match=r"rows 0\.\.29.*rows 0\.\.59.*--fresh") as err:
        checkpoints.load_checkpoint(path, [0, 60], {"pose": np.zeros((60, 3), np.float32)})
    assert "\n" not in str(err.value)
