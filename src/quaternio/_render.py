"""Pictures of a rotation for ``quaternio render`` and ``quaternio demo``, through matplotlib."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.floating[Any]]


def render(
    target: Path,
    q: FloatArray,
    *,
    source: Path | None,
    center: FloatArray,
    size: tuple[int, int],
    force: bool,
) -> None:
    """Draw the model before and after ``q`` about ``center`` into ``target`` (.png or .gif)."""
    raise NotImplementedError
