"""The types the typed functions' overloads share: which dtype and which shape a call gives.

The rule they encode is :func:`quaternio._validation.computation_dtype`'s: a call
computes in float32 when its array operands are float32 (or float16, which computes
in float32) and its other operands Python scalars, which are weak (NEP 50: an angle
of 0.5 keeps a float32 axis float32); in float64 otherwise (lists, ints, float64
anywhere, a NumPy float64 scalar, which is strong). With ``out=`` the result is
``out``. Each function lists its overloads in this order: ``out=``; a float64
scalar where a weak scalar may stand (``np.float64`` is a subclass of ``float``, so
it must be caught before the float32 overload); float32; everything else, float64.

Functions whose result for one item is a NumPy scalar (``norm``, ``angle``, ...)
also overload on the shape: a 1-D array (NumPy's shape-typed
``ndarray[tuple[int], ...]``) or a flat sequence of numbers is one item, and gives
a scalar; an array of 2 to 5 dimensions or a nested sequence is a batch, and gives
an array; an array whose shape is not known statically (``NDArray``, whose shape
is ``tuple[Any, ...]``) gives the union of both.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, Literal, NoReturn, SupportsIndex, TypeAlias, TypeVar

import numpy as np
from numpy.typing import NDArray

# An array of floats of a precision not known statically (the library's own
# arrays are typed so): the overload for it comes first (only such a dtype matches
# floating[NoReturn]), and gives the results typed as generically.
Floats: TypeAlias = NDArray[np.floating[Any]]
UnknownFloat: TypeAlias = np.ndarray[Any, np.dtype[np.floating[NoReturn]]]

Float32: TypeAlias = NDArray[np.float32]
Float64: TypeAlias = NDArray[np.float64]
Bools: TypeAlias = NDArray[np.bool_]

# Operands that compute in float32: arrays, and where a scalar may stand, weak scalars.
Float32In: TypeAlias = NDArray[np.float32] | NDArray[np.float16]
Float32Weak: TypeAlias = Float32In | np.float32 | np.float16 | float
Float32Scalar: TypeAlias = np.float32 | np.float16 | float

# out= and the tuple of outs of a function with several results: the results are them.
Out = TypeVar("Out", bound=NDArray[np.floating[Any]])
Out1 = TypeVar("Out1", bound=NDArray[np.floating[Any]])
Out2 = TypeVar("Out2", bound=NDArray[np.floating[Any]])
Out3 = TypeVar("Out3", bound=NDArray[np.floating[Any]])
BoolOut = TypeVar("BoolOut", bound=NDArray[np.bool_])

# Shapes. A shape that is not known statically is tuple[Any, ...], which matches
# every fixed-length tuple too, so one-item overloads would catch it: the
# overloads on UnknownShape come first, and only such a shape matches
# tuple[NoReturn] (no real tuple of ints does).
_Unknown: TypeAlias = tuple[NoReturn]
_Batch: TypeAlias = (
    tuple[int, int]
    | tuple[int, int, int]
    | tuple[int, int, int, int]
    | tuple[int, int, int, int, int]
)
UnknownShape32: TypeAlias = (
    np.ndarray[_Unknown, np.dtype[np.float32]] | np.ndarray[_Unknown, np.dtype[np.float16]]
)
UnknownShape: TypeAlias = np.ndarray[_Unknown, np.dtype[Any]]
One32: TypeAlias = (
    np.ndarray[tuple[int], np.dtype[np.float32]] | np.ndarray[tuple[int], np.dtype[np.float16]]
)
One: TypeAlias = np.ndarray[tuple[int], np.dtype[Any]] | Sequence[float]
Batch32: TypeAlias = (
    np.ndarray[_Batch, np.dtype[np.float32]] | np.ndarray[_Batch, np.dtype[np.float16]]
)
Batch: TypeAlias = (
    np.ndarray[_Batch, np.dtype[Any]]
    | Sequence[Sequence[float]]
    | Sequence[Sequence[Sequence[float]]]
)
Scalar: TypeAlias = float | np.floating[Any] | np.integer[Any] | np.bool_

# The constructors' dtype= (float32 or float64, as _rotation._float_dtype takes it).
Float32Dtype: TypeAlias = (
    type[np.float32] | np.dtype[np.float32] | Literal["float32", "f4", "<f4", "single", "f"]
)
Float64Dtype: TypeAlias = (
    type[np.float64]
    | type[float]
    | np.dtype[np.float64]
    | Literal["float64", "f8", "<f8", "double", "d"]
)
Shape: TypeAlias = SupportsIndex | tuple[SupportsIndex, ...]
