"""Every public function against its plain NumPy twin (tests/twins.py), fuzzed.

Hypothesis draws the batch shape of each operand (broadcast against the others,
with empty axes, or none at all), each operand's dtype, the memory layout of
each array (reversed, sliced, transposed, Fortran-ordered, strided inside the
core dimensions, broadcast with zero strides), ``out=`` (a fresh non-contiguous
array, or an input of the same call) and values mixed with ±0, ±inf, NaN,
subnormals and magnitudes near each dtype's overflow and underflow limits.

The compiled result must have the computation dtype and the broadcast shape,
the twin's NaN and infinity pattern, and its finite values to a few units of
rounding of the quantities involved; the inputs must be left as they were.
"""

from __future__ import annotations

import ast
import pathlib
from collections.abc import Callable
from typing import Any, NamedTuple

import numpy as np
import pytest
import reference
import twins
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp
from numpy.testing import assert_array_equal
from test_layout import SPECS

import quaternio as qn

# Seventeen functions share the time of one module: the CI profile's 1000
# examples each would take minutes, so each gets at most 200 (about 20 s in all
# on two cores); the default profile's 100 run as they are.
EXAMPLES = min(settings().max_examples, 200)

# Rounding allowed, in units of the computation dtype's eps. The twins repeat
# the kernels' operations, so most results agree to the last bit; what is left
# is the difference between NumPy's and the C library's sin, cos and atan2.
ULPS = 8

F32, F64 = np.dtype(np.float32), np.dtype(np.float64)

# Where a spread-out array keeps values that must never be read or written.
GARBAGE = 1234.5


def _extremes(dtype: Any) -> list[float]:
    """Finite values where rounding, overflow, underflow and rescaling change behaviour."""
    info = np.finfo(dtype)
    low, high = twins._SAFE_RANGE[np.dtype(dtype)]  # either side of the rescaling threshold
    values = [0.0, 1.0, 0.5, np.pi, low, high, float(np.nextafter(dtype(high), dtype(0)))]
    values += [float(info.smallest_subnormal), float(info.smallest_normal) * 3]
    values += [float(info.max), float(info.max) / 4]
    if dtype is np.float64:
        values += [1e300, 1e-300, 1e-310, 1e200, 1e-200]
    else:
        values += [3e38, 1e38, 1e-40, 1e30, 1e-30, 1e19, 1e-19]
    return sorted({float(dtype(v)) for v in values} | {-float(dtype(v)) for v in values})


EXTREMES = {F32: _extremes(np.float32), F64: _extremes(np.float64)}
NON_FINITE = [np.nan, np.inf, -np.inf]


# ---------------------------------------------------------------- tolerances
#
# bound(tol, args, expected) gives, for each result, the absolute error allowed on
# top of tol * |expected| (tol = ULPS * eps): the size of the terms that rounding
# scales with. args are the operands in float64.


def _relative(tol: float, args: list[Any], expected: tuple[Any, ...]) -> tuple[Any, ...]:
    return tuple(0.0 for _ in expected)


def _absolute(tol: float, args: list[Any], expected: tuple[Any, ...]) -> tuple[Any, ...]:
    return (tol,)


def _largest(v: Any) -> Any:
    """max |v_i| over the last axis, NaN ignored, as a column that broadcasts."""
    with np.errstate(all="ignore"):
        return np.nan_to_num(np.fmax.reduce(np.abs(v), axis=-1, keepdims=True), nan=0.0)


def _mul_bound(tol: float, args: list[Any], expected: tuple[Any, ...]) -> tuple[Any, ...]:
    # Component i of p q sums the four products p_j q_(i xor j); tol is applied
    # first so that finite terms cannot overflow the bound.
    p, q = np.abs(args[0]), np.abs(args[1])
    terms = [sum((tol * p[..., j]) * q[..., i ^ j] for j in range(4)) for i in range(4)]
    return (np.stack(np.broadcast_arrays(*terms), axis=-1),)


def _rotate_bound(tol: float, args: list[Any], expected: tuple[Any, ...]) -> tuple[Any, ...]:
    return (tol * _largest(args[1]),)  # every intermediate is the size of v


def _rodrigues_bound(tol: float, args: list[Any], expected: tuple[Any, ...]) -> tuple[Any, ...]:
    return (tol * _largest(args[0]),)


