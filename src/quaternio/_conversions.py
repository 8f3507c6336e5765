# mypy: disable-error-code="overload-overlap"
# (Each float32 overload is narrower than the float64 one after it, by design: see _typing.)
"""The conversions family: axis-angle, rotation vectors, 3x3 and 4x4 matrices,
modified Rodrigues parameters, scalar-last storage (kernels: ``_core/kernels/conversions.hpp``; gufunc table:
``_core/conversions.cpp``; tests: ``tests/test_conversions.py``).
"""

from __future__ import annotations

from typing import Any, overload

import numpy as np
from numpy.typing import ArrayLike

from . import _gufuncs
from ._docstrings import fill
from ._typing import (
    Batch,
    Batch32,
    Float32,
    Float32In,
    Float32Weak,
    Float64,
    Floats,
    One,
    One32,
    Out,
    Out1,
    UnknownFloat,
    UnknownShape,
    UnknownShape32,
)
from ._validation import MATRIX3, MATRIX4, FloatArray, as_array, call, degrees_flag, in_degrees

__all__ = [
    "from_axis_angle",
    "from_matrix",
    "from_mrp",
    "from_rotvec",
    "from_xyzw",
    "to_axis_angle",
    "to_homogeneous",
    "to_matrix",
    "to_mrp",
    "to_rotvec",
    "to_xyzw",
]

# The translation of to_homogeneous(q) without one: read-only, broadcast (stride 0),
# float32 so that it never raises the computation's dtype (float32 q stays float32).
_NO_TRANSLATION = np.zeros(3, dtype=np.float32)
_NO_TRANSLATION.flags.writeable = False


@overload
def from_axis_angle(
    axis: ArrayLike, angle: ArrayLike, *, degrees: bool = False, out: Out
) -> Out: ...
@overload
def from_axis_angle(
    axis: UnknownFloat, angle: ArrayLike, *, degrees: bool = False, out: None = None
) -> Floats: ...
@overload
def from_axis_angle(
    axis: ArrayLike, angle: np.float64, *, degrees: bool = False, out: None = None
) -> Float64: ...
@overload
def from_axis_angle(
    axis: Float32In, angle: Float32Weak, *, degrees: bool = False, out: None = None
) -> Float32: ...
@overload
def from_axis_angle(
    axis: ArrayLike, angle: ArrayLike, *, degrees: bool = False, out: None = None
) -> Float64: ...
@fill(_gufuncs.from_axis_angle)
def from_axis_angle(
    axis: ArrayLike,
    angle: ArrayLike,
    *,
    degrees: bool = False,
    out: FloatArray | None = None,
) -> FloatArray:
    """The unit quaternion ``(cos θ/2, sin θ/2 û)`` of a rotation by θ about ``axis``.

    The axis is normalized for you (without overflow for huge components). A zero
    axis gives the identity for a zero angle and NaN, with a ``RuntimeWarning``,
    for any other angle.

    Parameters
    ----------
    axis : array_like, shape (..., 3)
    angle : array_like, shape (...)
        Right-handed about ``axis``; radians unless ``degrees=True``. Its shape
        broadcasts against the batch shape of ``axis``: axes ``(N, 3)`` take
        angles ``(N,)`` (one each) or a scalar (one for all). Angles ``(N, 1)``
        beside axes ``(N, 3)`` are refused with a ``ValueError``: write
        ``angle[..., 0]``, or ``axis[None]`` for the deliberate outer product.
    {degrees}
    {out}

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    >>> from_axis_angle([0, 0, 2], 180, degrees=True).round(12)
    array([0., 0., 0., 1.])
    """
    degrees = degrees_flag(degrees)
    return call(
        _gufuncs.from_axis_angle,
        out,
        ("axis", axis),
        ("angle", angle),
        degrees_at=1 if degrees else None,
    )


