"""The test registry: one row per public function, and what the generic tests derive from it.

Every generic test (layouts, dtypes, Dask, the single-item fast path, the fuzz
against the twins, leaks, threads, bad input) iterates over ``ROWS``. A row
names the function, its gufunc and its twin (the plain-NumPy statement of its
specification in ``twins.py``) and adds only what cannot be read off them:

* ``bound``: the rounding the fuzz allows against the twin, as the size that
  rounding errors scale with (default: the largest component of each result
  item); None where the mathematics fixes every bit (copies, sign changes);
* ``domain``: how to sample an operand where normal random numbers are wrong;
* ``also``: another core shape an operand accepts.

Everything else is derived: the operand names from the function's positional
parameters, which of them may be left out (a default of None), whether it takes
``out=`` and ``degrees=``, and the core shapes of operands and results from the
gufunc's signature, with named (variable-length) dimensions as strings.

Adding a public function adds one row here; ``test_layout`` fails until it has one.
"""

from __future__ import annotations

import inspect
import itertools
import re
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any, NamedTuple

import numpy as np
import numpy.typing as npt
import twins

import quaternio as qn
from quaternio import _gufuncs

Array = npt.NDArray[Any]
Core = tuple[int | str, ...]  # a core shape: fixed sizes, and names of variable ones
Form = tuple[tuple[str, Core], ...]  # the operands of one way of calling, with their cores
# (operands in float64 by name, results in float64 with each item's core flattened
# into one last axis) -> the size rounding errors scale with, broadcastable to each result
Bound = Callable[[Mapping[str, Array], Sequence[Array]], Sequence[Any]]

# The public names that are not module functions; every other name in __all__ needs a row.
NOT_FUNCTIONS = frozenset({"Quaternion", "i", "j", "k", "__version__"})

# The size of a named core dimension where a test does not choose one.
SIZE = 2


# ---------------------------------------------------------------- signatures

_DIMENSION = re.compile(r"\d+|[A-Za-z_]\w*")


def parse_signature(signature: str) -> tuple[tuple[Core, ...], tuple[Core, ...]]:
    """The core shapes of a gufunc's inputs and of its results.

    ``"(4),(3)->(3)"`` gives ``(((4,), (3,)), ((3,),))``; a named dimension stays
    a name: ``"(n,4),(n)->(4)"`` gives ``((("n", 4), ("n",)), ((4,),))``.
    """

    def cores(side: str) -> tuple[Core, ...]:
        groups = [[d for d in group.split(",") if d] for group in re.findall(r"\(([^()]*)\)", side)]
        for d in itertools.chain.from_iterable(groups):
            if not _DIMENSION.fullmatch(d):
                raise ValueError(f"unsupported core dimension {d!r} in {signature!r}")
        return tuple(tuple(int(d) if d.isdigit() else d for d in group) for group in groups)

    inputs, results = signature.replace(" ", "").split("->")
    return cores(inputs), cores(results)


def concrete(core: Core, sizes: Mapping[str, int]) -> tuple[int, ...]:
    """``core`` with its named dimensions given their sizes."""
    return tuple(d if isinstance(d, int) else sizes[d] for d in core)


def shape_text(core: Core) -> str:
    """A core shape as the library's messages write it: ``(..., 3, 3)``."""
    return "(" + ", ".join(["...", *map(str, core)]) + ")"


class Domain(NamedTuple):
    """Where an operand's sample values lie: ``make`` maps values of core shape
    ``source``, drawn as plain numbers, to values for the operand's core shape."""

    source: tuple[int, ...]
    make: Callable[[Array, tuple[int, ...]], Array]


def _rotations(q: Array, core: tuple[int, ...]) -> Array:
    """The rotation matrix of q, or its homogeneous transform."""
    return twins.to_matrix(q) if core == (3, 3) else twins.to_homogeneous(q)


ROTATION_MATRICES = Domain((4,), _rotations)


# ---------------------------------------------------------------- the fuzz's bounds