def _slerp_bound(tol: float, args: list[Any], expected: tuple[Any, ...]) -> tuple[Any, ...]:
    # The weights, and the terms of t Ω and (1 − t) Ω whose rounding sin amplifies.
    t = args[2]
    _, _, ka, kb = twins.slerp_weights(args[0], args[1], t)
    size = np.abs(ka) + np.abs(kb) + np.abs(t) + np.abs(1 - t) + 1
    return (tol * np.nan_to_num(size, nan=0.0)[..., None],)


def _from_rotvec_bound(tol: float, args: list[Any], expected: tuple[Any, ...]) -> tuple[Any, ...]:
    return (np.array([tol, 0, 0, 0]),)  # cos θ/2 absolutely; the vector part relatively


def _homogeneous_bound(tol: float, args: list[Any], expected: tuple[Any, ...]) -> tuple[Any, ...]:
    block = np.zeros((4, 4))
    block[:3, :3] = tol  # the translation and the last row are copied exactly
    return (block,)


def _from_matrix_bound(tol: float, args: list[Any], expected: tuple[Any, ...]) -> tuple[Any, ...]:
    # Each of Shepperd's components adds up to four entries (and 1) before it is
    # divided by the length of the vector they make.
    m = args[0][..., :3, :3]
    size = tol + np.sum(tol * np.abs(m), axis=(-2, -1))
    length = twins.norm(twins.shepperd_vector(m))
    return (np.nan_to_num(size / length, nan=0.0)[..., None],)


class Case(NamedTuple):
    twin: Callable[..., Any]
    bound: Callable[[float, list[Any], tuple[Any, ...]], tuple[Any, ...]] | None  # None: exact
    degrees: bool = False


CASES = {
    "mul": Case(twins.mul, _mul_bound),
    "conj": Case(twins.conj, None),
    "norm": Case(twins.norm, _relative),
    "normalize": Case(twins.normalize, _relative),
    "inv": Case(twins.inv, _relative),
    "rotate": Case(twins.rotate, _rotate_bound),
    "rodrigues": Case(twins.rodrigues, _rodrigues_bound, degrees=True),
    "slerp": Case(twins.slerp, _slerp_bound),
    "from_axis_angle": Case(twins.from_axis_angle, _absolute, degrees=True),
    "to_axis_angle": Case(twins.to_axis_angle, _relative, degrees=True),
    "from_rotvec": Case(twins.from_rotvec, _from_rotvec_bound, degrees=True),
    "to_rotvec": Case(twins.to_rotvec, _relative, degrees=True),
    "to_matrix": Case(twins.to_matrix, _absolute),
    "to_homogeneous": Case(twins.to_homogeneous, _homogeneous_bound),
    "from_matrix": Case(twins.from_matrix, _from_matrix_bound),
    "from_xyzw": Case(twins.from_xyzw, None),
    "to_xyzw": Case(twins.to_xyzw, None),
}
NAMES = sorted(CASES)


def test_every_public_function_has_a_twin():
    public = {name for name in qn.__all__ if callable(getattr(qn, name)) and name != "Quaternion"}
    assert public == set(CASES) == set(SPECS)
    for name in public:
        assert CASES[name].twin is getattr(twins, name)


def test_twins_do_not_use_quaternio():
    tree = ast.parse(pathlib.Path(twins.__file__).read_text(encoding="utf-8"))
    imported = [
        alias.name
        for node in ast.walk(tree)
        if isinstance(node, ast.Import)
        for alias in node.names
    ]
    imported += [node.module or "" for node in ast.walk(tree) if isinstance(node, ast.ImportFrom)]
    assert not [name for name in imported if name.split(".")[0] == "quaternio"]


