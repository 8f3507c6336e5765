# mypy: disable-error-code="overload-overlap"
# (Each float32 overload is narrower than the float64 one after it, by design: see _typing.)
"""Rigid motions as unit dual quaternions: ``from quaternio import dual``.

A rigid motion ``p ↦ R p + t`` (rotate, then translate: the lecture's
homogeneous ``H = [R t; 0 1]``) is the dual quaternion ``r + ε d`` with
``ε² = 0``, ``r`` the rotation's unit quaternion and ``d = ½ t r``, ``t`` the
translation as the pure quaternion ``(0, t)``. It is stored as the last axis of
an array of length 8: ``(r_w, r_x, r_y, r_z, d_w, d_x, d_y, d_z)``, SciPy's
``RigidTransform.as_dual_quat(scalar_first=True)``. Products compose motions as
their matrices do: ``mul(a, b)`` is ``b``, then ``a``. ``dq`` and ``−dq`` are
the same motion.

Every function reads a dual quaternion as :func:`normalize` makes it unit: the
rotation of ``r / ‖r‖`` and the translation ``t = 2 vec(d r̄) / ‖r‖²`` (which
ignores the part of ``d`` along ``r``). A zero real part is no motion: NaN with
a ``RuntimeWarning``.

Kernels: ``_core/kernels/dual.hpp``; gufunc table: ``_core/dual.cpp``;
tests: ``tests/test_dual.py``.

>>> from quaternio import dual
>>> dq = dual.from_rotation_translation([0, 0, 0, 1], [1, 2, 3])  # half-turn about z, then shift
>>> dual.transform(dq, [1, 0, 0])
array([0., 2., 3.])
"""

from __future__ import annotations

from typing import Any, overload

import numpy as np
from numpy.typing import ArrayLike

from . import _gufuncs
from ._conversions import from_axis_angle  # noqa: F401  (the doctests use it)
from ._docstrings import fill
from ._estimation import gathered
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
    Out2,
    Out3,
    UnknownFloat,
    UnknownShape,
    UnknownShape32,
)
from ._validation import FloatArray, as_array, call, check_core

__all__ = [
    "blend",
    "conj",
    "from_exp_coords",
    "from_homogeneous",
    "from_rotation_translation",
    "from_screw",
    "inv",
    "mean",
    "mul",
    "normalize",
    "sclerp",
    "to_exp_coords",
    "to_homogeneous",
    "to_rotation_translation",
    "to_screw",
    "transform",
]


@overload
def from_rotation_translation(q: ArrayLike, t: ArrayLike, *, out: Out) -> Out: ...
@overload
def from_rotation_translation(q: UnknownFloat, t: ArrayLike, *, out: None = None) -> Floats: ...
@overload
def from_rotation_translation(q: ArrayLike, t: np.float64, *, out: None = None) -> Float64: ...
@overload
def from_rotation_translation(q: Float32In, t: Float32Weak, *, out: None = None) -> Float32: ...
@overload
def from_rotation_translation(q: ArrayLike, t: ArrayLike, *, out: None = None) -> Float64: ...
@fill(_gufuncs.dual_from_rotation_translation)
def from_rotation_translation(
    q: ArrayLike, t: ArrayLike, *, out: FloatArray | None = None
) -> FloatArray:
    """The unit dual quaternion ``r + ε ½ t r`` of "rotate by ``q``, then translate by ``t``".

    ``r = q / ‖q‖``; its sign is kept. The dual part is ``½ (0, t) r =
    ½ (−t·v, w t + t × v)`` for ``r = (w, v)``. This is SciPy's
    ``RigidTransform.from_components(t, Rotation)`` as a dual quaternion. Every
    finite ``t`` gives a finite dual part (``‖d‖ = ‖t‖ / 2``; ``t`` is halved
    first). A zero ``q`` is no rotation: NaN, with a ``RuntimeWarning``.

    Parameters
    ----------
    {q}
        The rotation; normalized here.
    t : array_like, shape (..., 3)
        The translation, applied after the rotation.
    {out}

    Returns
    -------
    ndarray, shape (..., 8)
        ``(r, d)``, scalar first in each part.

    Examples
    --------
    >>> from_rotation_translation([2, 0, 0, 0], [2, 0, 0])  # no rotation, then 2 along x
    array([ 1.,  0.,  0.,  0., -0.,  1.,  0.,  0.])
    """
    return call(_gufuncs.dual_from_rotation_translation, out, ("q", q), ("t", t))


