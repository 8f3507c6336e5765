"""The typed module functions: validate, then call one compiled gufunc each.

Conventions shared by every function here:

* A quaternion is the last axis, of length 4, of an array, scalar first:
  ``(w, x, y, z) = w + xi + yj + zk``, with Hamilton's rules
  ``i² = j² = k² = ijk = -1``, ``ij = k``, ``jk = i``, ``ki = j``.
* Vectors are the last axis of length 3; matrices are ``(..., 3, 3)`` or
  ``(..., 4, 4)`` and act on column vectors, ``v' = M v``.
* Rotations are active and right-handed: a positive angle about ẑ turns x̂ into ŷ.
* Angles are in radians unless ``degrees=True``.
* Leading axes broadcast as in NumPy. float32 input computes and returns float32;
  float64, integers and bools compute in float64.
* Degenerate input (the zero quaternion where a rotation is needed, a zero axis
  with a non-zero angle) gives NaN and a ``RuntimeWarning`` that ``np.errstate``
  controls, as NumPy's own ``0/0`` does. Bad arguments raise ``ValueError`` or
  ``TypeError`` naming the argument before any computation.
* Dask arrays go through lazily (chunked along the leading axes).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from . import _gufuncs
from ._validation import (
    MATRIX3,
    MATRIX4,
    QUATERNION,
    SCALAR,
    VECTOR,
    FloatArray,
    apply,
    as_array,
    prepare,
)

__all__ = [
    "conj",
    "from_axis_angle",
    "from_matrix",
    "from_rotvec",
    "from_xyzw",
    "inv",
    "mul",
    "norm",
    "normalize",
    "rodrigues",
    "rotate",
    "slerp",
    "to_axis_angle",
    "to_homogeneous",
    "to_matrix",
    "to_rotvec",
    "to_xyzw",
]

# Array dtypes that pass to a gufunc unvalidated: float32 and float64 in native order;
# and scalars, whose dtype rules in a gufunc are ours (Python floats weak, NumPy's not).
_DIRECT = (np.dtype(np.float32), np.dtype(np.float64))
_SCALARS = (float, np.float32, np.float64)
# Each gufunc's single-item fast path (see _core/single.hpp).
_SINGLE = _gufuncs.single

# The translation of to_homogeneous(q) without one; read-only, broadcast (stride 0).
_NO_TRANSLATION = {np.dtype(dtype): np.zeros(3, dtype=dtype) for dtype in (np.float32, np.float64)}
for _zeros in _NO_TRANSLATION.values():
    _zeros.flags.writeable = False


def _out_fits(
    out: object,
    out_core: tuple[int, ...],
    operands: tuple[tuple[str, object, tuple[int, ...]], ...],
) -> bool:
    """True if ``out`` is a float ndarray that NumPy would fill as we do.

    A gufunc broadcasts its inputs to the shape of ``out``; quaternio instead
    requires ``out`` to have the inputs' broadcast shape. They agree when every
    input's batch shape is ``out``'s or empty, and at least one is ``out``'s.
    (A read-only ``out`` is refused by the gufunc itself, before it writes.)
    """
    if not (type(out) is np.ndarray and out.dtype in _DIRECT):
        return False
    batch = out.shape[: out.ndim - len(out_core)]
    batches = [  # the values are ndarrays or scalars here
        value.shape[: value.ndim - len(core)] if type(value) is np.ndarray else ()
        for _, value, core in operands
    ]
    return all(b in (batch, ()) for b in batches) and (batch == () or batch in batches)


def _call(
    ufunc: np.ufunc,
    out: FloatArray | None,
    out_core: tuple[int, ...],
    *operands: tuple[str, object, tuple[int, ...]],
    degrees_at: int | None = None,
) -> FloatArray:
    """Validate ``(name, value, core_shape)`` operands and apply ``ufunc`` to them.

    ``degrees_at`` is the index of an operand given in degrees, converted to
    radians at the computation's precision. A gufunc with several results
    (``to_axis_angle``) gives a tuple of them, and takes no ``out``.
    """
    if degrees_at is None:
        if out is None:
            # One item of float ndarrays: one kernel call in C (None if it is not that).
            single: FloatArray | None = _SINGLE[ufunc](operands)
            if single is not None:
                return single
        # Batches of float ndarrays (or float scalars) go straight to the gufunc,
        # whose dtype rules are ours for these inputs; anything it refuses (a
        # wrong shape, a dtype without a loop) is diagnosed by the checks below.
        if all(
            (type(value) is np.ndarray and value.dtype in _DIRECT) or type(value) in _SCALARS
            for _, value, _ in operands
        ) and (out is None or _out_fits(out, out_core, operands)):
            try:
                direct: FloatArray = ufunc(*[value for _, value, _ in operands], out=out)
            except (ValueError, TypeError):
                pass
            else:
                return direct
    prepared = prepare(*operands)
    if degrees_at is not None:
        # Cast first: deg2rad of an int8 or float16 angle would round in float16.
        angle = prepared.arrays[degrees_at].astype(prepared.dtype, copy=False)
        prepared.arrays[degrees_at] = np.deg2rad(angle)
    result: FloatArray = apply(ufunc, prepared, out, out_core)
    return result


# ---------------------------------------------------------------- algebra


def mul(p: ArrayLike, q: ArrayLike, *, out: FloatArray | None = None) -> FloatArray:
    """Hamilton product ``p q``.

    ``p q = [s₁s₂ − u₁·u₂] + [s₁u₂ + s₂u₁ + u₁×u₂]`` for ``p = (s₁, u₁)`` and
    ``q = (s₂, u₂)``. Not commutative: ``i j = k`` but ``j i = −k``. As rotations,
    ``p q`` applies ``q`` first, then ``p``.

    Parameters
    ----------
    p, q : array_like, shape (..., 4)
        Quaternions ``(w, x, y, z)``; leading axes broadcast.
    out : ndarray, shape (..., 4), optional
        Where to write the result.

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    >>> mul([0, 1, 0, 0], [0, 0, 1, 0])  # i j = k
    array([0., 0., 0., 1.])
    """
    return _call(_gufuncs.mul, out, QUATERNION, ("p", p, QUATERNION), ("q", q, QUATERNION))


def conj(q: ArrayLike, *, out: FloatArray | None = None) -> FloatArray:
    """Conjugate ``q̄ = (s, −u)``; the inverse rotation for a unit quaternion.

    Parameters
    ----------
    q : array_like, shape (..., 4)
    out : ndarray, shape (..., 4), optional

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    >>> conj([1, 2, 3, 4])
    array([ 1., -2., -3., -4.])
    """
    return _call(_gufuncs.conj, out, QUATERNION, ("q", q, QUATERNION))


def norm(q: ArrayLike, *, out: FloatArray | None = None) -> FloatArray:
    """Euclidean norm ``‖q‖ = √(q q̄) = √(w² + x² + y² + z²)``.

    This is the length, not its square (which some libraries call "norm").
    Components near the overflow or underflow limit (1e±300 in float64) are
    rescaled by a power of two before squaring, so the result is exact to
    rounding for every finite ``q``.

    Parameters
    ----------
    q : array_like, shape (..., 4)
    out : ndarray, shape (...), optional

    Returns
    -------
    ndarray, shape (...)
        A NumPy scalar for a single quaternion.

    Examples
    --------
    >>> float(norm([1, 2, 2, 4]))
    5.0
    """
    return _call(_gufuncs.norm, out, SCALAR, ("q", q, QUATERNION))


def normalize(q: ArrayLike, *, out: FloatArray | None = None) -> FloatArray:
    """The versor ``q / ‖q‖``.

    The zero quaternion has no direction: NaN, with an "invalid value"
    ``RuntimeWarning``.

    Parameters
    ----------
    q : array_like, shape (..., 4)
    out : ndarray, shape (..., 4), optional

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    >>> normalize([0, 3, 0, 4])
    array([0. , 0.6, 0. , 0.8])
    """
    return _call(_gufuncs.normalize, out, QUATERNION, ("q", q, QUATERNION))


def inv(q: ArrayLike, *, out: FloatArray | None = None) -> FloatArray:
    """Inverse ``q⁻¹ = q̄ / ‖q‖²``, so that ``q q⁻¹ = q⁻¹ q = 1``.

    For a unit quaternion this is the conjugate. The zero quaternion has no
    inverse: NaN, with an "invalid value" ``RuntimeWarning``.

    Parameters
    ----------
    q : array_like, shape (..., 4)
    out : ndarray, shape (..., 4), optional

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    >>> inv([0, 2, 0, 0])
    array([ 0. , -0.5, -0. , -0. ])
    """
    return _call(_gufuncs.inv, out, QUATERNION, ("q", q, QUATERNION))


# ---------------------------------------------------------------- rotation


def rotate(q: ArrayLike, v: ArrayLike, *, out: FloatArray | None = None) -> FloatArray:
    """Rotate vectors: ``v' = q v q⁻¹``, with ``v`` as the pure quaternion (0, v).

    Valid for any non-zero ``q``, unit or not: the result is the rotation by
    ``q / ‖q‖`` and equals ``to_matrix(q) @ v``. Evaluated as
    ``v + (2/‖q‖²)(w t + u × t)`` with ``t = u × v``, which is the sandwich
    product expanded (15 multiplications instead of two Hamilton products).
    Batches broadcast: one quaternion and N vectors, or N of each, element-wise.
    The zero quaternion gives NaN with a ``RuntimeWarning``.

    Parameters
    ----------
    q : array_like, shape (..., 4)
    v : array_like, shape (..., 3)
    out : ndarray, shape (..., 3), optional

    Returns
    -------
    ndarray, shape (..., 3)

    Examples
    --------
    >>> q = from_axis_angle([0, 0, 1], np.pi / 2)  # 90° about z
    >>> np.allclose(rotate(q, [1, 0, 0]), [0, 1, 0])
    True
    """
    return _call(_gufuncs.rotate, out, VECTOR, ("q", q, QUATERNION), ("v", v, VECTOR))


def rodrigues(
    v: ArrayLike,
    axis: ArrayLike,
    angle: ArrayLike,
    *,
    degrees: bool = False,
    out: FloatArray | None = None,
) -> FloatArray:
    """Rotate ``v`` about ``axis`` by ``angle`` with Rodrigues' vector formula.

    ``v' = cos θ v + (1 − cos θ)(v·û)û + sin θ (û × v)`` with ``û = axis/‖axis‖``,
    computed from the vectors directly, without a quaternion (``1 − cos θ`` is
    evaluated as ``2 sin²(θ/2)``, which keeps its digits for small angles).
    It agrees with ``rotate(from_axis_angle(axis, angle), v)``. A zero axis with
    a zero angle leaves ``v`` unchanged; with a non-zero angle it gives NaN and
    a ``RuntimeWarning``.

    Parameters
    ----------
    v : array_like, shape (..., 3)
    axis : array_like, shape (..., 3)
        Need not be unit length.
    angle : array_like, shape (...)
        Right-handed about ``axis``; radians unless ``degrees=True``.
    degrees : bool, optional
    out : ndarray, shape (..., 3), optional

    Returns
    -------
    ndarray, shape (..., 3)

    Examples
    --------
    >>> np.allclose(rodrigues([1, 0, 0], [0, 0, 1], 90, degrees=True), [0, 1, 0])
    True
    """
    return _call(
        _gufuncs.rodrigues,
        out,
        VECTOR,
        ("v", v, VECTOR),
        ("axis", axis, VECTOR),
        ("angle", angle, SCALAR),
        degrees_at=2 if degrees else None,
    )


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
    out : ndarray, shape (..., 4), optional

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    >>> half = slerp([1, 0, 0, 0], from_axis_angle([0, 0, 1], 90, degrees=True), 0.5)
    >>> bool(np.allclose(half, from_axis_angle([0, 0, 1], 45, degrees=True)))
    True
    """
    return _call(
        _gufuncs.slerp,
        out,
        QUATERNION,
        ("p", p, QUATERNION),
        ("q", q, QUATERNION),
        ("t", t, SCALAR),
    )


