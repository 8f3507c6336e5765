# mypy: disable-error-code="overload-overlap"
# (Each float32 overload is narrower than the float64 one after it, by design: see _typing.)
"""The rotation family: rotating vectors (the quaternion sandwich, Rodrigues'
formula), interpolating rotations, rotations from vectors (the shortest arc, a
camera's look-at), the angle of and between rotations, and the constructors
``identity`` and ``random`` (kernels: ``_core/kernels/rotation.hpp``; gufunc
table: ``_core/rotation.cpp``; tests: ``tests/test_rotation.py``).
"""

from __future__ import annotations

import operator
from typing import Any, SupportsIndex, overload

import numpy as np
import numpy.typing as npt
from numpy.typing import ArrayLike, DTypeLike

from . import _gufuncs
from ._algebra import norm, normalize  # noqa: F401  (norm: the doctests use it)
from ._conversions import from_axis_angle  # noqa: F401  (the doctests use it)
from ._docstrings import fill
from ._typing import (
    Batch,
    Batch32,
    BoolOut,
    Bools,
    Float32,
    Float32Dtype,
    Float32In,
    Float32Weak,
    Float64,
    Float64Dtype,
    Floats,
    One,
    One32,
    Out,
    Scalar,
    Shape,
    UnknownFloat,
    UnknownShape,
    UnknownShape32,
)
from ._validation import FloatArray, call, check_out, degrees_flag, in_degrees

__all__ = [
    "angle",
    "angle_between",
    "approx_equal",
    "from_two_vectors",
    "identity",
    "look_at",
    "random",
    "rodrigues",
    "rotate",
    "slerp",
]


@overload
def rotate(q: ArrayLike, v: ArrayLike, *, out: Out) -> Out: ...
@overload
def rotate(q: UnknownFloat, v: ArrayLike, *, out: None = None) -> Floats: ...
@overload
def rotate(q: ArrayLike, v: UnknownFloat, *, out: None = None) -> Floats: ...
@overload
def rotate(q: Float32In, v: Float32In, *, out: None = None) -> Float32: ...
@overload
def rotate(q: ArrayLike, v: ArrayLike, *, out: None = None) -> Float64: ...
@fill(_gufuncs.rotate)
def rotate(q: ArrayLike, v: ArrayLike, *, out: FloatArray | None = None) -> FloatArray:
    """Rotate vectors: ``v' = q v q⁻¹``, with ``v`` as the pure quaternion (0, v).

    Valid for any non-zero ``q``, unit or not: the result is the rotation by
    ``q / ‖q‖`` and is evaluated as ``to_matrix(q) @ v``: the sandwich product
    expanded into the rotation matrix (the lecture's H), whose entries are
    sums of squares and products of ``q``'s components over ``‖q‖²``, then one
    dot product per component (a few ulps; the shorter form
    ``v + 2 (w t + u × t)`` rounds more often). ``q`` is scaled by a power of
    two before it is squared, so no ``q`` of any magnitude overflows. One
    quaternion and N vectors computes the matrix once.
    Batches broadcast: one quaternion and N vectors, or N of each, element-wise.
    The zero quaternion gives NaN with a ``RuntimeWarning``.

    Parameters
    ----------
    {q}
    v : array_like, shape (..., 3)
    {out}

    Returns
    -------
    ndarray, shape (..., 3)

    Examples
    --------
    >>> q = from_axis_angle([0, 0, 1], np.pi / 2)  # 90° about z
    >>> np.allclose(rotate(q, [1, 0, 0]), [0, 1, 0])
    True
    """
    return call(_gufuncs.rotate, out, ("q", q), ("v", v))


