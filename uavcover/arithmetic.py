"""One floating-point arithmetic on every x86-64 machine with AVX2.

The missions are chaotic: a last-bit difference anywhere (a matrix product in the autopilot
design, an ``exp`` in the power model) changes a mission from the step it first matters. Two
machines with the pinned library versions (``constraints.txt``) still differ in two ways,
both chosen when the libraries load, by the CPU:

* OpenBLAS (bundled with numpy and with scipy) picks its kernels by CPU: ``Haswell`` on an
  AVX2 machine, ``SkylakeX`` or newer on an AVX-512 one, with other summation orders;
* numpy dispatches its ufunc loops by CPU: on an AVX-512 machine ``exp``, ``log``, ``sin``
  and others run vectorised kernels that round differently from the AVX2 machine's.

Measured on the paper's mission at tau = 6 s (energy constraint, 6-DOF), with the same
versions and code: 74.5 % covered on an AMD EPYC (AVX2), 67.7 % on the machine that computed
the results before (whose OpenBLAS and numpy evidently chose other kernels).

``pin`` makes both choices the same everywhere before numpy loads: OpenBLAS's ``Haswell``
kernels (``OPENBLAS_CORETYPE``) and numpy's loops up to AVX2 (``NPY_DISABLE_CPU_FEATURES``
turns off the AVX-512 groups). ``uavcover`` calls it on import; a variable already set is
left as it is. ``state`` reports what is in effect (it goes into every run's cache key), so a
process that loaded numpy first on an AVX-512 machine, or a machine without AVX2, keys its
runs apart instead of mixing other arithmetic into one cache.
"""

from __future__ import annotations

import os
import platform
import sys
from functools import lru_cache

OPENBLAS_CORE = "Haswell"
"""OpenBLAS's kernels on every machine (AVX2 and FMA: x86-64 machines since 2013)."""

NUMPY_DISABLED = "X86_V4 AVX512_ICL AVX512_SPR"
"""numpy's dispatch groups above AVX2 (numpy 2.4's names), turned off."""

PINS = {"OPENBLAS_CORETYPE": OPENBLAS_CORE, "NPY_DISABLE_CPU_FEATURES": NUMPY_DISABLED}


def _has_avx2() -> bool:
    """Whether the CPU has AVX2 and FMA (Linux's /proc/cpuinfo; False where unreadable)."""
    try:
        with open("/proc/cpuinfo", encoding="ascii", errors="replace") as f:
            for line in f:
                if line.startswith("flags"):
                    flags = set(line.split(":", 1)[1].split())
                    return {"avx2", "fma"} <= flags
    except OSError:
        pass
    return False


def pin() -> bool:
    """Set ``PINS`` in the environment, unless already set (child processes inherit them),
    on an x86-64 machine with AVX2; True if this process's numpy loads (or loaded) with
    numpy's AVX-512 turned off: numpy not yet loaded, or the setting inherited from the
    parent process."""
    if platform.machine().lower() not in ("x86_64", "amd64") or not _has_avx2():
        return False
    inherited = "NPY_DISABLE_CPU_FEATURES" in os.environ
    for name, value in PINS.items():
        os.environ.setdefault(name, value)
    on = "X86_V4" in os.environ["NPY_DISABLE_CPU_FEATURES"].split()
    return on and (inherited or "numpy" not in sys.modules)


_AVX512_OFF = pin()


def _openblas_cores() -> list[str]:
    """The kernels each loaded OpenBLAS runs (numpy's, then scipy's), by asking it."""
    import ctypes
    import glob

    import numpy
    import scipy

    cores = []
    for package in (numpy, scipy):
        where = os.path.join(os.path.dirname(package.__file__), os.pardir, package.__name__)
        libs = where + ".libs/*openblas*"  # the wheel's bundled libraries
        for lib in sorted(glob.glob(libs)):
            try:
                handle = ctypes.CDLL(lib)
            except OSError:
                continue
            for name in ("scipy_openblas_get_corename64_", "scipy_openblas_get_corename"):
                getter = getattr(handle, name, None)
                if getter is not None:
                    getter.restype = ctypes.c_char_p
                    cores.append(getter().decode())
                    break
    return cores


@lru_cache(maxsize=1)
def state() -> dict[str, str]:
    """The arithmetic in effect: the OpenBLAS kernels (asked of each loaded OpenBLAS) and the
    widest SIMD level numpy dispatches to (the CPU's, less what was turned off before numpy
    loaded). Pinned, every AVX2 machine reports the same."""
    from numpy._core._multiarray_umath import __cpu_features__ as features

    if features.get("AVX512F") and not _AVX512_OFF:
        simd = "AVX-512"
    elif features.get("AVX2"):
        simd = "AVX2"
    else:
        simd = "baseline"
    return {
        "machine": platform.machine().lower(),
        "openblas": ",".join(_openblas_cores()),
        "numpy_simd": simd,
    }


__all__ = ["NUMPY_DISABLED", "OPENBLAS_CORE", "PINS", "pin", "state"]
