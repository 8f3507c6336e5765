"""Static check of the module functions' precise types: the dtype and the shape of a result.

Not run by pytest: `.ci/run` type-checks this file with `mypy --strict` (and it
passes pyright too). The rule is the run-time one (``_validation.computation_dtype``):
float32 (or float16) arrays with Python scalars compute in float32, anything else
in float64; ``out=`` is the result; one item of ``norm``, ``angle``, ... is a
NumPy scalar, a batch an array, and an array of statically unknown shape either.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt
from typing_extensions import assert_type

import quaternio as qn
from quaternio import dual

F64 = npt.NDArray[np.float64]
F32 = npt.NDArray[np.float32]
B = npt.NDArray[np.bool_]

# Values as a user has them: shape-typed from NumPy's constructors, or NDArray.
one64 = np.zeros(4)
one32 = np.zeros(4, dtype=np.float32)
one16 = np.zeros(4, dtype=np.float16)
batch64 = np.zeros((5, 4))
batch32 = np.zeros((5, 4), dtype=np.float32)
q64: F64 = batch64
q32: F32 = batch32
v64: F64 = np.zeros((5, 3))
v32: F32 = np.zeros((5, 3), dtype=np.float32)
m32: F32 = np.zeros((5, 3, 3), dtype=np.float32)
axes32: F32 = np.eye(3, dtype=np.float32)
dq64: F64 = np.zeros((5, 8))
dq32: F32 = np.zeros((5, 8), dtype=np.float32)
xi32 = np.zeros((5, 6), dtype=np.float32)
dqs32, weights32 = np.zeros((3, 8), dtype=np.float32), np.ones(3, dtype=np.float32)
# (Declared: NumPy's stubs type np.float32(0.5) as Any for Python 3.10, the
# version mypy checks for.)
half32: np.float32 = np.float32(0.5)
half64: np.float64 = np.float64(0.5)


def user(q: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
    """The issue's script: float64 in, float64 out, under mypy --strict and pyright."""
    return qn.normalize(q)


def user32(q: npt.NDArray[np.float32]) -> npt.NDArray[np.float32]:
    return qn.normalize(q)


# ---------------------------------------------------------------- algebra
assert_type(qn.mul(q64, q64), F64)
assert_type(qn.mul(q32, q32), F32)
assert_type(qn.mul(q32, q64), F64)
assert_type(qn.mul(q32, [1, 0, 0, 0]), F64)
assert_type(qn.mul([1, 0, 0, 0], [0, 1, 0, 0]), F64)
assert_type(qn.conj(q32), F32)
assert_type(qn.conj(one16), F32)  # float16 computes in float32
assert_type(qn.normalize(q64), F64)
assert_type(qn.normalize(q32), F32)
assert_type(qn.normalize([1, 2, 3, 4]), F64)
assert_type(qn.inv(q32), F32)
assert_type(qn.canonical(q64), F64)
assert_type(qn.exp(q32), F32)
assert_type(qn.log(q64), F64)
assert_type(qn.power(q32, 0.5), F32)  # a Python float is weak
assert_type(qn.power(q32, 2), F32)
assert_type(qn.power(q32, half32), F32)
assert_type(qn.power(q32, half64), F64)  # a NumPy float64 is not
assert_type(qn.power(q64, 0.5), F64)
out32 = np.empty((5, 4), dtype=np.float32)
assert_type(qn.mul(q64, q64, out=out32), np.ndarray[tuple[int, int], np.dtype[np.float32]])
assert_type(qn.normalize(q32, out=q32), F32)

# norm: one quaternion gives a scalar, a batch an array, an NDArray either
assert_type(qn.norm(one64), np.float64)
assert_type(qn.norm([1.0, 2.0, 2.0, 4.0]), np.float64)
assert_type(qn.norm([1, 2, 2, 4]), np.float64)
assert_type(qn.norm(one32), np.float32)
assert_type(qn.norm(one16), np.float32)
assert_type(qn.norm(batch64), F64)
assert_type(qn.norm(batch32), F32)
assert_type(qn.norm([[1.0, 0.0, 0.0, 0.0]]), F64)
assert_type(qn.norm(q64), F64 | np.float64)
assert_type(qn.norm(q32), F32 | np.float32)
norm_out = np.empty(5)
assert_type(qn.norm(q64, out=norm_out), np.ndarray[tuple[int], np.dtype[np.float64]])

