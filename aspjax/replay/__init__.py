"""Watching a trial: re-simulate any trial of a sweep exactly (``simulate``), draw it
(``frames``: top view or MuJoCo's 3-D view) and write a GIF or MP4 (``video``). The CLI
is ``aspjax-replay``."""

__all__ = ["TrialReplay", "find_trial", "load_sweep", "replay_trial"]


def __getattr__(name):
    # imported lazily: the first import of mujoco fixes its OpenGL backend (MUJOCO_GL), which
    # the CLI chooses before that
    if name in __all__:
        from aspjax.replay import simulate

        return getattr(simulate, name)
    raise AttributeError(f"module 'aspjax.replay' has no attribute {name!r}")
