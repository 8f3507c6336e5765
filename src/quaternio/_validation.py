"""Input checking and the call into the compiled gufuncs.

Every public function goes through :func:`prepare` (turn each argument into an
array, check its dtype and trailing shape, check that the batch shapes
broadcast, pick the computation dtype) and then :func:`apply` (check ``out=``
and call the gufunc, or hand it to Dask for a lazy array).

Only ``shape`` and ``dtype`` are read, never values, so a Dask array stays lazy
and an ndarray of the right dtype reaches the gufunc without a copy.
"""

from __future__ import annotations

import functools
import itertools
import re
from collections.abc import Sequence
from typing import Any, NamedTuple, TypeAlias

import numpy as np
import numpy.typing as npt

FloatArray: TypeAlias = npt.NDArray[np.floating[Any]]

QUATERNION = (4,)
VECTOR = (3,)
SCALAR = ()
MATRIX3 = (3, 3)
MATRIX4 = (4, 4)

_FLOAT32 = np.dtype(np.float32)
_FLOAT64 = np.dtype(np.float64)


def _shape_text(core: tuple[int, ...]) -> str:
    return "(" + ", ".join(["..."] + [str(n) for n in core]) + ")" if core else "any shape"


def is_lazy(value: object) -> bool:
    """True for Dask arrays (and other Dask collections), without importing Dask."""
    return hasattr(value, "__dask_graph__")


def huge_int_as_float(name: str, value: int) -> float:
    """A Python int beyond int64 as the float it rounds to; ValueError beyond float64."""
    try:
        return float(value)
    except OverflowError:
        raise ValueError(
            f"{name} is an integer too large for float64 (about {len(str(abs(value)))} digits)"
        ) from None


def as_array(name: str, value: object) -> Any:
    """``value`` as an array of real numbers: ndarrays and Dask arrays as they are."""
    if isinstance(value, np.ndarray) or is_lazy(value):
        array: Any = value
    else:
        if value is None:
            raise TypeError(f"{name} must be array_like of real numbers; got None")
        if type(value) is int and not -(2**63) <= value < 2**63:
            value = huge_int_as_float(name, value)  # NumPy would make an object array
        try:
            array = np.asarray(value)
        except (ValueError, TypeError) as error:
            raise ValueError(
                f"{name} must be array_like of real numbers; could not convert it ({error})"
            ) from None
    dtype = array.dtype
    if dtype.kind not in "biuf":
        what = "complex numbers" if dtype.kind == "c" else f"dtype {dtype}"
        raise TypeError(f"{name} must hold real numbers (bool, int or float); got {what}")
    if dtype.kind == "f" and dtype.itemsize > 8:
        raise TypeError(
            f"{name} has dtype {dtype}; quaternio computes in float32 or float64, "
            "convert it explicitly"
        )
    return array


def check_core(name: str, array: Any, core: tuple[int, ...]) -> None:
    """Raise ValueError unless ``array.shape`` ends in ``core``."""
    shape = tuple(array.shape)
    if len(shape) < len(core) or shape[len(shape) - len(core) :] != core:
        raise ValueError(f"{name} must have shape {_shape_text(core)}; got shape {shape}")


def computation_dtype(values: Sequence[object], arrays: Sequence[Any]) -> np.dtype[Any]:
    """float32 when the inputs are float32 (or float16), float64 otherwise.

    Python ``int`` and ``float`` scalars are weak, as in NumPy 2 (NEP 50): an angle
    of 0.5 does not turn a float32 batch into float64. Integers and bools compute
    in float64.
    """
    parts: list[Any] = [
        value if type(value) in (int, float) else array.dtype
        for value, array in zip(values, arrays, strict=True)
    ]
    common = np.result_type(*parts)
    if common.kind == "f" and common.itemsize <= 4:
        return _FLOAT32
    return _FLOAT64


class Prepared(NamedTuple):
    """Validated operands of one call, ready for :func:`apply`."""

    arrays: list[Any]
    dtype: np.dtype[Any]
    batch: tuple[int, ...] | None  # None when a lazy array's shape is not known


