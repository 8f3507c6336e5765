"""The compiled core: one NumPy gufunc per operation, in the build the CPU runs best.

meson.build compiles the C++ core once per instruction-set target, each into an
extension module of its own: ``_gufuncs_baseline`` always (SSE2 on x86-64, NEON on
arm64) and, on x86-64, ``_gufuncs_x86_64_v3`` (AVX2 and FMA) and
``_gufuncs_x86_64_v4`` (AVX-512). This module imports the highest target this CPU
runs, or the one the environment variable ``QUATERNIO_CPU_TARGET`` names (to
compare targets, or to rule out a wider one), and takes its names: the rest of the
package sees only ``quaternio._gufuncs``. Every build computes the same results
(docs/architecture.md says to what precision); ``quaternio.show_config`` reports
the one in use.
"""

from __future__ import annotations

import importlib
import os
from types import ModuleType

from . import _cpu

#: The environment variable that picks the target.
ENVIRONMENT_VARIABLE = "QUATERNIO_CPU_TARGET"


def chosen_target(compiled: tuple[str, ...], supported: tuple[str, ...]) -> str:
    """The target to use: the variable's if it is set and not empty, else the best supported."""
    requested = os.environ.get(ENVIRONMENT_VARIABLE, "").strip()
    if not requested:
        return supported[-1]
    if requested not in compiled:
        raise RuntimeError(
            f"{ENVIRONMENT_VARIABLE}={requested!r} is not a target of this build of quaternio, "
            f"which has {', '.join(compiled)}; unset it to use the best one this CPU runs"
        )
    if requested not in supported:
        raise RuntimeError(
            f"{ENVIRONMENT_VARIABLE}={requested!r}: this CPU does not support that target; "
            f"of this build's targets it runs {', '.join(supported)}"
        )
    return requested


def _load() -> ModuleType:
    target = chosen_target(_cpu.compiled_targets(), _cpu.supported_targets())
    return importlib.import_module(f"{__package__}._gufuncs_{target.replace('-', '_')}")


globals().update(
    {name: value for name, value in vars(_load()).items() if not name.startswith("__")}
)