# ---------------------------------------------------------------- rotation
assert_type(qn.rotate(q64, v64), F64)
assert_type(qn.rotate(q32, v32), F32)
assert_type(qn.rotate(q32, [1.0, 0.0, 0.0]), F64)
assert_type(qn.rodrigues(v32, v32, 0.5, degrees=True), F32)
assert_type(qn.rodrigues([1, 0, 0], [0, 0, 1], 0.5), F64)
assert_type(qn.slerp(q32, q32, 0.25), F32)
assert_type(qn.slerp(q32, q32, half64), F64)
assert_type(qn.slerp(q64, q64, [0.0, 0.5]), F64)
assert_type(qn.from_two_vectors(v32, v32), F32)
assert_type(qn.from_two_vectors([1, 0, 0], [0, 1, 0]), F64)
assert_type(qn.look_at(v32, v32), F32)
assert_type(qn.look_at(v64, v64, v64, v64), F64)
assert_type(qn.angle(one64), np.float64)
assert_type(qn.angle(one32, degrees=True), np.float32)
assert_type(qn.angle([0.0, 0.0, 0.0, 1.0]), np.float64)
assert_type(qn.angle(batch64), F64)
assert_type(qn.angle(batch32), F32)
assert_type(qn.angle(q64), F64 | np.float64)
assert_type(qn.angle(q32), F32 | np.float32)
assert_type(qn.angle(q64, out=norm_out), np.ndarray[tuple[int], np.dtype[np.float64]])
assert_type(qn.angle_between(one64, one64), np.float64)
assert_type(qn.angle_between(one32, one32), np.float32)
assert_type(qn.angle_between(one32, [1, 0, 0, 0]), np.float64)
assert_type(qn.angle_between(one32, batch32), F32)
assert_type(qn.angle_between(batch64, one64), F64)
assert_type(qn.angle_between(batch32, one64), F64)
assert_type(qn.angle_between(q64, q64, degrees=True), F64 | np.float64)
assert_type(qn.angle_between(q32, q32), F32 | np.float32)
assert_type(qn.approx_equal(one64, one64), np.bool_)
assert_type(qn.approx_equal(one32, one64, 1e-6, degrees=True), np.bool_)
assert_type(qn.approx_equal(batch64, one64), B)
assert_type(qn.approx_equal(q64, q64), B | np.bool_)
bools: B = np.empty(5, dtype=np.bool_)
assert_type(qn.approx_equal(q64, q64, out=bools), B)

# ---------------------------------------------------------------- conversions
assert_type(qn.from_axis_angle(v32, 0.5), F32)
assert_type(qn.from_axis_angle(v32, 90, degrees=True), F32)
assert_type(qn.from_axis_angle(v32, half64), F64)
assert_type(qn.from_axis_angle(v64, 0.5), F64)
assert_type(qn.from_axis_angle([0, 0, 1], 0.5), F64)
assert_type(qn.to_axis_angle(one64), tuple[F64, np.float64])
assert_type(qn.to_axis_angle(one32, degrees=True), tuple[F32, np.float32])
assert_type(qn.to_axis_angle(batch64), tuple[F64, F64])
assert_type(qn.to_axis_angle(batch32), tuple[F32, F32])
assert_type(qn.to_axis_angle(q64), tuple[F64, F64 | np.float64])
assert_type(qn.to_axis_angle(q32), tuple[F32, F32 | np.float32])
axis_out, angle_out = np.empty((5, 3), dtype=np.float32), np.empty(5, dtype=np.float32)
assert_type(
    qn.to_axis_angle(q64, out=(axis_out, angle_out)),
    tuple[
        np.ndarray[tuple[int, int], np.dtype[np.float32]],
        np.ndarray[tuple[int], np.dtype[np.float32]],
    ],
)
assert_type(qn.from_rotvec(v32), F32)
assert_type(qn.from_rotvec([0.0, 0.0, 0.5], degrees=False), F64)
assert_type(qn.to_rotvec(q32, degrees=True), F32)
assert_type(qn.to_matrix(q32), F32)
assert_type(qn.to_matrix(q64), F64)
assert_type(qn.to_homogeneous(q32), F32)
assert_type(qn.to_homogeneous(q32, v32), F32)
assert_type(qn.to_homogeneous(q32, [1, 2, 3]), F64)
assert_type(qn.from_matrix(m32), F32)
assert_type(qn.from_matrix(m32, assume_valid=True), F32)
assert_type(qn.from_matrix(np.eye(3)), F64)
assert_type(qn.from_xyzw(q32), F32)
assert_type(qn.to_xyzw(q64), F64)
assert_type(qn.from_mrp(v32), F32)
assert_type(qn.to_mrp(q32), F32)

