"""The keyframes family: rotations interpolated over keyframes in time,
:class:`Slerp` (piecewise spherical linear) and :class:`RotationSpline` (cubic
rotation vectors with continuous angular rate and acceleration), as SciPy's
``Slerp`` and ``RotationSpline`` (kernels: ``_core/kernels/keyframes.hpp`` and
the rotation and conversion kernels; gufunc table: ``_core/keyframes.cpp``;
tests: ``tests/test_keyframes.py``).

The classes hold NumPy arrays and call the gufuncs; the only arithmetic here is
the piecewise-polynomial bookkeeping (the segment of each time, its local time,
the cubic's coefficients) and the block-tridiagonal solve of the spline.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from . import _gufuncs
from ._algebra import conj, mul, normalize
from ._conversions import (
    from_axis_angle,  # noqa: F401  (the doctests use it)
    from_rotvec,
    to_rotvec,
)
from ._quaternion import Quaternion
from ._validation import FloatArray, as_array, call

__all__ = ["RotationSpline", "Slerp"]

_F64 = np.dtype(np.float64)
_F32 = np.dtype(np.float32)


# ---------------------------------------------------------------- validation


def _keyframe_times(times: object) -> FloatArray:
    """``times`` as a float64 array: 1-D, at least 2, finite, strictly increasing."""
    array = np.asarray(as_array("times", times))
    if array.ndim != 1:
        raise ValueError(f"times must be 1-D; got shape {array.shape}")
    if len(array) < 2:
        raise ValueError(f"times must hold at least 2 keyframe times; got {len(array)}")
    values = array.astype(np.float64)
    if not np.all(np.isfinite(values)):
        raise ValueError("times must be finite; got NaN or infinity")
    if not np.all(np.diff(values) > 0):
        raise ValueError("times must be strictly increasing")
    return values


def _keyframe_rotations(rotations: object, n: int) -> FloatArray:
    """``rotations`` as a float32 or float64 array of shape ``(n, 4)``, finite and non-zero."""
    if isinstance(rotations, Quaternion):
        array: Any = rotations.array
    else:
        array = np.asarray(as_array("rotations", rotations))
    if array.shape != (n, 4):
        raise ValueError(
            f"rotations must have shape (n, 4) with n = len(times) = {n}; got shape {array.shape}"
        )
    dtype = _F32 if array.dtype == _F32 or array.dtype == np.float16 else _F64
    # A copy: later changes to the input do not reach the interpolator.
    values: FloatArray = np.array(array, dtype=dtype)
    if not np.all(np.isfinite(values)):
        raise ValueError("rotations must be finite; got NaN or infinity")
    if np.any(np.all(values == 0, axis=-1)):
        raise ValueError("rotations must be non-zero quaternions; got a zero one")
    values.flags.writeable = False
    return values


def _query_times(t: object) -> FloatArray:
    """The times ``t`` to evaluate at, as a float64 array of their shape."""
    return np.asarray(as_array("t", t)).astype(np.float64)


def _span_text(times: FloatArray) -> str:
    return f"{len(times)} keyframes, t in [{times[0]:g}, {times[-1]:g}]"


# ---------------------------------------------------------------- Slerp


class Slerp:
    """Spherical linear interpolation between keyframe rotations.

    A callable over keyframes: ``rotations[i]`` at ``times[i]``, and between two
    keyframes the shorter arc between them, run at a constant angular rate,
    ``slerp(r[i], r[i + 1], (t − tᵢ) / (tᵢ₊₁ − tᵢ))`` (see :func:`slerp`). Equal, as
    rotations, to SciPy's ``scipy.spatial.transform.Slerp`` (whose quaternions
    are scalar-last: convert with :func:`from_xyzw` / :func:`to_xyzw`).

    Parameters
    ----------
    times : array_like, shape (n,)
        The keyframes' times: finite, strictly increasing, at least 2.
    rotations : array_like or Quaternion, shape (n, 4)
        The keyframes' rotations, scalar first ``(w, x, y, z)``: finite and
        non-zero, normalized inside.

    Raises
    ------
    ValueError
        If ``times`` is not 1-D, has fewer than 2 entries, is not finite or not
        strictly increasing, or if ``rotations`` is not of shape ``(n, 4)``, not
        finite, or holds a zero quaternion.
    TypeError
        If either holds numbers that are not real.

    See Also
    --------
    RotationSpline : Interpolation with continuous angular rate and acceleration.

    Notes
    -----
    Called with an array ``t`` of times of any shape (a scalar too), it gives
    rotations of shape ``t.shape + (4,)``, from one ``np.searchsorted``
    and one call of the :func:`slerp` kernel. At ``t = times[i]`` the result is
    ``rotations[i] / ‖rotations[i]‖``, with its sign, for every keyframe, the last
    included; within a segment the sign follows the shorter arc from
    ``rotations[i]``, so the quaternions may change sign at a keyframe (the
    rotations do not jump). A time outside ``[times[0], times[-1]]`` (or NaN)
    raises ``ValueError``, as in SciPy. The results are float32 for float32
    keyframe rotations and float64 otherwise, whatever the dtype of ``t``; the
    times themselves are float64.

    Examples
    --------
    >>> turn = Slerp([0, 1, 3], from_axis_angle([0, 0, 1], [0, 90, 180], degrees=True))
    >>> bool(np.allclose(turn(2), from_axis_angle([0, 0, 1], 135, degrees=True)))
    True
    >>> turn([[0.5, 1.5]]).shape
    (1, 2, 4)
    """

    __slots__ = ("_next", "_rotations", "_spans", "_times")

    def __init__(self, times: ArrayLike, rotations: ArrayLike | Quaternion) -> None:
        self._times = _keyframe_times(times)
        self._times.flags.writeable = False
        self._rotations = _keyframe_rotations(rotations, len(self._times))
        # Segment i runs from keyframe i to i + 1; the last keyframe starts a
        # segment of its own to itself, so that t = times[-1] gives it exactly.
        self._next = np.concatenate([self._rotations[1:], self._rotations[-1:]])
        self._spans = np.append(np.diff(self._times), 1.0)

    @property
    def times(self) -> FloatArray:
        """The keyframes' times, shape ``(n,)``, read-only."""
        return self._times

    @property
    def rotations(self) -> FloatArray:
        """The keyframes' rotations as given, shape ``(n, 4)``, read-only."""
        return self._rotations

    def __call__(self, t: ArrayLike) -> FloatArray:
        """Interpolate the rotation at the times ``t``.

        Parameters
        ----------
        t : array_like, shape (...)
            Times within ``[times[0], times[-1]]``.

        Returns
        -------
        ndarray, shape (..., 4)
            Unit quaternions, float32 for float32 keyframes, else float64.

        Raises
        ------
        ValueError
            If a time is outside the keyframes' range or is NaN.
        """
        times = _query_times(t)
        inside = (times >= self._times[0]) & (times <= self._times[-1])
        if not np.all(inside):
            raise ValueError(
                f"t must lie within the keyframes' times [{self._times[0]:g}, {self._times[-1]:g}]; "
                f"got {times[~inside].ravel()[0]!r}"
            )
        segment = np.searchsorted(self._times, times, side="right") - 1
        fraction = (times - self._times[segment]) / self._spans[segment]
        return call(
            _gufuncs.slerp,
            None,
            ("p", self._rotations[segment]),
            ("q", self._next[segment]),
            ("t", fraction.astype(self._rotations.dtype)),
        )

    def __repr__(self) -> str:
        return f"Slerp({_span_text(self._times)}, {self._rotations.dtype})"


