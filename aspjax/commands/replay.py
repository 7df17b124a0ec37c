"""``aspjax-replay``: any trial of a sweep as a video.

    aspjax-replay SWEEP_DIR --start P --rate A --seed S [--network N] [--from T0] [--seconds T] [--fps F]
        [--view top|3d|both] [--camera follow|overview] [--size PX] --out FILE.gif|FILE.mp4

Re-simulates the trial from the folder's resolved.yaml and the trial's key, with the rest
of its block as the sweep ran it, so the video shows exactly the trial behind its row of
trials.csv. ``--fps`` frames per second of simulated time (played in real time);
``--view 3d`` draws the scene with MuJoCo's renderer (floor, walls, the robot, its rays, the
trail; ``aspjax.replay.scene``; headless: ``MUJOCO_GL=egl``), its camera following the robot
or (``--camera overview``) over the arena; ``--view both`` puts the top view and the 3-D
view side by side in one frame. Exit codes: 0 done,
2 bad input (unknown trial, no resolved.yaml, a time window outside the trial, an
unwritable output, no OpenGL for --view 3d).
"""

from __future__ import annotations

import os
import pathlib
import sys
import time
import warnings

from aspjax.commands.common import CliParser, add_compile_arguments, from_compile_arguments
from aspjax.columns import parse_pose_label


def _error(message) -> int:
    print(f"aspjax-replay: error: {message}", file=sys.stderr)
    return 2


def _check_output(path: pathlib.Path) -> str | None:
    from aspjax.replay.video import FORMATS

    if path.suffix not in FORMATS:
        return f"--out {path}: unknown video format {path.suffix!r}; use one of {', '.join(FORMATS)}"
    if path.is_dir():
        return f"--out {path}: is a folder, not a file"
    folder = path.parent if str(path.parent) else pathlib.Path(".")
    if not folder.is_dir():
        return f"--out {path}: folder {folder} does not exist"
    if not os.access(folder, os.W_OK) or (path.exists() and not os.access(path, os.W_OK)):
        return f"--out {path}: not writable"
    return None


def _check_renderer() -> str | None:
    """None if MuJoCo can render offscreen here, else why not (one line)."""
    try:
        import mujoco

        model = mujoco.MjModel.from_xml_string("<mujoco><worldbody><geom size='1'/></worldbody></mujoco>")
        mujoco.Renderer(model, 8, 8).close()
    except Exception as err:  # no OpenGL backend: its error types vary by platform
        backend = os.environ.get("MUJOCO_GL", "default")
        return f"--view 3d needs an OpenGL backend for MuJoCo (MUJOCO_GL={backend}: {type(err).__name__}: {str(err).splitlines()[0] if str(err) else ''}); try MUJOCO_GL=egl, or --view top"
    return None


def _parser() -> CliParser:
    parser = CliParser(prog="aspjax-replay", description="Write a video of one trial of a sweep.")
    parser.add_argument("sweep", help="a folder written by aspjax-sweep (holding resolved.yaml)")
    parser.add_argument("--start", type=parse_pose_label, required=True, help="start pose: 1, 2, ... (named) or r1, r2, ... (random)")
    parser.add_argument("--rate", type=float, required=True, help="association rate")
    parser.add_argument("--seed", type=int, required=True, help="seed (run index)")
    parser.add_argument("--network", type=int, help="the trial's network, by its training seed (a sweep over networks: trials.csv's network column)")
    parser.add_argument("--from", dest="start_s", type=float, default=0.0, help="first second of the trial to show (default 0)")
    parser.add_argument("--seconds", type=float, help="seconds to show (default: to the end of the trial)")
    parser.add_argument("--fps", type=float, default=10.0, help="frames per second of simulated time (default 10)")
    parser.add_argument("--view", choices=("top", "3d", "both"), default="top", help="top (default), 3d, or both side by side")
    parser.add_argument("--camera", choices=("follow", "overview"), default="follow", help="the 3-D view's camera (default: follow the robot)")
    parser.add_argument("--size", type=int, default=480, help="frame width and height in pixels (default 480)")
    parser.add_argument("--out", required=True, help="video file, .gif or .mp4")
    add_compile_arguments(parser)
    return parser


