"""Static check of the types of Quaternion's and DualQuaternion's operators and methods.

Not run by pytest: `.ci/run` type-checks this file with `mypy --strict` (and it
passes pyright too), which fails if a revealed type differs from the asserted
one. The function `refused` (never called) holds operands the operators refuse:
a type checker flags each, and its `type: ignore[operator]` (which mypy
--strict's warn_unused_ignores requires to be needed) records that it does.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import numpy.typing as npt
from typing_extensions import assert_type

import quaternio as qn
from quaternio import DualQuaternion, Quaternion

FloatArray = npt.NDArray[np.floating[Any]]
BoolArray = npt.NDArray[np.bool_]

p = Quaternion(1, 2, 3, 4)
q = Quaternion("1 + 2i")

# Products, quotients, sums and differences: with another Quaternion or a real
# scalar (Python or NumPy), on either side, give a Quaternion.
assert_type(p * qn.i, Quaternion)
assert_type(p * q, Quaternion)
assert_type(p * 2, Quaternion)
assert_type(p * 2.5, Quaternion)
# (`p * np.float32(2)` works and gives a Quaternion too, but NumPy's stubs type a
# NumPy scalar's reflected operators as Any, which a checker then reports.)
assert_type(2 * p, Quaternion)
assert_type(2.5 * p, Quaternion)
assert_type(p / q, Quaternion)
assert_type(p / 2, Quaternion)
assert_type(1 / p, Quaternion)
assert_type(p + q, Quaternion)
assert_type(p + 1, Quaternion)
assert_type(1 + p, Quaternion)
assert_type(p - q, Quaternion)
assert_type(p - 1.0, Quaternion)
assert_type(1.0 - p, Quaternion)
assert_type(2 * p - 1, Quaternion)
assert_type(-p, Quaternion)
assert_type(+p, Quaternion)
assert_type(p**2, Quaternion)
assert_type(p**-1, Quaternion)
assert_type(p**0.5, Quaternion)
assert_type(qn.i**2, Quaternion)
assert_type(2**p, Quaternion)
assert_type(p.power(0.5), Quaternion)

# Comparisons: a bool for a single quaternion, a bool array for a batch.
assert_type(p == q, bool | BoolArray)
assert_type(p != q, bool | BoolArray)
assert_type(p == 1, bool | BoolArray)
assert_type(p.isclose(q), bool | BoolArray)
assert_type(p.isclose(q, rotation=True), bool | BoolArray)
assert_type(p.approx_equal(q), bool | BoolArray)
assert_type(bool(p), bool)

# A norm or an angle: a float for a single quaternion, an array for a batch
# (the class does not know statically which it holds).
assert_type(abs(p), float | FloatArray)
assert_type(p.norm(), float | FloatArray)
assert_type(p.angle(), float | FloatArray)
assert_type(p.angle_between(q, degrees=True), float | FloatArray)
assert_type(p.w, float | FloatArray)
assert_type(p.vector, FloatArray)
assert_type(p.array, FloatArray)

# Methods and constructors.
assert_type(p.conj(), Quaternion)
assert_type(p.inverse(), Quaternion)
assert_type(p.normalized(), Quaternion)
assert_type(p.canonical(), Quaternion)
assert_type(p.exp().log(), Quaternion)
assert_type(p.rotate([1, 0, 0]), FloatArray)
assert_type(p.to_axis_angle(degrees=True), tuple[FloatArray, FloatArray | np.floating[Any]])
assert_type(p.to_matrix(), FloatArray)
assert_type(p.to_euler("ZYX"), FloatArray)
assert_type(p.slerp(q, 0.5), Quaternion)
assert_type(p.shape, tuple[int, ...])
assert_type(Quaternion("1 + 2i"), Quaternion)
assert_type(Quaternion(1, 0, 0, 0, dtype=np.float32), Quaternion)
assert_type(Quaternion.identity((2, 3))[0], Quaternion)
assert_type(Quaternion.from_euler("x", 0.5), Quaternion)
assert_type(Quaternion.from_rotvec([0.0, 0.0, 0.5]).canonical(), Quaternion)
assert_type(Quaternion.random(3, rng=1), Quaternion)
assert_type(
    Quaternion.align_vectors([[0, 1, 0]], [[1, 0, 0]]),
    tuple[Quaternion, FloatArray | np.floating[Any]],
)
assert_type(
    Quaternion.align_vectors([[0, 1, 0]], [[1, 0, 0]], return_sensitivity=True),
    tuple[Quaternion, FloatArray | np.floating[Any], FloatArray],
)
assert_type(p.reduce(Quaternion.rotation_group("C2")), Quaternion)
assert_type(
    p.reduce(Quaternion.rotation_group("C2"), return_indices=True),
    tuple[Quaternion, npt.NDArray[np.int64] | None, npt.NDArray[np.int64] | None],
)

# Rigid motions.
m = DualQuaternion.from_rotation_translation(p, [1.0, 2.0, 3.0])
assert_type(m, DualQuaternion)
assert_type(m * m, DualQuaternion)
assert_type(m == m, bool | BoolArray)
assert_type(m != m, bool | BoolArray)
assert_type(m.isclose(m, motion=True), bool | BoolArray)
assert_type(m.inverse(), DualQuaternion)
assert_type(m.transform([1.0, 0.0, 0.0]), FloatArray)
assert_type(m.rotation, Quaternion)
assert_type(m.translation, FloatArray)
assert_type(m.to_rotation_translation(), tuple[Quaternion, FloatArray])
assert_type(m.to_homogeneous(), FloatArray)
assert_type(
    m.to_screw(),
    tuple[FloatArray, FloatArray | np.floating[Any], FloatArray | np.floating[Any], FloatArray],
)
assert_type(DualQuaternion.from_homogeneous(np.eye(4))[0], DualQuaternion)
assert_type(qn.dual.mul(m.array, m.array), FloatArray)


# Operands the operators refuse at run time (with a TypeError that says what to
# write instead) are refused by a type checker too.
def refused() -> None:
    p * "1 + 2i"  # type: ignore[operator]
    p * [1, 2, 3, 4]  # type: ignore[operator]
    p * 1j  # type: ignore[operator]
    p + None  # type: ignore[operator]
    p**q  # type: ignore[operator]
    m * p  # type: ignore[operator]
    m * 2  # type: ignore[operator]
    2 * m  # type: ignore[operator]
    p * m  # type: ignore[operator]
