"""This machine's processor, as the engine names it: model name, model number and
instruction-set flags (``/proc/cpuinfo``, which ``lscpu`` reads). The bottom of the
package: it imports nothing of aspjax, so the math mode (:mod:`aspjax.numerics`), the
compilation cache's folder per processor (:mod:`aspjax.compile_cache`) and the tests all
ask it, and neither of the first two imports the other for it."""

from __future__ import annotations

import pathlib
import platform


def _cpuinfo() -> list[tuple[str, str]]:
    try:
        return [(k.strip(), v.strip()) for k, _, v in (line.partition(":") for line in pathlib.Path("/proc/cpuinfo").read_text().splitlines())]
    except OSError:
        return []


def processor_model_and_flags() -> tuple[str, list[str]]:
    """This processor's model name and instruction-set flags (``/proc/cpuinfo``; on other
    systems ``platform.processor()`` and no flags)."""
    model, flags = "", []
    for key, value in _cpuinfo():
        if key in ("model name", "Processor", "CPU part") and not model:
            model = value
        elif key in ("flags", "Features") and not flags:
            flags = sorted(value.split())
    return model or platform.processor() or platform.machine(), flags


def model_number() -> str:
    """lscpu's "Model" (the processor's model number, e.g. ``106``; empty where unknown)."""
    return next((value for key, value in _cpuinfo() if key == "model"), "")


def processor() -> str:
    """This machine's processor, as a run's ``run.txt`` records it: model name and vector
    instruction set, e.g. ``Intel(R) Xeon(R) Processor (AVX-512)``."""
    model, flags = processor_model_and_flags()
    isa = "AVX-512" if "avx512f" in flags else "AVX2" if "avx2" in flags else platform.machine()
    return f"{model} ({isa})"
