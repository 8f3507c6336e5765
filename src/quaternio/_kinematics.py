# mypy: disable-error-code="overload-overlap"
# (Each float32 overload is narrower than the float64 one after it, by design: see _typing.)
"""The kinematics family: a rotation moving at a constant angular velocity, one
exact step forward (``integrate``) and its inverse (``angular_velocity``)
(kernels: ``_core/kernels/kinematics.hpp``; gufunc table:
``_core/kinematics.cpp``; tests: ``tests/test_kinematics.py``).

The frame of the angular velocity chooses the gufunc: ``"body"`` (the axes of the
moving body, as a gyroscope on it measures) or ``"world"`` (the fixed axes).
"""

from __future__ import annotations

from typing import overload

import numpy as np
from numpy.typing import ArrayLike

from . import _gufuncs
from ._conversions import from_axis_angle  # noqa: F401  (the doctests use it)
from ._docstrings import fill
from ._typing import Float32, Float32In, Float32Weak, Float64, Floats, Out, UnknownFloat
from ._validation import FloatArray, call

__all__ = ["angular_velocity", "integrate"]

_FRAMES = ("body", "world")


def _is_body(frame: object) -> bool:
    """True for the body frame, False for the world frame."""
    if isinstance(frame, str) and frame in _FRAMES:
        return frame == "body"
    raise ValueError(f"frame must be 'body' or 'world'; got {frame!r}")


def _integrate(body: bool) -> np.ufunc:
    return _gufuncs.integrate_body if body else _gufuncs.integrate_world


def _angular_velocity(body: bool) -> np.ufunc:
    return _gufuncs.angular_velocity_body if body else _gufuncs.angular_velocity_world


@overload
def integrate(
    q: ArrayLike, omega: ArrayLike, dt: ArrayLike, frame: str = "body", *, out: Out
) -> Out: ...
@overload
def integrate(
    q: UnknownFloat, omega: ArrayLike, dt: ArrayLike, frame: str = "body", *, out: None = None
) -> Floats: ...
@overload
def integrate(
    q: ArrayLike, omega: UnknownFloat, dt: ArrayLike, frame: str = "body", *, out: None = None
) -> Floats: ...
@overload
def integrate(
    q: ArrayLike, omega: ArrayLike, dt: np.float64, frame: str = "body", *, out: None = None
) -> Float64: ...
@overload
def integrate(
    q: Float32In, omega: Float32In, dt: Float32Weak, frame: str = "body", *, out: None = None
) -> Float32: ...
@overload
def integrate(
    q: ArrayLike, omega: ArrayLike, dt: ArrayLike, frame: str = "body", *, out: None = None
) -> Float64: ...
@fill(_gufuncs.integrate_body)
def integrate(
    q: ArrayLike,
    omega: ArrayLike,
    dt: ArrayLike,
    frame: str = "body",
    *,
    out: FloatArray | None = None,
) -> FloatArray:
    """The rotation ``q`` after turning at the constant angular velocity ``omega`` for ``dt``.

    One exact step of ``q' = ½ q ω`` (body frame) or ``q' = ½ ω q`` (world
    frame), ``ω`` as a pure quaternion: ``q exp(ω dt / 2)`` or
    ``exp(ω dt / 2) q``, where ``exp(ω dt / 2)`` is the rotation by the rotation
    vector ``ω dt`` (:func:`from_rotvec`). It is exact for any step, not a
    first-order approximation, so a constant ``ω`` can be integrated in one
    step or many with the same result up to rounding; for a varying ``ω``,
    steps with its value at each step's middle are second-order accurate.
    ``q``'s norm is kept: a unit ``q`` stays unit to rounding, nothing is
    normalized behind your back.

    Parameters
    ----------
    {q}
    omega : array_like, shape (..., 3)
        Angular velocity in radians per unit of time, in ``frame``.
    dt : array_like, shape (...)
        The time step; leading axes of all three broadcast.
    frame : {{"body", "world"}}, optional
        ``"body"`` (default): ``omega`` in the moving body's axes, as a gyroscope
        on it measures; ``"world"``: in the fixed axes.
    {out}

    Returns
    -------
    ndarray, shape (..., 4)

    See Also
    --------
    angular_velocity : the inverse.

    Examples
    --------
    Turning at π/2 rad/s about z for one second is a quarter turn:

    >>> q = integrate([1, 0, 0, 0], [0, 0, np.pi / 2], 1.0)
    >>> bool(np.allclose(q, from_axis_angle([0, 0, 1], 90, degrees=True)))
    True
    """
    return call(_integrate(_is_body(frame)), out, ("q", q), ("omega", omega), ("dt", dt))