@overload
def to_rotation_translation(dq: ArrayLike, *, out: tuple[Out, Out1]) -> tuple[Out, Out1]: ...
@overload
def to_rotation_translation(dq: UnknownFloat, *, out: None = None) -> tuple[Floats, Floats]: ...
@overload
def to_rotation_translation(dq: Float32In, *, out: None = None) -> tuple[Float32, Float32]: ...
@overload
def to_rotation_translation(dq: ArrayLike, *, out: None = None) -> tuple[Float64, Float64]: ...
@fill(_gufuncs.dual_to_rotation_translation)
def to_rotation_translation(
    dq: ArrayLike, *, out: tuple[FloatArray, FloatArray] | None = None
) -> tuple[FloatArray, FloatArray]:
    """The rotation ``r / ‖r‖`` and the translation ``t = 2 vec(d r̄) / ‖r‖²`` of a motion.

    The inverse of :func:`from_rotation_translation`: the quaternion keeps the
    sign of ``r``. Any non-zero ``r`` is read as :func:`normalize` would make it
    unit (the part of ``d`` along ``r`` does not change ``t``), and ``dq`` and
    ``−dq`` give the same ``t``. ``r`` and ``d`` are rescaled together by a
    power of two first, so huge and tiny components (``r`` at 1e150 and ``d`` at
    1e300, or both subnormal) give ``t`` without overflow where it is a number.
    A zero ``r`` gives NaN, with a ``RuntimeWarning``.

    Parameters
    ----------
    {dq}
    {out}

    Returns
    -------
    q : ndarray, shape (..., 4)
        Unit quaternions.
    t : ndarray, shape (..., 3)

    Examples
    --------
    >>> q, t = to_rotation_translation([0, 0, 0, 1, -1.5, 1, -0.5, 0])
    >>> q, t
    (array([0., 0., 0., 1.]), array([1., 2., 3.]))
    """
    q, t = call(_gufuncs.dual_to_rotation_translation, out, ("dq", dq))
    return q, t


@overload
def mul(a: ArrayLike, b: ArrayLike, *, out: Out) -> Out: ...
@overload
def mul(a: UnknownFloat, b: ArrayLike, *, out: None = None) -> Floats: ...
@overload
def mul(a: ArrayLike, b: UnknownFloat, *, out: None = None) -> Floats: ...
@overload
def mul(a: Float32In, b: Float32In, *, out: None = None) -> Float32: ...
@overload
def mul(a: ArrayLike, b: ArrayLike, *, out: None = None) -> Float64: ...
@fill(_gufuncs.dual_mul)
def mul(a: ArrayLike, b: ArrayLike, *, out: FloatArray | None = None) -> FloatArray:
    """The composition ``a b = a_r b_r + ε (a_r b_d + a_d b_r)``: the motion ``b``, then ``a``.

    As homogeneous matrices compose: ``to_homogeneous(mul(a, b))`` is
    ``to_homogeneous(a) @ to_homogeneous(b)``, and SciPy's ``a * b`` for
    ``RigidTransform``. Not commutative. The product of unit dual quaternions
    is unit (to rounding; :func:`normalize` restores it after many products),
    and that of any two is the composition of the motions they are read as.
    Algebra only: any input, a zero real part included, gives its product,
    with no NaN of its own.

    Parameters
    ----------
    a, b : array_like, shape (..., 8)
        Dual quaternions ``(r, d)``; leading axes broadcast.
    {out}

    Returns
    -------
    ndarray, shape (..., 8)

    Examples
    --------
    >>> shift = from_rotation_translation([1, 0, 0, 0], [1, 0, 0])
    >>> turn = from_rotation_translation([0, 0, 0, 1], [0, 0, 0])  # half-turn about z
    >>> transform(mul(shift, turn), [1, 0, 0])  # turned to (-1, 0, 0), then shifted
    array([0., 0., 0.])
    """
    return call(_gufuncs.dual_mul, out, ("a", a), ("b", b))


@overload
def conj(dq: ArrayLike, *, out: Out) -> Out: ...
@overload
def conj(dq: UnknownFloat, *, out: None = None) -> Floats: ...
@overload
def conj(dq: Float32In, *, out: None = None) -> Float32: ...
@overload
def conj(dq: ArrayLike, *, out: None = None) -> Float64: ...
@fill(_gufuncs.dual_conj)
def conj(dq: ArrayLike, *, out: FloatArray | None = None) -> FloatArray:
    """The quaternion conjugate of each part, ``r̄ + ε d̄``: the inverse of a unit motion.

    Exact (only signs change). Of the conjugates of dual quaternions this is
    the one for which ``dq conj(dq) = ‖r‖² + ε 2 (r·d)``, 1 for a unit ``dq``;
    use :func:`inv` for any other.

    Parameters
    ----------
    {dq}
    {out}

    Returns
    -------
    ndarray, shape (..., 8)

    Examples
    --------
    >>> conj([1, 0, 0, 0, 0, 1, 0, 0])  # the shift by -2 along x
    array([ 1., -0., -0., -0.,  0., -1., -0., -0.])
    """
    return call(_gufuncs.dual_conj, out, ("dq", dq))


@overload
def inv(dq: ArrayLike, *, out: Out) -> Out: ...
@overload
def inv(dq: UnknownFloat, *, out: None = None) -> Floats: ...
@overload
def inv(dq: Float32In, *, out: None = None) -> Float32: ...
@overload
def inv(dq: ArrayLike, *, out: None = None) -> Float64: ...
@fill(_gufuncs.dual_inv)
def inv(dq: ArrayLike, *, out: FloatArray | None = None) -> FloatArray:
    """The inverse ``(r + ε d)⁻¹ = r⁻¹ − ε r⁻¹ d r⁻¹``: ``mul(dq, inv(dq))`` is the identity.

    Defined for every ``r ≠ 0``, unit or not; for a unit dual quaternion it is
    :func:`conj`, the inverse motion ``p ↦ Rᵀ (p − t)``. A zero ``r`` gives NaN,
    with a ``RuntimeWarning``.

    Parameters
    ----------
    {dq}
    {out}

    Returns
    -------
    ndarray, shape (..., 8)

    Examples
    --------
    >>> inv([2, 0, 0, 0, 0, 2, 0, 0])
    array([ 0.5, -0. , -0. , -0. , -0. , -0.5, -0. , -0. ])
    """
    return call(_gufuncs.dual_inv, out, ("dq", dq))


