# mypy: disable-error-code="overload-overlap"
# (Each float32 overload is narrower than the float64 one after it, by design: see _typing.)
"""The symmetry family: the finite rotation groups and the reduction of rotations
by them (kernels: ``_core/kernels/symmetry.hpp``; gufunc table:
``_core/symmetry.cpp``; tests: ``tests/test_symmetry.py``).
"""

from __future__ import annotations

from typing import Any, Literal, overload

import numpy as np
import numpy.typing as npt
from numpy.typing import ArrayLike, DTypeLike

from . import _gufuncs
from ._algebra import canonical, mul
from ._conversions import from_axis_angle
from ._docstrings import fill
from ._rotation import _float_dtype
from ._typing import (
    Float32,
    Float32Dtype,
    Float32In,
    Float64,
    Float64Dtype,
    Floats,
    Out,
    UnknownFloat,
)
from ._validation import FloatArray, as_array, call, check_out, is_lazy

__all__ = ["reduce", "rotation_group"]

IntArray = npt.NDArray[np.int64]

_AXES = {"x": 0, "y": 1, "z": 2}

# The elements of the tetrahedral, octahedral and icosahedral groups in SciPy's
# order (Rotation.create_group), scalar first, one code letter per component:
# 0, 1, H = 1/2, S = √2/2, A = φ/2 and B = 1/(2φ) (φ the golden ratio, so
# A = (1 + √5)/4 and B = (√5 − 1)/4), lower case for the negative values. The
# octahedral and icosahedral groups begin with the tetrahedral one.
_TETRAHEDRAL = "0100 0010 0001 1000 HHhh HHhH HHHh HHHH hHhh hHhH hHHh hHHH"
_POLYHEDRAL = {
    "T": _TETRAHEDRAL,
    "O": _TETRAHEDRAL + " SS00 S0S0 S00S S00s S0s0 Ss00 00SS 00sS 0S0S 0s0S 0SS0 0sS0",
    "I": _TETRAHEDRAL + " 0HBA 0HBa BHA0 bHA0 0HbA 0Hba BHa0 bHa0 AH0B aH0B AH0b aH0b"
    " ABH0 aBH0 0BAH 0BAh ABh0 aBh0 0BaH 0Bah HB0A hB0A HB0a hB0a"
    " 0AHB 0AHb HAB0 hAB0 0AhB 0Ahb HAb0 hAb0 BA0H bA0H BA0h bA0h"
    " B0HA b0HA B0Ha b0Ha A0BH a0BH A0Bh a0Bh H0AB h0AB H0Ab h0Ab",
}
# The values of the letters, correctly rounded to float64 (tests/test_symmetry.py
# checks them with mpmath).
_VALUES = {
    "0": 0.0,
    "1": 1.0,
    "H": 0.5,
    "S": 0.7071067811865476,
    "A": 0.8090169943749475,
    "B": 0.30901699437494745,
}
_VALUES |= {letter.lower(): -value for letter, value in _VALUES.items() if letter.isalpha()}


def _polyhedral(name: str) -> FloatArray:
    """The group ``name`` ("T", "O" or "I") from its codes, in float64."""
    items = _POLYHEDRAL[name].split()
    return np.array([[_VALUES[c] for c in item] for item in items], dtype=np.float64)


