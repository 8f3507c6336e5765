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
import numbers
import os
import re
import sys
import threading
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


Core = tuple[int | str, ...]  # a core shape: fixed sizes, or names of variable-length dimensions


def is_lazy(value: object) -> bool:
    """True for Dask arrays (and other Dask collections), without importing Dask."""
    return hasattr(value, "__dask_graph__")


def _is_rotation(value: object) -> bool:
    """True for a SciPy ``Rotation``, without importing SciPy."""
    kind = type(value)
    return kind.__name__ == "Rotation" and kind.__module__.startswith("scipy.spatial")


def _first_item(value: object) -> object:
    """The first item of nested lists and tuples (``value`` itself if it is neither)."""
    while isinstance(value, (list, tuple)) and value:
        value = value[0]
    return value


_FROM_SCIPY = (
    "SciPy's quaternions are scalar-last (x, y, z, w) and quaternio's scalar-first: "
    "pass qn.from_xyzw(r.as_quat())"
)


def object_hint(value: object, array: npt.NDArray[np.object_], core: Core | None) -> str | None:
    """What an operand NumPy made an object array of is, and what to pass instead.

    ``value`` is what the caller passed, ``array`` the object array NumPy made
    of it (``value`` itself for an object ndarray), ``core`` the operand's core
    shape where known. None where there is nothing better to say than the
    dtype (an object array of numbers).
    """
    if _is_rotation(value):
        return f"a scipy.spatial.transform.Rotation; {_FROM_SCIPY}"
    if isinstance(value, (list, tuple)) and _is_rotation(_first_item(value)):
        return (
            f"a {type(value).__name__} of scipy.spatial.transform.Rotation objects; "
            f"{_FROM_SCIPY} for each r, or qn.from_xyzw(Rotation.concatenate(rotations)"
            ".as_quat()) for them all"
        )
    for item in array.flat:
        if isinstance(item, numbers.Real):
            continue  # bool, int, float, NumPy's: not what is wrong
        kind = type(item)
        if _is_rotation(item):
            return f"dtype object, holding scipy Rotation objects; {_FROM_SCIPY} for each r"
        if kind.__module__.startswith("quaternio"):
            return (
                f"dtype object, holding {kind.__name__} objects; pass one {kind.__name__} "
                f"of the batch, or np.stack([p.array for p in {kind.__name__.lower()}s])"
            )
        held = "None" if item is None else kind.__qualname__
        if kind.__module__ != "builtins":
            held = f"{kind.__module__}.{held}"
        expected = "" if core is None else f" (an array_like of shape {core_text(core)})"
        return f"dtype object, holding {held} where a real number was expected{expected}"
    return None


def huge_int_as_float(name: str, value: int) -> float:
    """A Python int beyond int64 as the float it rounds to; ValueError beyond float64."""
    try:
        return float(value)
    except OverflowError:
        raise ValueError(
            f"{name} is an integer too large for float64 (about {len(str(abs(value)))} digits)"
        ) from None


def as_array(name: str, value: object, core: Core | None = None) -> Any:
    """``value`` as an array of real numbers: ndarrays and Dask arrays as they are.

    ``core``, where known, is the operand's core shape, named in the hint the
    TypeError for an object array gives (see :func:`object_hint`).
    """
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
        if dtype.kind == "O":
            what = object_hint(value, array, core) or what
        raise TypeError(f"{name} must hold real numbers (bool, int or float); got {what}")
    if dtype.kind == "f" and dtype.itemsize > 8:
        raise TypeError(
            f"{name} has dtype {dtype}; quaternio computes in float32 or float64, "
            "convert it explicitly"
        )
    return array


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


def _batch_shape(value: object, core: Core) -> tuple[int, ...]:
    shape = tuple(getattr(value, "shape", ()))
    return shape[: len(shape) - len(core)]


