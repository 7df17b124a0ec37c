"""The 3-D view of a replayed trial, drawn by MuJoCo's renderer on a scene of its own (the
simulation's model is built for contact, not for looking at): a checkered floor, the
arena's walls as boxes with height, light with shadows, a Pioneer-like robot (body, two
wheels, caster, the five bumpers lit while touching), the 16 sonar rays coloured by their
reading as in the top view, the trail on the floor and a caption. The camera follows the
robot at a fixed height and angle, or (``camera="overview"``) looks at the whole arena.
Every frame is a function of the trial's record alone (:class:`TrialReplay`)."""

from __future__ import annotations

import matplotlib
import numpy as np

from aspjax.replay.frames import caption, sonar_rays
from aspjax.sim import robot

#: Drawn heights (m): the view's choice (the walls' height does not enter the simulation).
WALL_HEIGHT, BODY_HEIGHT = 0.25, 0.18  # the body below the sonars (0.209 m), so that their rays show over it
WALL_RGBA, FLOOR_RGB = "0.78 0.62 0.42 1", ("0.86 0.86 0.84", "0.70 0.70 0.68")
BUMPER_IDLE, BUMPER_LIT = (0.15, 0.35, 0.85, 0.7), (1.0, 0.55, 0.05, 1.0)
CAMERAS = ("follow", "overview")
#: The trail's most segments drawn (the scene holds a bounded number of geoms).
TRAIL_SEGMENTS = 300


def _wall_geoms(walls: np.ndarray, radius: float) -> list[str]:
    out = []
    for i, (x0, y0, x1, y1) in enumerate(np.asarray(walls, np.float64)):
        length = float(np.hypot(x1 - x0, y1 - y0))
        yaw = float(np.degrees(np.arctan2(y1 - y0, x1 - x0)))
        if length > 1e-6:
            out.append(f'<geom name="wall{i}" type="box" pos="{(x0 + x1) / 2:.5f} {(y0 + y1) / 2:.5f} {WALL_HEIGHT / 2}" euler="0 0 {yaw:.4f}" '
                       f'size="{length / 2:.5f} {radius:.5f} {WALL_HEIGHT / 2}" material="wall"/>')
        for x, y in ((x0, y0), (x1, y1)):  # the capsule's round ends, as the walls the sonars see
            out.append(f'<geom type="cylinder" pos="{x:.5f} {y:.5f} {WALL_HEIGHT / 2 + 0.001}" size="{radius:.5f} {WALL_HEIGHT / 2 + 0.001}" material="wall"/>')
    return out


