# mypy: disable-error-code="overload-overlap"
# (Each float32 overload is narrower than the float64 one after it, by design: see _typing.)
"""The interpolation family beyond ``slerp`` (which is in the rotation family):
normalized linear interpolation and Shoemake's spherical cubic, ``squad``, with
its control points (kernels: ``_core/kernels/interpolation.hpp``; gufunc table:
``_core/interpolation.cpp``; tests: ``tests/test_interpolation.py``).
"""

from __future__ import annotations

from typing import overload

import numpy as np
from numpy.typing import ArrayLike

from . import _gufuncs
from ._conversions import from_axis_angle  # noqa: F401  (the doctests use it)
from ._docstrings import fill
from ._rotation import angle_between, slerp  # noqa: F401  (the doctests use them)
from ._typing import Float32, Float32In, Float32Weak, Float64, Floats, Out, UnknownFloat
from ._validation import FloatArray, call

__all__ = ["nlerp", "squad", "squad_control_points"]


@overload
def nlerp(p: ArrayLike, q: ArrayLike, t: ArrayLike, *, out: Out) -> Out: ...
@overload
def nlerp(p: UnknownFloat, q: ArrayLike, t: ArrayLike, *, out: None = None) -> Floats: ...
@overload
def nlerp(p: ArrayLike, q: UnknownFloat, t: ArrayLike, *, out: None = None) -> Floats: ...
@overload
def nlerp(p: ArrayLike, q: ArrayLike, t: np.float64, *, out: None = None) -> Float64: ...
@overload
def nlerp(p: Float32In, q: Float32In, t: Float32Weak, *, out: None = None) -> Float32: ...
@overload
def nlerp(p: ArrayLike, q: ArrayLike, t: ArrayLike, *, out: None = None) -> Float64: ...
@fill(_gufuncs.nlerp)
def nlerp(p: ArrayLike, q: ArrayLike, t: ArrayLike, *, out: FloatArray | None = None) -> FloatArray:
    """Normalized linear interpolation from rotation ``p`` (``t = 0``) to ``q`` (``t = 1``).

    ``nlerp(p, q, t) = normalize((1 − t) p̂ + t q̂)``, with ``p̂ = p / ‖p‖`` and
    ``q̂ = ±q / ‖q‖`` on ``p̂``'s side, so that it follows the shorter arc, as
    :func:`slerp` does. The path is slerp's, but not at a constant speed: the
    middle is passed fastest, by a factor up to ``1 / cos(Ω/2)`` for an angle
    ``Ω`` between ``p̂`` and ``q̂`` as 4-vectors (1.08 for rotations 90° apart).
    It needs no trigonometry, which is why games use it for small steps and for
    blending. The result is a unit quaternion for every ``t``; ``t`` outside
    [0, 1] extrapolates along the chord. A zero ``p`` or ``q`` gives NaN with a
    ``RuntimeWarning``.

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

    See Also
    --------
    slerp : the same path at a constant angular speed.

    Examples
    --------
    >>> p, q = [1, 0, 0, 0], from_axis_angle([0, 0, 1], 90, degrees=True)
    >>> bool(np.allclose(nlerp(p, q, 0.5), slerp(p, q, 0.5)))  # the midpoint is the same
    True
    >>> float(angle_between(p, nlerp(p, q, 0.25), degrees=True).round(3))  # slerp: 22.5
    21.598
    """
    return call(_gufuncs.nlerp, out, ("p", p), ("q", q), ("t", t))