@overload
def normalize(dq: ArrayLike, *, out: Out) -> Out: ...
@overload
def normalize(dq: UnknownFloat, *, out: None = None) -> Floats: ...
@overload
def normalize(dq: Float32In, *, out: None = None) -> Float32: ...
@overload
def normalize(dq: ArrayLike, *, out: None = None) -> Float64: ...
@fill(_gufuncs.dual_normalize)
def normalize(dq: ArrayLike, *, out: FloatArray | None = None) -> FloatArray:
    """The unit dual quaternion of the motion ``dq`` stands for.

    ``r' = r / ‖r‖`` and ``d' = d / ‖r‖ − (r'·d/‖r‖) r'``, so ``‖r'‖ = 1`` and
    ``r'·d' = 0``: the rotation of ``r / ‖r‖`` and the translation
    ``2 vec(d r̄) / ‖r‖²`` are kept. Signs are kept. No overflow for huge
    components, none for tiny or subnormal ones where ``d / ‖r‖`` is a number;
    a zero ``r`` gives NaN, with a ``RuntimeWarning``.

    Parameters
    ----------
    dq : array_like, shape (..., 8)
        Dual quaternions ``(r, d)``, any non-zero ``r``.
    {out}

    Returns
    -------
    ndarray, shape (..., 8)

    Examples
    --------
    >>> normalize([2, 0, 0, 0, 1, 2, 0, 0])  # the w part of d is along r: dropped
    array([1., 0., 0., 0., 0., 1., 0., 0.])
    """
    return call(_gufuncs.dual_normalize, out, ("dq", dq))


@overload
def transform(dq: ArrayLike, points: ArrayLike, *, out: Out) -> Out: ...
@overload
def transform(dq: UnknownFloat, points: ArrayLike, *, out: None = None) -> Floats: ...
@overload
def transform(dq: ArrayLike, points: UnknownFloat, *, out: None = None) -> Floats: ...
@overload
def transform(dq: Float32In, points: Float32In, *, out: None = None) -> Float32: ...
@overload
def transform(dq: ArrayLike, points: ArrayLike, *, out: None = None) -> Float64: ...
@fill(_gufuncs.dual_transform)
def transform(dq: ArrayLike, points: ArrayLike, *, out: FloatArray | None = None) -> FloatArray:
    """The points moved by the motion: ``R p + t``.

    ``R`` is the rotation matrix of ``r / ‖r‖`` (as :func:`quaternio.to_matrix`)
    and ``t`` the translation (as :func:`to_rotation_translation`). SciPy's
    ``RigidTransform.apply``. One motion broadcast over many points derives its
    matrix once per call's loop, so the cost per point is a 3x3 product. A
    zero ``r`` gives NaN, with a ``RuntimeWarning``.

    Parameters
    ----------
    {dq}
    points : array_like, shape (..., 3)
        Broadcasts against the motions' batch.
    {out}

    Returns
    -------
    ndarray, shape (..., 3)

    Examples
    --------
    >>> dq = from_rotation_translation([1, 0, 0, 1], [0, 0, 1])  # a quarter turn about z
    >>> transform(dq, [[1, 0, 0], [0, 1, 0]]).round(12)
    array([[ 0.,  1.,  1.],
           [-1.,  0.,  1.]])
    """
    return call(_gufuncs.dual_transform, out, ("dq", dq), ("points", points))


@overload
def to_homogeneous(dq: ArrayLike, *, out: Out) -> Out: ...
@overload
def to_homogeneous(dq: UnknownFloat, *, out: None = None) -> Floats: ...
@overload
def to_homogeneous(dq: Float32In, *, out: None = None) -> Float32: ...
@overload
def to_homogeneous(dq: ArrayLike, *, out: None = None) -> Float64: ...
@fill(_gufuncs.dual_to_homogeneous)
def to_homogeneous(dq: ArrayLike, *, out: FloatArray | None = None) -> FloatArray:
    """The 4x4 homogeneous transform ``H = [R t; 0 0 0 1]`` of a motion.

    ``H @ (p, 1) = (R p + t, 1)``; :func:`quaternio.to_homogeneous` of the
    rotation and translation of :func:`to_rotation_translation`. SciPy's
    ``RigidTransform.as_matrix``. A zero ``r`` gives NaN in ``R`` and ``t``,
    with a ``RuntimeWarning``; the last row stays ``(0, 0, 0, 1)``.

    Parameters
    ----------
    {dq}
    {out}

    Returns
    -------
    ndarray, shape (..., 4, 4)

    Examples
    --------
    >>> to_homogeneous([1, 0, 0, 0, 0, 0.5, 1, 1.5])
    array([[1., 0., 0., 1.],
           [0., 1., 0., 2.],
           [0., 0., 1., 3.],
           [0., 0., 0., 1.]])
    """
    return call(_gufuncs.dual_to_homogeneous, out, ("dq", dq))


