# mypy: disable-error-code="overload-overlap"
# (Each float32 overload is narrower than the float64 one after it, by design: see _typing.)
"""The euler family: a rotation as rotations about given axes in turn, both ways
(kernels: ``_core/kernels/euler.hpp``; gufunc table: ``_core/euler.cpp``; tests:
``tests/test_euler.py``).

Euler angles are Davenport angles about the coordinate axes, so both pairs of
functions call the same two kernels, with the axes as an operand: the axes of a
sequence such as ``"ZYX"`` are constant rows of the identity.
"""

from __future__ import annotations

import itertools
import re
from typing import Any, NamedTuple, overload

import numpy as np
from numpy.typing import ArrayLike

from . import _gufuncs
from ._docstrings import fill
from ._typing import Float32, Float32In, Float32Weak, Float64, Floats, Out, UnknownFloat
from ._validation import FloatArray, as_array, call, degrees_flag, in_degrees

__all__ = ["from_davenport", "from_euler", "to_davenport", "to_euler"]

_SEQUENCE = re.compile(r"[xyz]{1,3}|[XYZ]{1,3}")
_ORDERS = {"extrinsic": True, "e": True, "intrinsic": False, "i": False}


class _Sequence(NamedTuple):
    axes: dict[np.dtype[Any], np.ndarray]  # the axes as rows of the identity, by dtype
    extrinsic: bool

    def axes_like(self, operand: Any) -> np.ndarray:
        """The axes in float32 for a float32 (or float16) operand, else in float64:
        constants that never change the computation's dtype."""
        dtype = getattr(operand, "dtype", _FLOAT64)
        return self.axes[_FLOAT32 if dtype.kind == "f" and dtype.itemsize <= 4 else _FLOAT64]


_FLOAT32, _FLOAT64 = np.dtype(np.float32), np.dtype(np.float64)
_SEQUENCES: dict[str, _Sequence] = {}  # read-only axes, shared by every call


def _sequence(seq: object, *, three: bool = False) -> _Sequence:
    """The axes and order of a valid ``seq``, which must have three axes if ``three``."""
    if not isinstance(seq, str):
        raise TypeError(f"seq must be a str such as 'xyz' or 'ZYX'; got {type(seq).__name__}")
    if seq not in _SEQUENCES:
        if not _SEQUENCE.fullmatch(seq) or any(a == b for a, b in itertools.pairwise(seq)):
            raise ValueError(
                "seq must be 1 to 3 axes from 'xyz' (extrinsic) or 'XYZ' (intrinsic), "
                f"not mixed, no axis twice in a row; got {seq!r}"
            )
        rows = np.eye(3)[["xyz".index(a) for a in seq.lower()]]
        axes = {dtype: rows.astype(dtype) for dtype in (_FLOAT32, _FLOAT64)}
        for a in axes.values():
            a.flags.writeable = False
        _SEQUENCES[seq] = _Sequence(axes, seq.islower())
    if three and len(seq) != 3:
        raise ValueError(f"seq must have 3 axes to decompose a rotation into; got {seq!r}")
    return _SEQUENCES[seq]


def _parse_order(order: object) -> bool:
    """True for an extrinsic order, False for an intrinsic one."""
    if isinstance(order, str) and order in _ORDERS:
        return _ORDERS[order]
    raise ValueError(f"order must be 'extrinsic' or 'intrinsic' ('e' or 'i'); got {order!r}")


def _check_angles(angles: Any, n: int) -> None:
    """Raise ValueError unless ``angles`` has one angle per axis, ``(..., n)``."""
    if angles.ndim == 0 or angles.shape[-1] != n:
        raise ValueError(f"angles must have shape (..., {n}); got shape {tuple(angles.shape)}")


def _composition(extrinsic: bool) -> np.ufunc:
    return _gufuncs.from_davenport_extrinsic if extrinsic else _gufuncs.from_davenport_intrinsic


def _decomposition(extrinsic: bool) -> np.ufunc:
    return _gufuncs.to_davenport_extrinsic if extrinsic else _gufuncs.to_davenport_intrinsic