# ---------------------------------------------------------------- RotationSpline


def _factor_block_tridiagonal(
    lower: FloatArray, diagonal: FloatArray, upper: FloatArray
) -> list[tuple[Any, ...]]:
    """Block cyclic reduction of ``L_k x_{k-1} + D_k x_k + U_k x_{k+1} = b_k``.

    The blocks ``lower`` (L), ``diagonal`` (D) and ``upper`` (U) are stacks
    ``(K, 3, 3)``, with ``lower[0]`` and ``upper[-1]`` zero. Each level keeps the odd-numbered equations, each with
    its even neighbours eliminated (``log2 K`` levels, every one a vectorized step
    over stacks of 3 x 3 blocks); what the right-hand side needs is kept for
    :func:`_solve_block_tridiagonal`.
    """
    levels: list[tuple[Any, ...]] = []
    while len(diagonal) > 1:
        size = len(diagonal)
        if size % 2 == 0:
            # A decoupled equation x = 0 at the end: every kept one has two neighbours.
            eye = np.eye(3)[None]
            zero = np.zeros((1, 3, 3))
            lower, diagonal, upper = (
                np.concatenate([lower, zero]),
                np.concatenate([diagonal, eye]),
                np.concatenate([upper, zero]),
            )
        even_inverse = np.linalg.inv(diagonal[0::2])
        alpha = -lower[1::2] @ even_inverse[:-1]
        beta = -upper[1::2] @ even_inverse[1:]
        levels.append((size, even_inverse, alpha, beta, lower[0::2], upper[0::2]))
        lower, diagonal, upper = (
            alpha @ lower[0:-1:2],
            diagonal[1::2] + alpha @ upper[0:-1:2] + beta @ lower[2::2],
            beta @ upper[2::2],
        )
    levels.append((1, np.linalg.inv(diagonal)))
    return levels


