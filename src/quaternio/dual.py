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
from ._conversions import from_axis_angle  # noqa: F401  (the doctests use it)
from ._docstrings import fill
from ._estimation import gathered
from ._validation import FloatArray, as_array, call, check_core

__all__ = [
    "blend",
    "conj",
    "from_homogeneous",
    "from_rotation_translation",
    "inv",
    "mean",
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
    ``RigidTransform.from_components(t, Rotation)`` as a dual quaternion. A zero
    ``q`` is no rotation: NaN, with a ``RuntimeWarning``.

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
    unit; a zero ``r`` gives NaN, with a ``RuntimeWarning``.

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
    ``RigidTransform``. Not commutative.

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
    components; a zero ``r`` gives NaN, with a ``RuntimeWarning``.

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
    matrix once per call's loop, so the cost per point is a 3x3 product.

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
    rotation and translation of :func:`to_rotation_translation`.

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
    ``(0, 0, 0, 1)`` is not a rigid motion: NaN, with a ``RuntimeWarning``
    (quietly where it holds NaN). SciPy's ``RigidTransform.from_matrix``.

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


@fill(_gufuncs.dual_blend)
def blend(dqs: ArrayLike, weights: ArrayLike, *, out: FloatArray | None = None) -> FloatArray:
    """Dual-quaternion linear blending of ``k`` motions: the skinning of Kavan et al.

    ``normalize(Σᵢ wᵢ sᵢ ûᵢ)`` with ``ûᵢ = normalize(dqsᵢ)`` and ``sᵢ = ±1`` the
    sign of ``r̂₀ · r̂ᵢ`` (``+1`` where it is 0), so that every motion counts on
    the side of the first one (``dq`` and ``−dq`` are the same motion); the
    result is normalized as :func:`normalize` does (Kavan, Collins, Žára and
    O'Sullivan, "Geometric skinning with approximate dual quaternion
    blending", ACM Trans. Graphics 27(4), 2008). The blend of rigid motions is
    a rigid motion (unlike blended matrices, which shrink and shear), it does
    not depend on the signs of the inputs, ``k`` copies of one motion blend to
    that motion, and two motions with equal weights blend to the midpoint of
    their screw motion (:func:`sclerp` at ``t = ½``; other weights only
    approximate it). Each input is read as :func:`normalize` makes it unit, so
    the weights alone say how much each motion counts; a positive common
    factor of the weights changes nothing.

    In skinning, ``dqs`` holds the bone transforms acting on a vertex and
    ``weights`` its bone weights; leading axes broadcast, so ``k`` bones of
    shape ``(k, 8)`` blend over the ``(n, k)`` weights of ``n`` vertices, and
    :func:`transform` then moves each vertex by its blend.

    Any real weights are accepted, negative ones too (the blend is linear in
    them; convex weights, non-negative and summing to 1, are the usual
    skinning weights). Degenerate cases: no motions (``k = 0``) raises
    ``ValueError`` (the gufunc called directly gives NaN with a
    ``RuntimeWarning``); all weights zero, weights for which the sum's real
    part cancels to zero, an infinite weight and a motion with a zero real
    part give NaN with a ``RuntimeWarning``. Near such
    a cancellation the blend is ill-conditioned, and where ``r̂₀ · r̂ᵢ`` is near
    0 (rotations half a turn apart) the sign, and so the blend, jumps.

    Parameters
    ----------
    dqs : array_like, shape (..., k, 8)
        The motions ``(r, d)`` to blend, ``k`` per item.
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
    dq : array_like, shape (..., 8)
        Dual quaternions ``(r, d)``.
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