@overload
def to_axis_angle(
    q: ArrayLike, *, degrees: bool = False, out: tuple[Out, Out1]
) -> tuple[Out, Out1]: ...
@overload
def to_axis_angle(
    q: UnknownFloat, *, degrees: bool = False, out: None = None
) -> tuple[Floats, Floats | np.floating[Any]]: ...
@overload
def to_axis_angle(
    q: UnknownShape32, *, degrees: bool = False, out: None = None
) -> tuple[Float32, Float32 | np.float32]: ...
@overload
def to_axis_angle(
    q: One32, *, degrees: bool = False, out: None = None
) -> tuple[Float32, np.float32]: ...
@overload
def to_axis_angle(
    q: Batch32, *, degrees: bool = False, out: None = None
) -> tuple[Float32, Float32]: ...
@overload
def to_axis_angle(
    q: Float32In, *, degrees: bool = False, out: None = None
) -> tuple[Float32, Float32 | np.float32]: ...
@overload
def to_axis_angle(
    q: UnknownShape, *, degrees: bool = False, out: None = None
) -> tuple[Float64, Float64 | np.float64]: ...
@overload
def to_axis_angle(
    q: One, *, degrees: bool = False, out: None = None
) -> tuple[Float64, np.float64]: ...
@overload
def to_axis_angle(
    q: Batch, *, degrees: bool = False, out: None = None
) -> tuple[Float64, Float64]: ...
@overload
def to_axis_angle(
    q: ArrayLike, *, degrees: bool = False, out: None = None
) -> tuple[Float64, Float64 | np.float64]: ...
@fill(_gufuncs.to_axis_angle)
def to_axis_angle(
    q: ArrayLike,
    *,
    degrees: bool = False,
    out: tuple[FloatArray, FloatArray] | None = None,
) -> tuple[FloatArray, FloatArray | np.floating[Any]]:
    """The axis and angle of the rotation ``q / ‖q‖``, with the angle in [0, π].

    ``q`` and ``−q`` are the same rotation; the sign of ``w`` is folded into the
    axis so the angle never exceeds π. The angle is ``2 atan2(‖u‖, |w|)``, accurate
    near 0 and π where ``2 acos(w)`` is not. The identity has no axis: it returns
    the axis (1, 0, 0) and angle 0. The zero quaternion is not a rotation: NaN,
    with a ``RuntimeWarning``.

    Parameters
    ----------
    {q}
    degrees : bool, optional
        Return the angle in degrees.
    {out}

    Returns
    -------
    axis : ndarray, shape (..., 3)
        Unit vectors.
    angle : ndarray, shape (...)

    Examples
    --------
    >>> axis, angle = to_axis_angle([0, 0, 0, 1], degrees=True)
    >>> axis, float(angle)
    (array([0., 0., 1.]), 180.0)
    """
    degrees = degrees_flag(degrees)
    axis, angle = call(_gufuncs.to_axis_angle, out, ("q", q))
    return axis, in_degrees(angle) if degrees else angle


@overload
def from_rotvec(rotvec: ArrayLike, *, degrees: bool = False, out: Out) -> Out: ...
@overload
def from_rotvec(rotvec: UnknownFloat, *, degrees: bool = False, out: None = None) -> Floats: ...
@overload
def from_rotvec(rotvec: Float32In, *, degrees: bool = False, out: None = None) -> Float32: ...
@overload
def from_rotvec(rotvec: ArrayLike, *, degrees: bool = False, out: None = None) -> Float64: ...
@fill(_gufuncs.from_rotvec)
def from_rotvec(
    rotvec: ArrayLike, *, degrees: bool = False, out: FloatArray | None = None
) -> FloatArray:
    """The unit quaternion of a rotation vector ``r = θ û`` (angle times unit axis).

    ``q = (cos θ/2, sin(θ/2) r / θ)`` with ``θ = ‖r‖``; the zero vector is the
    identity. This is SciPy's ``Rotation.from_rotvec`` (in scalar-first order) and
    the exponential map ``exp(r / 2)`` of robotics. ``sin(θ/2) / θ`` is accurate
    for every angle, including tiny ones, and ``‖r‖`` is taken without overflow.

    Parameters
    ----------
    rotvec : array_like, shape (..., 3)
        Radians unless ``degrees=True``.
    {degrees}
    {out}

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    >>> from_rotvec([0, 0, np.pi]).round(12)
    array([0., 0., 0., 1.])
    """
    degrees = degrees_flag(degrees)
    return call(
        _gufuncs.from_rotvec,
        out,
        ("rotvec", rotvec),
        degrees_at=0 if degrees else None,
    )


