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

from numpy.typing import ArrayLike

from . import _gufuncs
from ._docstrings import fill
from ._validation import FloatArray, call

__all__ = [
    "conj",
    "from_homogeneous",
    "from_rotation_translation",
    "inv",
    "mul",
    "normalize",
    "to_homogeneous",
    "to_rotation_translation",
    "transform",
]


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


@fill(_gufuncs.dual_to_rotation_translation)
def to_rotation_translation(dq: ArrayLike) -> tuple[FloatArray, FloatArray]:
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
    dq : array_like, shape (..., 8)
        Dual quaternions ``(r, d)``.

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
    q, t = call(_gufuncs.dual_to_rotation_translation, None, ("dq", dq))
    return q, t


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


@fill(_gufuncs.dual_conj)
def conj(dq: ArrayLike, *, out: FloatArray | None = None) -> FloatArray:
    """The quaternion conjugate of each part, ``r̄ + ε d̄``: the inverse of a unit motion.

    Exact (only signs change). Of the conjugates of dual quaternions this is
    the one for which ``dq conj(dq) = ‖r‖² + ε 2 (r·d)``, 1 for a unit ``dq``;
    use :func:`inv` for any other.

    Parameters
    ----------
    dq : array_like, shape (..., 8)
        Dual quaternions ``(r, d)``.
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


@fill(_gufuncs.dual_inv)
def inv(dq: ArrayLike, *, out: FloatArray | None = None) -> FloatArray:
    """The inverse ``(r + ε d)⁻¹ = r⁻¹ − ε r⁻¹ d r⁻¹``: ``mul(dq, inv(dq))`` is the identity.

    Defined for every ``r ≠ 0``, unit or not; for a unit dual quaternion it is
    :func:`conj`, the inverse motion ``p ↦ Rᵀ (p − t)``. A zero ``r`` gives NaN,
    with a ``RuntimeWarning``.

    Parameters
    ----------
    dq : array_like, shape (..., 8)
        Dual quaternions ``(r, d)``.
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
    dq : array_like, shape (..., 8)
        Dual quaternions ``(r, d)``.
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


@fill(_gufuncs.dual_to_homogeneous)
def to_homogeneous(dq: ArrayLike, *, out: FloatArray | None = None) -> FloatArray:
    """The 4x4 homogeneous transform ``H = [R t; 0 0 0 1]`` of a motion.

    ``H @ (p, 1) = (R p + t, 1)``; :func:`quaternio.to_homogeneous` of the
    rotation and translation of :func:`to_rotation_translation`. SciPy's
    ``RigidTransform.as_matrix``. A zero ``r`` gives NaN in ``R`` and ``t``,
    with a ``RuntimeWarning``; the last row stays ``(0, 0, 0, 1)``.

    Parameters
    ----------
    dq : array_like, shape (..., 8)
        Dual quaternions ``(r, d)``.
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