@overload
def from_homogeneous(h: ArrayLike, *, out: Out) -> Out: ...
@overload
def from_homogeneous(h: UnknownFloat, *, out: None = None) -> Floats: ...
@overload
def from_homogeneous(h: Float32In, *, out: None = None) -> Float32: ...
@overload
def from_homogeneous(h: ArrayLike, *, out: None = None) -> Float64: ...
@fill(_gufuncs.dual_from_homogeneous)
def from_homogeneous(h: ArrayLike, *, out: FloatArray | None = None) -> FloatArray:
    """The unit dual quaternion of a homogeneous transform ``H = [R t; 0 0 0 1]``.

    The rotation is read from ``R`` as :func:`quaternio.from_matrix` reads it
    (``w ≥ 0``; the nearest rotation where ``R`` is not one, NaN where
    ``det R ≤ 0``), and ``t`` is the last column. A last row other than exactly
    ``(0, 0, 0, 1)`` (``−0`` counts as 0) is not a rigid motion: NaN, with a
    ``RuntimeWarning`` (quietly where it holds NaN). SciPy's
    ``RigidTransform.from_matrix``, which raises for a last row it refuses.

    Parameters
    ----------
    h : array_like, shape (..., 4, 4)
        Homogeneous transforms acting on column vectors ``(p, 1)``.
    {out}

    Returns
    -------
    ndarray, shape (..., 8)

    Examples
    --------
    >>> h = [[1, 0, 0, 1], [0, 1, 0, 2], [0, 0, 1, 3], [0, 0, 0, 1]]
    >>> from_homogeneous(h)
    array([ 1. ,  0. ,  0. ,  0. , -0. ,  0.5,  1. ,  1.5])
    """
    return call(_gufuncs.dual_from_homogeneous, out, ("h", h))


# ---------------------------------------------------------------- screws, exponential coordinates


@overload
def to_exp_coords(dq: ArrayLike, *, out: Out) -> Out: ...
@overload
def to_exp_coords(dq: UnknownFloat, *, out: None = None) -> Floats: ...
@overload
def to_exp_coords(dq: Float32In, *, out: None = None) -> Float32: ...
@overload
def to_exp_coords(dq: ArrayLike, *, out: None = None) -> Float64: ...
@fill(_gufuncs.dual_to_exp_coords)
def to_exp_coords(dq: ArrayLike, *, out: FloatArray | None = None) -> FloatArray:
    """The exponential coordinates ``ξ = (φ, ρ)`` of a motion: SciPy's ``RigidTransform.as_exp_coords``.

    ``φ`` is the rotation vector of ``r`` (as :func:`quaternio.to_rotvec`: the
    angle ``θ = ‖φ‖`` in ``[0, π]``, so ``dq`` and ``−dq`` give the same ``ξ``),
    and ``ρ = V(φ)⁻¹ t`` for the translation ``t``, with ``S = [φ]×``::

        V⁻¹ = I − S / 2 + k S²,   k = (1 − (θ/2) cot(θ/2)) / θ²

    so that the 4x4 matrix exponential of ``[S ρ; 0 0]`` is the motion's
    ``H``. Near ``θ = 0`` ``k`` is its Taylor series (``1/12 + θ²/720 + …``),
    so small rotations lose no digits; near ``θ = π`` nothing is singular. The
    identity gives ``0``; a pure translation ``(0, t)``; a zero ``r`` NaN, with
    a ``RuntimeWarning``. The inverse of :func:`from_exp_coords` for ``θ ≤ π``.

    Parameters
    ----------
    {dq}
    {out}

    Returns
    -------
    ndarray, shape (..., 6)
        ``(φ, ρ)``: the rotation vector, then ``ρ``.

    Examples
    --------
    >>> dq = from_rotation_translation([1, 0, 0, 1], [1, 0, 0])  # a quarter turn about z, then x
    >>> to_exp_coords(dq).round(6)
    array([ 0.      ,  0.      ,  1.570796,  0.785398, -0.785398,  0.      ])
    """
    return call(_gufuncs.dual_to_exp_coords, out, ("dq", dq))