def test_twins_agree_with_the_textbook_formulas(rng):
    # The twins follow the kernels' evaluation order; reference.py writes the
    # textbook forms. Agreement on ordinary input ties the twins to the
    # mathematics, not only to the kernels.
    p, q = rng.normal(size=(2, 50, 4))
    v, axis = rng.normal(size=(2, 50, 3))
    angle = rng.uniform(-7, 7, size=50)
    close = {"rtol": 0, "atol": 1e-13}
    np.testing.assert_allclose(twins.mul(p, q), reference.hamilton(p, q), **close)
    np.testing.assert_allclose(twins.norm(q), reference.norm(q), **close)
    np.testing.assert_allclose(twins.inv(q), reference.inverse(q), **close)
    np.testing.assert_allclose(twins.rotate(q, v), reference.sandwich(q, v), **close)
    np.testing.assert_allclose(
        twins.rodrigues(v, axis, angle), reference.rodrigues(v, axis, angle), **close
    )
    unit = twins.from_axis_angle(axis, angle)
    np.testing.assert_allclose(unit, reference.versor(axis, angle), **close)
    np.testing.assert_allclose(twins.to_homogeneous(q), reference.homogeneous(q), **close)
    back = twins.from_matrix(twins.to_matrix(q))
    assert np.all(reference.same_rotation_distance(back, twins.normalize(q)) < 1e-13)
    w_positive = unit * np.sign(unit[..., :1])
    np.testing.assert_allclose(twins.from_rotvec(twins.to_rotvec(unit)), w_positive, **close)
    axis_back, angle_back = twins.to_axis_angle(unit)
    np.testing.assert_allclose(twins.from_axis_angle(axis_back, angle_back), w_positive, **close)
    p_hat, q_hat = twins.normalize(p), twins.normalize(q)
    np.testing.assert_allclose(twins.slerp(p, q, 0.0), p_hat, **close)
    assert np.all(reference.same_rotation_distance(twins.slerp(p, q, 1.0), q_hat) < 1e-13)
    np.testing.assert_allclose(twins.norm(twins.slerp(p, q, 0.3)), 1, **close)
    np.testing.assert_array_equal(twins.from_xyzw(twins.to_xyzw(q)), q)
    np.testing.assert_array_equal(twins.conj(twins.conj(q)), q)


# ---------------------------------------------------------------- layouts


def with_layout(a: np.ndarray, steps: list[tuple[Any, ...]]) -> np.ndarray:
    """A writeable array equal to ``a`` whose memory layout the steps describe.

    Each step wraps the layout of the steps after it: "flip" reverses an axis
    (negative stride), "transpose" permutes the axes in memory (Fortran order,
    transposed cores), "spread" leaves every other (or third) element of an
    axis unused (non-contiguous, and inside a core: a core stride).
    """
    if not steps:
        return a.copy()
    kind, *arg = steps[0]
    rest = steps[1:]
    if kind == "flip":
        return np.flip(with_layout(np.flip(a, arg[0]), rest), arg[0])
    if kind == "transpose":
        order = arg[0]
        return np.transpose(with_layout(np.transpose(a, order), rest), np.argsort(order))
    axis, step = arg
    shape = list(a.shape)
    shape[axis] *= step
    index = tuple(slice(None, None, step) if i == axis else slice(None) for i in range(a.ndim))
    storage = np.full(shape, GARBAGE, dtype=a.dtype)
    storage[index] = a
    return with_layout(storage, rest)[index]


@st.composite
def layouts(draw: st.DrawFn, ndim: int) -> list[tuple[Any, ...]]:
    if ndim == 0:
        return []
    axes = st.integers(0, ndim - 1)
    step = st.one_of(
        st.tuples(st.just("flip"), axes),
        st.tuples(st.just("transpose"), st.permutations(range(ndim))),
        st.tuples(st.just("transpose"), st.just(tuple(reversed(range(ndim))))),  # Fortran
        st.tuples(st.just("spread"), axes, st.sampled_from([2, 3])),
    )
    return draw(st.lists(step, max_size=3))


# ---------------------------------------------------------------- operands


def _elements(dtype: np.dtype[Any], style: str) -> st.SearchStrategy[float]:
    width = 8 * dtype.itemsize
    plain = st.floats(-8, 8, width=width)
    if style == "plain":
        return plain
    finite = st.one_of(
        st.sampled_from(EXTREMES[dtype]),
        st.floats(width=width, allow_nan=False, allow_infinity=False),
        plain,
    )
    if style == "extreme":
        return finite
    return st.one_of(finite, st.sampled_from(NON_FINITE))