def _names(names: Sequence[str]) -> str:
    return names[0] if len(names) == 1 else ", ".join(names[:-1]) + " and " + names[-1]


def prepare(*operands: tuple[str, object, tuple[int, ...]]) -> Prepared:
    """Validate ``(name, value, core_shape)`` triples for one gufunc call."""
    arrays = []
    for name, value, core in operands:
        array = as_array(name, value)
        check_core(name, array, core)
        arrays.append(array)
    dtype = computation_dtype([value for _, value, _ in operands], arrays)
    batches = [
        tuple(array.shape[: array.ndim - len(core)])
        for array, (_, _, core) in zip(arrays, operands, strict=True)
    ]
    batch: tuple[int, ...] | None
    if all(isinstance(n, int) for shape in batches for n in shape):
        try:
            batch = np.broadcast_shapes(*batches)
        except ValueError:
            names = _names([name for name, _, _ in operands])
            shapes = ", ".join(str(tuple(a.shape)) for a in arrays)
            raise ValueError(f"{names} do not broadcast together: shapes {shapes}") from None
    else:  # a Dask array with unknown chunk sizes: Dask checks when it knows
        batch = None
    return Prepared(arrays, dtype, batch)


def check_out(out: object, shape: tuple[int, ...] | None) -> npt.NDArray[Any]:
    """Raise unless ``out`` is a writeable float ndarray of the result's shape."""
    if not isinstance(out, np.ndarray):
        raise TypeError(f"out must be a numpy.ndarray; got {type(out).__name__}")
    if out.dtype not in (_FLOAT32, _FLOAT64):
        order = "" if out.dtype.isnative else " in native byte order"
        raise TypeError(f"out must have dtype float32 or float64{order}; got {out.dtype}")
    if shape is not None and out.shape != shape:
        raise ValueError(f"out must have shape {shape}; got shape {out.shape}")
    if not out.flags.writeable:
        raise ValueError("out is read-only")
    return out


@functools.cache
def _lazy_signature(signature: str) -> tuple[str, dict[str, int]]:
    """The gufunc signature with a distinct name for every fixed core dimension.

    Dask's ``apply_gufunc`` reads a signature with names, not sizes: "(4)->(3,3)"
    becomes "(d0)->(d1,d2)" with output sizes {"d1": 3, "d2": 3}.
    """
    counter = itertools.count()
    sizes: dict[str, int] = {}

    def rename(match: re.Match[str]) -> str:
        name = f"d{next(counter)}"
        sizes[name] = int(match.group())
        return name

    return re.sub(r"\d+", rename, signature), sizes


def _apply_lazy(ufunc: np.ufunc, prepared: Prepared) -> Any:
    import dask.array as da

    signature, sizes = _lazy_signature(ufunc.signature)
    dtypes: Any = (prepared.dtype,) * ufunc.nout if ufunc.nout > 1 else prepared.dtype
    return da.apply_gufunc(  # type: ignore[no-untyped-call]
        ufunc,
        signature,
        *prepared.arrays,
        output_dtypes=dtypes,
        output_sizes=sizes,
        allow_rechunk=True,  # core dimensions are 3 or 4 long: one chunk is cheap
        dtype=prepared.dtype,
    )


def apply(
    ufunc: np.ufunc,
    prepared: Prepared,
    out: object = None,
    out_core: tuple[int, ...] = (),
) -> Any:
    """Call ``ufunc`` on validated operands; ``out_core`` is the result's core shape."""
    if any(is_lazy(array) for array in prepared.arrays):
        if out is not None:
            raise TypeError("out= is not supported with Dask arrays; the result is lazy")
        return _apply_lazy(ufunc, prepared)
    if out is None:
        return ufunc(*prepared.arrays, dtype=prepared.dtype)
    shape = None if prepared.batch is None else prepared.batch + out_core
    return ufunc(*prepared.arrays, out=check_out(out, shape), dtype=prepared.dtype)