@overload
def from_exp_coords(xi: ArrayLike, *, out: Out) -> Out: ...
@overload
def from_exp_coords(xi: UnknownFloat, *, out: None = None) -> Floats: ...
@overload
def from_exp_coords(xi: Float32In, *, out: None = None) -> Float32: ...
@overload
def from_exp_coords(xi: ArrayLike, *, out: None = None) -> Float64: ...
@fill(_gufuncs.dual_from_exp_coords)
def from_exp_coords(xi: ArrayLike, *, out: FloatArray | None = None) -> FloatArray:
    """The motion of exponential coordinates ``ξ = (φ, ρ)``: SciPy's ``RigidTransform.from_exp_coords``.

    The rotation is :func:`quaternio.from_rotvec` of ``φ`` and the translation
    ``t = V(φ) ρ``, with ``θ = ‖φ‖`` and ``S = [φ]×``::

        V = I + (1 − cos θ)/θ² S + (θ − sin θ)/θ³ S²

    the 4x4 matrix exponential of ``[S ρ; 0 0]``; in dual quaternions
    ``exp((φ + ε ρ) / 2)``. Near ``θ = 0`` the last coefficient is its Taylor
    series (``1/6 − θ²/120 + …``), so small rotations lose no digits. Any
    ``φ``, ``θ > π`` too; ``ξ = 0`` gives the identity.

    Parameters
    ----------
    xi : array_like, shape (..., 6)
        ``(φ, ρ)``: a rotation vector, then ``ρ``.
    {out}

    Returns
    -------
    ndarray, shape (..., 8)
        Unit dual quaternions ``(r, d)``, ``r`` as :func:`quaternio.from_rotvec` gives it.

    Examples
    --------
    >>> dq = from_exp_coords([0, 0, np.pi / 2, np.pi / 4, -np.pi / 4, 0])
    >>> to_rotation_translation(dq)[1].round(12)  # the translation
    array([1., 0., 0.])
    """
    return call(_gufuncs.dual_from_exp_coords, out, ("xi", xi))


@overload
def to_screw(
    dq: ArrayLike, *, out: tuple[Out, Out1, Out2, Out3]
) -> tuple[Out, Out1, Out2, Out3]: ...
@overload
def to_screw(
    dq: UnknownFloat, *, out: None = None
) -> tuple[Floats, Floats | np.floating[Any], Floats | np.floating[Any], Floats]: ...
@overload
def to_screw(
    dq: UnknownShape32, *, out: None = None
) -> tuple[Float32, Float32 | np.float32, Float32 | np.float32, Float32]: ...
@overload
def to_screw(dq: One32, *, out: None = None) -> tuple[Float32, np.float32, np.float32, Float32]: ...
@overload
def to_screw(dq: Batch32, *, out: None = None) -> tuple[Float32, Float32, Float32, Float32]: ...
@overload
def to_screw(
    dq: Float32In, *, out: None = None
) -> tuple[Float32, Float32 | np.float32, Float32 | np.float32, Float32]: ...
@overload
def to_screw(
    dq: UnknownShape, *, out: None = None
) -> tuple[Float64, Float64 | np.float64, Float64 | np.float64, Float64]: ...
@overload
def to_screw(dq: One, *, out: None = None) -> tuple[Float64, np.float64, np.float64, Float64]: ...
@overload
def to_screw(dq: Batch, *, out: None = None) -> tuple[Float64, Float64, Float64, Float64]: ...
@overload
def to_screw(
    dq: ArrayLike, *, out: None = None
) -> tuple[Float64, Float64 | np.float64, Float64 | np.float64, Float64]: ...
@fill(_gufuncs.dual_to_screw)
def to_screw(
    dq: ArrayLike,
    *,
    out: tuple[FloatArray, FloatArray, FloatArray, FloatArray] | None = None,
) -> tuple[FloatArray, FloatArray | np.floating[Any], FloatArray | np.floating[Any], FloatArray]:
    """The screw of a motion: a turn by ``angle`` about a line, and a shift by ``pitch`` along it.

    Chasles' theorem: every rigid motion is a rotation about a line (the screw
    axis) followed by a translation along it. The line is given in Plücker
    coordinates: its unit direction ``axis`` ``l`` and its moment ``m = p × l``
    for any point ``p`` on it (``l · m = 0``). ``angle`` in ``[0, π]`` and
    ``axis`` are those of :func:`quaternio.to_axis_angle` of ``r``; with the
    translation ``t``::

        pitch = t · l,   m = (t × l + cot(angle/2) (t − pitch l)) / 2

    ``pitch`` is the advance along the axis, a length, as in the dual-quaternion
    literature (Kavan et al. 2008: ``dq = cos(θ̂/2) + sin(θ̂/2) (l + ε m)`` with
    the dual angle ``θ̂ = angle + ε pitch``); the pitch as length per radian is
    ``pitch / angle``. Degenerate motions have these answers:

    * pure translation (``angle = 0``, ``t ≠ 0``): no rotation axis; ``axis =
      t / ‖t‖``, ``pitch = ‖t‖``, ``moment = 0``;
    * identity: ``angle = 0``, ``pitch = 0``, ``axis = (1, 0, 0)`` (as
      :func:`quaternio.to_axis_angle` gives it), ``moment = 0``;
    * half-turn (``angle = π``): ``axis`` and ``−axis`` are the same turn; this
      gives :func:`quaternio.to_axis_angle`'s, and ``cot(π/2) = 0``.

    Near ``angle = 0`` with ``t`` not along the axis the line lies far away
    (``‖m‖`` grows as ``1/angle``): the screw is ill-conditioned there, as any
    computation of it is. A zero ``r`` gives NaN, with a ``RuntimeWarning``.
    The inverse of :func:`from_screw`.

    Parameters
    ----------
    {dq}
    {out}

    Returns
    -------
    axis : ndarray, shape (..., 3)
        The unit direction ``l`` of the screw axis.
    angle : ndarray, shape (...)
        The rotation angle about it, in ``[0, π]``, radians.
    pitch : ndarray, shape (...)
        The translation along it, a length.
    moment : ndarray, shape (..., 3)
        The moment ``p × l`` of the axis, perpendicular to ``l``.

    Examples
    --------
    >>> dq = from_rotation_translation([1, 0, 0, 1], [1, 1, 2])  # quarter turn about z, then shift
    >>> axis, angle, pitch, moment = to_screw(dq)
    >>> axis, angle.round(6), pitch, moment.round(12)  # about the line x = 0, y = 1, rising 2
    (array([0., 0., 1.]), np.float64(1.570796), np.float64(2.0), array([1., 0., 0.]))
    """
    axis, angle, pitch, moment = call(_gufuncs.dual_to_screw, out, ("dq", dq))
    return axis, angle, pitch, moment


