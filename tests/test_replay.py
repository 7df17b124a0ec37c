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


_SCENE_SCRIPT = """
import json, sys
import numpy as np
from aspjax.replay.scene import SceneView
from aspjax.replay.simulate import find_trial, load_sweep, replay_trial
config = load_sweep(sys.argv[1])
replay = replay_trial(config, find_trial(config, 2, 1.0, 0))
view = SceneView(replay, 240, "follow")
walls, radius = np.asarray(replay.arena.walls), replay.arena.wall_radius

def clearance(p):
    a, b = walls[:, :2], walls[:, 2:]
    t = np.clip(((p - a) * (b - a)).sum(1) / np.maximum(((b - a) ** 2).sum(1), 1e-12), 0, 1)
    return float(np.min(np.linalg.norm(a + t[:, None] * (b - a) - p, axis=1)) - radius)

def patch(image, column, row, half=2):
    c, r = int(round(column)), int(round(row))
    return image[max(r - half, 0):r + half + 1, max(c - half, 0):c + half + 1].reshape(-1, 3).astype(float)

out = {"floor": [], "ray": []}
for step in range(0, config.total_steps, 25):
    pose = replay.pose[step]
    trail = np.concatenate([replay.start_pose[None, :2], replay.pose[:step + 1, :2]])
    floor = None
    for dx in (0.0, -0.3, 0.3):  # on the camera's side of the robot (azimuth 90: the camera looks north)
        point = pose[:2] + np.array([dx, -0.4])
        # clear of the walls and of the line of sight over them (walls 0.25 m high seen from 38 degrees: 0.35 m toward
        # the camera), and off the trail
        if (min(clearance(point + np.array([0.0, -d])) for d in np.linspace(0.0, 0.35, 8)) >= 0.1
                and np.min(np.linalg.norm(trail - point, axis=1)) > 0.08):
            floor = point
            break
    if floor is None:
        continue
    image = view.frame(step)
    grey = patch(image, *view.project([*floor, 0.0]))
    out["floor"].append(float(np.mean((grey.max(1) - grey.min(1) < 30) & (grey.mean(1) > 90))))
    origins, ends, colours = view.rays(step)
    toward = np.flatnonzero(ends[:, 1] - origins[:, 1] < -0.1)  # rays pointing at the camera: nothing in front of them
    k = toward[np.argmax(np.linalg.norm(ends - origins, axis=1)[toward])]
    along = patch(image, *view.project((origins[k] + ends[k]) / 2), half=1)
    target = 255 * colours[k, :3]
    out["ray"].append(float(np.max(along @ target / (np.linalg.norm(along, axis=1) * np.linalg.norm(target) + 1e-9))))
    if len(out["floor"]) == 3:
        break
first, last = view.frame(0), view.frame(config.total_steps - 1)
out["times_differ"] = int((first != last).any(axis=-1).sum())
out["shape"] = list(first.shape)
view.close()
print(json.dumps(out))
"""


def test_3d_frames_show_the_floor_the_rays_and_the_time(sweep_dir):
    """The 3-D view (aspjax.replay.scene): beside the robot, on the camera's side, the floor's
    grey checker (low saturation, bright); at the middle of the longest sonar ray that
    points at the camera, the ray's own colour (the top view's colormap); and the first and
    last frames differ."""
    import json

    res = subprocess.run([sys.executable, "-c", _SCENE_SCRIPT, str(sweep_dir)], capture_output=True, text=True, timeout=600,
                         env={**os.environ, "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl")})
    assert res.returncode == 0, res.stderr[-2000:]
    out = json.loads(res.stdout.strip().splitlines()[-1])
    assert out["shape"] == [240, 240, 3] and out["floor"], out
    # most of the patch is the checker's greys (a ray or the trail may cross it), not a wall's tan, the robot's red or the sky
    assert all(share >= 0.5 for share in out["floor"]), out
    assert all(cosine > 0.99 for cosine in out["ray"]), out  # the ray's own colour (the light scales it, no hue shift)
    assert out["times_differ"] > 500, out
