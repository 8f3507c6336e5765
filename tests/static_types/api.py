"""Static check of the public API's types, as a user's code sees them.

Not run by pytest: `.ci/run` type-checks this file with `mypy --strict`, which
fails if a revealed type differs from the asserted one.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import numpy.typing as npt
from typing_extensions import assert_type

import quaternio as qn

FloatArray = npt.NDArray[np.floating[Any]]
Float64 = npt.NDArray[np.float64]

q = qn.from_axis_angle([0, 0, 1], 90, degrees=True)
assert_type(q, Float64)
assert_type(qn.mul(q, q), Float64)
assert_type(qn.rotate(q, [1.0, 0.0, 0.0]), Float64)
assert_type(qn.rodrigues([1, 0, 0], [0, 0, 1], 0.5), Float64)
assert_type(qn.to_axis_angle(q), tuple[Float64, Float64 | np.float64])
assert_type(qn.from_rotvec([0.0, 0.0, 0.5], degrees=False), Float64)
assert_type(qn.to_rotvec(q, degrees=True), Float64)
assert_type(qn.slerp(q, [1, 0, 0, 0], 0.25), Float64)
assert_type(qn.to_homogeneous(q, translation=[1, 2, 3]), Float64)
assert_type(
    qn.from_matrix(np.eye(3), out=np.empty(4)), np.ndarray[tuple[int], np.dtype[np.float64]]
)
assert_type(qn.__version__, str)

# The representations a SciPy user converts to and from.
assert_type(qn.from_euler("ZYX", [0.1, 0.2, 0.3], degrees=False), Float64)
assert_type(qn.to_euler(q, "xyz", degrees=True), Float64)
assert_type(qn.from_davenport(np.eye(3), "extrinsic", [0.1, 0.2, 0.3]), Float64)
assert_type(qn.to_davenport(q, np.eye(3), "intrinsic"), Float64)
assert_type(qn.from_mrp([0.0, 0.0, 0.5]), Float64)
assert_type(qn.to_mrp(q), Float64)
assert_type(qn.exp(q), Float64)
assert_type(qn.log(q), Float64)
assert_type(qn.power(q, 0.5), Float64)
assert_type(qn.from_two_vectors([1, 0, 0], [0, 1, 0]), Float64)
assert_type(qn.look_at([0, 0, -1], [0, 1, 0]), Float64)
assert_type(qn.from_matrix(np.eye(3), assume_valid=True), Float64)
assert_type(qn.random((2, 3), rng=0), Float64)
assert_type(qn.identity(4), Float64)
assert_type(qn.angle(q), Float64 | np.float64)
assert_type(qn.angle_between(q, q, degrees=True), Float64 | np.float64)
assert_type(qn.approx_equal(q, q, 1e-6), npt.NDArray[np.bool_] | np.bool_)