# ---------------------------------------------------------------- euler
assert_type(qn.from_euler("ZYX", v32), F32)
assert_type(qn.from_euler("x", 0.5), F64)  # no array: float64
assert_type(qn.from_euler("x", half32), F32)
assert_type(qn.from_euler("ZYX", [0.1, 0.2, 0.3], degrees=True), F64)
assert_type(qn.to_euler(q32, "xyz"), F32)
assert_type(qn.to_euler(q64, "xyz", degrees=True), F64)
assert_type(qn.from_davenport(axes32, "extrinsic", v32), F32)
assert_type(qn.from_davenport(np.eye(3), "extrinsic", [0.1, 0.2, 0.3]), F64)
assert_type(qn.to_davenport(q32, axes32, "intrinsic"), F32)
assert_type(qn.to_davenport(q64, np.eye(3), "intrinsic"), F64)

# ---------------------------------------------------------------- interpolation, kinematics
assert_type(qn.nlerp(q32, q32, 0.5), F32)
assert_type(qn.nlerp(q64, q64, 0.5), F64)
assert_type(qn.squad(q32, q32, q32, q32, 0.5), F32)
assert_type(qn.squad(q64, q64, q64, q64, 0.5), F64)
assert_type(qn.squad_control_points(q32), F32)
assert_type(qn.integrate(q32, v32, 0.01), F32)
assert_type(qn.integrate(q64, v64, 0.01, "world"), F64)
assert_type(qn.angular_velocity(q32, q32, 0.01), F32)
assert_type(qn.angular_velocity(q64, q64, [0.01]), F64)

# ---------------------------------------------------------------- estimation
assert_type(qn.mean(q32), F32)
assert_type(qn.mean(q64, [1.0, 2.0, 3.0, 4.0, 5.0]), F64)