@overload
def rodrigues(
    v: ArrayLike, axis: ArrayLike, angle: ArrayLike, *, degrees: bool = False, out: Out
) -> Out: ...
@overload
def rodrigues(
    v: UnknownFloat, axis: ArrayLike, angle: ArrayLike, *, degrees: bool = False, out: None = None
) -> Floats: ...
@overload
def rodrigues(
    v: ArrayLike, axis: UnknownFloat, angle: ArrayLike, *, degrees: bool = False, out: None = None
) -> Floats: ...
@overload
def rodrigues(
    v: ArrayLike, axis: ArrayLike, angle: np.float64, *, degrees: bool = False, out: None = None
) -> Float64: ...
@overload
def rodrigues(
    v: Float32In, axis: Float32In, angle: Float32Weak, *, degrees: bool = False, out: None = None
) -> Float32: ...
@overload
def rodrigues(
    v: ArrayLike, axis: ArrayLike, angle: ArrayLike, *, degrees: bool = False, out: None = None
) -> Float64: ...
@fill(_gufuncs.rodrigues)
def rodrigues(
    v: ArrayLike,
    axis: ArrayLike,
    angle: ArrayLike,
    *,
    degrees: bool = False,
    out: FloatArray | None = None,
) -> FloatArray:
    """Rotate ``v`` about ``axis`` by ``angle`` with Rodrigues' rotation formula.

    ``v' = cos θ v + (1 − cos θ)(v·û)û + sin θ (û × v)`` with ``û = axis/‖axis‖``,
    computed from the axis and angle directly, without a quaternion, as the
    matrix ``R = cos θ I + sin θ [û]× + (1 − cos θ) û ûᵀ`` applied to ``v``
    (``1 − cos θ`` is evaluated as ``2 sin²(θ/2)``, which keeps its digits for
    small angles, and ``û ûᵀ`` as ``axis axisᵀ / ‖axis‖²``, so the axis is never
    rounded to unit length); float32 input is computed in float64 and rounded
    once. It agrees with
    ``rotate(from_axis_angle(axis, angle), v)``. A zero axis with a zero angle
    leaves ``v`` unchanged; with a non-zero angle it gives NaN and a
    ``RuntimeWarning``.

    Parameters
    ----------
    v : array_like, shape (..., 3)
    axis : array_like, shape (..., 3)
        Need not be unit length.
    angle : array_like, shape (...)
        Right-handed about ``axis``; radians unless ``degrees=True``. Its shape
        broadcasts against the batch shape of ``v`` and ``axis``: vectors
        ``(N, 3)`` take angles ``(N,)`` or a scalar. Angles ``(N, 1)`` beside
        vectors ``(N, 3)`` are refused with a ``ValueError``: write
        ``angle[..., 0]``, or ``v[None]`` and ``axis[None]`` (every batched
        vector operand) for the deliberate outer product.
    {degrees}
    {out}

    Returns
    -------
    ndarray, shape (..., 3)

    Examples
    --------
    >>> np.allclose(rodrigues([1, 0, 0], [0, 0, 1], 90, degrees=True), [0, 1, 0])
    True
    """
    degrees = degrees_flag(degrees)
    return call(
        _gufuncs.rodrigues,
        out,
        ("v", v),
        ("axis", axis),
        ("angle", angle),
        degrees_at=2 if degrees else None,
    )


@overload
def slerp(p: ArrayLike, q: ArrayLike, t: ArrayLike, *, out: Out) -> Out: ...
@overload
def slerp(p: UnknownFloat, q: ArrayLike, t: ArrayLike, *, out: None = None) -> Floats: ...
@overload
def slerp(p: ArrayLike, q: UnknownFloat, t: ArrayLike, *, out: None = None) -> Floats: ...
@overload
def slerp(p: ArrayLike, q: ArrayLike, t: np.float64, *, out: None = None) -> Float64: ...
@overload
def slerp(p: Float32In, q: Float32In, t: Float32Weak, *, out: None = None) -> Float32: ...
@overload
def slerp(p: ArrayLike, q: ArrayLike, t: ArrayLike, *, out: None = None) -> Float64: ...
@fill(_gufuncs.slerp)
def slerp(p: ArrayLike, q: ArrayLike, t: ArrayLike, *, out: FloatArray | None = None) -> FloatArray:
    """Spherical linear interpolation from rotation ``p`` (``t = 0``) to ``q`` (``t = 1``).

    ``slerp(p, q, t) = [sin((1 − t)Ω) p̂ + sin(tΩ) q̂] / sin Ω``, with ``p̂ = p / ‖p‖``,
    ``q̂ = ±q / ‖q‖`` and ``Ω`` the angle between them as 4-vectors. The sign of
    ``q̂`` is the one nearer ``p̂``: ``q`` and ``−q`` are the same rotation, and this
    takes the shorter of the two arcs between them (as Eigen and GLM do), turning
    at a constant rate through half the rotation angle between ``p`` and ``q``.
    The result is a unit quaternion; ``t = 1`` gives ``q̂``, which may be ``−q/‖q‖``.
    ``Ω`` is computed as ``2 atan2(‖p̂ − q̂‖, ‖p̂ + q̂‖)``, accurate for rotations
    that are nearly equal. ``t`` outside [0, 1] extrapolates.

    Parameters
    ----------
    p, q : array_like, shape (..., 4)
        Non-zero quaternions.
    t : array_like, shape (...)
        Where to interpolate; leading axes of all three broadcast.
    {out}

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    >>> half = slerp([1, 0, 0, 0], from_axis_angle([0, 0, 1], 90, degrees=True), 0.5)
    >>> bool(np.allclose(half, from_axis_angle([0, 0, 1], 45, degrees=True)))
    True
    """
    return call(
        _gufuncs.slerp,
        out,
        ("p", p),
        ("q", q),
        ("t", t),
    )