def largest(a: Any) -> Any:
    """max |a_i| over the last axis, ignoring NaN and infinities, as a column."""
    a = np.abs(np.asarray(a, dtype=np.float64))
    return np.where(np.isfinite(a), a, 0.0).max(axis=-1, initial=0.0, keepdims=True)


def largest_component(args: Mapping[str, Array], results: Sequence[Array]) -> list[Any]:
    return [largest(r) for r in results]


def _mul_bound(args: Mapping[str, Array], results: Sequence[Array]) -> list[Any]:
    # Component i of p q sums the four products p_j q_(i xor j), which may cancel.
    p, q = np.abs(args["p"]), np.abs(args["q"])
    terms = [sum(p[..., j] * q[..., i ^ j] for j in range(4)) for i in range(4)]
    return [np.stack(np.broadcast_arrays(*terms), axis=-1)]


def _slerp_bound(args: Mapping[str, Array], results: Sequence[Array]) -> list[Any]:
    # The weights, and the terms of t Ω and (1 − t) Ω whose rounding sin amplifies.
    t = args["t"]
    _, _, ka, kb = twins.slerp_weights(args["p"], args["q"], t)
    return [(np.abs(ka) + np.abs(kb) + np.abs(t) + np.abs(1 - t) + 1)[..., None]]


def _from_rotvec_bound(args: Mapping[str, Array], results: Sequence[Array]) -> list[Any]:
    # A unit quaternion of sin and cos of θ/2, θ = ‖r‖ ≤ √3 max |r_i| known to rounding.
    return [1 + 2 * largest(args["rotvec"])]


def _to_homogeneous_bound(args: Mapping[str, Array], results: Sequence[Array]) -> list[Any]:
    block = np.zeros((4, 4))
    block[:3, :3] = 1  # a rotation; the translation and the last row are copied exactly
    return [block.reshape(16)]


def _from_matrix_bound(args: Mapping[str, Array], results: Sequence[Array]) -> list[Any]:
    # Read as it is (within the tolerance of a rotation): each of Shepperd's
    # components adds up to four entries (and 1) before it is divided by the
    # length of the vector they make. Where finite entries sum past the
    # overflow limit the largest divisor is undefined, and so is the result (an
    # infinite bound: anything goes); an infinite or NaN entry must give all
    # NaN (the bound is then immaterial: the NaN pattern is checked).
    m = args["m"][..., :3, :3]
    size = 1 + np.sum(np.abs(m), axis=(-2, -1))
    with np.errstate(invalid="ignore"):
        scale = np.where(np.isinf(size), np.inf, size / twins.norm(twins.shepperd_vector(m)))
    # Replaced by the nearest rotation: the polar factor's condition number
    # s1 / (s2 + s3) (singular values, largest first), as for any algorithm.
    # Where det m is within rounding of 0 (s3 near s1's rounding; the dtype is
    # not known here, float32's covers both) its sign, so NaN or a rotation, is
    # rounding's; and near the tolerance either reading will do: anything goes.
    deviation = twins.rotation_deviation(m)
    _, s, _ = twins.nearest_rotation(m)
    with np.errstate(divide="ignore", invalid="ignore"):
        conditioning = 4 * s[..., 0] / (s[..., 1] + s[..., 2])
    undetermined = np.abs(s[..., 2]) <= 64 * np.finfo(np.float32).eps * s[..., 0]
    tolerances = twins.ROTATION_TOLERANCE.values()
    near_threshold = np.any([(deviation > t / 4) & (deviation < 4 * t) for t in tolerances], axis=0)
    nearest = np.where(undetermined | near_threshold, np.inf, scale + conditioning)
    scale = np.where(deviation <= min(tolerances), scale, nearest)
    scale = np.where(np.isfinite(m).all(axis=(-2, -1)), scale, 1.0)
    return [scale[..., None]]


def _vector_bound(operand: str) -> Bound:
    """Three terms the size of ``operand`` (the vector being rotated) add up."""
    return lambda args, results: [3 * largest(args[operand])]


# ---------------------------------------------------------------- the row


