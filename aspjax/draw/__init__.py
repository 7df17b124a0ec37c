"""Top-down drawings of the robot world (matplotlib): walls, zones, the robot, its rays.

Drawing takes an :class:`aspjax.sim.Arena` and poses, never a simulator, and runs no
experiment. Command: ``python -m aspjax.commands.arenas`` (the arena pictures in docs/); one
AR-0 trial per start pose, run and drawn, is ``python -m aspjax.commands.closed_loop``.
"""

from aspjax.draw.world import draw_robot, draw_walls, setup_axes

__all__ = ["draw_robot", "draw_walls", "setup_axes"]
