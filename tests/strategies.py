"""Hypothesis strategies and random data shared by the tests."""

from __future__ import annotations

from typing import Any

import numpy as np
import numpy.typing as npt
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

# Components of moderate size: the identities below hold to a relative
# tolerance there, far from overflow and underflow (tested on their own).
component = st.floats(-1e3, 1e3, allow_nan=False, allow_infinity=False, allow_subnormal=False)


def quaternions(dtype: Any = np.float64) -> st.SearchStrategy[npt.NDArray[Any]]:
    return hnp.arrays(dtype, 4, elements=component)


def nonzero_quaternions(dtype: Any = np.float64) -> st.SearchStrategy[npt.NDArray[Any]]:
    return quaternions(dtype).filter(lambda q: float(np.linalg.norm(q)) > 1e-3)


vectors = hnp.arrays(np.float64, 3, elements=component)
unit_axes = hnp.arrays(np.float64, 3, elements=st.floats(-1, 1)).filter(
    lambda a: float(np.linalg.norm(a)) > 1e-2
)
angles = st.floats(-4 * np.pi, 4 * np.pi, allow_nan=False)


def random_unit_quaternions(
    rng: np.random.Generator, n: int | tuple[int, ...]
) -> npt.NDArray[np.float64]:
    """Uniformly random unit quaternions, ``n`` of them or of batch shape ``n``."""
    q = rng.normal(size=(n, 4) if isinstance(n, int) else (*n, 4))
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def random_axes(rng: np.random.Generator, n: int) -> npt.NDArray[np.float64]:
    a = rng.normal(size=(n, 3))
    return a / np.linalg.norm(a, axis=-1, keepdims=True)