@dataclass(frozen=True)
class Row:
    """One public function: what is declared, and what is derived from it (properties)."""

    function: Callable[..., Any]
    gufunc: np.ufunc  # the compiled gufunc it calls
    twin: Callable[..., Any]  # its specification in plain NumPy (twins.py)
    # The size rounding errors scale with, for the fuzz; None: every bit is fixed.
    bound: Bound | None = largest_component
    domain: Mapping[str, Domain] = field(default_factory=dict)  # where normal numbers are wrong
    also: Mapping[str, Core] = field(default_factory=dict)  # other core shapes an operand takes

    @property
    def name(self) -> str:
        return self.function.__name__

    @cached_property
    def _parameters(self) -> Mapping[str, inspect.Parameter]:
        return inspect.signature(self.function).parameters

    @cached_property
    def operands(self) -> tuple[str, ...]:
        """The positional parameters, in order: the gufunc's inputs."""
        positional = (inspect.Parameter.POSITIONAL_ONLY, inspect.Parameter.POSITIONAL_OR_KEYWORD)
        return tuple(n for n, p in self._parameters.items() if p.kind in positional)

    @cached_property
    def optional(self) -> frozenset[str]:
        """Operands that may be left out (their default is None)."""
        return frozenset(n for n in self.operands if self._parameters[n].default is None)

    @property
    def takes_out(self) -> bool:
        return "out" in self._parameters

    @property
    def takes_degrees(self) -> bool:
        return "degrees" in self._parameters

    @cached_property
    def _signature(self) -> tuple[tuple[Core, ...], tuple[Core, ...]]:
        return parse_signature(self.gufunc.signature)

    @property
    def cores(self) -> tuple[Core, ...]:
        return self._signature[0]

    @property
    def result_cores(self) -> tuple[Core, ...]:
        return self._signature[1]

    @property
    def out_core(self) -> Core | None:
        """The core shape of ``out=``, None if the function takes no ``out=``."""
        return self.result_cores[0] if self.takes_out else None

    @cached_property
    def form(self) -> Form:
        return tuple(zip(self.operands, self.cores, strict=True))

    @cached_property
    def forms(self) -> tuple[Form, ...]:
        """Every way of calling: the plain form, each other core, optional operands left out."""
        forms = [self.form]
        for operand, core in self.also.items():
            forms.append(tuple((n, core if n == operand else c) for n, c in self.form))
        if self.optional:
            forms.append(tuple((n, c) for n, c in self.form if n not in self.optional))
        return tuple(forms)

    def label(self, form: Form) -> str:
        """How ``form`` differs from the plain form, in words ("" for the plain form)."""
        cores = dict(form)
        words = [f"without {n}" for n in self.operands if n not in cores]
        words += [f"{n} {cores[n]}" for n, c in self.form if n in cores and cores[n] != c]
        return ", ".join(words)

    @cached_property
    def dimension_names(self) -> tuple[str, ...]:
        cores = self.cores + self.result_cores
        return tuple(dict.fromkeys(d for core in cores for d in core if isinstance(d, str)))

    def size_choices(self) -> list[dict[str, int]]:
        """Sizes of the named dimensions worth trying (several, 1 and 0), or one empty choice."""
        if not self.dimension_names:
            return [{}]
        return [{name: size for name in self.dimension_names} for size in (3, 1, 0)]

    def sample(
        self,
        rng: np.random.Generator,
        batch: tuple[int, ...] | list[tuple[int, ...]] = (),
        *,
        form: Form | None = None,
        sizes: Mapping[str, int] | None = None,
    ) -> list[Array]:
        """float64 operands for one call, of shape batch + core each.

        ``batch`` is one batch shape for all operands or a list, one per operand;
        named core dimensions take ``sizes`` (``SIZE`` where not given).
        """
        form = self.form if form is None else form
        sizes = {name: SIZE for name in self.dimension_names} | dict(sizes or {})
        batches = batch if isinstance(batch, list) else [batch] * len(form)
        values = []
        for (name, core), b in zip(form, batches, strict=True):
            shape = concrete(core, sizes)
            domain = self.domain.get(name)
            if domain is None:
                values.append(rng.normal(size=(*b, *shape)))
            else:
                values.append(domain.make(rng.normal(size=(*b, *domain.source)), shape))
        return values

    def accepted_shapes(self, operand: str) -> str:
        """How the library's messages name the shapes ``operand`` may have."""
        cores = [dict(self.form)[operand], *([self.also[operand]] if operand in self.also else [])]
        return " or ".join(shape_text(c) for c in cores)