# ---------------------------------------------------------------- rotations from vectors


@overload
def from_two_vectors(a: ArrayLike, b: ArrayLike, *, out: Out) -> Out: ...
@overload
def from_two_vectors(a: UnknownFloat, b: ArrayLike, *, out: None = None) -> Floats: ...
@overload
def from_two_vectors(a: ArrayLike, b: UnknownFloat, *, out: None = None) -> Floats: ...
@overload
def from_two_vectors(a: Float32In, b: Float32In, *, out: None = None) -> Float32: ...
@overload
def from_two_vectors(a: ArrayLike, b: ArrayLike, *, out: None = None) -> Float64: ...
@fill(_gufuncs.from_two_vectors)
def from_two_vectors(a: ArrayLike, b: ArrayLike, *, out: FloatArray | None = None) -> FloatArray:
    """The shortest-arc rotation taking the direction of ``a`` to that of ``b``.

    The unit quaternion ``(cos θ/2, sin θ/2 n̂)`` with θ ∈ [0, π] the angle between
    ``a`` and ``b`` and ``n̂ = (a × b) / ‖a × b‖``, so that
    ``rotate(q, a / ‖a‖) == b / ‖b‖``; of all rotations doing that, the one by the
    smallest angle (SciPy's ``Rotation.align_vectors(b, a)`` with one pair). The
    vectors need not be unit length: they are normalized inside, without
    overflow for huge or tiny components.

    ``(cos θ/2, sin θ/2)`` is the direction of ``(‖a‖‖b‖ + a·b, ‖a × b‖)`` when
    ``a·b ≥ 0`` and of ``(‖a × b‖, ‖a‖‖b‖ − a·b)`` otherwise, and ``a × b`` is
    evaluated with fused multiply-adds so that each component keeps its own
    relative accuracy: nothing cancels, and ``b`` within 1e-12 of ``−a`` still
    gives the angle and axis to a few units of rounding (the textbook
    ``normalize(1 + a·b, a × b)`` keeps no digit there).

    Parallel vectors give the identity. Antiparallel vectors give the half-turn
    ``(0, p̂)`` about ``p̂ = ±(a × e_k) / ‖a × e_k‖``, where ``e_k`` is the
    coordinate axis along which ``|a|`` is smallest (the first of equal ones) and
    the sign makes the first non-zero component of ``p̂`` positive: ``x`` to
    ``−x`` turns about ``z``, ``y`` to ``−y`` about ``z``, ``z`` to ``−z`` about
    ``y``. A zero or infinite vector has no direction: NaN with a
    ``RuntimeWarning``; NaN components give NaN.

    Parameters
    ----------
    a, b : array_like, shape (..., 3)
        Non-zero vectors; leading axes broadcast.
    {out}

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    >>> q = from_two_vectors([2, 0, 0], [0, 3, 0])  # 90° about z
    >>> q.round(12)
    array([0.70710678, 0.        , 0.        , 0.70710678])
    >>> bool(np.allclose(rotate(q, [1, 0, 0]), [0, 1, 0]))
    True
    >>> from_two_vectors([1, 0, 0], [-1, 0, 0])  # antiparallel: a half-turn about z
    array([0., 0., 0., 1.])
    """
    return call(_gufuncs.from_two_vectors, out, ("a", a), ("b", b))


# The default body axes of look_at: OpenGL's camera, looking down -z with y up.
# Read-only, and float32 so that they never raise the computation's dtype.
_OPENGL_FORWARD = np.array([0.0, 0.0, -1.0], dtype=np.float32)
_OPENGL_UP = np.array([0.0, 1.0, 0.0], dtype=np.float32)
_OPENGL_FORWARD.flags.writeable = False
_OPENGL_UP.flags.writeable = False