@overload
def rotation_group(
    name: str, axis: str = "z", dtype: DTypeLike = np.float64, *, out: Out
) -> Out: ...
@overload
def rotation_group(
    name: str, axis: str = "z", dtype: Float64Dtype = np.float64, *, out: None = None
) -> Float64: ...
@overload
def rotation_group(name: str, axis: str, dtype: Float32Dtype, *, out: None = None) -> Float32: ...
@overload
def rotation_group(
    name: str, axis: str = "z", *, dtype: Float32Dtype, out: None = None
) -> Float32: ...
@overload
def rotation_group(
    name: str, axis: str = "z", dtype: DTypeLike = np.float64, *, out: None = None
) -> Float32 | Float64: ...
def rotation_group(
    name: str, axis: str = "z", dtype: DTypeLike = np.float64, *, out: FloatArray | None = None
) -> FloatArray:
    """The unit quaternions of a finite rotation group, as SciPy's ``Rotation.create_group``.

    ``"C<n>"`` is the cyclic group of the ``n`` rotations by ``2πk/n`` about
    ``axis``, ``k = 0, …, n − 1``, each ``(cos πk/n, sin πk/n e)`` (so ``w < 0``
    for ``k > n/2``, as SciPy gives them); ``"D<n>"`` is the dihedral group of
    order ``2n``: the rotations of ``"C<n>"`` made canonical (``w ≥ 0``), then
    the ``n`` half-turns about the axes at angles ``πj/n`` in the plane
    perpendicular to ``axis``, starting from the next coordinate axis (``x``
    for ``axis="z"``, ``y`` for ``"x"``, ``z`` for ``"y"``). ``"T"`` (12
    rotations), ``"O"`` (24) and ``"I"`` (60) are the rotations of the
    tetrahedron, the cube and the icosahedron, whose elements are the closed
    forms 0, ±1, ±1/2, ±√2/2, ±φ/2 and ±1/(2φ) (φ the golden ratio), correctly
    rounded; ``axis`` does not apply to them. The order of the elements is
    SciPy's, so that indices (as :func:`reduce` returns them) mean the same
    rotation in both. Half-turns have ``w = 0`` exactly (SciPy's ``6e-17``).

    Parameters
    ----------
    name : str
        ``"C<n>"`` or ``"D<n>"`` with ``n ≥ 1`` in decimal digits, ``"T"``,
        ``"O"`` or ``"I"`` (upper case, as SciPy).
    axis : {"x", "y", "z"}, optional
        The main axis of the cyclic and dihedral groups (upper case too, as SciPy).
    dtype : {float64, float32}, optional
        The result's dtype (``ValueError`` for any other).
    out : ndarray, shape (n, 4), optional
        Where to write the result instead: a writeable float32 or float64 array
        of the group's shape, whose dtype is the result's. Returned.

    Returns
    -------
    ndarray, shape (k, 4)
        The ``k`` elements, scalar first.

    Examples
    --------
    >>> rotation_group("C4")  # quarter turns about z
    array([[ 1.        ,  0.        ,  0.        ,  0.        ],
           [ 0.70710678,  0.        ,  0.        ,  0.70710678],
           [ 0.        ,  0.        ,  0.        ,  1.        ],
           [-0.70710678,  0.        ,  0.        ,  0.70710678]])
    >>> rotation_group("O").shape
    (24, 4)
    """
    if not isinstance(name, str):
        raise TypeError(f"name must be a str; got {type(name).__name__}")
    if not isinstance(axis, str) or axis.lower() not in _AXES:
        raise ValueError(f"axis must be one of 'x', 'y', 'z' (or upper case); got {axis!r}")
    chosen = _float_dtype(dtype)
    main = _AXES[axis.lower()]
    if name in ("T", "O", "I"):
        group = _polyhedral(name)
    elif name[:1] in ("C", "D") and name[1:].isascii() and name[1:].isdigit():
        order = int(name[1:])
        if order < 1:
            raise ValueError(f"name {name!r}: the group's order must be at least 1")
        cyclic = _cyclic(order, main)
        if name[0] == "C":
            group = cyclic
        else:
            # The half-turn about the axis at πj/n from the next coordinate axis e
            # is element j of the cyclic group times the half-turn about e: (0, cos, sin).
            half_turn = np.zeros(4)
            half_turn[1 + (main + 1) % 3] = 1.0
            group = np.concatenate([canonical(cyclic), mul(cyclic, half_turn)])
    else:
        raise ValueError(f"name must be 'C<n>', 'D<n>' (n >= 1), 'T', 'O' or 'I'; got {name!r}")
    if out is not None:
        filled: FloatArray = check_out(out, group.shape)
        np.copyto(filled, group)
        return filled
    result: FloatArray = group.astype(chosen)
    return result