ROWS: dict[str, Row] = {
    row.name: row
    for row in [
        Row(qn.mul, _gufuncs.mul, twins.mul, bound=_mul_bound),
        Row(qn.conj, _gufuncs.conj, twins.conj, bound=None),
        Row(qn.canonical, _gufuncs.canonical, twins.canonical, bound=None),
        Row(qn.norm, _gufuncs.norm, twins.norm),
        Row(qn.normalize, _gufuncs.normalize, twins.normalize),
        Row(qn.inv, _gufuncs.inv, twins.inv),
        Row(qn.rotate, _gufuncs.rotate, twins.rotate, bound=_vector_bound("v")),
        Row(qn.rodrigues, _gufuncs.rodrigues, twins.rodrigues, bound=_vector_bound("v")),
        Row(qn.slerp, _gufuncs.slerp, twins.slerp, bound=_slerp_bound),
        Row(qn.from_axis_angle, _gufuncs.from_axis_angle, twins.from_axis_angle),
        Row(qn.to_axis_angle, _gufuncs.to_axis_angle, twins.to_axis_angle),
        Row(qn.from_rotvec, _gufuncs.from_rotvec, twins.from_rotvec, bound=_from_rotvec_bound),
        Row(qn.to_rotvec, _gufuncs.to_rotvec, twins.to_rotvec),
        Row(qn.to_matrix, _gufuncs.to_matrix, twins.to_matrix),
        Row(
            qn.to_homogeneous,
            _gufuncs.to_homogeneous,
            twins.to_homogeneous,
            bound=_to_homogeneous_bound,
        ),
        Row(
            qn.from_matrix,
            _gufuncs.from_matrix,
            twins.from_matrix,
            bound=_from_matrix_bound,
            domain={"m": ROTATION_MATRICES},
            also={"m": (4, 4)},
        ),
        Row(qn.from_xyzw, _gufuncs.from_xyzw, twins.from_xyzw, bound=None),
        Row(qn.to_xyzw, _gufuncs.to_xyzw, twins.to_xyzw, bound=None),
    ]
}
NAMES = sorted(ROWS)
BY_GUFUNC = {row.gufunc: row for row in ROWS.values()}


def public_functions() -> set[str]:
    return set(qn.__all__) - NOT_FUNCTIONS


# ---------------------------------------------------------------- the single-item path


def single_path(ufunc: np.ufunc, values: Any) -> Any:
    """The gufunc's single-item fast path (``_gufuncs.single[ufunc]``) on these input values.

    The path takes the call's ``(name, value)`` pairs, as ``_validation.call``
    receives them; every test calls it through here.
    """
    return _gufuncs.single[ufunc](_as_pairs(ufunc, values))


def _as_pairs(ufunc: np.ufunc, values: Any) -> Any:
    """A tuple of values as the path's ``(name, value)`` pairs; anything else as
    it is, to see it refused."""
    if not isinstance(values, tuple):
        return values
    names = [name for name, _ in BY_GUFUNC[ufunc].form] + ["extra"] * len(values)
    return tuple(zip(names, values, strict=False))


# ---------------------------------------------------------------- results and operands


def as_tuple(result: Any) -> tuple[Any, ...]:
    """The results of one call, as a tuple (one item for single-result functions)."""
    return result if isinstance(result, tuple) else (result,)


class Sub(np.ndarray):
    """A user's subclass of ndarray that adds nothing."""


# A scalar of every kind: an operand of core shape () takes each; any other operand
# refuses each with a ValueError naming it.
SCALARS: dict[str, Any] = {
    "np.float64": np.float64(0.375),
    "np.float32": np.float32(0.375),
    "np.int64": np.int64(3),
    "0-d array": np.array(0.375),
    "float": 0.375,
    "int": 3,
}