# ---------------------------------------------------------------- conversions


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
        Right-handed about ``axis``; radians unless ``degrees=True``.
    degrees : bool, optional
    out : ndarray, shape (..., 4), optional

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    >>> from_axis_angle([0, 0, 2], 180, degrees=True).round(12)
    array([0., 0., 0., 1.])
    """
    return _call(
        _gufuncs.from_axis_angle,
        out,
        QUATERNION,
        ("axis", axis, VECTOR),
        ("angle", angle, SCALAR),
        degrees_at=1 if degrees else None,
    )


def to_axis_angle(q: ArrayLike, *, degrees: bool = False) -> tuple[FloatArray, FloatArray]:
    """The axis and angle of the rotation ``q / ‖q‖``, with the angle in [0, π].

    ``q`` and ``−q`` are the same rotation; the sign of ``w`` is folded into the
    axis so the angle never exceeds π. The angle is ``2 atan2(‖u‖, |w|)``, accurate
    near 0 and π where ``2 acos(w)`` is not. The identity has no axis: it returns
    the axis (1, 0, 0) and angle 0. The zero quaternion is not a rotation: NaN,
    with a ``RuntimeWarning``.

    Parameters
    ----------
    q : array_like, shape (..., 4)
    degrees : bool, optional
        Return the angle in degrees.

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
    axis, angle = _call(_gufuncs.to_axis_angle, None, (), ("q", q, QUATERNION))
    if degrees:
        angle = np.rad2deg(angle)
    return axis, angle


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
    degrees : bool, optional
    out : ndarray, shape (..., 4), optional

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    >>> from_rotvec([0, 0, np.pi]).round(12)
    array([0., 0., 0., 1.])
    """
    return _call(
        _gufuncs.from_rotvec,
        out,
        QUATERNION,
        ("rotvec", rotvec, VECTOR),
        degrees_at=0 if degrees else None,
    )


def to_rotvec(q: ArrayLike, *, degrees: bool = False, out: FloatArray | None = None) -> FloatArray:
    """The rotation vector ``θ û`` of ``q / ‖q‖``, with θ in [0, π].

    The axis and angle of :func:`to_axis_angle` multiplied together, so ``q`` and
    ``−q`` give the same vector and the identity gives the zero vector. The zero
    quaternion is not a rotation: NaN, with a ``RuntimeWarning``.

    Parameters
    ----------
    q : array_like, shape (..., 4)
    degrees : bool, optional
        Return the vector in degrees.
    out : ndarray, shape (..., 3), optional

    Returns
    -------
    ndarray, shape (..., 3)

    Examples
    --------
    >>> to_rotvec([0, 0, 0, 1], degrees=True)
    array([  0.,   0., 180.])
    """
    result: FloatArray = _call(_gufuncs.to_rotvec, out, VECTOR, ("q", q, QUATERNION))
    if not degrees:
        return result
    # In place on a fresh (or the caller's) array; a lazy Dask result has no place.
    return np.rad2deg(result, out=result) if isinstance(result, np.ndarray) else np.rad2deg(result)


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
    q : array_like, shape (..., 4)
    out : ndarray, shape (..., 3, 3), optional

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
    return _call(_gufuncs.to_matrix, out, MATRIX3, ("q", q, QUATERNION))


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
    q : array_like, shape (..., 4)
    translation : array_like, shape (..., 3), optional
        Broadcasts against the batch of ``q``.
    out : ndarray, shape (..., 4, 4), optional

    Returns
    -------
    ndarray, shape (..., 4, 4)

    Examples
    --------
    >>> h = to_homogeneous(from_axis_angle([0, 0, 1], np.pi / 2), [1, 2, 3])
    >>> np.allclose(h @ [1, 0, 0, 1], [1, 3, 3, 1])
    True
    """
    if translation is not None:
        t = ("translation", translation, VECTOR)
        return _call(_gufuncs.to_homogeneous, out, MATRIX4, ("q", q, QUATERNION), t)
    ops = prepare(("q", q, QUATERNION))
    ops.arrays.append(_NO_TRANSLATION[ops.dtype])
    result: FloatArray = apply(_gufuncs.to_homogeneous, ops, out, MATRIX4)
    return result