@overload
def from_euler(seq: str, angles: ArrayLike, *, degrees: bool = False, out: Out) -> Out: ...
@overload
def from_euler(
    seq: str, angles: UnknownFloat, *, degrees: bool = False, out: None = None
) -> Floats: ...
@overload
def from_euler(
    seq: str, angles: np.float64, *, degrees: bool = False, out: None = None
) -> Float64: ...
@overload
def from_euler(
    seq: str,
    angles: Float32In | np.float32 | np.float16,
    *,
    degrees: bool = False,
    out: None = None,
) -> Float32: ...
@overload
def from_euler(
    seq: str, angles: ArrayLike, *, degrees: bool = False, out: None = None
) -> Float64: ...
@fill(_gufuncs.from_davenport_extrinsic)
def from_euler(
    seq: str, angles: ArrayLike, *, degrees: bool = False, out: FloatArray | None = None
) -> FloatArray:
    """The rotation by Euler (or Tait–Bryan) angles about the axes of ``seq``.

    ``seq`` is one to three of ``x``, ``y``, ``z``, lower case for extrinsic
    rotations (about the fixed axes: ``"xyz"`` is ``q = q_z q_y q_x``, the x
    rotation applied first) or upper case for intrinsic ones (about the moving
    body's axes: ``"XYZ"`` is ``q = q_X q_Y q_Z``), no axis twice in a row:
    SciPy's ``Rotation.from_euler`` rules. ``q_a`` is the rotation
    ``(cos θ/2, sin θ/2 â)`` by the angle about that axis.

    Parameters
    ----------
    seq : str
        Such as ``"xyz"``, ``"ZYX"``, ``"zxz"`` or ``"y"``.
    angles : array_like, shape (..., len(seq))
        One angle per axis, in the order of ``seq``; for a one-axis ``seq``
        plain angles, shape ``(...)``, which is the batch shape itself: ``N``
        rotations about one axis take angles ``(N,)``. Radians unless
        ``degrees=True``.
    {degrees}
    {out}

    Returns
    -------
    ndarray, shape (..., 4)

    See Also
    --------
    to_euler, from_davenport

    Examples
    --------
    >>> from_euler("z", 90, degrees=True)  # (cos 45°, 0, 0, sin 45°)
    array([0.70710678, 0.        , 0.        , 0.70710678])
    >>> bool(np.allclose(from_euler("ZYX", [90, 0, 0], degrees=True), from_euler("z", np.pi / 2)))
    True
    """
    degrees = degrees_flag(degrees)
    sequence = _sequence(seq)
    values = as_array("angles", angles)
    if len(seq) == 1:
        values = values[..., np.newaxis]
    else:
        _check_angles(values, len(seq))
    return call(
        _composition(sequence.extrinsic),
        out,
        ("axes", sequence.axes_like(values)),
        ("angles", values),
        degrees_at=1 if degrees else None,
    )