def _solve_block_tridiagonal(levels: list[tuple[Any, ...]], b: FloatArray) -> FloatArray:
    """The solution ``(K, 3)`` of the factored system for the right-hand side ``b`` ``(K, 3)``."""
    sides = []
    for size, _, alpha, beta, _, _ in levels[:-1]:
        if size % 2 == 0:
            b = np.concatenate([b, np.zeros((1, 3))])
        sides.append(b)
        b = b[1::2] + (alpha @ b[0:-1:2, :, None])[..., 0] + (beta @ b[2::2, :, None])[..., 0]
    x: FloatArray = (levels[-1][1] @ b[:, :, None])[..., 0]
    for (size, even_inverse, _, _, even_lower, even_upper), side in zip(
        reversed(levels[:-1]), reversed(sides), strict=True
    ):
        full = np.zeros((len(side), 3))
        full[1::2] = x
        before = np.concatenate([np.zeros((1, 3)), x])  # x_{j-1} for the even j (x_{-1} = 0)
        after = np.concatenate([x, np.zeros((1, 3))])  # x_{j+1} (0 past the end)
        rest = (
            side[0::2]
            - (even_lower @ before[:, :, None])[..., 0]
            - (even_upper @ after[:, :, None])[..., 0]
        )
        full[0::2] = (even_inverse @ rest[:, :, None])[..., 0]
        x = full[:size]
    return x


def _matrix_times(m: FloatArray, v: FloatArray) -> FloatArray:
    result: FloatArray = (m @ v[..., None])[..., 0]
    return result