def from_matrix(m: ArrayLike, *, out: FloatArray | None = None) -> FloatArray:
    """The unit quaternion, with ``w ≥ 0``, of a rotation matrix.

    ``m`` is ``(..., 3, 3)``, or ``(..., 4, 4)`` of which the upper-left 3x3
    rotation block is used (the rest is ignored). The method is Shepperd's (1978)
    as written by Markley (2008): of the four ways to read q off the matrix, the
    one with the largest divisor is taken, which is accurate for every angle,
    including π where the plain trace formula divides by zero.

    Input that is not a rotation is not checked (values are never inspected):
    for a nearly orthogonal matrix the result is close to its nearest rotation;
    for anything else (a reflection, a scaled or singular matrix) it is a unit
    quaternion without a meaning. Orthonormalize such input first.

    Parameters
    ----------
    m : array_like, shape (..., 3, 3) or (..., 4, 4)
    out : ndarray, shape (..., 4), optional

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    >>> from_matrix(np.diag([-1, -1, 1]))  # 180° about z
    array([0., 0., 0., 1.])
    """
    array = as_array("m", m)
    trailing = tuple(array.shape[-2:])
    if trailing == MATRIX4:
        array = array[..., :3, :3]  # a view: no copy
    elif trailing != MATRIX3:
        raise ValueError(
            f"m must have shape (..., 3, 3) or (..., 4, 4); got shape {tuple(array.shape)}"
        )
    return _call(_gufuncs.from_matrix, out, QUATERNION, ("m", array, MATRIX3))