@overload
def from_screw(
    axis: ArrayLike, angle: ArrayLike, pitch: ArrayLike, moment: ArrayLike, *, out: Out
) -> Out: ...
@overload
def from_screw(
    axis: UnknownFloat, angle: ArrayLike, pitch: ArrayLike, moment: ArrayLike, *, out: None = None
) -> Floats: ...
@overload
def from_screw(
    axis: ArrayLike, angle: ArrayLike, pitch: ArrayLike, moment: UnknownFloat, *, out: None = None
) -> Floats: ...
@overload
def from_screw(
    axis: ArrayLike, angle: np.float64, pitch: ArrayLike, moment: ArrayLike, *, out: None = None
) -> Float64: ...
@overload
def from_screw(
    axis: ArrayLike, angle: ArrayLike, pitch: np.float64, moment: ArrayLike, *, out: None = None
) -> Float64: ...
@overload
def from_screw(
    axis: Float32In, angle: Float32Weak, pitch: Float32Weak, moment: Float32In, *, out: None = None
) -> Float32: ...
@overload
def from_screw(
    axis: ArrayLike, angle: ArrayLike, pitch: ArrayLike, moment: ArrayLike, *, out: None = None
) -> Float64: ...
@fill(_gufuncs.dual_from_screw)
def from_screw(
    axis: ArrayLike,
    angle: ArrayLike,
    pitch: ArrayLike,
    moment: ArrayLike,
    *,
    out: FloatArray | None = None,
) -> FloatArray:
    """The screw motion: a turn by ``angle`` about a line, and a shift by ``pitch`` along it.

    The line has the direction ``l = axis / ‖axis‖`` and the moment ``m``, the
    part of ``moment`` perpendicular to ``l`` (a part along ``l`` belongs to no
    line and is dropped), so it passes through ``p = l × m``. With
    ``s, c = sin, cos(angle/2)`` and ``h = pitch / 2``::

        r = (c, s l),   d = (−h s, s m + h c l)

    the motion ``x ↦ R (x − p) + p + pitch l``. ``pitch`` is a length (the
    advance along the axis), not per radian: see :func:`to_screw`. Any angle
    and pitch; a zero or infinite ``axis`` has no direction: NaN, with a
    ``RuntimeWarning``. The inverse of :func:`to_screw`.

    Parameters
    ----------
    axis : array_like, shape (..., 3)
        The direction of the screw axis; normalized here.
    angle : array_like, shape (...)
        The rotation angle about it, radians. ``angle`` and ``pitch`` broadcast
        against the batch shape of ``axis`` and ``moment``: axes ``(N, 3)`` take
        ``(N,)`` or scalars. Shapes ``(N, 1)`` beside axes ``(N, 3)`` are refused
        with a ``ValueError``: write ``angle[..., 0]``, or ``axis[None]`` and
        ``moment[None]`` (every batched vector operand) for the deliberate outer
        product.
    pitch : array_like, shape (...)
        The translation along it.
    moment : array_like, shape (..., 3)
        The moment ``p × l`` of the axis for a point ``p`` on it.
    {out}

    Returns
    -------
    ndarray, shape (..., 8)
        Unit dual quaternions ``(r, d)``.

    Examples
    --------
    >>> dq = from_screw([0, 0, 2], np.pi / 2, 2, [1, 0, 0])  # the line x = 0, y = 1
    >>> transform(dq, [0, 1, 0]).round(12)  # a point of the axis only rises
    array([0., 1., 2.])
    """
    return call(
        _gufuncs.dual_from_screw,
        out,
        ("axis", axis),
        ("angle", angle),
        ("pitch", pitch),
        ("moment", moment),
    )