@overload
def look_at(
    forward: ArrayLike,
    up: ArrayLike,
    forward_axis: ArrayLike | None = None,
    up_axis: ArrayLike | None = None,
    *,
    out: Out,
) -> Out: ...
@overload
def look_at(
    forward: UnknownFloat,
    up: ArrayLike,
    forward_axis: ArrayLike | None = None,
    up_axis: ArrayLike | None = None,
    *,
    out: None = None,
) -> Floats: ...
@overload
def look_at(
    forward: ArrayLike,
    up: UnknownFloat,
    forward_axis: ArrayLike | None = None,
    up_axis: ArrayLike | None = None,
    *,
    out: None = None,
) -> Floats: ...
@overload
def look_at(
    forward: Float32In,
    up: Float32In,
    forward_axis: Float32In | None = None,
    up_axis: Float32In | None = None,
    *,
    out: None = None,
) -> Float32: ...
@overload
def look_at(
    forward: ArrayLike,
    up: ArrayLike,
    forward_axis: ArrayLike | None = None,
    up_axis: ArrayLike | None = None,
    *,
    out: None = None,
) -> Float64: ...
@fill(_gufuncs.look_at)
def look_at(
    forward: ArrayLike,
    up: ArrayLike,
    forward_axis: ArrayLike | None = None,
    up_axis: ArrayLike | None = None,
    *,
    out: FloatArray | None = None,
) -> FloatArray:
    """The rotation of a camera (or any body) looking along ``forward`` with ``up`` up.

    The rotation ``R`` that takes the body's ``forward_axis`` to the direction of
    ``forward`` and its ``up_axis`` into the half-plane spanned by ``forward``
    and ``up`` on ``up``'s side, i.e. onto the part of ``up`` perpendicular to
    ``forward``, normalized. As a camera's orientation it is camera-to-world:
    ``R`` is the transpose of the rotation block of the view matrix that
    ``gluLookAt(eye, eye + forward, up)`` builds.

    The defaults are OpenGL's camera, looking down ``−z`` with ``y`` up:
    ``forward_axis = (0, 0, −1)``, ``up_axis = (0, 1, 0)``. Conventions that
    look along ``+z`` (Unity, ROS optical frames with ``up_axis = (0, −1, 0)``)
    pass ``forward_axis = (0, 0, 1)``.

    Both frames are built as ``gluLookAt`` does: ``f = forward / ‖forward‖``,
    ``s = (f × up) / ‖f × up‖`` and ``u = s × f``, and ``R`` maps the body's
    frame (``forward_axis``, ``up_axis``, side) onto ``(f, u, s)``; the
    quaternion (``w ≥ 0``) is read off ``R`` as :func:`from_matrix` does. Both
    frames are right-handed, so ``R`` is a proper rotation. ``forward_axis``
    and ``up_axis`` should be perpendicular; if they are not, ``up_axis``
    counts by its part perpendicular to ``forward_axis`` (the same rule as for
    ``up``), and then ``rotate(R, up_axis)`` is not perpendicular to ``forward``.
    Vectors need not be unit length.

    An ``up`` parallel to ``forward`` (or an ``up_axis`` parallel to
    ``forward_axis``) leaves the roll undefined, and a zero or infinite vector
    has no direction: NaN with a ``RuntimeWarning``. NaN components give NaN.

    Parameters
    ----------
    forward : array_like, shape (..., 3)
        The direction to look along, e.g. ``target − eye``.
    up : array_like, shape (..., 3)
        Not parallel to ``forward``; only its part perpendicular to it counts.
    forward_axis : array_like, shape (..., 3), optional
        The body's own forward direction; ``(0, 0, −1)`` by default.
    up_axis : array_like, shape (..., 3), optional
        The body's own up direction; ``(0, 1, 0)`` by default.
    {out}

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    >>> q = look_at([1, 0, 0], [0, 0, 1])  # look along +x with z up
    >>> bool(np.allclose(rotate(q, [0, 0, -1]), [1, 0, 0]))
    True
    >>> bool(np.allclose(rotate(q, [0, 1, 0]), [0, 0, 1]))
    True
    >>> q = look_at([1, 0, 0], [0, 0, 1], forward_axis=[0, 0, 1])  # +z forward
    >>> bool(np.allclose(rotate(q, [0, 0, 1]), [1, 0, 0]))
    True
    """
    return call(
        _gufuncs.look_at,
        out,
        ("forward", forward),
        ("up", up),
        ("forward_axis", _OPENGL_FORWARD if forward_axis is None else forward_axis),
        ("up_axis", _OPENGL_UP if up_axis is None else up_axis),
    )