@overload
def to_rotvec(q: ArrayLike, *, degrees: bool = False, out: Out) -> Out: ...
@overload
def to_rotvec(q: UnknownFloat, *, degrees: bool = False, out: None = None) -> Floats: ...
@overload
def to_rotvec(q: Float32In, *, degrees: bool = False, out: None = None) -> Float32: ...
@overload
def to_rotvec(q: ArrayLike, *, degrees: bool = False, out: None = None) -> Float64: ...
@fill(_gufuncs.to_rotvec)
def to_rotvec(q: ArrayLike, *, degrees: bool = False, out: FloatArray | None = None) -> FloatArray:
    """The rotation vector ``θ û`` of ``q / ‖q‖``, with θ in [0, π].

    The axis and angle of :func:`to_axis_angle` multiplied together, so ``q`` and
    ``−q`` give the same vector and the identity gives the zero vector. The zero
    quaternion is not a rotation: NaN, with a ``RuntimeWarning``.

    Parameters
    ----------
    {q}
    degrees : bool, optional
        Return the vector in degrees.
    {out}

    Returns
    -------
    ndarray, shape (..., 3)

    Examples
    --------
    >>> to_rotvec([0, 0, 0, 1], degrees=True)
    array([  0.,   0., 180.])
    """
    degrees = degrees_flag(degrees)
    result = call(_gufuncs.to_rotvec, out, ("q", q))
    return in_degrees(result) if degrees else result


@overload
def to_matrix(q: ArrayLike, *, out: Out) -> Out: ...
@overload
def to_matrix(q: UnknownFloat, *, out: None = None) -> Floats: ...
@overload
def to_matrix(q: Float32In, *, out: None = None) -> Float32: ...
@overload
def to_matrix(q: ArrayLike, *, out: None = None) -> Float64: ...
@fill(_gufuncs.to_matrix)
def to_matrix(q: ArrayLike, *, out: FloatArray | None = None) -> FloatArray:
    """The 3x3 rotation matrix of ``q / ‖q‖``, so that ``to_matrix(q) @ v == rotate(q, v)``.

    For a unit quaternion ``(q0, q1, q2, q3)``::

        [q0²+q1²−q2²−q3²   2(q1q2 − q0q3)    2(q1q3 + q0q2) ]
        [2(q1q2 + q0q3)    q0²−q1²+q2²−q3²   2(q2q3 − q0q1) ]
        [2(q1q3 − q0q2)    2(q2q3 + q0q1)    q0²−q1²−q2²+q3²]

    A non-unit ``q`` is divided by ``‖q‖²`` inside the formula, so the matrix is
    orthonormal for any non-zero ``q``. Rotating many vectors by one quaternion
    is cheapest through this matrix.

    Parameters
    ----------
    {q}
    {out}

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Examples
    --------
    >>> to_matrix([0, 0, 0, 1])  # 180° about z
    array([[-1.,  0.,  0.],
           [ 0., -1.,  0.],
           [ 0.,  0.,  1.]])
    """
    return call(_gufuncs.to_matrix, out, ("q", q))


