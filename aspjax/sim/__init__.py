"""The robot world (Pioneer 2, its sensors, the paper's arenas) in MuJoCo MJX.

Importing it caps XLA's CPU instruction set at AVX (no FMA) for the process, unless JAX already
runs or ``ASPJAX_NATIVE_MATH=1`` (portable math: :func:`aspjax.processor.configure_process`).
The simulator's names are imported on first use, so the JAX-free parts (``arenas``,
``robot``) load without JAX, for drawings and reports.
"""

from aspjax import processor

processor.configure_process()

__all__ = ["ARENAS", "Arena", "Env", "EnvConfig", "State", "get_arena", "make_env", "sonar_distances", "sonar_response"]
_FROM = {"ARENAS": "arenas", "Arena": "arenas", "get_arena": "arenas"}


def __getattr__(name):
    if name in __all__:
        import importlib

        return getattr(importlib.import_module(f"aspjax.sim.{_FROM.get(name, 'env')}"), name)
    raise AttributeError(f"module 'aspjax.sim' has no attribute {name!r}")