@overload
def to_euler(q: ArrayLike, seq: str, *, degrees: bool = False, out: Out) -> Out: ...
@overload
def to_euler(q: UnknownFloat, seq: str, *, degrees: bool = False, out: None = None) -> Floats: ...
@overload
def to_euler(q: Float32In, seq: str, *, degrees: bool = False, out: None = None) -> Float32: ...
@overload
def to_euler(q: ArrayLike, seq: str, *, degrees: bool = False, out: None = None) -> Float64: ...
@fill(_gufuncs.to_davenport_extrinsic)
def to_euler(
    q: ArrayLike, seq: str, *, degrees: bool = False, out: FloatArray | None = None
) -> FloatArray:
    """The Euler (or Tait–Bryan) angles of the rotation ``q / ‖q‖`` about the axes of ``seq``.

    The inverse of :func:`from_euler` for three axes, with SciPy's ranges
    (``Rotation.as_euler``): the first and third angles in [−π, π), the second
    in [−π/2, π/2] for Tait–Bryan sequences (``"xyz"``, ``"ZYX"``, …) and in
    [0, π] for proper Euler ones (``"zxz"``, ``"YXY"``, …). The method is
    Bernardes and Viollet's (2022), one kernel for every sequence, accurate
    near the singular angles.

    At gimbal lock (the second angle within 1e-7 of 0 or π, or of ±π/2 for a
    Tait–Bryan sequence) the first and third rotations are about the same axis
    and only their sum or difference is defined: the third angle is set to
    zero, the first takes the whole, the angles still reproduce the rotation,
    and a ``UserWarning`` says "gimbal lock". The zero quaternion is not a
    rotation: NaN, with a ``RuntimeWarning``.

    Parameters
    ----------
    {q}
    seq : str
        Three axes, as for :func:`from_euler`.
    {degrees}
    {out}

    Returns
    -------
    ndarray, shape (..., 3)
        The angles in the order of ``seq``.

    See Also
    --------
    from_euler, to_davenport

    Examples
    --------
    >>> q = from_euler("ZYX", [30, 20, 10], degrees=True)
    >>> to_euler(q, "ZYX", degrees=True).round(9)
    array([30., 20., 10.])
    """
    degrees = degrees_flag(degrees)
    sequence = _sequence(seq, three=True)
    axes = sequence.axes_like(q)
    result = call(_decomposition(sequence.extrinsic), out, ("q", q), ("axes", axes))
    return in_degrees(result) if degrees else result


@overload
def from_davenport(
    axes: ArrayLike, order: str, angles: ArrayLike, *, degrees: bool = False, out: Out
) -> Out: ...
@overload
def from_davenport(
    axes: UnknownFloat, order: str, angles: ArrayLike, *, degrees: bool = False, out: None = None
) -> Floats: ...
@overload
def from_davenport(
    axes: ArrayLike, order: str, angles: np.float64, *, degrees: bool = False, out: None = None
) -> Float64: ...
@overload
def from_davenport(
    axes: Float32In, order: str, angles: Float32Weak, *, degrees: bool = False, out: None = None
) -> Float32: ...
@overload
def from_davenport(
    axes: ArrayLike, order: str, angles: ArrayLike, *, degrees: bool = False, out: None = None
) -> Float64: ...
@fill(_gufuncs.from_davenport_extrinsic)
def from_davenport(
    axes: ArrayLike,
    order: str,
    angles: ArrayLike,
    *,
    degrees: bool = False,
    out: FloatArray | None = None,
) -> FloatArray:
    """The rotation by angles about one to three axes in turn, each perpendicular to the next.

    Davenport angles generalize Euler angles to any axes; this is the lecture's
    opening problem in general: reaching an arbitrary orientation by chained
    elementary rotations (Rot_X, then Rot_Z, …). ``order="extrinsic"`` rotates
    about the fixed axes, the first applied first (``q = q_3 q_2 q_1``);
    ``"intrinsic"`` about the moving body's axes (``q = q_1 q_2 q_3``). Each
    axis is normalized. As SciPy's ``Rotation.from_davenport``, consecutive
    axes must be perpendicular (to within 1e-7 of their unit vectors' cosine);
    where they are not, the result is NaN with a ``RuntimeWarning`` (SciPy
    raises ``ValueError``), as for a zero axis with a non-zero angle.

    Parameters
    ----------
    axes : array_like, shape (..., n, 3) or (3,)
        ``n`` = 1 to 3 axes, in the order they are applied; batches of axes
        broadcast against the batch of ``angles``. A single axis of shape
        ``(3,)`` takes plain angles.
    order : {{"extrinsic", "intrinsic"}}
        Also ``"e"`` or ``"i"``.
    angles : array_like, shape (..., n)
        One angle per axis; shape ``(...)`` for a single axis of shape ``(3,)``.
        The batch shape (``...``) broadcasts against that of ``axes``: ``N``
        axis triples ``(N, 3, 3)`` take angles ``(N, 3)`` or ``(3,)``.
        Radians unless ``degrees=True``.
    {degrees}
    {out}

    Returns
    -------
    ndarray, shape (..., 4)

    See Also
    --------
    to_davenport, from_euler

    Examples
    --------
    >>> axes = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
    >>> q = from_davenport(axes, "extrinsic", [0.1, 0.2, 0.3])
    >>> bool(np.allclose(q, from_euler("xyz", [0.1, 0.2, 0.3])))
    True
    """
    degrees = degrees_flag(degrees)
    extrinsic = _parse_order(order)
    axis_values = as_array("axes", axes)
    angle_values = as_array("angles", angles)
    if axis_values.ndim == 1:
        axis_values = axis_values[np.newaxis]
        angle_values = angle_values[..., np.newaxis]
    shape = tuple(axis_values.shape)
    if len(shape) < 2 or shape[-1] != 3:
        raise ValueError(f"axes must have shape (..., n, 3); got shape {shape}")
    if not 1 <= shape[-2] <= 3:
        raise ValueError(
            f"axes must hold 1 to 3 axes, shape (..., n, 3) or (3,); got shape {shape}"
        )
    _check_angles(angle_values, shape[-2])
    return call(
        _composition(extrinsic),
        out,
        ("axes", axis_values),
        ("angles", angle_values),
        degrees_at=1 if degrees else None,
    )


