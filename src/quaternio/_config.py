"""How this copy of quaternio was built, and which CPU target its compiled core runs."""

from __future__ import annotations

import os
import platform
import sys
from typing import Any, Literal, overload

import numpy as np

from . import _build, _cpu, _gufuncs
from ._version import __version__

__all__ = ["show_config"]


def _config() -> dict[str, Any]:
    requested = os.environ.get(_gufuncs.ENVIRONMENT_VARIABLE, "").strip()
    return {
        "quaternio": {"version": __version__},
        "CPU dispatch": {
            "target in use": _gufuncs.cpu_target,
            "compiled targets": list(_cpu.compiled_targets()),
            "targets this CPU runs": list(_cpu.supported_targets()),
            "forced by": f"{_gufuncs.ENVIRONMENT_VARIABLE}={requested}" if requested else None,
        },
        "build": {
            "compiler": f"{_build.COMPILER} {_build.COMPILER_VERSION}",
            "host CPU family": _build.CPU_FAMILY,
        },
        "runtime": {
            "python": platform.python_version(),
            "numpy": np.__version__,
            "machine": platform.machine(),
            "platform": sys.platform,
        },
    }


@overload
def show_config(mode: Literal["stdout"] = "stdout") -> None: ...
@overload
def show_config(mode: Literal["dicts"]) -> dict[str, Any]: ...
def show_config(mode: Literal["stdout", "dicts"] = "stdout") -> dict[str, Any] | None:
    """Print, or return, how quaternio was built and which CPU target it runs.

    The compiled core is built once per instruction-set target: ``baseline``
    (SSE2 on x86-64, NEON on arm64) and, on x86-64, ``x86-64-v3`` (AVX2 and FMA)
    and ``x86-64-v4`` (AVX-512). ``import quaternio`` picks the highest target the
    CPU runs; the environment variable ``QUATERNIO_CPU_TARGET`` (read once, at
    import) forces one of the others, for example to compare them. Every target
    computes the same results (bit for bit for the arithmetic kernels; see the
    architecture notes for the rest), only faster.

    Parameters
    ----------
    mode : {"stdout", "dicts"}
        ``"stdout"`` prints the report; ``"dicts"`` returns it as nested
        dictionaries instead, as ``numpy.show_config`` does.

    Returns
    -------
    dict or None
        The report for ``mode="dicts"``, else None.

    Examples
    --------
    >>> config = show_config(mode="dicts")
    >>> config["CPU dispatch"]["target in use"] in config["CPU dispatch"]["compiled targets"]
    True
    """
    if mode not in ("stdout", "dicts"):
        raise ValueError(f"mode must be 'stdout' or 'dicts', got {mode!r}")
    config = _config()
    if mode == "dicts":
        return config
    for section, entries in config.items():
        print(f"{section}:")
        for key, value in entries.items():
            shown = ", ".join(value) if isinstance(value, list) else "—" if value is None else value
            print(f"  {key}: {shown}")
    return None
