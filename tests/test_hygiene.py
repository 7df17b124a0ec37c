"""Run hygiene with real processes: a folder in use is refused and left untouched, a lock of
a dead run is taken over, and a warm compilation cache skips compiling."""

import os
import pathlib
import re
import signal
import socket
import subprocess
import sys
import time

import pytest

from aspjax import compile_cache

CLI = [sys.executable, "-m", "aspjax.commands.sweep"]
ENV = dict(os.environ, PYTHONUNBUFFERED="1")


def snapshot(folder):
    return {p.name: (p.stat().st_size, p.stat().st_mtime_ns) for p in sorted(folder.iterdir())}


def wait_stopped(proc, seconds=30):
    """Until ``proc`` is stopped (state T): a SIGSTOP takes effect at the process's next
    return from the kernel, so a file it was writing may still change just after the signal."""
    deadline = time.time() + seconds
    while pathlib.Path(f"/proc/{proc.pid}/stat").read_text().rsplit(")", 1)[1].split()[0] not in ("T", "t"):
        assert time.time() < deadline, "did not stop"
        time.sleep(0.01)


def wait_for(condition, proc, seconds=300):
    deadline = time.time() + seconds
    while not condition():
        assert proc.poll() is None, proc.communicate()[1][-2000:]
        assert time.time() < deadline, "timed out"
        time.sleep(0.05)


@pytest.mark.xdist_group("short")  # tests/shapes.py
def test_busy_folder_is_refused_untouched_and_a_dead_holder_is_taken_over(tmp_path, write_config):
    cfg = write_config(duration=0.32, seeds=1)  # the shape of other tests' runs: compiled once per test session
    out = tmp_path / "out"
    lock = out / ".aspjax-sweep.lock"
    first = subprocess.Popen(CLI + [str(cfg), "--out", str(out), "--quiet"], env=ENV, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    wait_for(lambda: (out / "resolved.yaml").exists() and lock.exists() and lock.read_text().strip(), first)
    first.send_signal(signal.SIGSTOP)  # nothing changes in the folder but what the second run might do
    try:
        wait_stopped(first)
        before = snapshot(out)
        second = subprocess.run(CLI + [str(cfg), "--out", str(out), "--quiet"], env=ENV, capture_output=True, text=True, timeout=300)
        assert snapshot(out) == before
    finally:
        first.send_signal(signal.SIGCONT)
    assert second.returncode == 2
    err = second.stderr.strip()
    assert len(err.splitlines()) == 1 and "Traceback" not in err
    assert f"pid {first.pid} on {socket.gethostname()}" in err and "in use" in err
    # the holder dies without releasing: the next run takes the lock over and finishes
    first.send_signal(signal.SIGKILL)
    first.wait()
    third = subprocess.run(CLI + [str(cfg), "--out", str(out), "--quiet"], env=ENV, capture_output=True, text=True, timeout=600)
    assert third.returncode == 0, third.stderr[-2000:]
    assert f"took over .aspjax-sweep.lock from pid {first.pid}" in third.stderr
    assert (out / "trials.csv").exists() and lock.read_text() == ""  # released on exit


def compile_seconds(stdout: str) -> float:
    return float(re.search(r" compile ([0-9.]+) s,", stdout).group(1))


def test_a_warm_cache_skips_compiling(tmp_path, smoke):
    cache = tmp_path / "cache"
    run = lambda out, *flags: subprocess.run(CLI + [str(smoke), "--out", str(tmp_path / out), "--quiet", "--seeds", "1", "--duration", "0.32",
                                                    *flags], env=ENV, capture_output=True, text=True, timeout=600)
    cold = run("cold", "--compile-cache", str(cache))
    warm = run("warm", "--compile-cache", str(cache))
    assert cold.returncode == 0 and warm.returncode == 0, cold.stderr[-2000:] + warm.stderr[-2000:]
    assert compile_seconds(warm.stdout) <= 0.2 * compile_seconds(cold.stdout), (cold.stdout, warm.stdout)
    assert (tmp_path / "cold" / "trials.csv").read_text() == (tmp_path / "warm" / "trials.csv").read_text()
    # the cache lives in this processor's subfolder; --no-compile-cache writes none
    assert [p.name for p in cache.iterdir()] == [compile_cache.processor_key()]
    # (both CLIs take the flags from commands.common.add_compile_arguments; aspjax-train compiles in seconds)
    off = tmp_path / "off-cache"
    env = dict(ENV, JAX_COMPILATION_CACHE_DIR=str(off))
    res = subprocess.run([sys.executable, "-m", "aspjax.commands.train", "--steps", "20", "--out", str(tmp_path / "net.npz"), "--no-compile-cache"],
                         env=env, capture_output=True, text=True, timeout=600)
    assert res.returncode in (0, 1), res.stderr[-2000:]  # 1: 20 steps miss the tolerance; it trained all the same
    assert "trained in" in res.stdout and not off.exists()