# ---------------------------------------------------------------- angles


@overload
def angle(q: ArrayLike, *, degrees: bool = False, out: Out) -> Out: ...
@overload
def angle(
    q: UnknownFloat, *, degrees: bool = False, out: None = None
) -> Floats | np.floating[Any]: ...
@overload
def angle(
    q: UnknownShape32, *, degrees: bool = False, out: None = None
) -> Float32 | np.float32: ...
@overload
def angle(q: One32, *, degrees: bool = False, out: None = None) -> np.float32: ...
@overload
def angle(q: Batch32, *, degrees: bool = False, out: None = None) -> Float32: ...
@overload
def angle(q: Float32In, *, degrees: bool = False, out: None = None) -> Float32 | np.float32: ...
@overload
def angle(q: UnknownShape, *, degrees: bool = False, out: None = None) -> Float64 | np.float64: ...
@overload
def angle(q: One, *, degrees: bool = False, out: None = None) -> np.float64: ...
@overload
def angle(q: Batch, *, degrees: bool = False, out: None = None) -> Float64: ...
@overload
def angle(q: ArrayLike, *, degrees: bool = False, out: None = None) -> Float64 | np.float64: ...
@fill(_gufuncs.angle)
def angle(
    q: ArrayLike, *, degrees: bool = False, out: FloatArray | None = None
) -> FloatArray | np.floating[Any]:
    """The rotation angle of ``q / ‖q‖``, in [0, π]: SciPy's ``Rotation.magnitude()``.

    ``θ = 2 atan2(‖u‖, |w|)`` for ``q = (w, u)``, the angle of
    :func:`to_axis_angle`: the same for ``q`` and ``−q``, accurate near 0 and π
    (where ``2 acos(w)`` is not), and independent of ``‖q‖``. The zero quaternion
    and infinite components are not a rotation: NaN with a ``RuntimeWarning``.

    Parameters
    ----------
    {q}
    degrees : bool, optional
        Return the angle in degrees.
    {out}

    Returns
    -------
    ndarray, shape (...)

    Examples
    --------
    >>> float(angle([0, 0, 0, 1]))  # 180° about z
    3.141592653589793
    >>> float(angle(from_axis_angle([1, 1, 0], -90, degrees=True), degrees=True).round(12))
    90.0
    """
    degrees = degrees_flag(degrees)
    result = call(_gufuncs.angle, out, ("q", q))
    return in_degrees(result) if degrees else result