def _window_problem(args, config) -> str | None:
    """What is wrong with the time window, the frame rate or the view (one line), or None."""
    duration = config.duration
    seconds = duration - args.start_s if args.seconds is None else args.seconds
    if not (0 <= args.start_s < duration and 0 < seconds and args.start_s + seconds <= duration + 1e-9):
        return f"the window --from {args.start_s:g} --seconds {seconds:g} lies outside the trial (0..{duration:g} s)"
    if not 0 < args.fps <= 1 / config.control_dt:
        return f"--fps must be in (0, {1 / config.control_dt:g}] (one frame per control step at most), got {args.fps:g}"
    return _check_renderer() if args.view != "top" else None


def _write(args, config, index: int, out: pathlib.Path, t_start: float) -> None:
    """Re-simulate the trial, draw its frames, write the video and say what it shows."""
    import numpy as np

    from aspjax.replay.frames import BothViews, TopView
    from aspjax.replay.scene import SceneView
    from aspjax.replay.simulate import recorded_row, replay_trial
    from aspjax.replay.video import write_video

    seconds = config.duration - args.start_s if args.seconds is None else args.seconds
    replay = replay_trial(config, index)
    t_sim = time.perf_counter()
    times = args.start_s + (np.arange(int(round(seconds * args.fps))) + 1) / args.fps
    steps = np.clip(np.round(times / config.control_dt).astype(int) - 1, 0, config.total_steps - 1)
    if args.view == "top":
        view = TopView(replay, args.size)
    else:
        scene = SceneView(replay, args.size, args.camera)
        view = scene if args.view == "3d" else BothViews(TopView(replay, args.size), scene)
    try:
        with warnings.catch_warnings():  # the encoder is started with fork + exec at once
            warnings.filterwarnings("ignore", message="os.fork", category=RuntimeWarning)
            written = write_video(out, (view.frame(int(k)) for k in steps), args.fps)
    finally:
        view.close()
    collisions, path = int(replay.collisions[-1]), f"{float(replay.path_length[-1]):.6g}"
    print(f"wrote {out}: {written} frames ({seconds:g} s of trial {index} from {args.start_s:g} s at {args.fps:g} fps, {args.view} view); "
          f"trial: {collisions} collisions, path {path} m; simulated in {t_sim - t_start:.1f} s, frames in {time.perf_counter() - t_sim:.1f} s")
    row = recorded_row(args.sweep, index)
    if row is not None and (row["collisions"] != str(collisions) or row["path_length_m"] != path):
        print(f"note: the sweep recorded {row['collisions']} collisions and a {row['path_length_m']} m path for this trial; the replay "
              f"runs it in another compiled program, whose last bits differ (docs/reproducibility.md)")


def main(argv: list[str] | None = None) -> int:
    """The command (the module's doc): its exit code."""
    args = _parser().parse_args(argv)
    t_start = time.perf_counter()
    if args.view != "top" and "MUJOCO_GL" not in os.environ and not os.environ.get("DISPLAY"):
        os.environ["MUJOCO_GL"] = "egl"  # headless; read when mujoco is first imported

    try:
        from aspjax.replay.simulate import find_trial, load_sweep
    except RuntimeError as err:  # MuJoCo refuses an unknown MUJOCO_GL when it is first imported
        return _error(f"{err}; use MUJOCO_GL=egl (headless), glfw or osmesa, or --view top")
    from aspjax.decoding import ConfigError

    out = pathlib.Path(args.out)
    problem = _check_output(out)
    if problem:
        return _error(problem)
    if not (16 <= args.size <= 4096 and args.size % 16 == 0):
        return _error(f"--size must be a multiple of 16 in 16..4096, got {args.size}")
    try:
        config = load_sweep(args.sweep)
        index = find_trial(config, args.start, args.rate, args.seed, args.network)
    except ConfigError as err:
        return _error(err)
    problem = _window_problem(args, config)
    if problem:
        return _error(problem)
    from_compile_arguments(args)
    _write(args, config, index, out, t_start)
    return 0


if __name__ == "__main__":
    sys.exit(main())
