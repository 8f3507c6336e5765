# Type stub of the compiled core (src/quaternio/_core/module.cpp): one gufunc per
# operation, their single-item fast paths, and the C base of Quaternion. Call them
# through the typed functions in quaternio, which validate.
from collections.abc import Callable
from typing import Any

import numpy as np
import numpy.typing as npt
from typing_extensions import Self

_FloatArray = npt.NDArray[np.floating[Any]]

single: dict[np.ufunc, Callable[[tuple[tuple[str, object, tuple[int, ...]], ...]], Any]]

class QuaternionBase:
    _q: _FloatArray
    def __mul__(self, other: object) -> Self: ...
    def __rmul__(self, other: object) -> Self: ...
    def __truediv__(self, other: object) -> Self: ...
    def __rtruediv__(self, other: object) -> Self: ...
    def rotate(self, v: npt.ArrayLike) -> _FloatArray: ...

mul: np.ufunc
conj: np.ufunc
norm: np.ufunc
normalize: np.ufunc
inv: np.ufunc
rotate: np.ufunc
rodrigues: np.ufunc
slerp: np.ufunc
from_axis_angle: np.ufunc
to_axis_angle: np.ufunc
from_rotvec: np.ufunc
to_rotvec: np.ufunc
to_matrix: np.ufunc
to_homogeneous: np.ufunc
from_matrix: np.ufunc
from_xyzw: np.ufunc
to_xyzw: np.ufunc
