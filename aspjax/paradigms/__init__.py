"""The conditioning phenomena battery (docs/paradigms.md): the canonical Pavlovian
paradigms (:mod:`aspjax.paradigms.schedules`, NumPy only) run through every plasticity
rule in one jitted program (:mod:`aspjax.paradigms.battery`), on small reflex networks
of the engine's own kind. No MuJoCo. Its command is ``aspjax-paradigms``
(aspjax/commands/paradigms.py), its report :mod:`aspjax.reports.paradigms`.

The battery's names load JAX when first used, so the JAX-free reports may read the
paradigms' definitions."""

from aspjax.paradigms.schedules import PARADIGMS, PHENOMENA, STIMULI, Paradigm, schedule

_BATTERY = ("BatteryConfig", "BatteryRows", "RuleEntry", "load_battery_config", "run_battery", "run_row")
__all__ = ["PARADIGMS", "PHENOMENA", "Paradigm", "STIMULI", "schedule", *_BATTERY]


def __getattr__(name: str):
    if name in _BATTERY:
        from aspjax.paradigms import battery

        return getattr(battery, name)
    raise AttributeError(f"module 'aspjax.paradigms' has no attribute {name!r}")