@overload
def angular_velocity(
    q0: ArrayLike, q1: ArrayLike, dt: ArrayLike, frame: str = "body", *, out: Out
) -> Out: ...
@overload
def angular_velocity(
    q0: UnknownFloat, q1: ArrayLike, dt: ArrayLike, frame: str = "body", *, out: None = None
) -> Floats: ...
@overload
def angular_velocity(
    q0: ArrayLike, q1: UnknownFloat, dt: ArrayLike, frame: str = "body", *, out: None = None
) -> Floats: ...
@overload
def angular_velocity(
    q0: ArrayLike, q1: ArrayLike, dt: np.float64, frame: str = "body", *, out: None = None
) -> Float64: ...
@overload
def angular_velocity(
    q0: Float32In, q1: Float32In, dt: Float32Weak, frame: str = "body", *, out: None = None
) -> Float32: ...
@overload
def angular_velocity(
    q0: ArrayLike, q1: ArrayLike, dt: ArrayLike, frame: str = "body", *, out: None = None
) -> Float64: ...
@fill(_gufuncs.angular_velocity_body)
def angular_velocity(
    q0: ArrayLike,
    q1: ArrayLike,
    dt: ArrayLike,
    frame: str = "body",
    *,
    out: FloatArray | None = None,
) -> FloatArray:
    """The constant angular velocity that turns ``q0`` into ``q1`` in time ``dt``.

    The inverse of :func:`integrate`: the rotation vector of the relative
    rotation ``q0⁻¹ q1`` (body frame) or ``q1 q0⁻¹`` (world frame), divided by
    ``dt``. Its angle is taken in [0, π], the shorter way round, so
    ``angular_velocity(q, integrate(q, ω, dt), dt) = ω`` whenever
    ``‖ω‖ dt < π``; faster turns between two samples cannot be told apart from
    slower ones the other way round. The relative rotation is computed so that
    it keeps its relative accuracy when ``q0`` and ``q1`` are nearly equal (a
    slow rotation sampled fast). ``q0`` and ``q1`` need not be unit; ``±q``
    give the same result. A zero quaternion gives NaN, ``dt = 0`` infinities
    or NaN, each with a ``RuntimeWarning``.

    Parameters
    ----------
    q0, q1 : array_like, shape (..., 4)
        The rotations at the start and at the end of the step.
    dt : array_like, shape (...)
        The time between them; leading axes of all three broadcast.
    frame : {{"body", "world"}}, optional
        ``"body"`` (default): the result in the body's axes; ``"world"``: in the
        fixed axes.
    {out}

    Returns
    -------
    ndarray, shape (..., 3)

    See Also
    --------
    integrate : the inverse.

    Examples
    --------
    >>> q0 = from_axis_angle([0, 0, 1], 10, degrees=True)
    >>> q1 = from_axis_angle([0, 0, 1], 40, degrees=True)
    >>> np.rad2deg(angular_velocity(q0, q1, 0.5)).round(9)  # 30° in half a second
    array([ 0.,  0., 60.])
    """
    body = _is_body(frame)
    return call(_angular_velocity(body), out, ("q0", q0), ("q1", q1), ("dt", dt))