@overload
def sclerp(a: ArrayLike, b: ArrayLike, t: ArrayLike, *, out: Out) -> Out: ...
@overload
def sclerp(a: UnknownFloat, b: ArrayLike, t: ArrayLike, *, out: None = None) -> Floats: ...
@overload
def sclerp(a: ArrayLike, b: UnknownFloat, t: ArrayLike, *, out: None = None) -> Floats: ...
@overload
def sclerp(a: ArrayLike, b: ArrayLike, t: np.float64, *, out: None = None) -> Float64: ...
@overload
def sclerp(a: Float32In, b: Float32In, t: Float32Weak, *, out: None = None) -> Float32: ...
@overload
def sclerp(a: ArrayLike, b: ArrayLike, t: ArrayLike, *, out: None = None) -> Float64: ...
@fill(_gufuncs.dual_sclerp)
def sclerp(
    a: ArrayLike, b: ArrayLike, t: ArrayLike, *, out: FloatArray | None = None
) -> FloatArray:
    """Screw linear interpolation ``a (a⁻¹ b)ᵗ``: the constant screw motion from ``a`` to ``b``.

    Both are read as :func:`normalize` makes them unit. The relative motion
    ``a⁻¹ b`` is taken in its exponential coordinates (:func:`to_exp_coords`,
    whose angle in ``[0, π]`` picks the sign of ``a⁻¹ b`` with ``w ≥ 0``: the
    shorter of the two paths), scaled by ``t`` and mapped back
    (:func:`from_exp_coords`)::

        sclerp(a, b, t) = a exp(t log(a⁻¹ b))

    so the motion turns at a constant rate about one fixed screw axis and
    advances along it at a constant rate. ``t = 0`` gives ``normalize(a)`` (``a``
    itself, to rounding, for a unit ``a``), ``t = 1`` gives ``b`` or ``−b`` (the
    same motion), to rounding; a pure translation between them moves
    linearly in ``t``, a pure rotation is :func:`quaternio.slerp` about its fixed
    axis. ``t`` outside ``[0, 1]`` extrapolates. Where ``a`` and ``b`` are a
    half-turn apart the shorter path is not determined; this takes the one of
    :func:`to_exp_coords`. The result is a unit dual quaternion.

    Parameters
    ----------
    a, b : array_like, shape (..., 8)
        Dual quaternions ``(r, d)``, the motions at ``t = 0`` and ``t = 1``.
    t : array_like, shape (...)
        Where to interpolate; leading axes of all three broadcast.
    {out}

    Returns
    -------
    ndarray, shape (..., 8)

    Examples
    --------
    >>> a = from_rotation_translation([1, 0, 0, 0], [0, 0, 0])
    >>> b = from_rotation_translation([0, 0, 0, 1], [0, 0, 2])  # half-turn about z, rising 2
    >>> half = sclerp(a, b, 0.5)
    >>> q, t = to_rotation_translation(half)
    >>> q.round(6), t.round(12)  # a quarter turn, half way up
    (array([0.707107, 0.      , 0.      , 0.707107]), array([0., 0., 1.]))
    """
    return call(_gufuncs.dual_sclerp, out, ("a", a), ("b", b), ("t", t))


@overload
def blend(dqs: ArrayLike, weights: ArrayLike, *, out: Out) -> Out: ...
@overload
def blend(dqs: UnknownFloat, weights: ArrayLike, *, out: None = None) -> Floats: ...
@overload
def blend(dqs: ArrayLike, weights: UnknownFloat, *, out: None = None) -> Floats: ...
@overload
def blend(dqs: Float32In, weights: Float32In, *, out: None = None) -> Float32: ...
@overload
def blend(dqs: ArrayLike, weights: ArrayLike, *, out: None = None) -> Float64: ...
@fill(_gufuncs.dual_blend)
def blend(dqs: ArrayLike, weights: ArrayLike, *, out: FloatArray | None = None) -> FloatArray:
    """Dual-quaternion linear blending of ``k`` motions: the skinning of Kavan et al.

    ``normalize(Σᵢ wᵢ sᵢ dqᵢ)`` with ``sᵢ = ±1`` the sign of ``r₀ · rᵢ`` (``+1``
    where it is 0), so that every motion counts on the side of the first one
    (``dq`` and ``−dq`` are the same motion); the result is normalized as
    :func:`normalize` does (Kavan, Collins, Žára and O'Sullivan, "Geometric
    skinning with approximate dual quaternion blending", ACM Trans. Graphics
    27(4), 2008). The blend of rigid motions is a rigid motion (unlike blended
    matrices, which shrink and shear), it does not depend on the signs of the
    inputs, ``k`` copies of one motion blend to that motion, and two motions
    with equal weights blend to the midpoint of their screw motion
    (:func:`sclerp` at ``t = ½``; other weights only approximate it). A
    positive common factor of the weights changes nothing.

    The inputs are taken as they are: unit dual quaternions, as skinning holds
    its bones (normalize the bones once with :func:`normalize`, not once per
    vertex). An input that is not unit counts in proportion to the norm of its
    real part, as if its weight were that much larger.

    In skinning, ``dqs`` holds the bone transforms acting on a vertex and
    ``weights`` its bone weights; leading axes broadcast, so ``k`` bones of
    shape ``(k, 8)`` blend over the ``(n, k)`` weights of ``n`` vertices, and
    :func:`transform` then moves each vertex by its blend.

    Any real weights are accepted, negative ones too (the blend is linear in
    them; convex weights, non-negative and summing to 1, are the usual
    skinning weights). Degenerate cases: no motions (``k = 0``) raises
    ``ValueError`` (the gufunc called directly gives NaN with a
    ``RuntimeWarning``); all weights zero, weights for which the sum's real
    part cancels to zero and an infinite weight give NaN with a
    ``RuntimeWarning``. Near such
    a cancellation the blend is ill-conditioned, and where ``r₀ · rᵢ`` is near
    0 (rotations half a turn apart) the sign, and so the blend, jumps.

    Parameters
    ----------
    dqs : array_like, shape (..., k, 8)
        The unit dual quaternions ``(r, d)`` to blend, ``k`` per item.
    weights : array_like, shape (..., k)
        Their weights; leading axes broadcast with those of ``dqs``.
    {out}

    Returns
    -------
    ndarray, shape (..., 8)
        Unit dual quaternions.

    Examples
    --------
    >>> shifts = [[1, 0, 0, 0, 0, 1, 0, 0], [1, 0, 0, 0, 0, 0, 1, 0]]  # 2 along x, 2 along y
    >>> to_rotation_translation(blend(shifts, [0.5, 0.5]))[1]
    array([1., 1., 0.])
    >>> turns = from_rotation_translation(from_axis_angle([0, 0, 1], [0, 90], degrees=True), [0, 0, 0])
    >>> half = blend(turns * [[1], [-1]], [1, 1])  # either sign of each
    >>> bool(np.allclose(half[:4], from_axis_angle([0, 0, 1], 45, degrees=True)))
    True
    """
    array = as_array("dqs", dqs)
    check_core("dqs", array, ("k", 8))
    k = array.shape[-2]
    if isinstance(k, int) and k == 0:
        raise ValueError("dqs holds no motions to blend (k = 0)")
    return call(_gufuncs.dual_blend, out, ("dqs", array), ("weights", weights))


