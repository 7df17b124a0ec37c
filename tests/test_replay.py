"""aspjax-replay: the replayed trial is the sweep's trial (same collisions and path as its
trials.csv row), the video has the frames asked for, and bad input is one line, exit 2."""

import os
import subprocess
import sys

import numpy as np
import pytest
from PIL import Image

from aspjax.commands.replay import main as replay_main
from aspjax.replay.simulate import find_trial, load_sweep, replay_trial
from aspjax.commands.sweep import main as sweep_main
from shapes import short

pytestmark = pytest.mark.xdist_group("short")  # its sweep is the short shape (tests/shapes.py)


@pytest.fixture(scope="module")
def sweep_dir(tmp_path_factory, smoke):
    """The short shape (tests/shapes.py: 15 trials, its compiled chunk) for 24 s: long enough for a 20 s clip."""
    import yaml

    raw = short(duration=24.0)
    folder = tmp_path_factory.mktemp("replay")
    (folder / "cfg.yaml").write_text(yaml.safe_dump(raw))
    assert sweep_main([str(folder / "cfg.yaml"), "--out", str(folder / "sweep"), "--quiet"]) == 0
    return folder / "sweep"


def test_replay_has_the_numbers_of_its_trials_csv_row(sweep_dir, read_csv):
    config = load_sweep(sweep_dir)
    rows = read_csv(sweep_dir / "trials.csv")
    for start, rate in [(3, 0.0), (1, 1.0)]:
        i = find_trial(config, start, rate, 0)
        replay = replay_trial(config, i)
        assert replay.pose.shape == (config.total_steps, 3)
        assert int(replay.collisions[-1]) == int(rows[i]["collisions"]) and int(rows[i]["collisions"]) > 0
        assert f"{float(replay.path_length[-1]):.6g}" == rows[i]["path_length_m"]
        assert np.all(np.diff(replay.collisions) >= 0)


def test_replay_is_bit_for_bit_the_sweeps_trajectory(sweep_dir):
    """Every recorded position of the sweep (traces/xy.npy) equals the replay's, bit for bit,
    for trials with ASP at work (where constant-folded network inputs would round differently)."""
    config = load_sweep(sweep_dir)
    xy = np.load(sweep_dir / "traces" / "xy.npy")
    every = config.record_every
    for start, rate in [(1, 1.0), (2, 0.01), (3, 0.1)]:
        i = find_trial(config, start, rate, 0)
        replay = replay_trial(config, i)
        np.testing.assert_array_equal(replay.pose[every - 1::every, :2], xy[i])


def test_twenty_seconds_at_ten_fps_is_a_200_frame_gif(sweep_dir, tmp_path, capsys):
    out = tmp_path / "a.gif"
    assert replay_main([str(sweep_dir), "--start", "3", "--rate", "0", "--seed", "0", "--seconds", "20", "--fps", "10", "--out", str(out)]) == 0
    with Image.open(out) as gif:
        assert gif.n_frames == 200 and gif.size == (480, 480)
    assert "200 frames" in capsys.readouterr().out


@pytest.mark.filterwarnings("ignore:os.fork:RuntimeWarning")  # reading the MP4 back starts ffmpeg
def test_mp4_from_a_later_start(sweep_dir, tmp_path):
    import imageio.v3 as iio

    out = tmp_path / "b.mp4"
    assert replay_main([str(sweep_dir), "--start", "1", "--rate", "0.1", "--seed", "0", "--from", "14", "--fps", "5", "--size", "320", "--out", str(out)]) == 0
    frames = iio.imread(out)
    assert frames.shape == (50, 320, 320, 3)  # 24 - 14 = 10 s at 5 fps


def test_3d_view_renders(sweep_dir, tmp_path):
    """MuJoCo's renderer headless (the CLI picks EGL without a display; .ci/run installs
    Debian's EGL libraries where they are missing): frames, not the fallback."""
    out = tmp_path / "c.gif"
    res = subprocess.run([sys.executable, "-m", "aspjax.commands.replay", str(sweep_dir), "--start", "2", "--rate", "1", "--seed", "0",
                          "--seconds", "2", "--view", "3d", "--size", "160", "--out", str(out)], capture_output=True, text=True, timeout=600)
    assert res.returncode == 0, res.stderr[-2000:]
    with Image.open(out) as gif:
        assert gif.n_frames == 20 and gif.size == (160, 160)
        frame = np.asarray(gif.convert("RGB"))
    assert frame.std() > 5  # a scene, not a blank frame