def from_xyzw(a: ArrayLike, *, out: FloatArray | None = None) -> FloatArray:
    """Scalar-last ``(x, y, z, w)`` to quaternio's scalar-first ``(w, x, y, z)``.

    For quaternions from SciPy's ``Rotation.as_quat()``, ROS, Unity, three.js and
    Eigen's ``coeffs()``, which all store the scalar last.

    Parameters
    ----------
    a : array_like, shape (..., 4)
    out : ndarray, shape (..., 4), optional

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    >>> from_xyzw([1, 2, 3, 4])
    array([4., 1., 2., 3.])
    """
    return _call(_gufuncs.from_xyzw, out, QUATERNION, ("a", a, QUATERNION))


def to_xyzw(q: ArrayLike, *, out: FloatArray | None = None) -> FloatArray:
    """Scalar-first ``(w, x, y, z)`` to scalar-last ``(x, y, z, w)``.

    The inverse of :func:`from_xyzw`, e.g. for ``scipy.spatial.transform.Rotation.from_quat``.

    Parameters
    ----------
    q : array_like, shape (..., 4)
    out : ndarray, shape (..., 4), optional

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    >>> to_xyzw([4, 1, 2, 3])
    array([1., 2., 3., 4.])
    """
    return _call(_gufuncs.to_xyzw, out, QUATERNION, ("q", q, QUATERNION))