def _cyclic(order: int, main: int) -> FloatArray:
    """The rotations by 2πk/n about the coordinate axis ``main``, k = 0..n−1, in float64.

    2πk/n = hπ + πm/n: h half-turns (h = 0, 1 or 2, the nearest multiple of π;
    their quaternions 1, e and −1 are exact, and so is their product with
    another rotation about e) and the rest, πm/n with m = 2k − hn, |m| ≤ n/2,
    whose angle is π times m/n in lowest terms: so the multiples of π are exact
    (w = 0 for the half-turn, not cos(π/2) rounded), so are the quarter-turns
    (π/2 of a reduced 1/2, where 6π/12 would round twice), and the others are
    within two roundings of the angle and the rounding of cos and sin.
    """
    k = np.arange(order)
    h = (4 * k + order) // (2 * order)  # round(2k/n), halves up
    m = 2 * k - h * order
    g = np.gcd(m, order)
    e = np.zeros(3)
    e[main] = 1.0
    rest = from_axis_angle(e, np.pi * (m // g) / (order // g))
    turns = np.zeros((3, 4))
    turns[0, 0], turns[1, 1 + main], turns[2, 0] = 1.0, 1.0, -1.0
    return mul(turns[h], rest)


@overload
def reduce(
    q: ArrayLike,
    left: ArrayLike | None = ...,
    right: ArrayLike | None = ...,
    return_indices: Literal[False] = ...,
    *,
    out: Out,
) -> Out: ...
@overload
def reduce(
    q: ArrayLike,
    left: ArrayLike | None,
    right: ArrayLike | None,
    return_indices: Literal[True],
    *,
    out: Out,
) -> tuple[Out, IntArray | None, IntArray | None]: ...
@overload
def reduce(
    q: ArrayLike,
    left: ArrayLike | None = ...,
    right: ArrayLike | None = ...,
    *,
    return_indices: Literal[True],
    out: Out,
) -> tuple[Out, IntArray | None, IntArray | None]: ...
@overload
def reduce(
    q: UnknownFloat,
    left: ArrayLike | None = ...,
    right: ArrayLike | None = ...,
    return_indices: Literal[False] = ...,
    *,
    out: None = ...,
) -> Floats: ...
@overload
def reduce(
    q: UnknownFloat,
    left: ArrayLike | None,
    right: ArrayLike | None,
    return_indices: Literal[True],
    *,
    out: None = ...,
) -> tuple[Floats, IntArray | None, IntArray | None]: ...
@overload
def reduce(
    q: UnknownFloat,
    left: ArrayLike | None = ...,
    right: ArrayLike | None = ...,
    *,
    return_indices: Literal[True],
    out: None = ...,
) -> tuple[Floats, IntArray | None, IntArray | None]: ...
@overload
def reduce(
    q: Float32In,
    left: Float32In | None = ...,
    right: Float32In | None = ...,
    return_indices: Literal[False] = ...,
    *,
    out: None = ...,
) -> Float32: ...
@overload
def reduce(
    q: Float32In,
    left: Float32In | None,
    right: Float32In | None,
    return_indices: Literal[True],
    *,
    out: None = ...,
) -> tuple[Float32, IntArray | None, IntArray | None]: ...
@overload
def reduce(
    q: Float32In,
    left: Float32In | None = ...,
    right: Float32In | None = ...,
    *,
    return_indices: Literal[True],
    out: None = ...,
) -> tuple[Float32, IntArray | None, IntArray | None]: ...
@overload
def reduce(
    q: ArrayLike,
    left: ArrayLike | None = ...,
    right: ArrayLike | None = ...,
    return_indices: Literal[False] = ...,
    *,
    out: None = ...,
) -> Float64: ...
@overload
def reduce(
    q: ArrayLike,
    left: ArrayLike | None,
    right: ArrayLike | None,
    return_indices: Literal[True],
    *,
    out: None = ...,
) -> tuple[Float64, IntArray | None, IntArray | None]: ...
@overload
def reduce(
    q: ArrayLike,
    left: ArrayLike | None = ...,
    right: ArrayLike | None = ...,
    *,
    return_indices: Literal[True],
    out: None = ...,
) -> tuple[Float64, IntArray | None, IntArray | None]: ...
@fill(_gufuncs.reduce)
def reduce(
    q: ArrayLike,
    left: ArrayLike | None = None,
    right: ArrayLike | None = None,
    return_indices: bool = False,
    *,
    out: FloatArray | None = None,
) -> FloatArray | tuple[FloatArray, IntArray | None, IntArray | None]:
    """The rotation ``p = l q r`` of smallest angle, for ``l`` in ``left`` and ``r`` in ``right``.

    As SciPy's ``Rotation.reduce``: if ``left`` and ``right`` are the symmetry
    groups of two objects (:func:`rotation_group`) and ``q`` rotates one onto
    the other, ``p`` is the smallest rotation that does it up to those
    symmetries (the misorientation of two crystals, say). The angle of ``p`` is
    ``2 acos |w|``, so ``p`` maximizes ``|w|`` over the pairs. Every
    quaternion is read as a rotation, ``q / ‖q‖``; ``p`` is a unit quaternion
    with ``w ≥ 0`` (SciPy leaves the sign of ``w`` as it comes out). ``None``
    is the identity alone.

    Ties: pairs whose ``|w|`` lies within 32 ulps of 1 (the rounding of the
    products) of the largest count as equal, and the first of them in the
    order ``(i, j)``, left major, is kept, as NumPy's ``argmax`` keeps the
    first. With both groups given, exact ties are the rule, not the exception
    (``|w|`` of ``l q r`` depends on ``r l`` alone): there SciPy's indices are
    chosen by its rounding and may differ from these, for the same angle.

    Degenerate input: a zero, infinite or NaN ``q`` gives NaN, as do group
    elements like that (a ``RuntimeWarning`` for zero and infinite ones, as in
    :func:`normalize`).

    Parameters
    ----------
    {q}
    left, right : array_like, shape (..., m, 4) and (..., k, 4), optional
        The groups (any sets of rotations will do), which broadcast with ``q``
        like its batch: usually one ``(m, 4)`` array for all. ``None``: the
        identity only. A group must have at least one element.
    return_indices : bool, optional
        Also return the indices of ``l`` in ``left`` and ``r`` in ``right``.
    {out}

    Returns
    -------
    p : ndarray, shape (..., 4)
    left_index, right_index : ndarray of int64, shape (...), or None
        With ``return_indices=True``: the indices, ``None`` for a group that
        was ``None`` (as SciPy).

    Examples
    --------
    >>> octahedral = rotation_group("O")
    >>> q = from_axis_angle([0, 0, 1], 100, degrees=True)  # 10° past a quarter turn
    >>> p, i, j = reduce(q, octahedral, return_indices=True)
    >>> float(np.degrees(2 * np.arccos(p[0])).round(9)), int(i)  # its angle
    (10.0, 15)
    >>> octahedral[i].round(6)  # a quarter turn back about z
    array([ 0.707107,  0.      ,  0.      , -0.707107])
    >>> bool(np.allclose(mul(octahedral[i], q), p))
    True
    """
    groups = [_group(label, group) for label, group in (("left", left), ("right", right))]
    operands = (("q", q), ("left", groups[0]), ("right", groups[1]))
    if not return_indices:
        return call(_gufuncs.reduce, out, *operands)
    p, i, j = call(_gufuncs.reduce_with_indices, None, *operands)
    if out is not None:
        if is_lazy(p):
            raise TypeError("out= is not supported with Dask arrays; the result is lazy")
        np.copyto(check_out(out, p.shape), p, casting="same_kind")
        p = out
    return p, (None if left is None else i), (None if right is None else j)


def _group(label: str, group: ArrayLike | None) -> Any:
    """A group operand as an array (the identity alone for None); ValueError if empty."""
    if group is None:
        return _IDENTITY
    array = as_array(label, group)
    shape = array.shape
    if len(shape) >= 2 and shape[-1] == 4 and shape[-2] == 0:
        raise ValueError(f"{label} must hold at least one rotation; got shape {tuple(shape)}")
    return array


# The group of the identity alone, for a missing group: read-only, float32 so
# that it never raises the computation's dtype.
_IDENTITY: Any = np.array([[1.0, 0.0, 0.0, 0.0]], dtype=np.float32)
_IDENTITY.flags.writeable = False
