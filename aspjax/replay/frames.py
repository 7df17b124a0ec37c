"""Video frames of a replayed trial: the top view (matplotlib, one figure whose artists are
updated and blitted over a static background), and both views side by side (the 3-D view
is :mod:`aspjax.replay.scene`'s)."""

from __future__ import annotations

import matplotlib
import numpy as np
from matplotlib import patches
from matplotlib.collections import LineCollection
from PIL import Image, ImageDraw

from aspjax.draw import setup_axes
from aspjax.figure import figure
from aspjax.sim import geometry, robot, sonar_distances


def sonar_rays(replay, step: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The 16 sonar rays after control step ``step``, as both views draw them: (16, 2) origins
    and ends (each to its first hit, at most the sonar's range) and (16,) levels in [0, 1]
    (the stimulus's reading, coloured by the views' colormap)."""
    pose = replay.pose[step].astype(np.float64)
    origins = geometry.to_world(pose, robot.SONAR_XY, xp=np)
    length = np.minimum(sonar_distances(replay.arena, pose, xp=np), robot.SONAR_RANGE)
    ends = origins + length[:, None] * geometry.directions(pose, robot.SONAR_ANGLE, xp=np)
    return origins, ends, np.clip(replay.config.stimulus.ray_levels(replay.conditioned[step]), 0, 1)


def caption(replay, step: int) -> str:
    """Both views' caption after control step ``step``: time, collisions so far, degree of association, the stimulus's part."""
    t = (step + 1) * replay.config.control_dt
    text = f"{t:5.1f} s  {int(replay.collisions[step]):4d} collisions  association {float(replay.association[step]):.2f}"
    return text + replay.config.stimulus.caption(replay.conditioned[step])


class TopView:
    """Top-down frames: arena, body and heading, the five bumpers lit while touching, the 16
    sonar rays coloured by their reading, the trail, and a caption (time, collisions so far,
    degree of association)."""

    def __init__(self, replay, size_px: int = 480):
        self.r = replay
        dpi = 96
        self.fig = figure(figsize=(size_px / dpi, size_px / dpi), dpi=dpi)
        ax = self.fig.add_axes([0.0, 0.0, 1.0, 0.92])
        setup_axes(ax, replay.arena)
        ax.set_axis_off()
        self.trail = ax.plot([], [], color="tab:green", lw=0.8, alpha=0.7)[0]
        self.body = ax.add_patch(patches.Circle((0, 0), robot.BODY_RADIUS, fill=False, ec="tab:red", lw=1.4))
        self.heading = ax.plot([], [], color="tab:red", lw=2.0)[0]
        self.bumpers = [ax.add_patch(patches.Circle((0, 0), robot.BUMPER_RADIUS, lw=0)) for _ in robot.BUMPER_XY]
        self.rays = ax.add_collection(LineCollection([], lw=1.0))
        self.cmap = matplotlib.colormaps["plasma"]
        self.dynamic = [self.trail, self.body, self.heading, *self.bumpers, self.rays]
        for artist in self.dynamic:
            artist.set_animated(True)
        self.fig.canvas.draw()
        self.background = self.fig.canvas.copy_from_bbox(self.fig.bbox)
        # the caption is drawn by Pillow: matplotlib's text layout would be most of a frame's time
        from PIL import ImageFont
        from matplotlib import font_manager

        self.font = ImageFont.truetype(font_manager.findfont("DejaVu Sans Mono"), size=max(8, size_px // 36))

    def frame(self, step: int) -> np.ndarray:
        """The RGB image (H, W, 3) after control step ``step`` (0-based) of the trial."""
        r = self.r
        pose = r.pose[step].astype(np.float64)
        trail = np.concatenate([r.start_pose[None, :2], r.pose[: step + 1, :2]])
        self.trail.set_data(trail[:, 0], trail[:, 1])
        self.body.center = geometry.to_world(pose, np.array([[robot.BODY_OFFSET_X, 0.0]]), xp=np)[0]
        tip = pose[:2] + 0.2 * np.array([np.cos(pose[2]), np.sin(pose[2])])
        self.heading.set_data([pose[0], tip[0]], [pose[1], tip[1]])
        for patch, centre, pressed in zip(self.bumpers, geometry.to_world(pose, robot.BUMPER_XY, xp=np), r.touch[step] > 0):
            patch.center = centre
            patch.set_facecolor("tab:orange" if pressed else "tab:blue")
            patch.set_alpha(0.9 if pressed else 0.35)
        origins, ends, levels = sonar_rays(r, step)
        self.rays.set_segments(np.stack([origins, ends], axis=1))
        self.rays.set_color(self.cmap(0.15 + 0.85 * levels))
        canvas = self.fig.canvas
        canvas.restore_region(self.background)
        for artist in self.dynamic:
            self.fig.draw_artist(artist)
        image = Image.fromarray(np.asarray(canvas.buffer_rgba())[..., :3])
        ImageDraw.Draw(image).text((image.width // 2, image.height * 0.04), caption(r, step), fill=(0, 0, 0), font=self.font, anchor="mm")
        return np.asarray(image)

    def close(self) -> None:
        self.fig.clear()  # no pyplot registry to leave


class BothViews:
    """The top view and the 3-D view side by side in one frame (``--view both``)."""

    def __init__(self, *views):
        self.views = views

    def frame(self, step: int) -> np.ndarray:
        return np.concatenate([v.frame(step) for v in self.views], axis=1)

    def close(self) -> None:
        for v in self.views:
            v.close()
