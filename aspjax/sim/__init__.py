"""The robot world (Pioneer 2, its sensors, the paper's arenas) in MuJoCo MJX.

Importing it caps XLA's CPU instruction set at AVX2 for the process, unless JAX already
runs or ``ASPJAX_NATIVE_MATH=1`` (portable math: :func:`aspjax.numerics.configure_process`).
"""

from aspjax import numerics

numerics.configure_process()

from aspjax.sim.arenas import ARENAS, Arena, get_arena
from aspjax.sim.env import Env, EnvConfig, State, make_env, sonar_distances, sonar_response

__all__ = ["ARENAS", "Arena", "Env", "EnvConfig", "State", "get_arena", "make_env", "sonar_distances", "sonar_response"]