class RotationSpline:
    """Rotations interpolated with continuous angular rate and acceleration.

    Between keyframes ``i`` and ``i + 1`` the rotation is
    ``rotations[i] · from_rotvec(r(t − tᵢ))`` with ``r`` a cubic rotation vector: ``r(0) = 0``,
    ``r(tᵢ₊₁ − tᵢ)`` the rotation vector of ``rotations[i]⁻¹ rotations[i + 1]`` (the
    shorter arc), and its derivatives chosen so that the angular rate and
    acceleration are continuous at the interior keyframes, the analogue of a
    cubic spline. The construction is SciPy's ``RotationSpline`` [1]_ (the angular
    rates at the first and last keyframe are the mean rates of the first and the
    last segment; the interior ones solve a block-tridiagonal system, repeated
    up to 10 times for the acceleration's nonlinear term, to a relative 1e-9),
    and the results equal SciPy's (see the Notes for where that iteration
    does not converge).

    Parameters
    ----------
    times : array_like, shape (n,)
        The keyframes' times: finite, strictly increasing, at least 2.
    rotations : array_like or Quaternion, shape (n, 4)
        The keyframes' rotations, scalar first ``(w, x, y, z)``: finite and
        non-zero, normalized inside.

    Raises
    ------
    ValueError
        If ``times`` is not 1-D, has fewer than 2 entries, is not finite or not
        strictly increasing, or if ``rotations`` is not of shape ``(n, 4)``, not
        finite, or holds a zero quaternion.
    TypeError
        If either holds numbers that are not real.

    See Also
    --------
    Slerp : Piecewise spherical linear interpolation.

    Notes
    -----
    ``spline(t, order=0)`` takes times of any shape (a scalar too) and gives
    rotations, shape ``t.shape + (4,)``, for ``order=0``, the angular rate ω in
    the body frame (``R' = R [ω]×``, radians per unit of time), shape
    ``t.shape + (3,)``, for ``order=1``, and the angular acceleration ω' for
    ``order=2``. At ``t = times[i]`` the rotation is ``rotations[i] / ‖rotations[i]‖``
    with its sign, the derivatives are those from the right (the segment that
    starts there), except at the last keyframe. Times outside the keyframes'
    range extrapolate the first or last segment's cubic, as SciPy does; NaN
    gives NaN. The spline is computed in float64; its results are float32 for
    float32 keyframe rotations and float64 otherwise.

    The interior rates come from SciPy's fixed-point iteration, at most 10 steps.
    For keyframes a radian or more apart (and unevenly spaced times) it often
    stops before converging: the rates and rotations stay continuous, but the
    acceleration then jumps at the keyframes, by as much as SciPy's does. For
    keyframes near half turns apart it can diverge, to rates far beyond the
    keyframes' (SciPy's too); the two then agree no better than the roundings
    that the iteration amplifies. Denser keyframes avoid both.

    Construction costs O(n) (cyclic reduction over 3 x 3 blocks, factored once
    for the iteration's right-hand sides); each evaluation is one ``np.searchsorted``, a cubic per
    time, and one kernel call (two for rotations: ``from_rotvec`` and ``mul``).

    References
    ----------
    .. [1] "Smooth attitude interpolation", the note behind SciPy's
       ``RotationSpline``,
       https://github.com/scipy/scipy/files/2932755/attitude_interpolation.pdf

    Examples
    --------
    >>> spline = RotationSpline([0, 1, 2], from_axis_angle([0, 0, 1], [0, 90, 180], degrees=True))
    >>> bool(np.allclose(spline(1), from_axis_angle([0, 0, 1], 90, degrees=True)))
    True
    >>> np.round(spline([0, 1, 2], order=1), 6) + 0.0  # a steady turn about z, π/2 per unit
    array([[0.      , 0.      , 1.570796],
           [0.      , 0.      , 1.570796],
           [0.      , 0.      , 1.570796]])
    """

    __slots__ = ("_coefficients", "_rotations", "_times", "_unit")

    # The iteration for the angular rates, as SciPy's.
    _MAX_ITERATIONS = 10
    _TOLERANCE = 1e-9

    def __init__(self, times: ArrayLike, rotations: ArrayLike | Quaternion) -> None:
        self._times = _keyframe_times(times)
        self._times.flags.writeable = False
        self._rotations = _keyframe_rotations(rotations, len(self._times))
        self._unit = normalize(self._rotations.astype(np.float64))
        dt: FloatArray = np.diff(self._times)
        rotvecs = to_rotvec(mul(conj(self._unit[:-1]), self._unit[1:]))
        rates: FloatArray = rotvecs / dt[:, None]
        if len(dt) == 1:
            rates_dot = rates
        else:
            rates, rates_dot = self._solve_for_rates(dt, rates, rotvecs)
        span = dt[:, None]
        # r(τ) = ((c0 τ + c1) τ + c2) τ on each segment: r(0) = 0, r'(0) = ω_i,
        # r(Δ) = rotvec_i, r'(Δ) = A(rotvec_i) ω_{i+1}.
        # Stored (segment, power, component), so that each time gathers one block.
        self._coefficients = np.stack(
            [
                (-2 * rotvecs + span * rates + span * rates_dot) / span**3,
                (3 * rotvecs - 2 * span * rates - span * rates_dot) / span**2,
                rates,
            ],
            axis=1,
        )

    def _solve_for_rates(
        self, dt: FloatArray, rates: FloatArray, rotvecs: FloatArray
    ) -> tuple[FloatArray, FloatArray]:
        """SciPy's iteration: the rates at the keyframes, the rotation vectors' end derivatives.

        ``rates`` holds the segments' mean rates on entry; ``rates[0]`` stays the
        first keyframe's rate and ``rates[-1]`` the last's. The interior rates
        make the acceleration continuous: for each interior keyframe k, the
        block row ``2 B(r_{k-1})/Δ_{k-1} ω_{k-1} + 4 (1/Δ_{k-1} + 1/Δ_k) ω_k +
        2 A(r_k)/Δ_k ω_{k+1} = 6 (r_{k-1}/Δ_{k-1}² + r_k/Δ_k²) − N(r_{k-1}, A(r_{k-1}) ω_k)``
        (SciPy's system, with the nonlinear term N taken at the previous
        iterate).
        """
        first = rates[0].copy()
        a = call(_gufuncs.rotvec_dot_matrix, None, ("r", rotvecs))
        b = call(_gufuncs.angular_rate_matrix, None, ("r", rotvecs))
        size = len(dt) - 1
        diagonal = (4 * (1 / dt[:-1] + 1 / dt[1:]))[:, None, None] * np.eye(3)
        lower = np.zeros((size, 3, 3))
        lower[1:] = 2 * b[1:-1] / dt[1:-1, None, None]
        upper = np.zeros((size, 3, 3))
        upper[:-1] = 2 * a[1:-1] / dt[1:-1, None, None]
        levels = _factor_block_tridiagonal(lower, diagonal, upper)
        b0 = 6 * (rotvecs[:-1] * dt[:-1, None] ** -2 + rotvecs[1:] * dt[1:, None] ** -2)
        b0[0] -= 2 / dt[0] * (b[0] @ first)
        b0[-1] -= 2 / dt[-1] * (a[-1] @ rates[-1])
        zero = np.zeros(3)
        for _ in range(self._MAX_ITERATIONS):
            rotvecs_dot = _matrix_times(a[:-1], rates[:-1])
            nonlinear = call(
                _gufuncs.angular_acceleration_of_rotvec,
                None,
                ("r", rotvecs[:-1]),
                ("dr", rotvecs_dot),
                ("ddr", zero),
            )
            new = _solve_block_tridiagonal(levels, b0 - nonlinear)
            delta = np.abs(new - rates[:-1])
            rates[:-1] = new
            if np.all(delta < self._TOLERANCE * (1 + np.abs(new))):
                break
        rotvecs_dot = _matrix_times(a, rates)
        return np.concatenate([first[None], rates[:-1]]), rotvecs_dot

    @property
    def times(self) -> FloatArray:
        """The keyframes' times, shape ``(n,)``, read-only."""
        return self._times

    @property
    def rotations(self) -> FloatArray:
        """The keyframes' rotations as given, shape ``(n, 4)``, read-only."""
        return self._rotations

    def __call__(self, t: ArrayLike, order: int = 0) -> FloatArray:
        """Evaluate the rotation (``order=0``), angular rate (1) or acceleration (2).

        Parameters
        ----------
        t : array_like, shape (...)
            Times; outside the keyframes' range the end segments extrapolate.
        order : {0, 1, 2}, optional
            What to evaluate: rotations (default), the angular rate or the
            angular acceleration, both in the body frame.

        Returns
        -------
        ndarray, shape (..., 4) or (..., 3)
            Unit quaternions for ``order=0``, vectors otherwise; float32 for
            float32 keyframes, else float64.

        Raises
        ------
        ValueError
            If ``order`` is not 0, 1 or 2.
        """
        if (
            isinstance(order, bool)
            or not isinstance(order, (int, np.integer))
            or order not in (0, 1, 2)
        ):
            raise ValueError(f"order must be 0, 1 or 2; got {order!r}")
        times = _query_times(t)
        segment = np.clip(
            np.searchsorted(self._times, times, side="right") - 1, 0, len(self._times) - 2
        )
        tau = (times - self._times[segment])[..., None]
        coefficients = self._coefficients[segment]
        c0, c1, c2 = coefficients[..., 0, :], coefficients[..., 1, :], coefficients[..., 2, :]
        rotvec = ((c0 * tau + c1) * tau + c2) * tau
        if order == 0:
            result = mul(self._unit[segment], from_rotvec(rotvec))
        else:
            rotvec_dot = (3 * c0 * tau + 2 * c1) * tau + c2
            if order == 1:
                result = call(
                    _gufuncs.angular_rate_of_rotvec, None, ("r", rotvec), ("dr", rotvec_dot)
                )
            else:
                result = call(
                    _gufuncs.angular_acceleration_of_rotvec,
                    None,
                    ("r", rotvec),
                    ("dr", rotvec_dot),
                    ("ddr", 6 * c0 * tau + 2 * c1),
                )
        if self._rotations.dtype == _F32:
            return result.astype(np.float32)
        return result

    def __repr__(self) -> str:
        return f"RotationSpline({_span_text(self._times)}, {self._rotations.dtype})"
