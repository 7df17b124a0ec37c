"""The two drives: how wheel speeds move the robot's three planar joints (x, y, yaw).

Written once for ``xp = jax.numpy`` (the MJX env) and ``xp = numpy`` (the MuJoCo C
reference in the tests and benchmarks). docs/modelling.md ("Drive") gives the model and
the source of every constant.

- **kinematic**: the wheels set the body velocity (:func:`kinematic_velocity`); the walls'
  frictionless contacts remove what goes into them.
- **dynamic**: the wheels push through ground friction (:func:`traction_force`, applied as
  ``qfrc_applied``); MuJoCo integrates the body's mass and inertia, and the walls push
  back with friction (condim 3).
"""

from __future__ import annotations

import numpy as np

from aspjax.sim import robot

DRIVES = ("kinematic", "dynamic")

_MASS, _COM_X, _INERTIA_COM = robot.planar_mass_properties()
#: Mass matrix of the planar body in the robot's frame, for the axle centre's velocity
#: (forward, sideways) and the yaw rate; constant because the frame turns with the body.
BODY_FRAME_MASS_MATRIX = np.array(
    [[_MASS, 0.0, 0.0], [0.0, _MASS, _MASS * _COM_X], [0.0, _MASS * _COM_X, _INERTIA_COM + _MASS * _COM_X**2]]
)
BODY_FRAME_MASS_MATRIX.setflags(write=False)
#: Coulomb limit of each drive wheel's ground force (N): friction coefficient x normal load.
WHEEL_FRICTION_LIMIT = robot.COULOMB_FRICTION * robot.drive_wheel_load()


def kinematic_velocity(pose, wheel_speeds, xp=np):
    """Differential drive: world ``(vx, vy, yaw rate)`` of the axle centre from the (left,
    right) wheel speeds in rad/s, for the robot at ``pose`` = (x, y, yaw)."""
    left, right = wheel_speeds[0], wheel_speeds[1]
    forward = robot.WHEEL_RADIUS * (left + right) / 2.0
    turn = robot.WHEEL_RADIUS * (right - left) / robot.AXLE_LENGTH
    return xp.stack([forward * xp.cos(pose[2]), forward * xp.sin(pose[2]), turn])


def traction_force(pose, velocity, wheel_speeds, dt, xp=np):
    """Generalised force ``(fx, fy, torque)`` on the planar joints from the two drive wheels.

    Each wheel's contact patch, at (0, +-axle/2) in the robot frame, slips by the difference
    between its surface speed ``r * omega`` (along the heading, 0 sideways) and the ground
    speed under it. The ground answers as rigid Coulomb friction does in ODE, Webots'
    engine: with the force that ends the slip within the step ``dt`` (the body's mass
    matrix times the velocity change, plus the centripetal force of the offset centre of
    mass), each wheel's share capped by the friction circle ``mu * N``. So a free robot
    reaches its commanded velocity within a few steps and then follows the kinematic path;
    a blocked one slips, pushing with at most ``mu * N`` per wheel. The walls are solved
    after this by MuJoCo's contact solver (docs/modelling.md: not jointly).
    """
    dtype = velocity.dtype
    cos, sin = xp.cos(pose[2]), xp.sin(pose[2])
    target = kinematic_velocity(pose, wheel_speeds, xp)
    change = target - velocity
    # world -> robot frame (the yaw rate is the same in both)
    change_body = xp.stack([cos * change[0] + sin * change[1], -sin * change[0] + cos * change[1], change[2]])
    yaw_rate = velocity[2]
    centripetal = xp.stack([-_MASS * _COM_X * yaw_rate**2, xp.zeros_like(yaw_rate), xp.zeros_like(yaw_rate)])
    needed = xp.asarray(BODY_FRAME_MASS_MATRIX, dtype) @ change_body / dt + centripetal
    # split over the wheels: forward force and torque about the axle centre fix the two
    # longitudinal forces; the sideways force (no torque about the axle) is shared evenly
    half_axle = robot.AXLE_LENGTH / 2.0
    long_left = (needed[0] - needed[2] / half_axle) / 2.0
    long_right = (needed[0] + needed[2] / half_axle) / 2.0
    lateral = needed[1] / 2.0
    limit = WHEEL_FRICTION_LIMIT

    def friction_circle(longitudinal):
        norm = xp.sqrt(longitudinal**2 + lateral**2)
        scale = xp.minimum(1.0, limit / xp.maximum(norm, 1e-12))
        return longitudinal * scale, lateral * scale

    long_left, lat_left = friction_circle(long_left)
    long_right, lat_right = friction_circle(long_right)
    forward = long_left + long_right
    sideways = lat_left + lat_right
    torque = half_axle * (long_right - long_left)
    return xp.stack([cos * forward - sin * sideways, sin * forward + cos * sideways, torque]).astype(dtype)


__all__ = ["BODY_FRAME_MASS_MATRIX", "DRIVES", "WHEEL_FRICTION_LIMIT", "kinematic_velocity", "traction_force"]
