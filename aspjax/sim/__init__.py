"""The robot world (Pioneer 2, its sensors, the paper's arenas) in MuJoCo MJX."""

from aspjax.sim.arenas import ARENAS, Arena, get_arena
from aspjax.sim.env import Env, EnvConfig, State, make_env, sonar_distances, sonar_response

__all__ = ["ARENAS", "Arena", "Env", "EnvConfig", "State", "get_arena", "make_env", "sonar_distances", "sonar_response"]