@overload
def to_homogeneous(q: ArrayLike, translation: ArrayLike | None = None, *, out: Out) -> Out: ...
@overload
def to_homogeneous(
    q: UnknownFloat, translation: ArrayLike | None = None, *, out: None = None
) -> Floats: ...
@overload
def to_homogeneous(
    q: Float32In, translation: Float32In | None = None, *, out: None = None
) -> Float32: ...
@overload
def to_homogeneous(
    q: ArrayLike, translation: ArrayLike | None = None, *, out: None = None
) -> Float64: ...
@fill(_gufuncs.to_homogeneous)
def to_homogeneous(
    q: ArrayLike,
    translation: ArrayLike | None = None,
    *,
    out: FloatArray | None = None,
) -> FloatArray:
    """The 4x4 homogeneous transform ``H = [R t; 0 0 0 1]``, acting as ``H @ [v, 1]``.

    ``R = to_matrix(q)`` is the rotation of ``q / ‖q‖`` and ``t`` the translation
    column (zero by default), so ``H @ [v, 1] = [R v + t, 1]``: rotate, then
    translate.

    Parameters
    ----------
    {q}
    translation : array_like, shape (..., 3), optional
        Broadcasts against the batch of ``q``.
    {out}

    Returns
    -------
    ndarray, shape (..., 4, 4)

    Examples
    --------
    >>> h = to_homogeneous(from_axis_angle([0, 0, 1], np.pi / 2), [1, 2, 3])
    >>> np.allclose(h @ [1, 0, 0, 1], [1, 3, 3, 1])
    True
    """
    t = _NO_TRANSLATION if translation is None else translation
    return call(_gufuncs.to_homogeneous, out, ("q", q), ("translation", t))


@overload
def from_matrix(m: ArrayLike, *, assume_valid: bool = False, out: Out) -> Out: ...
@overload
def from_matrix(m: UnknownFloat, *, assume_valid: bool = False, out: None = None) -> Floats: ...
@overload
def from_matrix(m: Float32In, *, assume_valid: bool = False, out: None = None) -> Float32: ...
@overload
def from_matrix(m: ArrayLike, *, assume_valid: bool = False, out: None = None) -> Float64: ...
@fill(_gufuncs.from_matrix)
def from_matrix(
    m: ArrayLike, *, assume_valid: bool = False, out: FloatArray | None = None
) -> FloatArray:
    """The unit quaternion, with ``w ≥ 0``, of a rotation matrix, or of the rotation nearest to ``m``.

    ``m`` is ``(..., 3, 3)``, or ``(..., 4, 4)`` of which the upper-left 3x3
    rotation block is used (the rest is ignored). Each matrix is checked, as
    SciPy's ``Rotation.from_matrix`` does:

    * a rotation to within 1e-12 (rows ``r₀, r₁, r₂``: ``r₁`` and ``r₂``
      orthonormal and ``r₀ = r₁ × r₂``, the six deviations summing to at most
      1e-12; SciPy bounds each entry of ``m mᵀ − I`` by 1e-12, the same up to a
      small factor; in float32 2⁻¹⁸ ≈ 3.8e-6, 32 ε, as 1e-12 would reject every
      float32 matrix) is read as it is by Shepperd's method (1978) as written
      by Markley (2008): of the four ways to read q off the matrix, the one
      with the largest divisor is taken, which is accurate for every angle,
      including π where the plain trace formula divides by zero;
    * any other matrix with ``det m > 0`` is replaced by the rotation nearest to
      it in the Frobenius norm, its orthogonal polar factor ``U Vᵀ`` for
      ``m = U S Vᵀ`` (SciPy's SVD result, and the rotation of Bar-Itzhack's
      optimal quaternion), found by Newton's scaled polar iteration: a scaled
      rotation ``c R`` gives R, a noisy or sheared matrix its nearest rotation,
      with an error of about ε s₁ / (s₂ + s₃) for singular values s₁ ≥ s₂ ≥ s₃
      (its condition number). A nearly singular matrix still gives a rotation;
      where its determinant is within rounding of 0 its sign, and so the
      result, is decided by rounding;
    * ``det m ≤ 0`` (a reflection, a singular matrix, or a determinant that
      underflows even after an exact rescaling) is not a rotation: all NaN,
      with a ``RuntimeWarning`` (invalid value), or ``FloatingPointError`` under
      ``np.errstate(invalid="raise")``. SciPy raises ``ValueError``; quaternio
      never inspects values in Python (Dask arrays stay lazy, data is read
      once), so the rest of a batch is converted and the item is flagged;
    * a NaN or infinite entry gives all NaN (quietly for NaN).

    The test costs a few ns per matrix; the nearest rotation is computed only
    for the matrices that fail it.

    Parameters
    ----------
    m : array_like, shape (..., 3, 3) or (..., 4, 4)
    assume_valid : bool, optional
        Skip the checks and read every matrix with Shepperd's formula, as SciPy's
        ``assume_valid=True``. The same result for a rotation matrix; for any
        other a unit quaternion without a meaning (a scaled rotation gets a
        wrong angle, a reflection some rotation).
    {out}

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    >>> from_matrix(np.diag([-1, -1, 1]))  # 180° about z
    array([0., 0., 0., 1.])
    >>> from_matrix(0.5 * np.diag([-1, -1, 1]))  # scaled: the same rotation
    array([0., 0., 0., 1.])
    >>> with np.errstate(invalid="ignore"):
    ...     from_matrix(np.diag([-1, 1, 1]))  # a reflection
    array([nan, nan, nan, nan])
    """
    array = as_array("m", m)
    trailing = tuple(array.shape[-2:])
    if trailing == MATRIX4:
        array = array[..., :3, :3]  # a view: no copy
    elif trailing != MATRIX3:
        raise ValueError(
            f"m must have shape (..., 3, 3) or (..., 4, 4); got shape {tuple(array.shape)}"
        )
    gufunc = _gufuncs.from_matrix_assume_valid if assume_valid else _gufuncs.from_matrix
    return call(gufunc, out, ("m", array))


