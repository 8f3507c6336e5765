"""The algebra family: the Hamilton product, conjugate, norm, normalization,
inverse and canonical sign (kernels: ``_core/kernels/algebra.hpp``; gufunc
table: ``_core/algebra.cpp``; tests: ``tests/test_algebra.py``).

The conventions every function shares are in ``quaternio``'s module docstring.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from . import _gufuncs
from ._docstrings import fill
from ._validation import FloatArray, call

__all__ = [
    "canonical",
    "conj",
    "inv",
    "mul",
    "norm",
    "normalize",
]


@fill(_gufuncs.mul)
def mul(p: ArrayLike, q: ArrayLike, *, out: FloatArray | None = None) -> FloatArray:
    """Hamilton product ``p q``.

    ``p q = [s₁s₂ − u₁·u₂] + [s₁u₂ + s₂u₁ + u₁×u₂]`` for ``p = (s₁, u₁)`` and
    ``q = (s₂, u₂)``. Not commutative: ``i j = k`` but ``j i = −k``. As rotations,
    ``p q`` applies ``q`` first, then ``p``.

    Parameters
    ----------
    p, q : array_like, shape (..., 4)
        Quaternions ``(w, x, y, z)``; leading axes broadcast.
    {out}

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    >>> mul([0, 1, 0, 0], [0, 0, 1, 0])  # i j = k
    array([0., 0., 0., 1.])
    """
    return call(_gufuncs.mul, out, ("p", p), ("q", q))


@fill(_gufuncs.conj)
def conj(q: ArrayLike, *, out: FloatArray | None = None) -> FloatArray:
    """Conjugate ``q̄ = (s, −u)``; the inverse rotation for a unit quaternion.

    Parameters
    ----------
    {q}
    {out}

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    >>> conj([1, 2, 3, 4])
    array([ 1., -2., -3., -4.])
    """
    return call(_gufuncs.conj, out, ("q", q))


@fill(_gufuncs.norm)
def norm(q: ArrayLike, *, out: FloatArray | None = None) -> FloatArray | np.floating[Any]:
    """Euclidean norm ``‖q‖ = √(q q̄) = √(w² + x² + y² + z²)``.

    This is the length, not its square (which some libraries call "norm").
    Components near the overflow or underflow limit (1e±300 in float64) are
    rescaled by a power of two before squaring, so the result is within 2 ulps
    for every finite ``q`` (measured against mpmath in the test suite).

    Parameters
    ----------
    {q}
    {out}

    Returns
    -------
    ndarray, shape (...), or numpy.floating
        A NumPy scalar (``np.float64`` or ``np.float32``) for a single quaternion.

    Examples
    --------
    >>> float(norm([1, 2, 2, 4]))
    5.0
    """
    return call(_gufuncs.norm, out, ("q", q))


@fill(_gufuncs.normalize)
def normalize(q: ArrayLike, *, out: FloatArray | None = None) -> FloatArray:
    """The versor ``q / ‖q‖``.

    The zero quaternion has no direction: NaN, with an "invalid value"
    ``RuntimeWarning``.

    Parameters
    ----------
    {q}
    {out}

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    >>> normalize([0, 3, 0, 4])
    array([0. , 0.6, 0. , 0.8])
    """
    return call(_gufuncs.normalize, out, ("q", q))


@fill(_gufuncs.inv)
def inv(q: ArrayLike, *, out: FloatArray | None = None) -> FloatArray:
    """Inverse ``q⁻¹ = q̄ / ‖q‖²``, so that ``q q⁻¹ = q⁻¹ q = 1``.

    For a unit quaternion this is the conjugate. The zero quaternion has no
    inverse: NaN, with an "invalid value" ``RuntimeWarning``.

    Parameters
    ----------
    {q}
    {out}

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    >>> inv([0, 2, 0, 0])
    array([ 0. , -0.5, -0. , -0. ])
    """
    return call(_gufuncs.inv, out, ("q", q))


@fill(_gufuncs.canonical)
def canonical(q: ArrayLike, *, out: FloatArray | None = None) -> FloatArray:
    """The same rotation with ``w ≥ 0``: ``q`` or ``−q``, as SciPy's canonical form.

    ``q`` and ``−q`` are one rotation; this picks the one with a positive scalar
    part, and for ``w = 0`` (a rotation by π) the one whose first non-zero
    component of ``x, y, z`` is positive, so that ``canonical(q) ==
    canonical(-q)`` always (``−0`` counts as zero). The norm is unchanged: this is
    a choice of sign, not a normalization. NaN stays NaN, quietly.

    Parameters
    ----------
    {q}
    {out}

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    >>> canonical([-1, 0, 0, 0])
    array([ 1., -0., -0., -0.])
    >>> canonical([0, 0, -1, 0])
    array([-0., -0.,  1., -0.])
    """
    return call(_gufuncs.canonical, out, ("q", q))
