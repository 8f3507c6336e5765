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
import warnings
from collections.abc import Callable, Sequence
from typing import Any, NamedTuple, TypeAlias

import numpy as np
import numpy.typing as npt

from . import _gufuncs

FloatArray: TypeAlias = npt.NDArray[np.floating[Any]]

QUATERNION = (4,)
MATRIX3 = (3, 3)
MATRIX4 = (4, 4)

_FLOAT32 = np.dtype(np.float32)
_FLOAT64 = np.dtype(np.float64)
# Each gufunc's single-item fast path (see _core/single.hpp).
_SINGLE = _gufuncs.single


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
    if type(value) is np.ndarray or is_lazy(value):
        array: Any = value
    elif isinstance(value, np.ndarray):
        # A subclass (np.matrix, a user's) as a plain ndarray view: results are
        # plain arrays, and np.matrix's 2-d rules cannot reshape them.
        array = value.view(np.ndarray)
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


Core = tuple[int | str, ...]  # a core shape: fixed sizes, or names of variable-length dimensions


def core_text(core: Core) -> str:
    """``(..., 4)``, ``(..., n, 4)``; ``(...)`` for a scalar core."""
    return "(" + ", ".join(["...", *map(str, core)]) + ")"


def check_core(name: str, array: Any, core: Core) -> None:
    """Raise ValueError unless ``array.shape`` ends in ``core`` (names match any length)."""
    shape = tuple(array.shape)
    trailing = shape[len(shape) - len(core) :] if core else ()
    if len(shape) < len(core) or any(
        isinstance(want, int) and got != want for got, want in zip(trailing, core, strict=True)
    ):
        raise ValueError(f"{name} must have shape {core_text(core)}; got shape {shape}")


def _dimension_signature(part: str) -> tuple[Core, ...]:
    return tuple(
        tuple(int(d) if d.isdigit() else d for d in group.split(",") if d)
        for group in re.findall(r"\(([^)]*)\)", part)
    )


def signature_of(ufunc: np.ufunc) -> str:
    """``ufunc.signature``, or ``"(),()->()"`` for a plain element-wise ufunc.

    NumPy registers a gufunc whose core shapes are all scalar as a plain ufunc,
    without a signature.
    """
    if ufunc.signature is not None:
        return str(ufunc.signature)
    return ",".join(["()"] * ufunc.nin) + "->" + ",".join(["()"] * ufunc.nout)


_CORE_SHAPES: dict[str, tuple[tuple[Core, ...], tuple[Core, ...]]] = {}


def core_shapes(signature: str) -> tuple[tuple[Core, ...], tuple[Core, ...]]:
    """The input and output core shapes of a gufunc signature (parsed once).

    ``"(n,4),(n)->(4)"`` gives ``((("n", 4), ("n",)), ((4,),))``.
    """
    shapes = _CORE_SHAPES.get(signature)
    if shapes is None:
        inputs, outputs = signature.replace(" ", "").split("->")
        shapes = _CORE_SHAPES[signature] = (
            _dimension_signature(inputs),
            _dimension_signature(outputs),
        )
    return shapes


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
    lengths: dict[str, int]  # the length of each named core dimension, where known


def _names(names: Sequence[str]) -> str:
    return names[0] if len(names) == 1 else ", ".join(names[:-1]) + " and " + names[-1]


def _check_lengths(
    operands: Sequence[tuple[str, object, Core]], arrays: Sequence[Any]
) -> dict[str, int]:
    """The length of each named core dimension; ValueError unless the operands agree."""
    seen: dict[str, tuple[str, int]] = {}
    for (name, _, core), array in zip(operands, arrays, strict=True):
        for dim, length in zip(core, array.shape[array.ndim - len(core) :], strict=True):
            if isinstance(dim, int) or not isinstance(length, int):
                continue  # a fixed size, or a Dask length not known yet
            first = seen.setdefault(dim, (name, length))
            if first[1] != length:
                raise ValueError(
                    f"{first[0]} and {name} must have the same length along their "
                    f"dimension {dim}; got {first[1]} and {length}"
                )
    return {dim: length for dim, (_, length) in seen.items()}


