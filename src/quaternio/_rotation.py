"""The rotation family: rotating vectors (the quaternion sandwich, Rodrigues'
formula) and interpolating rotations (kernels: ``_core/kernels/rotation.hpp``;
gufunc table: ``_core/rotation.cpp``; tests: ``tests/test_rotation.py``).
"""

from __future__ import annotations

from numpy.typing import ArrayLike

from . import _gufuncs
from ._conversions import from_axis_angle  # noqa: F401  (the doctests use it)
from ._docstrings import fill
from ._validation import FloatArray, call

__all__ = [
    "rodrigues",
    "rotate",
    "slerp",
]


@fill(_gufuncs.rotate)
def rotate(q: ArrayLike, v: ArrayLike, *, out: FloatArray | None = None) -> FloatArray:
    """Rotate vectors: ``v' = q v q⁻¹``, with ``v`` as the pure quaternion (0, v).

    Valid for any non-zero ``q``, unit or not: the result is the rotation by
    ``q / ‖q‖`` and equals ``to_matrix(q) @ v``. Evaluated by normalizing
    ``q`` to ``(w, u)`` first, then ``v + 2 (w t + u × t)`` with ``t = u × v``:
    the sandwich product expanded (15 multiplications instead of two Hamilton
    products), with every intermediate the size of ``v``, so no ``q`` of any
    magnitude overflows.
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


@fill(_gufuncs.rodrigues)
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
    return call(
        _gufuncs.rodrigues,
        out,
        ("v", v),
        ("axis", axis),
        ("angle", angle),
        degrees_at=2 if degrees else None,
    )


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