@overload
def to_davenport(
    q: ArrayLike, axes: ArrayLike, order: str, *, degrees: bool = False, out: Out
) -> Out: ...
@overload
def to_davenport(
    q: UnknownFloat, axes: ArrayLike, order: str, *, degrees: bool = False, out: None = None
) -> Floats: ...
@overload
def to_davenport(
    q: ArrayLike, axes: UnknownFloat, order: str, *, degrees: bool = False, out: None = None
) -> Floats: ...
@overload
def to_davenport(
    q: Float32In, axes: Float32In, order: str, *, degrees: bool = False, out: None = None
) -> Float32: ...
@overload
def to_davenport(
    q: ArrayLike, axes: ArrayLike, order: str, *, degrees: bool = False, out: None = None
) -> Float64: ...
@fill(_gufuncs.to_davenport_extrinsic)
def to_davenport(
    q: ArrayLike,
    axes: ArrayLike,
    order: str,
    *,
    degrees: bool = False,
    out: FloatArray | None = None,
) -> FloatArray:
    """The Davenport angles of the rotation ``q / ‖q‖`` about three axes.

    The inverse of :func:`from_davenport` for three axes, as SciPy's
    ``Rotation.as_davenport``: with λ the angle from the third axis to the first
    about the second, the first and third angles lie in [−π, π) and the second
    in [−λ, π − λ] (λ = π/2 for three mutually perpendicular axes, λ = 0 for a
    proper Euler sequence, the first axis equal to the third). The kernel is
    the one of :func:`to_euler`, with its gimbal-lock rule (the third angle set
    to zero, a ``UserWarning``). Axes that are not perpendicular to the next
    give NaN with a ``RuntimeWarning`` (SciPy raises ``ValueError``).

    Parameters
    ----------
    {q}
    axes : array_like, shape (..., 3, 3)
        The three axes as rows, in the order they are applied; normalized for
        you; batches broadcast against the batch of ``q``.
    order : {{"extrinsic", "intrinsic"}}
        Also ``"e"`` or ``"i"``.
    {degrees}
    {out}

    Returns
    -------
    ndarray, shape (..., 3)

    See Also
    --------
    from_davenport, to_euler

    Examples
    --------
    >>> axes = [[0, 0, 1], [1, 0, 0], [0, 0, 1]]  # z, x, z: proper Euler angles
    >>> q = from_davenport(axes, "intrinsic", [0.5, 0.25, -1.0])
    >>> to_davenport(q, axes, "intrinsic").round(12)
    array([ 0.5 ,  0.25, -1.  ])
    """
    degrees = degrees_flag(degrees)
    extrinsic = _parse_order(order)
    result = call(_decomposition(extrinsic), out, ("q", q), ("axes", axes))
    return in_degrees(result) if degrees else result