def prepare(*operands: tuple[str, object, Core]) -> Prepared:
    """Validate ``(name, value, core_shape)`` triples for one gufunc call."""
    arrays = []
    for name, value, core in operands:
        array = as_array(name, value)
        check_core(name, array, core)
        arrays.append(array)
    lengths = _check_lengths(operands, arrays)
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
    return Prepared(arrays, dtype, batch, lengths)


def check_out(
    out: object,
    shape: tuple[int, ...] | None,
    name: str = "out",
    dtypes: tuple[np.dtype[Any], ...] = (_FLOAT32, _FLOAT64),
) -> npt.NDArray[Any]:
    """Raise unless ``out`` is a writeable ndarray of one of ``dtypes`` and the result's shape.

    ``name`` is how the messages call it: ``out``, or ``out[1]`` for the second
    array of a tuple given to a function with several results.
    """
    if not isinstance(out, np.ndarray):
        raise TypeError(f"{name} must be a numpy.ndarray; got {type(out).__name__}")
    if out.dtype not in dtypes:
        order = "" if out.dtype.isnative else " in native byte order"
        allowed = " or ".join(str(d) for d in dtypes)
        raise TypeError(f"{name} must have dtype {allowed}{order}; got {out.dtype}")
    if shape is not None and out.shape != shape:
        raise ValueError(f"{name} must have shape {shape}; got shape {out.shape}")
    if not out.flags.writeable:
        raise ValueError(f"{name} is read-only")
    return out


def check_outs(out: object, count: int) -> tuple[object, ...]:
    """``out`` of a function with ``count`` results as a tuple of that length, or raise.

    As for a ufunc with several outputs, ``out`` is a tuple holding one array
    per result.
    """
    if not isinstance(out, tuple):
        raise TypeError(
            f"out must be a tuple of {count} arrays, one for each result; got {type(out).__name__}"
        )
    if len(out) != count:
        raise ValueError(
            f"out must be a tuple of {count} arrays, one for each result; got a tuple of {len(out)}"
        )
    return out


_LAZY_SIGNATURES: dict[str, tuple[str, dict[str, int]]] = {}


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

    if signature not in _LAZY_SIGNATURES:
        _LAZY_SIGNATURES[signature] = re.sub(r"\d+", rename, signature), sizes
    return _LAZY_SIGNATURES[signature]


_LOOPS: dict[tuple[np.ufunc, np.dtype[Any]], tuple[dict[str, Any], tuple[np.dtype[Any], ...]]] = {}


def loop_for(
    ufunc: np.ufunc, dtype: np.dtype[Any]
) -> tuple[dict[str, Any], tuple[np.dtype[Any], ...]]:
    """The keywords that select ``ufunc``'s loop for ``dtype``, and its results' dtypes.

    ``dtype=`` names the results' dtype, which is the computation dtype for every
    gufunc with float results; one with a bool result (``approx_equal``) is asked
    for its loop by the whole type signature (``"ddd->?"``) instead.
    """
    key = (ufunc, dtype)
    if key not in _LOOPS:
        keywords: dict[str, Any] = {"dtype": dtype}
        results = (dtype,) * ufunc.nout
        for types in ufunc.types:
            inputs, outputs = types.split("->")
            if set(outputs) <= set("fd"):
                break  # float results: dtype= selects the loop
            if all(c == dtype.char for c in inputs if c in "fd"):
                keywords = {"signature": types}
                results = tuple(dtype if c in "fd" else np.dtype(c) for c in outputs)
                break
        _LOOPS[key] = keywords, results
    return _LOOPS[key]