def refuse_outer_products(
    operands: Sequence[tuple[str, object, Core]], arrays: Sequence[Any]
) -> None:
    """ValueError for a scalar operand shaped like a batch beside it plus an axis of 1.

    An angle of shape ``(N, 1)`` beside axes of shape ``(N, 3)`` would broadcast
    to ``(N, N)`` items, an outer product, where one angle per axis was almost
    surely meant. The rule needs a batch of at least one axis: an angle of shape
    ``(1,)`` beside one axis ``(3,)`` is the ordinary broadcast to one item.
    ``operands`` are ``(name, value, core)`` as for :func:`prepare`, ``arrays``
    their arrays (or the values: those without a shape, Python floats, pass).
    Only shapes are read, of Dask arrays where they are known.
    """
    for k, (name, _, core) in enumerate(operands):
        if core:
            continue
        shape = tuple(getattr(arrays[k], "shape", ()))
        if len(shape) < 2 or shape[-1] != 1:
            continue
        batch = shape[:-1]
        beside = [
            other_name
            for (other_name, _, other), value in zip(operands, arrays, strict=True)
            if other and _batch_shape(value, other) == batch
        ]
        if beside:
            items = f"item of {beside[0]}" if len(beside) == 1 else "item"
            raise ValueError(
                f"{name} has shape {shape}, the batch shape {batch} of {_names(beside)} "
                f"plus an axis of length 1: it would broadcast as an outer product, every "
                f"{name} with every {items}; pass {name}[..., 0] for one {name} per item, "
                f"or {' and '.join(n + '[None]' for n in beside)} for a deliberate outer "
                "product"
            )


# For each gufunc with a scalar operand beside one with a core shape, the indices
# of its scalar operands; () for the others.
_SCALAR_BESIDE: dict[np.ufunc, tuple[int, ...]] = {}


def refuse_outer_operands(ufunc: np.ufunc, operands: Sequence[tuple[str, object]]) -> None:
    """:func:`refuse_outer_products` for ``call``'s ``(name, value)`` operands.

    Cheap where it passes: a look-up, and a glance at each scalar operand's shape.
    """
    scalars = _SCALAR_BESIDE.get(ufunc)
    if scalars is None:
        cores = core_shapes(signature_of(ufunc))[0]
        scalars = tuple(k for k, core in enumerate(cores) if not core) if any(cores) else ()
        _SCALAR_BESIDE[ufunc] = scalars
    for k in scalars:
        shape: tuple[int, ...] = getattr(operands[k][1], "shape", ())
        if len(shape) >= 2 and shape[-1] == 1:
            cores = core_shapes(signature_of(ufunc))[0]
            triples = [(n, v, c) for (n, v), c in zip(operands, cores, strict=True)]
            refuse_outer_products(triples, [v for _, v in operands])


def prepare(*operands: tuple[str, object, Core]) -> Prepared:
    """Validate ``(name, value, core_shape)`` triples for one gufunc call."""
    arrays = []
    for name, value, core in operands:
        array = as_array(name, value, core)
        check_core(name, array, core)
        arrays.append(array)
    lengths = _check_lengths(operands, arrays)
    refuse_outer_products(operands, arrays)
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
            if _SCALAR_BESIDE.get(ufunc, True):  # () for a gufunc without scalar operands
                refuse_outer_operands(ufunc, operands)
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


# ---------------------------------------------------------------- warnings at the user's line

_PACKAGE = os.path.dirname(__file__) + os.sep  # as the package's code objects name their files


def warn_at_user(message: str, category: type[Warning], stacklevel: int) -> None:
    """``warnings.warn`` at the first line outside quaternio, from ``stacklevel`` out.

    ``stacklevel`` counts from the caller of this function, as ``warnings.warn``
    does from its own caller (1 names the caller's line); the frames of the
    package from there on are skipped, so a module function called by a
    ``Quaternion`` method or operator warns at the line that used the object.
    """
    level = stacklevel
    try:
        frame = sys._getframe(level)
        while frame.f_code.co_filename.startswith(_PACKAGE) and frame.f_back is not None:
            frame, level = frame.f_back, level + 1
    except ValueError:  # fewer frames than stacklevel: warnings.warn copes
        pass
    warnings.warn(message, category, stacklevel=level + 1)


# How np.errstate is kept: a context variable holding NumPy's error state, and
# the function that makes one (NumPy 2's, not public). Without them, NumPy warns
# in the library's frames as it always has.
_ERRSTATE: Any  # contextvars.ContextVar, or None
_MAKE_ERRSTATE: Any
try:
    from numpy._core import umath as _umath

    _ERRSTATE, _MAKE_ERRSTATE = _umath._extobj_contextvar, _umath._make_extobj
except (ImportError, AttributeError):  # pragma: no cover - a NumPy that keeps it elsewhere
    _ERRSTATE = _MAKE_ERRSTATE = None

# NumPy's texts for the four IEEE flags ("call" mode receives them, "warn" adds
# " encountered in <ufunc>"), and the np.errstate keyword of each.
_FLAG_MODES = {
    "divide by zero": "divide",
    "overflow": "over",
    "underflow": "under",
    "invalid value": "invalid",
}
# The "warn" flags of the calls running now, by thread (NumPy calls the callback
# in the thread that ran the gufunc): empty but while a flag waits to be warned.
_PENDING: dict[int, list[str]] = {}