def scene_xml(arena) -> str:
    """The MJCF of the 3-D view of ``arena``: floor, walls, lights and the robot on three
    joints (x, y, yaw: qpos is the trial's pose)."""
    half = 1.0 + 0.2
    bumpers = "\n".join(f'<geom name="bumper{i}" type="cylinder" pos="{x:.4f} {y:.4f} 0.06" size="{robot.BUMPER_RADIUS * 0.6:.4f} 0.02" '
                        f'rgba="{" ".join(map(str, BUMPER_IDLE))}" contype="0" conaffinity="0"/>' for i, (x, y) in enumerate(robot.BUMPER_XY))
    wheels = "\n".join(f'<geom type="cylinder" pos="0 {s * robot.AXLE_LENGTH / 2:.4f} {robot.WHEEL_RADIUS}" euler="90 0 0" '
                       f'size="{robot.WHEEL_RADIUS} {robot.WHEEL_WIDTH / 2}" rgba="0.08 0.08 0.08 1"/>' for s in (1, -1))
    return f"""<mujoco model="aspjax replay">
  <visual><headlight ambient="0.35 0.35 0.35" diffuse="0.35 0.35 0.35" specular="0 0 0"/><quality shadowsize="4096"/>
    <global offwidth="1280" offheight="1280"/><map znear="0.01"/></visual>
  <asset>
    <texture name="floor" type="2d" builtin="checker" rgb1="{FLOOR_RGB[0]}" rgb2="{FLOOR_RGB[1]}" width="256" height="256"/>
    <material name="floor" texture="floor" texrepeat="8 8" reflectance="0.05"/>
    <material name="wall" rgba="{WALL_RGBA}"/>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.55 0.7 0.9" rgb2="0.95 0.97 1" width="64" height="64"/>
  </asset>
  <worldbody>
    <light pos="0.6 -0.8 3.0" dir="-0.2 0.25 -1" directional="true" castshadow="true" diffuse="0.6 0.6 0.6"/>
    <geom name="floor" type="plane" size="{half} {half} 0.05" material="floor"/>
    {chr(10).join(_wall_geoms(arena.walls, arena.wall_radius))}
    <body name="robot">
      <joint name="x" type="slide" axis="1 0 0"/><joint name="y" type="slide" axis="0 1 0"/><joint name="yaw" type="hinge" axis="0 0 1"/>
      <geom name="body" type="cylinder" pos="{robot.BODY_OFFSET_X} 0 {0.04 + (BODY_HEIGHT - 0.04) / 2}" size="{robot.BODY_RADIUS * 0.92:.4f} {(BODY_HEIGHT - 0.04) / 2}"
            rgba="0.75 0.1 0.08 1"/>
      <geom type="cylinder" pos="{robot.BODY_OFFSET_X} 0 {BODY_HEIGHT + 0.005}" size="{robot.BODY_RADIUS * 0.8:.4f} 0.005" rgba="0.15 0.15 0.15 1"/>
      <geom type="box" pos="0.12 0 {BODY_HEIGHT + 0.012}" size="0.03 0.012 0.004" rgba="1 1 1 1"/>
      {wheels}
      <geom type="sphere" pos="{robot.CASTER_X} 0 0.03" size="0.03" rgba="0.2 0.2 0.2 1"/>
      {bumpers}
    </body>
  </worldbody>
</mujoco>"""