@overload
def from_xyzw(a: ArrayLike, *, out: Out) -> Out: ...
@overload
def from_xyzw(a: UnknownFloat, *, out: None = None) -> Floats: ...
@overload
def from_xyzw(a: Float32In, *, out: None = None) -> Float32: ...
@overload
def from_xyzw(a: ArrayLike, *, out: None = None) -> Float64: ...
@fill(_gufuncs.from_xyzw)
def from_xyzw(a: ArrayLike, *, out: FloatArray | None = None) -> FloatArray:
    """Scalar-last ``(x, y, z, w)`` to quaternio's scalar-first ``(w, x, y, z)``.

    For quaternions from SciPy's ``Rotation.as_quat()``, ROS, Unity, three.js and
    Eigen's ``coeffs()``, which all store the scalar last.

    Parameters
    ----------
    a : array_like, shape (..., 4)
    {out}

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    >>> from_xyzw([1, 2, 3, 4])
    array([4., 1., 2., 3.])
    """
    return call(_gufuncs.from_xyzw, out, ("a", a))


@overload
def to_xyzw(q: ArrayLike, *, out: Out) -> Out: ...
@overload
def to_xyzw(q: UnknownFloat, *, out: None = None) -> Floats: ...
@overload
def to_xyzw(q: Float32In, *, out: None = None) -> Float32: ...
@overload
def to_xyzw(q: ArrayLike, *, out: None = None) -> Float64: ...
@fill(_gufuncs.to_xyzw)
def to_xyzw(q: ArrayLike, *, out: FloatArray | None = None) -> FloatArray:
    """Scalar-first ``(w, x, y, z)`` to scalar-last ``(x, y, z, w)``.

    The inverse of :func:`from_xyzw`, e.g. for ``scipy.spatial.transform.Rotation.from_quat``.

    Parameters
    ----------
    {q}
    {out}

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    >>> to_xyzw([4, 1, 2, 3])
    array([1., 2., 3., 4.])
    """
    return call(_gufuncs.to_xyzw, out, ("q", q))