def _apply_lazy(ufunc: np.ufunc, prepared: Prepared) -> Any:
    import dask.array as da

    signature, sizes = _lazy_signature(signature_of(ufunc))
    keywords, results = loop_for(ufunc, prepared.dtype)
    dtypes: Any = results if ufunc.nout > 1 else results[0]
    return da.apply_gufunc(  # type: ignore[no-untyped-call]
        # Each chunk warns of its own conditions, and computes in the declared
        # dtype (apply_gufunc keeps its own dtype= for the meta).
        functools.partial(reported, 1, ufunc, **keywords),
        signature,
        *prepared.arrays,
        output_dtypes=dtypes,
        output_sizes=sizes,
        allow_rechunk=True,  # core dimensions are 3 or 4 long: one chunk is cheap
        dtype=results[0],
    )


def apply(ufunc: np.ufunc, prepared: Prepared, out: object = None) -> Any:
    """Call ``ufunc`` on validated operands, into ``out`` if given.

    ``out`` is one array, or for a gufunc with several results a tuple of one
    array per result (named ``out[0]``, ``out[1]``, ... in the messages).
    """
    if any(is_lazy(array) for array in prepared.arrays):
        if out is not None:
            raise TypeError("out= is not supported with Dask arrays; the result is lazy")
        return _apply_lazy(ufunc, prepared)
    keywords, results = loop_for(ufunc, prepared.dtype)
    if out is None:
        return ufunc(*prepared.arrays, **keywords)
    outs = (out,) if ufunc.nout == 1 else check_outs(out, ufunc.nout)
    checked = tuple(
        check_out(
            array,
            _result_shape(prepared, core),
            "out" if ufunc.nout == 1 else f"out[{k}]",
            (_FLOAT32, _FLOAT64) if dtype.kind == "f" else (dtype,),
        )
        for k, (array, core, dtype) in enumerate(
            zip(outs, core_shapes(signature_of(ufunc))[1], results, strict=True)
        )
    )
    return ufunc(*prepared.arrays, out=checked if ufunc.nout > 1 else checked[0], **keywords)


def _result_shape(prepared: Prepared, core: Core) -> tuple[int, ...] | None:
    """The shape of a result of core shape ``core``; None where a length is not known."""
    if prepared.batch is None or not all(isinstance(d, int) or d in prepared.lengths for d in core):
        return None
    return prepared.batch + tuple(d if isinstance(d, int) else prepared.lengths[d] for d in core)


# ---------------------------------------------------------------- the call

# Array dtypes that pass to a gufunc unvalidated: float32 and float64 in native order;
# and scalars, whose dtype rules in a gufunc are ours (Python floats weak, NumPy's not).
_DIRECT = (_FLOAT32, _FLOAT64)
_SCALARS: tuple[type, ...] = (float, np.float32, np.float64)


def _out_fits(out: object, ufunc: np.ufunc, values: Sequence[object]) -> bool:
    """True if ``out`` is a float ndarray that NumPy would fill as we do.

    A gufunc broadcasts its inputs to the shape of ``out``; quaternio instead
    requires ``out`` to have the inputs' broadcast shape. They agree when every
    input's batch shape is ``out``'s or empty, and at least one is ``out``'s.
    (A read-only ``out`` is refused by the gufunc itself, before it writes.)
    Only for fixed core shapes: a named dimension's length needs the checks.
    """
    if not (type(out) is np.ndarray and out.dtype in _DIRECT):
        return False
    if loop_for(ufunc, out.dtype)[1][0].kind != "f":
        return False  # a bool result (approx_equal): NumPy would cast it into a float out
    in_cores, out_cores = core_shapes(signature_of(ufunc))
    if not all(isinstance(d, int) for core in (*in_cores, out_cores[0]) for d in core):
        return False
    batch = out.shape[: out.ndim - len(out_cores[0])]
    batches = [  # the values are ndarrays or scalars here
        value.shape[: value.ndim - len(core)] if type(value) is np.ndarray else ()
        for value, core in zip(values, in_cores, strict=True)
    ]
    return all(b in (batch, ()) for b in batches) and (batch == () or batch in batches)


