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
from quaternio import Quaternion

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

p = Quaternion(1, 2, 3, 4)
assert_type(p * qn.i, Quaternion)
assert_type(2 * p - 1, Quaternion)
assert_type(p / p, Quaternion)
assert_type(abs(p), float | FloatArray)
assert_type(p.rotate([1, 0, 0]), FloatArray)
assert_type(p.to_axis_angle(degrees=True), tuple[FloatArray, FloatArray])
assert_type(p.shape, tuple[int, ...])
assert_type(Quaternion("1 + 2i"), Quaternion)
assert_type(Quaternion.identity((2, 3))[0], Quaternion)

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
assert_type(p.to_euler("ZYX"), FloatArray)
assert_type(Quaternion.from_euler("x", 0.5), Quaternion)
assert_type(Quaternion.from_rotvec([0.0, 0.0, 0.5]).canonical(), Quaternion)
assert_type(Quaternion.random(3, rng=1), Quaternion)
assert_type(qn.angle(q), Float64 | np.float64)
assert_type(qn.angle_between(q, q, degrees=True), Float64 | np.float64)
assert_type(qn.approx_equal(q, q, 1e-6), npt.NDArray[np.bool_] | np.bool_)

# Rigid motions: the object, and the functions of quaternio.dual it calls.
m = qn.DualQuaternion.from_rotation_translation(p, [1.0, 2.0, 3.0])
assert_type(m, qn.DualQuaternion)
assert_type(m * m, qn.DualQuaternion)
assert_type(m.inverse(), qn.DualQuaternion)
assert_type(m.transform([1.0, 0.0, 0.0]), FloatArray)
assert_type(m.rotation, Quaternion)
assert_type(m.translation, FloatArray)
assert_type(m.to_rotation_translation(), tuple[Quaternion, FloatArray])
assert_type(m.to_homogeneous(), FloatArray)
assert_type(qn.DualQuaternion.from_homogeneous(np.eye(4))[0], qn.DualQuaternion)
assert_type(qn.dual.mul(m.array, m.array), FloatArray)
