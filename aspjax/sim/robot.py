"""The Webots Pioneer 2 as the paper's authors used it (numbers from shared/FACTS.md).

Defined once here: the sensor table, the bumper table and the drive geometry.
Robot frame: x forward, y left, origin at the wheel-axle centre, yaw positive to the left.
"""

from __future__ import annotations

import numpy as np

CONTROL_DT = 0.032  # s, Webots basicTimeStep used by the authors' controllers
TRIAL_STEPS = 9375  # control steps in a 5-minute trial (RUN_TIME in their controller)

WHEEL_RADIUS = 0.0825  # m
AXLE_LENGTH = 0.3206  # m, wheels at y = +-0.1603
MAX_WHEEL_SPEED = 10.0  # rad/s
SLIP_NOISE = 0.1  # DifferentialWheels slipNoise: each wheel's speed x U(1 - 0.1, 1 + 0.1)

BODY_RADIUS = 0.219  # m, bounding cylinder
BODY_OFFSET_X = -0.0447  # m, the cylinder's centre lies behind the axle
ROBOT_MASS = 9.0  # kg, the Pioneer 2's mass; only the contact solve sees it (kinematic drive)

# 16 distance sensors ds0...ds15 = c1...c16 of Table 1: x, y (m) and direction (deg from forward).
_SONAR_LEFT = np.array(
    [
        [0.164, 0.027, 10.0],
        [0.147, 0.077, 30.0],
        [0.116, 0.118, 50.0],
        [0.071, 0.136, 90.0],
        [-0.160, 0.136, 90.0],
        [-0.205, 0.118, 130.0],
        [-0.236, 0.077, 150.0],
        [-0.253, 0.027, 170.0],
    ]
)
_SONAR_RIGHT = _SONAR_LEFT[::-1] * np.array([1.0, -1.0, -1.0])  # ds8...ds15 mirror ds7...ds0
SONAR_TABLE = np.concatenate([_SONAR_LEFT, _SONAR_RIGHT])  # (16, 3)
SONAR_TABLE.setflags(write=False)
SONAR_XY = SONAR_TABLE[:, :2]
SONAR_ANGLE = np.deg2rad(SONAR_TABLE[:, 2])
SONAR_HEIGHT = 0.209  # m
SONAR_RANGE = 0.5  # m
SONAR_MAX_RESPONSE = 1024.0  # response at 0 m; 0 at SONAR_RANGE (lookup table, linear)
SONAR_NOISE = 0.1  # lookup-table noise fraction at SONAR_RANGE (0 at 0 m)

# 5 touch sensors u1...u5 ("bumper" spheres), in Table 1's row order.
BUMPER_NAMES = ("front_left", "left", "back", "right", "front_right")
BUMPER_XY = np.array([[0.10, 0.10], [0.02, 0.16], [-0.25, 0.00], [0.02, -0.16], [0.10, -0.10]])
BUMPER_XY.setflags(write=False)
BUMPER_RADIUS = 0.07  # m

# The authors' reflex (data-collection controller), in 0.1 rad/s: rows = bumpers above,
# columns = (left wheel, right wheel); speed = sum_i M[i] * (1 - touch_i).
REFLEX_MATRIX = np.array([[-10, 35], [-7, 2], [-7, -7], [2, -7], [35, -10]], dtype=np.float64)
REFLEX_MATRIX.setflags(write=False)
REFLEX_UNIT = 0.1  # rad/s per unit of REFLEX_MATRIX


# --- The dynamic drive (docs/modelling.md, "Drive"): the authors' world file ------------------
BODY_MASS = 0.5  # kg, the DifferentialWheels' physics node (openbox.wbt)
WHEEL_MASS = 0.05  # kg each, a Solid with a bounding cylinder ...
WHEEL_WIDTH = 0.037  # m ... of radius WHEEL_RADIUS and this width
BUMPER_MASS = 0.01  # kg each TouchSensor
CASTER_X = -0.2147  # m, the caster's contact point behind the axle (it carries load, no traction)
COULOMB_FRICTION = 1.0  # Webots' default ContactProperties coulombFriction, for wheels and walls alike
GRAVITY = 9.81  # m/s^2


def planar_mass_properties() -> tuple[float, float, float]:
    """``(mass, com_x, inertia)`` of the robot in the plane: total mass (kg), the centre of
    mass on the robot's x axis (m, it is symmetric in y) and the moment of inertia about the
    vertical axis through it (kg m^2). Parts as the world file gives them: the body as a solid
    cylinder of its bounding cylinder, the wheels as solid cylinders, the bumpers as solid
    spheres (the caster has no physics node: no mass)."""
    parts = [(BODY_MASS, BODY_OFFSET_X, 0.0, 0.5 * BODY_MASS * BODY_RADIUS**2)]
    wheel_own = WHEEL_MASS * (3 * WHEEL_RADIUS**2 + WHEEL_WIDTH**2) / 12.0  # cylinder about a diameter
    parts += [(WHEEL_MASS, 0.0, side * AXLE_LENGTH / 2, wheel_own) for side in (1.0, -1.0)]
    parts += [(BUMPER_MASS, x, y, 0.4 * BUMPER_MASS * BUMPER_RADIUS**2) for x, y in BUMPER_XY]
    mass = sum(p[0] for p in parts)
    com_x = sum(p[0] * p[1] for p in parts) / mass
    com_y = sum(p[0] * p[2] for p in parts) / mass
    inertia = sum(m * ((x - com_x) ** 2 + (y - com_y) ** 2) + own for m, x, y, own in parts)
    return mass, com_x, inertia


def drive_wheel_load() -> float:
    """Normal force (N) on each drive wheel at rest: the weight shared between the axle and the
    caster by the balance of moments about the axle."""
    mass, com_x, _ = planar_mass_properties()
    caster_load = mass * GRAVITY * com_x / CASTER_X
    return (mass * GRAVITY - caster_load) / 2.0


def reflex_wheel_speeds(touch: np.ndarray) -> np.ndarray:
    """The authors' touch reflex in rad/s: ``0.1 * sum_i M[i] (1 - touch_i)``; touch (..., 5)."""
    return REFLEX_UNIT * (1.0 - np.asarray(touch, dtype=np.float64)) @ REFLEX_MATRIX