@overload
def angle_between(p: ArrayLike, q: ArrayLike, *, degrees: bool = False, out: Out) -> Out: ...
@overload
def angle_between(
    p: UnknownFloat, q: ArrayLike, *, degrees: bool = False, out: None = None
) -> Floats | np.floating[Any]: ...
@overload
def angle_between(
    p: ArrayLike, q: UnknownFloat, *, degrees: bool = False, out: None = None
) -> Floats | np.floating[Any]: ...
@overload
def angle_between(
    p: UnknownShape32, q: Float32In, *, degrees: bool = False, out: None = None
) -> Float32 | np.float32: ...
@overload
def angle_between(
    p: Float32In, q: UnknownShape32, *, degrees: bool = False, out: None = None
) -> Float32 | np.float32: ...
@overload
def angle_between(p: One32, q: One32, *, degrees: bool = False, out: None = None) -> np.float32: ...
@overload
def angle_between(
    p: Batch32, q: Float32In, *, degrees: bool = False, out: None = None
) -> Float32: ...
@overload
def angle_between(
    p: Float32In, q: Batch32, *, degrees: bool = False, out: None = None
) -> Float32: ...
@overload
def angle_between(
    p: Float32In, q: Float32In, *, degrees: bool = False, out: None = None
) -> Float32 | np.float32: ...
@overload
def angle_between(
    p: UnknownShape, q: ArrayLike, *, degrees: bool = False, out: None = None
) -> Float64 | np.float64: ...
@overload
def angle_between(
    p: ArrayLike, q: UnknownShape, *, degrees: bool = False, out: None = None
) -> Float64 | np.float64: ...
@overload
def angle_between(p: One, q: One, *, degrees: bool = False, out: None = None) -> np.float64: ...
@overload
def angle_between(
    p: Batch, q: ArrayLike, *, degrees: bool = False, out: None = None
) -> Float64: ...
@overload
def angle_between(
    p: ArrayLike, q: Batch, *, degrees: bool = False, out: None = None
) -> Float64: ...
@overload
def angle_between(
    p: ArrayLike, q: ArrayLike, *, degrees: bool = False, out: None = None
) -> Float64 | np.float64: ...
@fill(_gufuncs.angle_between)
def angle_between(
    p: ArrayLike, q: ArrayLike, *, degrees: bool = False, out: FloatArray | None = None
) -> FloatArray | np.floating[Any]:
    """The angle, in [0, π], of the rotation from ``p`` to ``q``: their geodesic distance.

    ``angle(conj(p) q)`` for the rotations ``p / ‖p‖`` and ``q / ‖q‖``: the
    smallest angle of a rotation taking one onto the other, the same for ``±p``
    and ``±q`` and symmetric in ``p`` and ``q``. It equals SciPy's
    ``(P.inv() * Q).magnitude()``. With ``d = conj(p) q`` it is
    ``2 atan2(‖d_v‖, |d_w|)``, where the vector part ``d_v`` is summed from
    differences of products taken with fused multiply-adds: for nearly equal
    rotations those nearly cancel, and a small angle still keeps its relative
    accuracy. A zero quaternion or an infinite component is not a rotation:
    NaN with a ``RuntimeWarning``.

    Parameters
    ----------
    p, q : array_like, shape (..., 4)
        Non-zero quaternions, need not be unit; leading axes broadcast.
    degrees : bool, optional
        Return the angle in degrees.
    {out}

    Returns
    -------
    ndarray, shape (...)

    Examples
    --------
    >>> p = from_axis_angle([0, 0, 1], 10, degrees=True)
    >>> q = from_axis_angle([0, 0, 1], 350, degrees=True)  # −10°
    >>> float(angle_between(p, q, degrees=True).round(9))
    20.0
    """
    degrees = degrees_flag(degrees)
    result = call(_gufuncs.angle_between, out, ("p", p), ("q", q))
    return in_degrees(result) if degrees else result


# SciPy's default tolerance for Rotation.approx_equal, in radians.
_DEFAULT_ATOL = 1e-8


@overload
def approx_equal(
    p: ArrayLike,
    q: ArrayLike,
    atol: ArrayLike | None = None,
    *,
    degrees: bool = False,
    out: BoolOut,
) -> BoolOut: ...
@overload
def approx_equal(
    p: UnknownShape,
    q: ArrayLike,
    atol: ArrayLike | None = None,
    *,
    degrees: bool = False,
    out: None = None,
) -> Bools | np.bool_: ...
@overload
def approx_equal(
    p: ArrayLike,
    q: UnknownShape,
    atol: ArrayLike | None = None,
    *,
    degrees: bool = False,
    out: None = None,
) -> Bools | np.bool_: ...
@overload
def approx_equal(
    p: One, q: One, atol: Scalar | None = None, *, degrees: bool = False, out: None = None
) -> np.bool_: ...
@overload
def approx_equal(
    p: Batch,
    q: ArrayLike,
    atol: ArrayLike | None = None,
    *,
    degrees: bool = False,
    out: None = None,
) -> Bools: ...
@overload
def approx_equal(
    p: ArrayLike,
    q: Batch,
    atol: ArrayLike | None = None,
    *,
    degrees: bool = False,
    out: None = None,
) -> Bools: ...
@overload
def approx_equal(
    p: ArrayLike,
    q: ArrayLike,
    atol: ArrayLike | None = None,
    *,
    degrees: bool = False,
    out: None = None,
) -> Bools | np.bool_: ...
def approx_equal(
    p: ArrayLike,
    q: ArrayLike,
    atol: ArrayLike | None = None,
    *,
    degrees: bool = False,
    out: npt.NDArray[np.bool_] | None = None,
) -> npt.NDArray[np.bool_] | np.bool_:
    """Whether ``p`` and ``q`` are the same rotation to within ``atol``.

    ``angle_between(p, q) < atol``, element-wise, as SciPy's
    ``Rotation.approx_equal`` (a strict comparison: with ``atol = 0`` nothing is
    equal): ``q`` and ``−q`` and any positive multiple of ``q`` are the same
    rotation. ``atol`` defaults to 1e-8 radians, SciPy's default; with
    ``degrees=True`` a given ``atol`` is in degrees, and without one the default
    is still 1e-8 radians (as in SciPy, which also warns there; quaternio does
    not). NaN in ``p``,
    ``q`` or ``atol`` gives ``False``, as a comparison with NaN does; a zero
    quaternion, not a rotation, gives ``False`` with a ``RuntimeWarning``.
    One gufunc, so batches broadcast (``atol`` too) and Dask arrays stay lazy.

    Parameters
    ----------
    p, q : array_like, shape (..., 4)
        Quaternions; leading axes broadcast.
    atol : array_like, shape (...), optional
        The angular tolerance; 1e-8 radians by default.
    degrees : bool, optional
        ``atol`` is in degrees instead of radians (default ``False``).
    out : ndarray of bool, shape (...), optional
        Where to write the result: a writeable bool array of the inputs'
        broadcast batch shape. Returned.

    Returns
    -------
    ndarray of bool, shape (...)
        A NumPy bool scalar for single quaternions.

    Examples
    --------
    >>> q = from_axis_angle([0, 0, 1], 30, degrees=True)
    >>> bool(approx_equal(q, -q))
    True
    >>> approx_equal(q, [q, [1, 0, 0, 0]], 31, degrees=True)
    array([ True,  True])
    >>> approx_equal(q, [q, [1, 0, 0, 0]])
    array([ True, False])
    """
    degrees = degrees_flag(degrees)
    if atol is None:  # the default is in radians, degrees=True or not (as SciPy's)
        atol, degrees = _DEFAULT_ATOL, False
    result: npt.NDArray[np.bool_] = call(  # type: ignore[assignment]
        _gufuncs.approx_equal,
        out,
        ("p", p),
        ("q", q),
        ("atol", atol),
        degrees_at=2 if degrees else None,
    )
    return result