def bad_operands(row: Row, operand: str, value: Array) -> Iterator[tuple[str, Any, type, str]]:
    """``(label, bad value, exception type, message pattern)`` for the slot ``operand``.

    ``value`` is a valid value for it (one item); each bad value is to be passed
    in its place, the other operands valid.
    """
    core = dict(row.form)[operand]
    must = rf"^{operand} must"
    if core and isinstance(core[-1], int):
        wrong = np.ones((2, *value.shape[:-1], core[-1] + 1))
        shapes, shape = re.escape(row.accepted_shapes(operand)), re.escape(str(wrong.shape))
        pattern = rf"{must} have shape {shapes}; got shape {shape}$"
        yield "wrong last axis", wrong, ValueError, pattern
    if core:
        for label, scalar in SCALARS.items():
            pattern = rf"{must} have shape .*; got shape \(\)$"
            yield label, scalar, ValueError, pattern
    else:
        pattern = rf"^{operand} is an integer too large for float64 \(about 332 digits\)$"
        yield "huge int", 2**1100, ValueError, pattern
    if operand not in row.optional:  # None leaves an optional operand out
        yield "None", None, TypeError, rf"{must} be array_like of real numbers; got None$"
    ragged = [np.zeros(value.shape).tolist(), [0.0]]
    yield "ragged", ragged, ValueError, rf"{must} be array_like of real numbers; could not convert"
    real = rf"{must} hold real numbers \(bool, int or float\); got"
    yield "complex", value.astype(complex), TypeError, rf"{real} complex numbers$"
    for dtype, text in [
        (object, "object"),
        (str, r"<U\d+"),
        ("S1", r"\|S1"),
        ("datetime64[s]", r"datetime64\[s\]"),
        ("timedelta64[s]", r"timedelta64\[s\]"),
    ]:
        wrong = np.zeros(value.shape, dtype=dtype)
        yield f"dtype {text}", wrong, TypeError, rf"{real} dtype {text}$"


def bad_outs(row: Row, batch: tuple[int, ...]) -> Iterator[tuple[str, Any, type, str]]:
    """``(label, bad out=, exception type, message pattern)`` for a call of result batch ``batch``."""
    if row.out_core is None:
        pattern = rf"^{row.name}\(\) got an unexpected keyword argument 'out'$"
        yield "no out=", np.empty((*batch, 4)), TypeError, pattern
        return
    shape = (*batch, *concrete(row.out_core, {n: SIZE for n in row.dimension_names}))
    for other in (np.zeros(shape).tolist(), 0.0, qn.Quaternion(np.zeros(4))):
        name = type(other).__name__
        yield f"out {name}", other, TypeError, rf"^out must be a numpy.ndarray; got {name}$"
    for dtype in (np.int64, np.float16, np.complex128, np.bool_):
        text = np.dtype(dtype).name
        pattern = rf"^out must have dtype float32 or float64; got {text}$"
        yield f"out {text}", np.empty(shape, dtype=dtype), TypeError, pattern
    swapped = np.empty(shape, dtype=np.dtype(np.float64).newbyteorder())
    pattern = r"^out must have dtype float32 or float64 in native byte order; got [<>]f8$"
    yield "out byte-swapped", swapped, TypeError, pattern
    wrong_shapes = [shape[len(batch) :], (*shape, 1)]
    if shape:
        wrong_shapes.append((*shape[:-1], shape[-1] + 1))
    for wrong in wrong_shapes:
        text = rf"^out must have shape {re.escape(str(shape))}; got shape {re.escape(str(wrong))}$"
        yield f"out shape {wrong}", np.empty(wrong), ValueError, text
    read_only = np.zeros(shape)
    read_only.flags.writeable = False
    yield "out read-only", read_only, ValueError, r"^out is read-only$"
    broadcast = np.broadcast_to(np.zeros(shape[len(batch) :]), shape)
    yield "out broadcast", broadcast, ValueError, r"^out is read-only$"
