"""MJCF of the Pioneer 2 in an arena, built from robot.py and arenas.py."""

from __future__ import annotations

import mujoco
import numpy as np

from aspjax.sim import robot
from aspjax.sim.arenas import Arena

#: Height of the common sensor plane: walls, body, bumpers and sonar rays all lie in it
#: (walls are 0.5 m tall vertical prisms, so the problem is planar; docs/modelling.md).
PLANE_Z = robot.SONAR_HEIGHT
#: MJX: every robot-wall pair gets its (cheap, analytic) sphere-capsule test, then only the 4
#: deepest contacts enter the solver. (``max_geom_pairs`` would pre-select pairs by bounding
#: sphere, and a 2 m wall's bounding sphere covers the arena, crowding out the wall touched.)
MAX_CONTACT_POINTS = 4
#: Newton iterations of the dynamic drive's contact solve (friction makes it nonlinear).
DYNAMIC_SOLVER_ITERATIONS = 4


def build_mjcf(arena: Arena, control_dt: float = robot.CONTROL_DT, substeps: int = 1, sensors: bool = True,
               bumper_colliders: bool = False, drive: str = "kinematic") -> str:
    """The MJCF text of the robot in ``arena``.

    ``sensors=False`` leaves out the bumper spheres (massless, colliding with nothing), the
    sonar sites and their rangefinders: the MJX copy, whose sensors are computed in closed
    form (env.py), so kinematics does not transform 21 frames nobody reads (the dynamics are
    bit-identical, tests/test_sim.py). ``bumper_colliders=True`` makes the bumper spheres
    collide with the walls (the authors' world file gives each TouchSensor a boundingObject
    and physics); they are then kept whatever ``sensors`` says.

    ``drive="dynamic"`` (drive.py) gives the body the world file's mass and inertia and its
    wall contacts Coulomb friction (condim 3); the solver then needs more than the
    kinematic drive's single Newton iteration (docs/modelling.md).
    """
    dynamic = drive == "dynamic"
    z = PLANE_Z
    walls = "\n".join(
        f'    <geom name="wall{i}" type="capsule" size="{arena.wall_radius}" '
        f'fromto="{x0:.6f} {y0:.6f} {z} {x1:.6f} {y1:.6f} {z}" material="wall" contype="1" conaffinity="0"/>'
        for i, (x0, y0, x1, y1) in enumerate(arena.walls)
    )
    # dynamic: the robot's geoms set the contact's dimension (MuJoCo takes the larger of the pair)
    friction = f' condim="3" friction="{robot.COULOMB_FRICTION} 0 0"' if dynamic else ""
    bumpers = "\n".join(
        f'      <geom name="bumper_{name}" type="sphere" size="{robot.BUMPER_RADIUS}" '
        f'pos="{x} {y} {z}" contype="0" conaffinity="{int(bumper_colliders)}" mass="0"{friction} material="bumper"/>'
        for name, (x, y) in zip(robot.BUMPER_NAMES, robot.BUMPER_XY)
    )
    sites = "\n".join(
        f'      <site name="sonar{i}" pos="{x} {y} {z}" zaxis="{np.cos(a):.9f} {np.sin(a):.9f} 0" size="0.01"/>'
        for i, ((x, y), a) in enumerate(zip(robot.SONAR_XY, robot.SONAR_ANGLE))
    )
    rangefinders = "\n".join(f'    <rangefinder name="sonar{i}" site="sonar{i}"/>' for i in range(len(robot.SONAR_XY)))
    if not sensors:
        sites = rangefinders = ""
        bumpers = bumpers if bumper_colliders else ""
    if dynamic:
        mass, com_x, inertia = robot.planar_mass_properties()
        # only the vertical axis's inertia matters to the planar joints; the others are set equal
        inertial = f'      <inertial pos="{com_x:.9f} 0 {z}" mass="{mass:.9f}" diaginertia="{inertia:.9f} {inertia:.9f} {inertia:.9f}"/>\n'
        body_mass = 'mass="0"'
        solver = f'iterations="{DYNAMIC_SOLVER_ITERATIONS}" ls_iterations="{DYNAMIC_SOLVER_ITERATIONS}"'
    else:
        inertial = ""
        body_mass = f'mass="{robot.ROBOT_MASS}"'
        solver = 'iterations="1" ls_iterations="1"'
    return f"""<mujoco model="pioneer2_{arena.name}">
  <compiler angle="radian"/>
  <option timestep="{control_dt / substeps}" gravity="0 0 0" integrator="Euler"
          solver="Newton" {solver} cone="pyramidal">
    <!-- nothing here uses these stages; skipping them saves ~15% of an MJX step -->
    <flag gravity="disable" actuation="disable" clampctrl="disable" frictionloss="disable"
          limit="disable" equality="disable" spring="disable" damper="disable" warmstart="disable"
          eulerdamp="disable"/>
  </option>
  <custom><numeric name="max_contact_points" data="{MAX_CONTACT_POINTS}"/></custom>
  <asset>
    <material name="wall" rgba="0.55 0.55 0.6 1"/>
    <material name="body" rgba="0.8 0.2 0.15 1"/>
    <material name="bumper" rgba="0.2 0.3 0.9 0.4"/>
  </asset>
  <default><geom condim="1"/></default>
  <worldbody>
{walls}
    <body name="robot">
{inertial}      <joint name="x" type="slide" axis="1 0 0"/>
      <joint name="y" type="slide" axis="0 1 0"/>
      <joint name="yaw" type="hinge" axis="0 0 1"/>
      <geom name="body" type="sphere" size="{robot.BODY_RADIUS}" pos="{robot.BODY_OFFSET_X} 0 {z}"
            {body_mass} contype="0" conaffinity="1"{friction} material="body"/>
{bumpers}
{sites}
    </body>
  </worldbody>
  <sensor>
{rangefinders}
  </sensor>
</mujoco>
"""


def build_model(arena: Arena, control_dt: float = robot.CONTROL_DT, substeps: int = 1, sensors: bool = True,
                bumper_colliders: bool = False, drive: str = "kinematic") -> mujoco.MjModel:
    """Compile :func:`build_mjcf`."""
    return mujoco.MjModel.from_xml_string(build_mjcf(arena, control_dt, substeps, sensors, bumper_colliders, drive))