class SceneView:
    """3-D frames of ``replay`` (:class:`aspjax.replay.simulate.TrialReplay`), ``size_px``
    square, from the ``camera`` (:data:`CAMERAS`). Needs an OpenGL backend (headless:
    ``MUJOCO_GL=egl``)."""

    def __init__(self, replay, size_px: int = 480, camera: str = "follow"):
        import mujoco

        if camera not in CAMERAS:
            raise ValueError(f"camera must be one of {', '.join(CAMERAS)}, got {camera!r}")
        self.mujoco, self.r, self.camera_kind = mujoco, replay, camera
        self.model = mujoco.MjModel.from_xml_string(scene_xml(replay.arena))
        self.data = mujoco.MjData(self.model)
        self.renderer = mujoco.Renderer(self.model, size_px, size_px, max_geom=2000)
        self.camera = mujoco.MjvCamera()
        self.bumpers = [mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_GEOM, f"bumper{i}") for i in range(len(robot.BUMPER_XY))]
        self.cmap = matplotlib.colormaps["plasma"]
        from PIL import ImageFont
        from matplotlib import font_manager

        self.font = ImageFont.truetype(font_manager.findfont("DejaVu Sans Mono"), size=max(8, size_px // 36))

    def _place_camera(self, pose: np.ndarray) -> None:
        if self.camera_kind == "follow":  # behind-and-above at a fixed angle: the robot at the centre
            self.camera.lookat[:] = (pose[0], pose[1], 0.1)
            self.camera.distance, self.camera.elevation, self.camera.azimuth = 1.7, -38.0, 90.0
        else:
            self.camera.lookat[:] = (0.0, -0.1, 0.0)
            self.camera.distance, self.camera.elevation, self.camera.azimuth = 3.3, -58.0, 90.0

    def rays(self, step: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The sonar rays after step ``step`` (:func:`aspjax.replay.frames.sonar_rays`) at the
        sonars' height: (16, 3) origins, (16, 3) ends and (16, 4) colours (the top view's)."""
        origins, ends, levels = sonar_rays(self.r, step)
        lift = lambda xy: np.concatenate([xy, np.full((len(xy), 1), robot.SONAR_HEIGHT)], axis=1)
        return lift(origins), lift(ends), self.cmap(0.15 + 0.85 * levels)

    def _connector(self, a, b, width: float, rgba) -> None:
        scene = self.renderer.scene
        if scene.ngeom >= scene.maxgeom:
            return
        g = scene.geoms[scene.ngeom]
        self.mujoco.mjv_initGeom(g, self.mujoco.mjtGeom.mjGEOM_CAPSULE, np.zeros(3), np.zeros(3), np.eye(3).ravel(), np.asarray(rgba, np.float32))
        self.mujoco.mjv_connector(g, self.mujoco.mjtGeom.mjGEOM_CAPSULE, width, np.asarray(a, np.float64), np.asarray(b, np.float64))
        g.emission, g.specular = 0.4, 0.0  # its own colour, as in the top view, scaled by the light but not washed out
        g.category = self.mujoco.mjtCatBit.mjCAT_DECOR
        scene.ngeom += 1

    def render(self, step: int) -> np.ndarray:
        """The scene after control step ``step``, without the caption (H, W, 3)."""
        r = self.r
        pose = r.pose[step].astype(np.float64)
        self.data.qpos[:] = pose
        for i, pressed in zip(self.bumpers, r.touch[step] > 0):
            self.model.geom_rgba[i] = BUMPER_LIT if pressed else BUMPER_IDLE
        self.mujoco.mj_forward(self.model, self.data)
        self._place_camera(pose)
        self.renderer.update_scene(self.data, self.camera)
        trail = np.concatenate([r.start_pose[None, :2], r.pose[: step + 1, :2]])
        trail = trail[np.unique(np.linspace(0, len(trail) - 1, min(len(trail), TRAIL_SEGMENTS + 1)).astype(int))]
        for a, b in zip(trail[:-1], trail[1:]):
            self._connector((*a, 0.004), (*b, 0.004), 0.008, (0.1, 0.6, 0.2, 0.9))
        for a, b, colour in zip(*self.rays(step)):
            self._connector(a, b, 0.006, colour)
        return self.renderer.render().copy()

    def project(self, point) -> tuple[float, float]:
        """Pixel (column, row) of world ``point`` in the last rendered frame (perspective camera)."""
        cam, other = self.renderer.scene.camera[0], self.renderer.scene.camera[1]
        # the two eyes sit ipd / 2 to either side; a mono frame is drawn from their middle
        pos, forward, up = (np.asarray(cam.pos) + np.asarray(other.pos)) / 2, np.asarray(cam.forward), np.asarray(cam.up)
        right = np.cross(forward, up)
        rel = np.asarray(point, np.float64) - pos
        z = rel @ forward
        x, y = cam.frustum_near * (rel @ right) / z, cam.frustum_near * (rel @ up) / z
        width, height = self.renderer.width, self.renderer.height
        half = cam.frustum_width or (cam.frustum_top - cam.frustum_bottom) / 2 * width / height  # 0: from the aspect ratio, as MuJoCo draws
        column = (x - (cam.frustum_center - half)) / (2 * half) * width
        row = (cam.frustum_top - y) / (cam.frustum_top - cam.frustum_bottom) * height
        return float(column), float(row)

    def frame(self, step: int) -> np.ndarray:
        """The RGB image (H, W, 3) after control step ``step``: the scene and its caption."""
        from PIL import Image, ImageDraw

        image = Image.fromarray(self.render(step))
        text = caption(self.r, step)
        draw = ImageDraw.Draw(image)
        box = draw.textbbox((image.width // 2, image.height * 0.04), text, font=self.font, anchor="mm")
        draw.rectangle((box[0] - 4, box[1] - 2, box[2] + 4, box[3] + 2), fill=(255, 255, 255))
        draw.text((image.width // 2, image.height * 0.04), text, fill=(0, 0, 0), font=self.font, anchor="mm")
        return np.asarray(image)

    def close(self) -> None:
        self.renderer.close()
