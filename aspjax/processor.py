"""This machine's processor, as the engine names it (model name, model number and
instruction-set flags, from ``/proc/cpuinfo``, which ``lscpu`` reads), and the math mode:
the cap of XLA's instruction set at AVX, below every processor of the project, which
leaves out FMA (portable math; why: :mod:`aspjax.numerics`, docs/reproducibility.md). The bottom
of the package, importing neither JAX nor anything of aspjax: the math mode is set before
JAX starts (importing ``aspjax.sim`` does it), the compilation cache's folder per
processor (:mod:`aspjax.compile_cache`) and the tests ask it, and the reports read the
math line without JAX."""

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


def family_number() -> str:
    """lscpu's "CPU family" (e.g. ``25``; empty where unknown)."""
    return next((value for key, value in _cpuinfo() if key == "cpu family"), "")


def processor() -> str:
    """This machine's processor, as a run's ``run.txt`` records it: model name and vector
    instruction set, e.g. ``Intel(R) Xeon(R) Processor (AVX-512)``."""
    model, flags = processor_model_and_flags()
    isa = "AVX-512" if "avx512f" in flags else "AVX2" if "avx2" in flags else platform.machine()
    return f"{model} ({isa})"


#: XLA's cap for every program: AVX, the vector instruction set without FMA. With FMA
#: (AVX2 and later), LLVM contracts ``a * b + c`` into one rounding where it finds the
#: pattern, and it finds other patterns once XLA has folded a constant (``1 * x`` to
#: ``x``), so a step with the world as constants rounded differently from the same step
#: with the world as data (docs/speed.md: 1,471 of 95,760 sonar distances
#: in 400 steps of the tests' short shape; none without FMA).
PORTABLE_ISA = "AVX"
#: oneDNN's cap (below): its AVX2 kernels, as on every processor of the project.
ONEDNN_ISA = "AVX2"
_ISA_FLAG = "--xla_cpu_max_isa="
#: The oneDNN library, to which XLA's CPU backend hands some dots (the target weights of
#: Eq. 5 of a network padded to 32 hidden units: ``trial._network_arrays``), picks its kernels by the processor
#: at run time, past XLA's cap; its own cap is this variable, read when it first runs.
#: Without it the AVX-512 and the AVX2 kernels sum those dots in other orders
#: (docs/reproducibility.md: 449 of the tune's 2,700 held-out trials).
_ONEDNN_ISA_VARIABLE = "ONEDNN_MAX_CPU_ISA"


def configure_process(native: bool | None = None) -> bool:
    """Cap XLA's CPU instruction set at :data:`PORTABLE_ISA` for this process (append it to
    ``XLA_FLAGS``, where the last value wins over a user's, and set oneDNN's own cap,
    ``ONEDNN_MAX_CPU_ISA``, over a user's), or with ``native`` remove both caps again;
    ``native=None`` reads ``ASPJAX_NATIVE_MATH``. Effective only before JAX starts its CPU
    backend (the first computation); called when ``aspjax.sim`` is imported and by the
    CLIs' ``--native-math``. Returns whether it could still act."""
    import os

    if native is None:
        native = os.environ.get("ASPJAX_NATIVE_MATH", "") not in ("", "0")
    if _backend_started():
        return False
    flags, ours = os.environ.get("XLA_FLAGS", "").split(), _ISA_FLAG + PORTABLE_ISA
    while flags and flags[-1] == ours:
        # ours, from an earlier call or inherited from the process that started this one: not
        # appended twice, since JAX's compilation cache keys hash XLA_FLAGS as written (a CLI
        # started by a configured process compiled every program again)
        flags.pop()
    if not native:
        flags.append(ours)
        os.environ[_ONEDNN_ISA_VARIABLE] = ONEDNN_ISA
    elif os.environ.get(_ONEDNN_ISA_VARIABLE) == ONEDNN_ISA:
        del os.environ[_ONEDNN_ISA_VARIABLE]
    os.environ["XLA_FLAGS"] = " ".join(flags)
    return True


def _backend_started() -> bool:
    import sys

    if "jax" not in sys.modules:  # JAX not even imported: its backend cannot have started
        return False
    from jax._src import xla_bridge

    return xla_bridge.backends_are_initialized()


def math_mode() -> str:
    """``portable`` when this process's XLA is capped at :data:`PORTABLE_ISA` (the last
    ``--xla_cpu_max_isa`` of ``XLA_FLAGS``), else ``native``."""
    import os

    isa = [f[len(_ISA_FLAG):] for f in os.environ.get("XLA_FLAGS", "").split() if f.startswith(_ISA_FLAG)]
    return "portable" if isa and isa[-1].upper() == PORTABLE_ISA else "native"


def math_line() -> str:
    """The math mode a run was made with, as its committed files record it: the same line
    on every processor that computes the same bytes (the processor goes to ``run.txt``)."""
    mode = math_mode()
    detail = f"XLA capped at {PORTABLE_ISA}" if mode == "portable" else "XLA's own instruction set"
    return f"math: {mode} ({detail}; aspjax.numerics)"