def test_3d_view_without_opengl_is_one_line_exit_2(sweep_dir, tmp_path, capsys, monkeypatch):
    import mujoco

    def no_context(*args, **kwargs):
        raise RuntimeError("gladLoadGL error")  # what MuJoCo raises where no OpenGL context can be made

    monkeypatch.setattr(mujoco, "Renderer", no_context)
    monkeypatch.setenv("MUJOCO_GL", os.environ.get("MUJOCO_GL", "egl"))  # the CLI sets it where unset: restored after
    out = tmp_path / "c.gif"
    assert replay_main([str(sweep_dir), "--start", "2", "--rate", "1", "--seed", "0", "--seconds", "2", "--view", "3d", "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and err.startswith("aspjax-replay: error: --view 3d needs an OpenGL backend") and not out.exists()


def test_an_unknown_opengl_backend_is_one_line_exit_2(sweep_dir, tmp_path):
    res = subprocess.run([sys.executable, "-m", "aspjax.commands.replay", str(sweep_dir), "--start", "2", "--rate", "1", "--seed", "0",
                          "--view", "3d", "--out", str(tmp_path / "c.gif")], capture_output=True, text=True, timeout=600,
                         env={**os.environ, "MUJOCO_GL": "nonexistent"})
    err = res.stderr.strip()
    assert res.returncode == 2 and len(err.splitlines()) == 1 and "MUJOCO_GL" in err, err[-2000:]


BAD = {
    "unknown trial": (["--start", "3", "--rate", "0.5", "--seed", "0"], "no trial start 3, rate 0.5"),
    "unknown seed": (["--start", "1", "--rate", "0", "--seed", "9"], "seeds 0..0"),
    "window past the end": (["--start", "1", "--rate", "0", "--seed", "0", "--from", "20", "--seconds", "10"], "outside the trial"),
    "negative start": (["--start", "1", "--rate", "0", "--seed", "0", "--from", "-1"], "outside the trial"),
    "fps too high": (["--start", "1", "--rate", "0", "--seed", "0", "--fps", "100"], "--fps"),
}


@pytest.mark.parametrize("case", list(BAD))
def test_bad_input_is_one_line_exit_2(sweep_dir, tmp_path, capsys, case):
    flags, words = BAD[case]
    out = tmp_path / "x.gif"
    assert replay_main([str(sweep_dir), *flags, "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and words in err and not out.exists()


def test_no_sweep_folder_or_unwritable_output(sweep_dir, tmp_path, capsys):
    trial = ["--start", "1", "--rate", "0", "--seed", "0"]
    assert replay_main([str(tmp_path), *trial, "--out", str(tmp_path / "x.gif")]) == 2
    assert "no resolved.yaml" in capsys.readouterr().err
    assert replay_main([str(sweep_dir), *trial, "--out", str(tmp_path / "no" / "such" / "x.gif")]) == 2
    assert "does not exist" in capsys.readouterr().err
    assert replay_main([str(sweep_dir), *trial, "--out", str(tmp_path / "x.avi")]) == 2
    assert "unknown video format" in capsys.readouterr().err
    (tmp_path / "folder.gif").mkdir()
    assert replay_main([str(sweep_dir), *trial, "--out", str(tmp_path / "folder.gif")]) == 2
    assert "is a folder" in capsys.readouterr().err


def test_replay_says_when_its_numbers_differ_from_the_sweeps(sweep_dir, tmp_path, capsys):
    """The dynamic drive's last bits depend on the compiled program (docs/reproducibility.md): when a
    replay's counts differ from its trials.csv row, the command says so, with both."""
    import shutil

    folder = tmp_path / "sweep"
    shutil.copytree(sweep_dir, folder)
    config = load_sweep(folder)
    i = find_trial(config, 3, 0.0, 0)
    lines = (folder / "trials.csv").read_text().splitlines()
    cells = lines[i + 1].split(",")
    assert cells[0] == str(i)
    cells[4] = str(int(cells[4]) + 7)  # the collisions column, as if the sweep had rounded otherwise
    lines[i + 1] = ",".join(cells)
    (folder / "trials.csv").write_text("\n".join(lines) + "\n")
    args = [str(folder), "--start", "3", "--rate", "0", "--seed", "0", "--seconds", "1", "--fps", "2", "--out", str(tmp_path / "a.gif")]
    assert replay_main(args) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[-1].startswith(f"note: the sweep recorded {cells[4]} collisions") and "docs/reproducibility.md" in out[-1]
    assert replay_main([str(sweep_dir)] + args[1:]) == 0  # the sweep's own numbers: no note
    assert not capsys.readouterr().out.splitlines()[-1].startswith("note:")