@overload
def mean(
    dq: ArrayLike,
    weights: ArrayLike | None = None,
    axis: int | tuple[int, ...] | None = None,
    *,
    out: Out,
) -> Out: ...
@overload
def mean(
    dq: UnknownFloat,
    weights: ArrayLike | None = None,
    axis: int | tuple[int, ...] | None = None,
    *,
    out: None = None,
) -> Floats: ...
@overload
def mean(
    dq: Float32In,
    weights: Float32In | None = None,
    axis: int | tuple[int, ...] | None = None,
    *,
    out: None = None,
) -> Float32: ...
@overload
def mean(
    dq: ArrayLike,
    weights: ArrayLike | None = None,
    axis: int | tuple[int, ...] | None = None,
    *,
    out: None = None,
) -> Float64: ...
@fill(_gufuncs.dual_mean)
def mean(
    dq: ArrayLike,
    weights: ArrayLike | None = None,
    axis: int | tuple[int, ...] | None = None,
    *,
    out: FloatArray | None = None,
) -> FloatArray:
    """The mean of rigid motions: SciPy's ``RigidTransform.mean``.

    The rotation is the chordal L2 mean of the rotations, as
    :func:`quaternio.mean` computes it (the unit quaternion maximizing
    ``Σ wᵢ (m · r̂ᵢ)²``, canonical: ``w ≥ 0``), and the translation is the
    weighted mean ``Σ wᵢ tᵢ / Σ wᵢ`` of the translations ``tᵢ`` (as
    :func:`to_rotation_translation` reads them); the result is the unit dual
    quaternion of the two. It does not depend on the sign of any ``dqᵢ``.
    Computed in double for float32 input too, and rounded once.

    ``axis`` and ``weights`` work as in :func:`quaternio.mean`: ``axis``
    chooses the batch axes to average over (an int or a tuple, negative
    counting from the last batch axis; never the dual quaternion axis), None
    all of them; ``weights`` broadcast against the batch shape of ``dq``. The
    axes averaged over become the core dimension ``n`` of one gufunc call
    ``(n,8),(n)->(8)``, so a Dask array stays lazy.

    Degenerate cases: no motions (an axis of length 0) and negative weights
    raise ``ValueError`` (in a Dask array, or in the gufunc called directly, a
    negative weight gives NaN with a ``RuntimeWarning``); all weights zero, an
    infinite weight and a zero real part give NaN with a ``RuntimeWarning``.
    Where the mean rotation is not unique (see :func:`quaternio.mean`) one of
    the optimal rotations is returned, with the mean translation.

    Parameters
    ----------
    {dq}
    weights : array_like, optional
        Non-negative weights, broadcast against the batch shape of ``dq`` (one
        per motion); equal weights by default.
    axis : int or tuple of int, optional
        The batch axes to average over (of the batch shape ``dq`` and
        ``weights`` broadcast to); all of them by default.
    {out}

    Returns
    -------
    ndarray, shape (..., 8)
        The batch axes not averaged over, then the unit dual quaternion.

    Examples
    --------
    >>> q = from_axis_angle([0, 0, 1], [10, 30], degrees=True)
    >>> dq = from_rotation_translation(q, [[0, 0, 0], [2, 4, 0]])
    >>> rotation, translation = to_rotation_translation(mean(dq))
    >>> bool(np.allclose(rotation, from_axis_angle([0, 0, 1], 20, degrees=True)))
    True
    >>> translation.round(12)
    array([1., 2., 0.])
    >>> to_rotation_translation(mean(dq, weights=[3, 1]))[1].round(12)
    array([0.5, 1. , 0. ])
    """
    array, w = gathered("dq", dq, 8, weights, axis, "motions")
    return call(_gufuncs.dual_mean, out, ("dq", array), ("weights", w))