# ---------------------------------------------------------------- rigid motions
assert_type(dual.from_rotation_translation(q32, v32), F32)
assert_type(dual.from_rotation_translation(q64, [1, 2, 3]), F64)
assert_type(dual.to_rotation_translation(dq32), tuple[F32, F32])
assert_type(dual.to_rotation_translation(dq64), tuple[F64, F64])
assert_type(dual.mul(dq32, dq32), F32)
assert_type(dual.mul(dq64, dq64), F64)
assert_type(dual.conj(dq32), F32)
assert_type(dual.inv(dq64), F64)
assert_type(dual.normalize(dq32), F32)
assert_type(dual.transform(dq32, v32), F32)
assert_type(dual.transform(dq32, [1.0, 0.0, 0.0]), F64)
assert_type(dual.to_homogeneous(dq32), F32)
assert_type(dual.from_homogeneous(np.eye(4)), F64)
assert_type(dual.to_exp_coords(dq64), F64)
assert_type(dual.from_exp_coords(xi32), F32)
assert_type(dual.to_screw(np.zeros(8)), tuple[F64, np.float64, np.float64, F64])
assert_type(dual.to_screw(dq32), tuple[F32, F32 | np.float32, F32 | np.float32, F32])
assert_type(dual.from_screw(v32, 0.5, 0.25, v32), F32)
assert_type(dual.from_screw(v32, half64, 0.25, v32), F64)
assert_type(dual.from_screw(v32, 0.5, half64, v32), F64)
assert_type(dual.sclerp(dq32, dq32, 0.5), F32)
assert_type(dual.sclerp(dq64, dq64, 0.5), F64)
assert_type(dual.blend(dqs32, weights32), F32)
assert_type(dual.blend(dq64, [1.0, 1.0, 1.0, 1.0, 1.0]), F64)
assert_type(dual.mean(dq32), F32)
assert_type(dual.mean(dq64), F64)
screw_out = (np.empty(3), np.empty(()), np.empty(()), np.empty(3))
assert_type(
    dual.to_screw(np.zeros(8), out=screw_out),
    tuple[
        np.ndarray[tuple[int], np.dtype[np.float64]],
        np.ndarray[tuple[()], np.dtype[np.float64]],
        np.ndarray[tuple[()], np.dtype[np.float64]],
        np.ndarray[tuple[int], np.dtype[np.float64]],
    ],
)

# ---------------------------------------------------------------- constructors
assert_type(qn.identity(), F64)
assert_type(qn.identity(3, np.float32), F32)
assert_type(qn.identity((2, 3), dtype="float32"), F32)
assert_type(qn.identity(dtype=np.float64), F64)
assert_type(qn.random(3, rng=0), F64)
assert_type(qn.random(3, 0, np.float32), F32)
assert_type(qn.random((2,), dtype=np.dtype(np.float32)), F32)
assert_type(qn.rotation_group("O"), F64)
assert_type(qn.rotation_group("D3", "x", np.float32), F32)
assert_type(qn.rotation_group("T", dtype=np.float32), F32)
out_q: np.ndarray[tuple[int, int], np.dtype[np.float32]] = np.empty((3, 4), dtype=np.float32)
assert_type(qn.identity(3, out=out_q), np.ndarray[tuple[int, int], np.dtype[np.float32]])
assert_type(qn.random(3, out=out_q), np.ndarray[tuple[int, int], np.dtype[np.float32]])
assert_type(qn.rotation_group("C3", out=out_q), np.ndarray[tuple[int, int], np.dtype[np.float32]])

# ---------------------------------------------------------------- symmetry, alignment
I64 = npt.NDArray[np.int64]
group32: F32 = np.zeros((3, 4), dtype=np.float32)
assert_type(qn.reduce(q64), F64)
assert_type(qn.reduce(q32, group32), F32)
assert_type(qn.reduce(q32, [[1, 0, 0, 0]]), F64)
assert_type(qn.reduce(q64, group32, return_indices=True), tuple[F64, I64 | None, I64 | None])
assert_type(qn.reduce(q32, group32, None, True), tuple[F32, I64 | None, I64 | None])
assert_type(qn.reduce(q64, out=out32), np.ndarray[tuple[int, int], np.dtype[np.float32]])
pairs32: F32 = np.zeros((5, 3), dtype=np.float32)
assert_type(qn.align_vectors(v64, v64), tuple[F64, F64 | np.float64])
assert_type(qn.align_vectors(pairs32, pairs32), tuple[F32, F32 | np.float32])
assert_type(
    qn.align_vectors(pairs32, pairs32, return_sensitivity=True),
    tuple[F32, F32 | np.float32, F32],
)
assert_type(qn.align_vectors([[1, 0, 0]], [[0, 1, 0]], [1.0]), tuple[F64, F64 | np.float64])
q_out, rssd_out = np.empty(4), np.empty(())  # one problem of five pairs
assert_type(
    qn.align_vectors(v64, v64, out=(q_out, rssd_out)),
    tuple[
        np.ndarray[tuple[int], np.dtype[np.float64]], np.ndarray[tuple[()], np.dtype[np.float64]]
    ],
)