@overload
def squad(
    q0: ArrayLike, q1: ArrayLike, s0: ArrayLike, s1: ArrayLike, t: ArrayLike, *, out: Out
) -> Out: ...
@overload
def squad(
    q0: UnknownFloat, q1: ArrayLike, s0: ArrayLike, s1: ArrayLike, t: ArrayLike, *, out: None = None
) -> Floats: ...
@overload
def squad(
    q0: ArrayLike, q1: UnknownFloat, s0: ArrayLike, s1: ArrayLike, t: ArrayLike, *, out: None = None
) -> Floats: ...
@overload
def squad(
    q0: ArrayLike, q1: ArrayLike, s0: UnknownFloat, s1: ArrayLike, t: ArrayLike, *, out: None = None
) -> Floats: ...
@overload
def squad(
    q0: ArrayLike, q1: ArrayLike, s0: ArrayLike, s1: UnknownFloat, t: ArrayLike, *, out: None = None
) -> Floats: ...
@overload
def squad(
    q0: ArrayLike, q1: ArrayLike, s0: ArrayLike, s1: ArrayLike, t: np.float64, *, out: None = None
) -> Float64: ...
@overload
def squad(
    q0: Float32In, q1: Float32In, s0: Float32In, s1: Float32In, t: Float32Weak, *, out: None = None
) -> Float32: ...
@overload
def squad(
    q0: ArrayLike, q1: ArrayLike, s0: ArrayLike, s1: ArrayLike, t: ArrayLike, *, out: None = None
) -> Float64: ...
@fill(_gufuncs.squad)
def squad(
    q0: ArrayLike,
    q1: ArrayLike,
    s0: ArrayLike,
    s1: ArrayLike,
    t: ArrayLike,
    *,
    out: FloatArray | None = None,
) -> FloatArray:
    """The spherical cubic (Shoemake's squad) from keyframe ``q0`` (``t = 0``) to ``q1`` (``t = 1``).

    ``squad(q0, q1, s0, s1, t) = slerp(slerp(q0, q1, t), slerp(s0, s1, t), 2t(1 − t))``
    (Shoemake, "Animating rotation with quaternion curves", SIGGRAPH 1985), each
    slerp the shorter-arc one of :func:`slerp`. With the control points ``s0``,
    ``s1`` of :func:`squad_control_points` for a sequence of keyframes, the
    segments between consecutive keyframes join with a continuous angular
    velocity (for keyframes equally spaced in time), where a chain of slerps
    turns abruptly at each keyframe. The result is a unit quaternion, on
    ``q0 / ‖q0‖``'s side at ``t = 0`` and equal to ``±q1 / ‖q1‖`` at ``t = 1``.

    Parameters
    ----------
    q0, q1 : array_like, shape (..., 4)
        The keyframes at either end of the segment.
    s0, s1 : array_like, shape (..., 4)
        Their control points.
    t : array_like, shape (...)
        Where to interpolate, in [0, 1]; leading axes of all five broadcast.
    {out}

    Returns
    -------
    ndarray, shape (..., 4)

    See Also
    --------
    squad_control_points, slerp

    Examples
    --------
    Keyframes about z at 0°, 90°, 180° and 270°, and the curve through them:

    >>> keys = from_axis_angle([0, 0, 1], [0, 90, 180, 270], degrees=True)
    >>> s = squad_control_points(keys)
    >>> t = np.linspace(0, 1, 5)[:, None]  # five times in each of the 3 segments
    >>> curve = squad(keys[:-1], keys[1:], s[:-1], s[1:], t)  # shape (5, 3, 4)
    >>> angle_between(curve[-1], keys[1:]).max() < 1e-15
    np.True_
    """
    return call(_gufuncs.squad, out, ("q0", q0), ("q1", q1), ("s0", s0), ("s1", s1), ("t", t))


@overload
def squad_control_points(q: ArrayLike, *, out: Out) -> Out: ...
@overload
def squad_control_points(q: UnknownFloat, *, out: None = None) -> Floats: ...
@overload
def squad_control_points(q: Float32In, *, out: None = None) -> Float32: ...
@overload
def squad_control_points(q: ArrayLike, *, out: None = None) -> Float64: ...
@fill(_gufuncs.squad_control_points)
def squad_control_points(q: ArrayLike, *, out: FloatArray | None = None) -> FloatArray:
    """The control points of a sequence of keyframes for :func:`squad`.

    For each interior keyframe ``qᵢ`` (normalized),
    ``sᵢ = qᵢ exp(−(log(qᵢ⁻¹ qᵢ₊₁) + log(qᵢ⁻¹ qᵢ₋₁)) / 4)``, which makes the squad
    curve's angular velocity continuous at ``qᵢ``. Each relative rotation
    ``qᵢ⁻¹ qᵢ±₁`` is taken with ``w ≥ 0``, the shorter way round, so the signs of
    the keyframes do not matter. At the first and last keyframe, which lack a
    neighbour, ``sᵢ = qᵢ / ‖qᵢ‖``. The keyframes run along the second-to-last
    axis; ``out`` may be ``q`` itself.

    Parameters
    ----------
    q : array_like, shape (..., n, 4)
        Keyframes, non-zero quaternions, in the order they are passed; batches of
        sequences along the leading axes.
    {out}

    Returns
    -------
    ndarray, shape (..., n, 4)

    See Also
    --------
    squad

    Examples
    --------
    >>> keys = from_axis_angle([0, 0, 1], [0, 90, 180], degrees=True)
    >>> s = squad_control_points(keys)
    >>> bool(np.allclose(s, keys))  # a constant rotation rate needs no correction
    True
    """
    return call(_gufuncs.squad_control_points, out, ("q", q))