# ---------------------------------------------------------------- constructors


def _batch_shape(shape: object) -> tuple[int, ...]:
    """``shape`` (an int or a tuple or list of ints, none negative) as a tuple."""
    items = shape if isinstance(shape, tuple | list) else (shape,)
    if any(isinstance(n, bool | np.bool_) for n in items):
        raise TypeError(f"shape must be an int or a tuple of ints; got {shape!r}")
    try:
        batch = tuple(operator.index(n) for n in items)
    except TypeError:
        raise TypeError(f"shape must be an int or a tuple of ints; got {shape!r}") from None
    if any(n < 0 for n in batch):
        raise ValueError(f"shape must not be negative; got {shape!r}")
    return batch


_FLOAT_DTYPES = (np.dtype(np.float32), np.dtype(np.float64))


def _float_dtype(dtype: object) -> np.dtype[Any]:
    """``dtype`` as float32 or float64; ValueError naming it for anything else."""
    try:
        chosen = np.dtype(dtype)  # type: ignore[call-overload]
    except TypeError:
        pass
    else:
        for allowed in _FLOAT_DTYPES:
            if chosen == allowed:
                return allowed
    raise ValueError(f"dtype must be float32 or float64; got {dtype!r}")


@overload
def identity(shape: Shape = (), dtype: DTypeLike = np.float64, *, out: Out) -> Out: ...
@overload
def identity(
    shape: Shape = (), dtype: Float64Dtype = np.float64, *, out: None = None
) -> Float64: ...
@overload
def identity(shape: Shape, dtype: Float32Dtype, *, out: None = None) -> Float32: ...
@overload
def identity(shape: Shape = (), *, dtype: Float32Dtype, out: None = None) -> Float32: ...
@overload
def identity(
    shape: Shape = (), dtype: DTypeLike = np.float64, *, out: None = None
) -> Float32 | Float64: ...
def identity(
    shape: SupportsIndex | tuple[SupportsIndex, ...] = (),
    dtype: DTypeLike = np.float64,
    *,
    out: FloatArray | None = None,
) -> FloatArray:
    """The identity rotation ``(1, 0, 0, 0)``, or an array of them of batch shape ``shape``.

    A fresh, writeable array of shape ``shape + (4,)``: ``identity()`` is one
    quaternion of shape ``(4,)``, ``identity(3)`` three of them.

    Parameters
    ----------
    shape : int or tuple of int, optional
        The batch shape; ``()`` (the default) for a single quaternion.
    dtype : {float64, float32}, optional
        The result's dtype (``ValueError`` for any other).
    out : ndarray, shape (..., 4), optional
        Where to write the result instead: a writeable float32 or float64 array
        of shape ``shape + (4,)``, whose dtype is the result's. Returned.

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    >>> identity()
    array([1., 0., 0., 0.])
    >>> identity((2,), dtype=np.float32)
    array([[1., 0., 0., 0.],
           [1., 0., 0., 0.]], dtype=float32)
    """
    chosen, batch = _float_dtype(dtype), _batch_shape(shape)
    if out is None:
        result: FloatArray = np.zeros((*batch, 4), dtype=chosen)
    else:
        result = check_out(out, (*batch, 4))
        result[...] = 0
    result[..., 0] = 1
    return result