def call(
    ufunc: np.ufunc,
    out: Any,
    *operands: tuple[str, object],
    degrees_at: int | None = None,
) -> FloatArray:
    """Validate ``(name, value)`` operands and apply ``ufunc`` to them.

    The operands' core shapes come from the gufunc's signature. ``degrees_at`` is
    the index of an operand given in degrees, converted to radians at the
    computation's precision. A gufunc with several results gives a tuple.
    Conditions the kernels report (see ``_gufuncs.take_conditions``) become
    ``UserWarning``s at the line that called the typed function (for Dask
    arrays, when each chunk is computed). The one-item path declines any call
    whose kernel reported one, as it declines IEEE flags.
    """
    if degrees_at is None:
        if out is None:
            # One item of float ndarrays: one kernel call in C (None if it is not that).
            single: FloatArray | None = _SINGLE[ufunc](operands)
            if single is not None:
                return single
        values = [value for _, value in operands]
        # Batches of float ndarrays (or float scalars) go straight to the gufunc,
        # whose dtype rules are ours for these inputs; anything it refuses (a
        # wrong shape, a dtype without a loop) is diagnosed by the checks below.
        if all(
            (type(value) is np.ndarray and value.dtype in _DIRECT) or type(value) in _SCALARS
            for value in values
        ) and (out is None or _out_fits(out, ufunc, values)):
            try:
                direct: FloatArray = reported(3, ufunc, *values, out=out)
            except (ValueError, TypeError):
                pass
            else:
                return direct
    in_cores = core_shapes(signature_of(ufunc))[0]
    prepared = prepare(
        *[(name, value, core) for (name, value), core in zip(operands, in_cores, strict=True)]
    )
    if degrees_at is not None:
        # Cast first: deg2rad of an int8 or float16 angle would round in float16.
        angle = prepared.arrays[degrees_at].astype(prepared.dtype, copy=False)
        prepared.arrays[degrees_at] = np.deg2rad(angle)
    result: FloatArray = reported(3, apply, ufunc, prepared, out)
    return result


def degrees_flag(degrees: object) -> bool:
    """``degrees`` as a bool; TypeError for anything but ``bool`` or ``np.bool_``.

    A truthy string (``degrees="no"``) or a number would otherwise silently
    select degrees: only the two booleans say which unit is meant.
    """
    if isinstance(degrees, bool | np.bool_):
        return bool(degrees)
    text = repr(degrees)
    text = text if len(text) <= 40 else text[:37] + "..."
    raise TypeError(
        f"degrees must be a bool (True or False); got {text} of type {type(degrees).__name__}"
    )


def in_degrees(result: FloatArray) -> FloatArray:
    """A result's angles, in radians, converted to degrees: in place on a fresh
    (or the caller's ``out=``) array; a lazy Dask result gets a lazy conversion."""
    converted: FloatArray = (
        np.rad2deg(result, out=result) if isinstance(result, np.ndarray) else np.rad2deg(result)
    )
    return converted


def reported(stacklevel: int, run: Callable[..., Any], *args: Any, **kwargs: Any) -> Any:
    """``run(*args, **kwargs)``, then the conditions its kernels reported, as UserWarnings.

    What this thread reported before (a direct use of a gufunc) is cleared first:
    it is not this call's. ``stacklevel`` as for :func:`warn_conditions`, counted
    from the caller of this function; 3 from ``call`` names the line that called
    the typed function.
    """
    _gufuncs.take_conditions()
    result = run(*args, **kwargs)
    warn_conditions(stacklevel + 1)
    return result


def warn_conditions(stacklevel: int) -> None:
    """Turn the conditions the kernels reported in this thread into UserWarnings.

    ``stacklevel`` counts from the caller of this function, as ``warnings.warn``
    does from its own caller: 1 names the caller's line.
    """
    for message in _gufuncs.take_conditions() or ():
        warnings.warn(message, UserWarning, stacklevel=stacklevel + 1)