@st.composite
def operands(
    draw: st.DrawFn, shape: tuple[int, ...], core: tuple[int, ...], dtype: np.dtype[Any]
) -> np.ndarray:
    """An array of ``shape``, its values and layout drawn, maybe broadcast (zero strides)."""
    rotation = core in ((3, 3), (4, 4)) and draw(st.booleans())
    # Axes to broadcast: the values are drawn with length 1 there. A core axis
    # only now and then, as its items then repeat one value; never in a rotation.
    batch_axes = list(range(len(shape) - len(core)))
    broadcast = set()
    if batch_axes and draw(st.booleans()):
        broadcast = draw(st.sets(st.sampled_from(batch_axes), min_size=1))
    if core and not rotation and draw(st.integers(0, 7)) == 7:
        broadcast.add(draw(st.integers(len(batch_axes), len(shape) - 1)))
    base = tuple(1 if i in broadcast else n for i, n in enumerate(shape))
    if rotation:  # a proper rotation, so that Shepperd's method is exercised as meant
        batch = base[: len(base) - len(core)]
        q = draw(hnp.arrays(F64, (*batch, 4), elements=_elements(F64, "plain"), fill=st.nothing()))
        with np.errstate(all="ignore"):
            matrix = twins.to_homogeneous(q) if core == (4, 4) else twins.to_matrix(q)
        values = matrix.astype(dtype)
    else:
        style = draw(st.sampled_from(["plain", "extreme", "non-finite"]))
        values = draw(hnp.arrays(dtype, base, elements=_elements(dtype, style), fill=st.nothing()))
    array = with_layout(values, draw(layouts(values.ndim)))
    return np.broadcast_to(array, shape) if broadcast else array


class Call(NamedTuple):
    name: str
    arrays: list[np.ndarray]
    cores: list[tuple[int, ...]]
    degrees: bool | None
    out: np.ndarray | None
    aliased: bool  # out is (part of) one of the inputs


def _alias_views(a: np.ndarray, core: tuple[int, ...], out_core: tuple[int, ...]) -> list[Any]:
    """Views of input ``a`` that could take the result: the same memory, read and written."""
    if core == out_core:
        return [a]
    if core == (4,) and out_core == (3,):
        return [a[..., 1:], a[..., :3]]
    if core == (4,) and out_core == ():
        return [a[..., 0], a[..., 3]]
    if core == (4, 4) and out_core == (4,):
        return [a[..., 3, :], a[..., :, 3]]  # the part of m that from_matrix ignores
    return []


@st.composite
def calls(draw: st.DrawFn, name: str) -> Call:
    spec = SPECS[name]
    cores = list(spec.cores)
    if name == "from_matrix" and draw(st.booleans()):
        cores = [(4, 4)]  # the rotation block of a homogeneous transform
    if name == "to_homogeneous" and draw(st.booleans()):
        cores = cores[:1]  # no translation
    signature = ",".join("(" + ",".join(map(str, c)) + ")" for c in cores) + "->()"
    shapes = draw(
        hnp.mutually_broadcastable_shapes(
            signature=signature, max_dims=3, max_side=3, min_side=draw(st.sampled_from([1, 0]))
        )
    ).input_shapes
    dtypes = [draw(st.sampled_from([F64, F32])) for _ in cores]
    arrays = [draw(operands(s, c, d)) for s, c, d in zip(shapes, cores, dtypes, strict=True)]
    if name in ("mul", "slerp") and shapes[0] == shapes[1]:
        # Equal and nearly equal rotations: slerp's sin Ω = 0 rule and its
        # cancellation; one array as both operands (and as out=, below).
        relation = draw(st.sampled_from(["none", "same", "negated", "scaled", "nudged"]))
        p = arrays[0]
        with np.errstate(all="ignore"):
            if relation == "same":
                arrays[1] = p
            elif relation == "negated":
                arrays[1] = -p
            elif relation == "scaled":
                arrays[1] = p * p.dtype.type(draw(st.sampled_from([2.0**-60, 0.375, 3.0, 2.0**60])))
            elif relation == "nudged":
                arrays[1] = p + p * p.dtype.type(draw(st.sampled_from([2.0**-20, -(2.0**-50)])))
    degrees = draw(st.booleans()) if CASES[name].degrees else None

    out, aliased = None, False
    if spec.out_core is not None:
        dtype = F32 if all(a.dtype == F32 for a in arrays) else F64
        batch = np.broadcast_shapes(
            *(s[: len(s) - len(c)] for s, c in zip(shapes, cores, strict=True))
        )
        candidates = [
            view
            for a, c in zip(arrays, cores, strict=True)
            if a.dtype == dtype and a.flags.writeable and a.shape[: a.ndim - len(c)] == batch
            for view in _alias_views(a, c, spec.out_core)
        ]
        kind = draw(
            st.sampled_from(["none", "fresh", "alias"] if candidates else ["none", "fresh"])
        )
        if kind == "fresh":
            shape = batch + spec.out_core
            out = with_layout(np.full(shape, GARBAGE, dtype=dtype), draw(layouts(len(shape))))
        elif kind == "alias":
            out, aliased = draw(st.sampled_from(candidates)), True
    return Call(name, arrays, cores, degrees, out, aliased)


