# mypy: disable-error-code="overload-overlap"
# (Each float32 overload is narrower than the float64 one after it, by design: see _typing.)
"""The algebra family: the Hamilton product, conjugate, norm, normalization,
inverse, canonical sign, exponential, logarithm and real power (kernels: ``_core/kernels/algebra.hpp``; gufunc
table: ``_core/algebra.cpp``; tests: ``tests/test_algebra.py``).

The conventions every function shares are in ``quaternio``'s module docstring.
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
    UnknownFloat,
    UnknownShape,
    UnknownShape32,
)
from ._validation import FloatArray, call

__all__ = [
    "canonical",
    "conj",
    "exp",
    "inv",
    "log",
    "mul",
    "norm",
    "normalize",
    "power",
]


@overload
def mul(p: ArrayLike, q: ArrayLike, *, out: Out) -> Out: ...
@overload
def mul(p: UnknownFloat, q: ArrayLike, *, out: None = None) -> Floats: ...
@overload
def mul(p: ArrayLike, q: UnknownFloat, *, out: None = None) -> Floats: ...
@overload
def mul(p: Float32In, q: Float32In, *, out: None = None) -> Float32: ...
@overload
def mul(p: ArrayLike, q: ArrayLike, *, out: None = None) -> Float64: ...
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


@overload
def conj(q: ArrayLike, *, out: Out) -> Out: ...
@overload
def conj(q: UnknownFloat, *, out: None = None) -> Floats: ...
@overload
def conj(q: Float32In, *, out: None = None) -> Float32: ...
@overload
def conj(q: ArrayLike, *, out: None = None) -> Float64: ...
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


@overload
def norm(q: ArrayLike, *, out: Out) -> Out: ...
@overload
def norm(q: UnknownFloat, *, out: None = None) -> Floats | np.floating[Any]: ...
@overload
def norm(q: UnknownShape32, *, out: None = None) -> Float32 | np.float32: ...
@overload
def norm(q: One32, *, out: None = None) -> np.float32: ...
@overload
def norm(q: Batch32, *, out: None = None) -> Float32: ...
@overload
def norm(q: Float32In, *, out: None = None) -> Float32 | np.float32: ...
@overload
def norm(q: UnknownShape, *, out: None = None) -> Float64 | np.float64: ...
@overload
def norm(q: One, *, out: None = None) -> np.float64: ...
@overload
def norm(q: Batch, *, out: None = None) -> Float64: ...
@overload
def norm(q: ArrayLike, *, out: None = None) -> Float64 | np.float64: ...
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


@overload
def normalize(q: ArrayLike, *, out: Out) -> Out: ...
@overload
def normalize(q: UnknownFloat, *, out: None = None) -> Floats: ...
@overload
def normalize(q: Float32In, *, out: None = None) -> Float32: ...
@overload
def normalize(q: ArrayLike, *, out: None = None) -> Float64: ...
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


@overload
def inv(q: ArrayLike, *, out: Out) -> Out: ...
@overload
def inv(q: UnknownFloat, *, out: None = None) -> Floats: ...
@overload
def inv(q: Float32In, *, out: None = None) -> Float32: ...
@overload
def inv(q: ArrayLike, *, out: None = None) -> Float64: ...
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


@overload
def canonical(q: ArrayLike, *, out: Out) -> Out: ...
@overload
def canonical(q: UnknownFloat, *, out: None = None) -> Floats: ...
@overload
def canonical(q: Float32In, *, out: None = None) -> Float32: ...
@overload
def canonical(q: ArrayLike, *, out: None = None) -> Float64: ...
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


@overload
def exp(q: ArrayLike, *, out: Out) -> Out: ...
@overload
def exp(q: UnknownFloat, *, out: None = None) -> Floats: ...
@overload
def exp(q: Float32In, *, out: None = None) -> Float32: ...
@overload
def exp(q: ArrayLike, *, out: None = None) -> Float64: ...
@fill(_gufuncs.exp)
def exp(q: ArrayLike, *, out: FloatArray | None = None) -> FloatArray:
    """The exponential ``exp(q) = e^w (cos ‖u‖, sin ‖u‖ u/‖u‖)`` of ``q = (w, u)``.

    For any quaternion, not only unit ones: ``q`` lies in the complex plane of
    1 and ``n = u/‖u‖`` (``n² = −1``), and this is the complex exponential
    there, so on ``(w, x, 0, 0)`` it is ``np.exp(w + 1j*x)`` written as a
    quaternion. Of a pure quaternion ``(0, v)`` it is the unit quaternion
    ``(cos ‖v‖, sin ‖v‖ v/‖v‖)``, the rotation by ``2‖v‖`` about ``v``
    (:func:`from_rotvec` of ``2v``). ``sin ‖u‖ / ‖u‖`` is 1 at ``u = 0`` and
    multiplies ``u`` itself, so tiny vector parts are exact, and ``‖u‖`` is
    taken without overflow.

    A zero component of ``u`` stays that zero (as C's ``cexp(w + 0i)``), so the
    exponential of a real ``w`` is ``(e^w, 0, 0, 0)``; where ``e^w`` overflows
    the result is infinite with an "overflow" ``RuntimeWarning``, as for
    ``np.exp``. An infinite vector part (or one longer than the largest float)
    has no sine: NaN, with an "invalid value" warning. NaN stays NaN, quietly.

    Parameters
    ----------
    {q}
    {out}

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    >>> exp([0, 0, 0, np.pi / 2]).round(12)  # exp(kπ/2) = k
    array([0., 0., 0., 1.])
    >>> exp([1, 0, 0, 0])
    array([2.71828183, 0.        , 0.        , 0.        ])
    """
    return call(_gufuncs.exp, out, ("q", q))


@overload
def log(q: ArrayLike, *, out: Out) -> Out: ...
@overload
def log(q: UnknownFloat, *, out: None = None) -> Floats: ...
@overload
def log(q: Float32In, *, out: None = None) -> Float32: ...
@overload
def log(q: ArrayLike, *, out: None = None) -> Float64: ...
@fill(_gufuncs.log)
def log(q: ArrayLike, *, out: FloatArray | None = None) -> FloatArray:
    """The principal logarithm ``log(q) = (ln ‖q‖, θ u/‖u‖)``, ``θ = atan2(‖u‖, w)``.

    For any non-zero quaternion, the inverse of :func:`exp`: ``exp(log(q)) ==
    q`` to rounding, with ``θ`` in ``[0, π]`` (so ``log(exp(p)) == p`` where
    the vector part of ``p`` is shorter than π). On ``(w, x, 0, 0)`` it is
    ``np.log(w + 1j*x)`` as a quaternion, signed zeros included. For a unit
    quaternion ``(cos θ, sin θ n)`` it is the pure quaternion ``(0, θ n)``:
    half the rotation vector (:func:`to_rotvec` gives ``2θ n`` for ``θ ≤
    π/2``; this keeps ``q``'s sign, so ``log(-q)`` differs from ``log(q)``).

    ``ln ‖q‖`` is computed as ``½ log1p(‖q‖² − 1)`` near ``‖q‖ = 1``, which
    keeps it accurate for quaternions close to the unit sphere, and without
    overflow or underflow for any finite ``q``.

    Degenerate input: ``log(0) = (−inf, 0, 0, 0)`` with a "divide by zero"
    ``RuntimeWarning``, as ``np.log(0)``. A negative real ``(w < 0, 0, 0, 0)``
    has every ``(ln|w|, π n)`` with a unit ``n`` as a logarithm; this returns
    ``(ln|w|, ±π, 0, 0)``, the sign of ``x``'s zero (``π`` for ``+0``), which
    is NumPy's ``np.log(w ± 0j)``. An infinite ``w`` with a finite vector part
    gives ``(inf, θ n)`` with ``θ`` 0 or π; an infinite component of the
    vector part gives a NaN vector part with an "invalid value" warning. NaN
    stays NaN, quietly.

    Parameters
    ----------
    {q}
    {out}

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    >>> log([0, 0, 0, 1]) / np.pi  # log k = kπ/2
    array([0. , 0. , 0. , 0.5])
    >>> log([-1, 0, 0, 0]) / np.pi
    array([0., 1., 0., 0.])
    """
    return call(_gufuncs.log, out, ("q", q))


@overload
def power(q: ArrayLike, t: ArrayLike, *, out: Out) -> Out: ...
@overload
def power(q: UnknownFloat, t: ArrayLike, *, out: None = None) -> Floats: ...
@overload
def power(q: ArrayLike, t: np.float64, *, out: None = None) -> Float64: ...
@overload
def power(q: Float32In, t: Float32Weak, *, out: None = None) -> Float32: ...
@overload
def power(q: ArrayLike, t: ArrayLike, *, out: None = None) -> Float64: ...
@fill(_gufuncs.power)
def power(q: ArrayLike, t: ArrayLike, *, out: FloatArray | None = None) -> FloatArray:
    """The real power ``qᵗ = exp(t log q) = ‖q‖ᵗ (cos tθ, sin tθ n)``.

    ``θ`` and ``n`` are those of :func:`log`: ``q = ‖q‖ (cos θ, sin θ n)``
    with ``θ`` in ``[0, π]``, so this is the principal power (``power(q, 0.5)``
    is the square root whose scalar part is non-negative). Integer powers are
    products: ``power(q, 2)`` is ``mul(q, q)`` exactly (so ``i² = −1``), and
    ``power(q, 3) == mul(mul(q, q), q)`` and ``power(q, -1) == inv(q)`` to
    rounding. ``‖q‖ᵗ`` comes from ``pow`` (not ``exp(t ln ‖q‖)``, whose error
    grows with ``t ln ‖q‖``) and without overflow for any finite ``q``.

    For a unit quaternion, the rotation by ``t`` times the angle of ``q``
    about its axis: ``power(q, 0.5)`` is half of ``q``'s rotation. ``q`` and
    ``−q`` are one rotation but have different non-integer powers (by angles
    ``tθ`` and ``t(π − θ)`` the other way round); use :func:`canonical` first
    for the one SciPy's ``Rotation ** t`` gives (the shorter way).

    As ``np.power``: ``power(q, 0)`` is ``(1, 0, 0, 0)`` for every ``q``, NaN
    included; ``power(q, 1)`` is ``q`` exactly. ``power(0, t)`` is 0 for
    ``t > 0`` and ``(inf, 0, 0, 0)`` with a "divide by zero" warning for
    ``t < 0``. A negative real ``q`` takes ``n = (±1, 0, 0)`` as :func:`log`
    does, so ``power([-1, 0, 0, 0], 0.5)`` is ``i``. A zero component of the
    vector part of ``q`` stays zero. NaN stays NaN, quietly.

    Parameters
    ----------
    {q}
    t : array_like, shape (...)
        Real exponents; broadcast against the batch of ``q``.
    {out}

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    >>> power([0, 0, 0, 2], 2)  # (2k)² = −4
    array([-4.,  0.,  0.,  0.])
    >>> quarter_turn = [np.cos(np.pi / 4), 0, 0, np.sin(np.pi / 4)]  # 90° about z
    >>> bool(np.allclose(power(quarter_turn, 0.5), [np.cos(np.pi / 8), 0, 0, np.sin(np.pi / 8)]))
    True
    """
    return call(_gufuncs.power, out, ("q", q), ("t", t))