def _generator(rng: object) -> np.random.Generator:
    if isinstance(rng, np.random.Generator):
        return rng
    if rng is None or (isinstance(rng, int | np.integer) and not isinstance(rng, bool)):
        try:
            return np.random.default_rng(rng)
        except ValueError:
            raise ValueError(f"rng must be a non-negative int seed; got {rng!r}") from None
    raise TypeError(
        f"rng must be None, an int seed or a numpy.random.Generator; got {type(rng).__name__}"
    )


@overload
def random(
    shape: Shape = (),
    rng: int | np.random.Generator | None = None,
    dtype: DTypeLike = np.float64,
    *,
    out: Out,
) -> Out: ...
@overload
def random(
    shape: Shape = (),
    rng: int | np.random.Generator | None = None,
    dtype: Float64Dtype = np.float64,
    *,
    out: None = None,
) -> Float64: ...
@overload
def random(
    shape: Shape, rng: int | np.random.Generator | None, dtype: Float32Dtype, *, out: None = None
) -> Float32: ...
@overload
def random(
    shape: Shape = (),
    rng: int | np.random.Generator | None = None,
    *,
    dtype: Float32Dtype,
    out: None = None,
) -> Float32: ...
@overload
def random(
    shape: Shape = (),
    rng: int | np.random.Generator | None = None,
    dtype: DTypeLike = np.float64,
    *,
    out: None = None,
) -> Float32 | Float64: ...
def random(
    shape: SupportsIndex | tuple[SupportsIndex, ...] = (),
    rng: int | np.random.Generator | None = None,
    dtype: DTypeLike = np.float64,
    *,
    out: FloatArray | None = None,
) -> FloatArray:
    """Random rotations, uniform on SO(3) (its Haar measure), as unit quaternions.

    Four independent standard normal numbers make a direction uniform on the
    unit 3-sphere of quaternions, whose rotations are then uniform on SO(3)
    (Marsaglia 1972; Shoemake 1992 reaches the same distribution another way):
    the rotation angle θ has the density ``(1 − cos θ)/π`` on [0, π] and the
    axis is uniform on the sphere. The draws are normalized with
    :func:`normalize` and returned as drawn, not made canonical (as SciPy's
    ``Rotation.random``): ``w`` has either sign; apply :func:`canonical` for
    ``w ≥ 0``. The same seed (or a Generator in the same state) and dtype give
    the same rotations. float32 draws are made in float32.

    Parameters
    ----------
    shape : int or tuple of int, optional
        The batch shape; ``()`` (the default) for one quaternion of shape ``(4,)``.
    rng : int, numpy.random.Generator or None, optional
        An int seeds ``numpy.random.default_rng``; a Generator is used (and
        advanced) as it is; None draws fresh entropy from the operating system.
    dtype : {float64, float32}, optional
        The result's dtype (``ValueError`` for any other).
    out : ndarray, shape (..., 4), optional
        Where to draw the result instead: a writeable float32 or float64 array
        of shape ``shape + (4,)``, whose dtype is the result's (the draws are
        those of ``random(shape, rng, out.dtype)``). Returned.

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    >>> q = random((1000,), rng=7)
    >>> q.shape
    (1000, 4)
    >>> bool(np.allclose(norm(q), 1))
    True
    >>> bool(np.array_equal(random(rng=7), random(rng=7)))
    True
    """
    generator, chosen, batch = _generator(rng), _float_dtype(dtype), _batch_shape(shape)
    if out is None:
        draws: npt.NDArray[Any] = generator.standard_normal((*batch, 4), dtype=chosen)
        return normalize(draws, out=draws)
    result = check_out(out, (*batch, 4))
    if result.flags.c_contiguous:
        generator.standard_normal(dtype=result.dtype, out=result)
    else:  # the generator draws only into contiguous memory
        result[...] = generator.standard_normal(result.shape, dtype=result.dtype)
    return normalize(result, out=result)