# ---------------------------------------------------------------- the test


def _invoke(call: Call, out: np.ndarray | None = None) -> tuple[np.ndarray, ...]:
    kwargs: dict[str, Any] = {}
    if call.degrees is not None:
        kwargs["degrees"] = call.degrees
    if out is not None:
        kwargs["out"] = out
    with np.errstate(all="ignore"):
        result = SPECS[call.name].function(*call.arrays, **kwargs)
    return tuple(result) if isinstance(result, tuple) else (result,)


def _twin(call: Call, dtype: np.dtype[Any]) -> tuple[np.ndarray, ...]:
    args = [a.astype(dtype) for a in call.arrays]
    kwargs = {} if call.degrees is None else {"degrees": call.degrees}
    with np.errstate(all="ignore"):
        result = CASES[call.name].twin(*args, **kwargs)
    return tuple(np.asarray(r) for r in (result if isinstance(result, tuple) else (result,)))


def _check_agreement(call: Call, got: tuple[Any, ...], dtype: np.dtype[Any]) -> None:
    expected = _twin(call, dtype)
    case = CASES[call.name]
    args64 = [a.astype(F64) for a in call.arrays]
    tol = ULPS * float(np.finfo(dtype).eps)
    with np.errstate(all="ignore"):
        bounds = (0.0,) * len(expected) if case.bound is None else case.bound(tol, args64, expected)
    floor = 4 * float(np.finfo(dtype).smallest_subnormal)
    for k, (g, e, bound) in enumerate(zip(got, expected, bounds, strict=True)):
        g = np.asarray(g)
        assert e.dtype == dtype, "the twin must compute in the computation dtype"
        assert g.dtype == dtype
        assert g.shape == e.shape
        assert_array_equal(np.isnan(g), np.isnan(e), err_msg=f"NaN pattern of result {k}")
        assert_array_equal(np.isposinf(g), np.isposinf(e), err_msg=f"+inf pattern of result {k}")
        assert_array_equal(np.isneginf(g), np.isneginf(e), err_msg=f"-inf pattern of result {k}")
        if case.bound is None:  # a copy or a sign change: every bit, NaN's sign included
            assert_array_equal(np.signbit(g), np.signbit(e))
            assert_array_equal(g, e)
            continue
        finite = np.isfinite(e)
        g64, e64 = g.astype(F64)[finite], e.astype(F64)[finite]
        with np.errstate(all="ignore"):
            allowed = tol * np.abs(e64) + np.broadcast_to(bound, e.shape)[finite] + floor
            error = np.abs(g64 - e64)
        bad = ~(error <= allowed)
        assert not bad.any(), (
            f"result {k} differs from the twin at {np.argwhere(finite)[bad][:5].tolist()}: "
            f"got {g64[bad][:5]}, twin {e64[bad][:5]}, allowed {allowed[bad][:5]}"
        )


@pytest.mark.parametrize("name", NAMES)
@settings(max_examples=EXAMPLES)
@given(data=st.data())
def test_agrees_with_its_twin(name, data):
    call = data.draw(calls(name), label="call")
    dtype = F32 if all(a.dtype == F32 for a in call.arrays) else F64
    before = [a.tobytes() for a in call.arrays]

    got = _invoke(call)
    assert [a.tobytes() for a in call.arrays] == before, "an input was modified"
    spec = SPECS[call.name]
    batch = np.broadcast_shapes(
        *(a.shape[: a.ndim - len(c)] for a, c in zip(call.arrays, call.cores, strict=True))
    )
    cores = [(3,), ()] if spec.out_core is None else [spec.out_core]
    assert [np.shape(g) for g in got] == [batch + c for c in cores]
    _check_agreement(call, got, dtype)

    if call.out is not None:
        result = _invoke(call, out=call.out)
        assert result[0] is call.out
        if not call.aliased:
            assert [a.tobytes() for a in call.arrays] == before, "an input was modified"
        # The same kernel on the same values, wherever it reads and writes them.
        assert_array_equal(call.out, got[0])
        numbers = ~np.isnan(got[0])  # a NaN's sign depends on the order of the operands
        assert_array_equal(np.signbit(call.out)[numbers], np.signbit(got[0])[numbers])