class _Deferred:
    """NumPy's error callback while a gufunc runs: ``warn`` flags kept for later.

    The user's ``warn`` modes become ``call`` with this object: a warning NumPy
    issued would point into quaternio, so the flags are kept (in ``_PENDING``)
    and warned afterwards at the user's line. The user's own ``call`` and
    ``log`` modes still reach the user's callback, and the ``write`` method of
    the user's log object.
    """

    __slots__ = ("modes", "user")

    def __init__(self, modes: dict[str, str], user: Any) -> None:
        self.modes = modes
        self.user = user

    def __call__(self, flag: str, status: int) -> None:
        if self.modes.get(_FLAG_MODES.get(flag, ""), "warn") == "warn":
            _PENDING.setdefault(threading.get_ident(), []).append(flag)
        else:
            self.user(flag, status)

    def write(self, text: str) -> None:
        self.user.write(text)


# The user's NumPy error state -> the one that defers its warnings (None when no
# mode warns). Error states are immutable objects; a user's `with np.errstate`
# makes a new one each time, hence the bound.
_DEFERRING: dict[object, object] = {}


def _deferring(state: object) -> object:
    """The error state that defers ``state``'s warnings; ``state`` is the current one."""
    deferring = None
    modes = {k: str(mode) for k, mode in np.geterr().items()}
    user = np.geterrcall()
    # A "call" mode without a callback (or "log" without a log) is NumPy's to
    # refuse, with its own error, when the flag is raised: left as it is.
    handled = ("call" not in modes.values() or user is not None) and (
        "log" not in modes.values() or hasattr(user, "write")
    )
    if state is not None and "warn" in modes.values() and handled:
        ours = {k: "call" if mode == "warn" else mode for k, mode in modes.items()}
        deferring = _MAKE_ERRSTATE(call=_Deferred(modes, user), **ours)
    if len(_DEFERRING) >= 64:
        _DEFERRING.clear()
    _DEFERRING[state] = deferring
    return deferring


def reported(stacklevel: int, run: Callable[..., Any], *args: Any, **kwargs: Any) -> Any:
    """``run(*args, **kwargs)``, with its IEEE warnings and kernel conditions at the user's line.

    ``run`` is a gufunc, or a function whose first argument is one. NumPy's
    floating-point warnings for it (``np.errstate``'s ``warn`` modes) and then
    the conditions its kernels reported (``UserWarning``) are issued after the
    call by :func:`warn_at_user` from ``stacklevel`` (counted from the caller of
    this function; 3 from ``call`` names the line that called the typed
    function, or the first one outside quaternio above it), with NumPy's text.
    The user's other modes act during the call as NumPy defines them. What this
    thread's kernels reported before (a direct use of a gufunc) is cleared
    first: it is not this call's.
    """
    _gufuncs.take_conditions()
    state = None if _ERRSTATE is None else _ERRSTATE.get()
    deferring = _DEFERRING.get(state, _DEFERRING)
    if deferring is _DEFERRING:
        deferring = _deferring(state)
    if deferring is None:
        result = run(*args, **kwargs)
    else:
        token = _ERRSTATE.set(deferring)
        try:
            result = run(*args, **kwargs)
        except BaseException as error:
            if _PENDING:  # a "raise" mode: NumPy warns of the earlier flags first
                _warn_pending(run, args, stacklevel + 1, isinstance(error, FloatingPointError))
            raise
        finally:
            _ERRSTATE.reset(token)
        if _PENDING:
            _warn_pending(run, args, stacklevel + 1)
    if messages := _gufuncs.take_conditions():
        for message in messages:
            warn_at_user(message, UserWarning, stacklevel + 1)
    return result


def _warn_pending(run: Callable[..., Any], args: Any, stacklevel: int, warn: bool = True) -> None:
    """NumPy's RuntimeWarnings for this thread's pending flags, raised in ``run``."""
    flags = _PENDING.pop(threading.get_ident(), [])
    ufunc = run if isinstance(run, np.ufunc) else args[0]
    for flag in flags if warn else ():
        warn_at_user(f"{flag} encountered in {ufunc.__name__}", RuntimeWarning, stacklevel + 1)


def warn_conditions(stacklevel: int) -> None:
    """Turn the conditions the kernels reported in this thread into UserWarnings.

    ``stacklevel`` counts from the caller of this function, as ``warnings.warn``
    does from its own caller: 1 names the caller's line, or the first line
    outside quaternio above it (see :func:`warn_at_user`).
    """
    for message in _gufuncs.take_conditions() or ():
        warn_at_user(message, UserWarning, stacklevel + 1)