@overload
def from_mrp(p: ArrayLike, *, out: Out) -> Out: ...
@overload
def from_mrp(p: UnknownFloat, *, out: None = None) -> Floats: ...
@overload
def from_mrp(p: Float32In, *, out: None = None) -> Float32: ...
@overload
def from_mrp(p: ArrayLike, *, out: None = None) -> Float64: ...
@fill(_gufuncs.from_mrp)
def from_mrp(p: ArrayLike, *, out: FloatArray | None = None) -> FloatArray:
    """The unit quaternion of modified Rodrigues parameters ``p = n̂ tan(θ/4)``.

    ``q = (1 − ‖p‖², 2p) / (1 + ‖p‖²)``, SciPy's ``Rotation.from_mrp`` (in
    scalar-first order): the rotation by θ about the unit axis ``n̂``. ``‖p‖ ≤
    1`` is a rotation by at most π and gives ``w ≥ 0``; ``‖p‖ > 1`` (the
    "shadow" set ``−p/‖p‖²`` of the same rotation) gives ``w < 0``. No square
    of a large ``‖p‖`` is formed (the formula is evaluated in ``1/‖p‖``
    there), so huge parameters do not overflow; as ``‖p‖ → ∞`` the result
    tends to ``(−1, 0, 0, 0)``, the rotation by 2π, which is also what an
    infinite ``p`` gives. NaN stays NaN.

    Parameters
    ----------
    p : array_like, shape (..., 3)
    {out}

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    >>> from_mrp([0, 0, 1])  # tan(π/4) = 1: 180° about z
    array([0., 0., 0., 1.])
    """
    return call(_gufuncs.from_mrp, out, ("p", p))


@overload
def to_mrp(q: ArrayLike, *, out: Out) -> Out: ...
@overload
def to_mrp(q: UnknownFloat, *, out: None = None) -> Floats: ...
@overload
def to_mrp(q: Float32In, *, out: None = None) -> Float32: ...
@overload
def to_mrp(q: ArrayLike, *, out: None = None) -> Float64: ...
@fill(_gufuncs.to_mrp)
def to_mrp(q: ArrayLike, *, out: FloatArray | None = None) -> FloatArray:
    """The modified Rodrigues parameters ``n̂ tan(θ/4)`` of ``q / ‖q‖``, with ``‖p‖ ≤ 1``.

    Of the two sets of a rotation this returns the shorter one, as SciPy's
    ``Rotation.as_mrp``: ``p = u / (‖q‖ + w)`` for the sign of ``q`` with
    ``w ≥ 0`` (for a unit quaternion ``u / (1 + w)``), so θ is in [0, π],
    ``to_mrp(q) == to_mrp(−q)`` and ``to_mrp(c q) == to_mrp(q)`` for any
    ``c ≠ 0``. At a half-turn (``w = 0``, ``‖p‖ = 1``) both ``±p`` are as
    short; the one of :func:`canonical` (first non-zero of ``x, y, z``
    positive) is returned, where SciPy returns ``u / ‖u‖`` whatever its sign.
    Both terms of the denominator are non-negative (no cancellation) and ``q``
    is rescaled first (no overflow). The zero quaternion and infinite
    components are not a rotation: NaN, with a "invalid value"
    ``RuntimeWarning``. NaN stays NaN, quietly.

    Parameters
    ----------
    {q}
    {out}

    Returns
    -------
    ndarray, shape (..., 3)

    Examples
    --------
    >>> to_mrp([0, 0, 0, -1])  # 180° about z, either sign
    array([-0., -0.,  1.])
    >>> to_mrp(from_axis_angle([1, 0, 0], np.pi / 2)).round(12)  # tan(π/8)
    array([0.41421356, 0.        , 0.        ])
    """
    return call(_gufuncs.to_mrp, out, ("q", q))
