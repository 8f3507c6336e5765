"""Every public function against its plain NumPy twin (tests/twins.py), fuzzed.

The functions, their twins and the rounding each may show come from the
registry (``tests/registry.py``). Hypothesis draws the batch shape of each
operand (broadcast against the others, with empty axes, or none at all), the
sizes of named core dimensions, each operand's dtype, the memory layout of each
array (reversed, sliced, transposed, Fortran-ordered, strided inside the core
dimensions, broadcast with zero strides), for an operand of core shape () given
alone a 0-d array, a NumPy scalar or a Python float, ``out=`` (a fresh
non-contiguous array, or an input of the same call) and values mixed with ±0,
±inf, NaN, subnormals and magnitudes near each dtype's overflow and underflow
limits.

The compiled result must have the computation dtype and the broadcast shape and
the twin's NaN and infinity pattern; its finite values must agree to a few
units of rounding of the quantities involved (see ``_check_agreement``), which
any correct order of the arithmetic meets. Copies and sign changes must agree
bit for bit. The inputs must be left as they were.
"""

from __future__ import annotations

import ast
import os
import pathlib
import warnings
from typing import Any, NamedTuple

import numpy as np
import pytest
import reference
import twins
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp
from numpy.testing import assert_array_equal
from registry import NAMES, ROWS, Core, Domain, Form, Row, as_tuple, concrete

# Where the Hypothesis budget goes: the compiled kernels, on every layout, dtype
# and special value. The CI profile gives each function 150 examples (about
# 4 minutes for the 80 functions on the two-core CI machine, whose other core
# runs the other jobs; 300 took twice that, which CI's half hour cannot spare
# now that it also builds the core once per CPU target); the default profile's
# 100 (and the sanitized run's) run as they are. A longer search is `QUATERNIO_FUZZ_EXAMPLES=5000 python -m pytest
# tests/test_fuzz.py`.
EXAMPLES = int(
    os.environ.get(
        "QUATERNIO_FUZZ_EXAMPLES",
        150 if os.environ.get("QUATERNIO_HYPOTHESIS_PROFILE") == "ci" else settings().max_examples,
    )
)

# Rounding allowed, in units of the computation dtype's eps, times the size
# rounding scales with (the registry's bound for each function).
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


def test_every_public_function_has_a_twin():
    # The twin of dual.mul is twins.dual_mul.
    for name, row in ROWS.items():
        assert row.twin is getattr(twins, name.replace(".", "_"))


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
    # The twins state the documented rules (rescaling, conventions, degenerate
    # cases); reference.py writes the textbook forms. Agreement on ordinary input
    # ties the twins to the mathematics, not only to the rules.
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
    draw: st.DrawFn,
    shape: tuple[int, ...],
    core: tuple[int, ...],
    dtype: np.dtype[Any],
    domain: Domain | None,
) -> Any:
    """An array of ``shape``, its values and layout drawn, maybe broadcast (zero strides).

    With a ``domain``, half the time its values are made from plain numbers (a
    proper rotation matrix, say, so that Shepperd's method is exercised as meant).
    A single item of core shape () may also come as a NumPy scalar or a Python float.
    """
    in_domain = domain is not None and draw(st.booleans())
    # Axes to broadcast: the values are drawn with length 1 there. A core axis
    # only now and then, as its items then repeat one value; never in a domain.
    batch_axes = list(range(len(shape) - len(core)))
    broadcast = set()
    if batch_axes and draw(st.booleans()):
        broadcast = draw(st.sets(st.sampled_from(batch_axes), min_size=1))
    if core and not in_domain and 0 not in core and draw(st.integers(0, 7)) == 7:
        broadcast.add(draw(st.integers(len(batch_axes), len(shape) - 1)))
    base = tuple(1 if i in broadcast else n for i, n in enumerate(shape))
    if in_domain:
        assert domain is not None
        batch = base[: len(base) - len(core)]
        plain = _elements(F64, "plain")
        source = draw(hnp.arrays(F64, (*batch, *domain.source), elements=plain, fill=st.nothing()))
        with np.errstate(all="ignore"):
            values = domain.make(source, core).astype(dtype)
    else:
        style = draw(st.sampled_from(["plain", "extreme", "non-finite"]))
        values = draw(hnp.arrays(dtype, base, elements=_elements(dtype, style), fill=st.nothing()))
    if shape == ():
        kind = draw(st.sampled_from(["0-d array", "NumPy scalar", "float"]))
        return (
            values
            if kind == "0-d array"
            else values[()]
            if kind == "NumPy scalar"
            else float(values)
        )
    array = with_layout(values, draw(layouts(values.ndim)))
    return np.broadcast_to(array, shape) if broadcast else array


class Call(NamedTuple):
    row: Row
    form: Form
    operands: list[Any]  # arrays, or NumPy scalars and Python floats where the core is ()
    cores: list[tuple[int, ...]]  # with the named dimensions' sizes
    sizes: dict[str, int]  # the named dimensions' sizes
    batch: tuple[int, ...]  # the broadcast batch shape
    dtype: np.dtype[Any]  # the computation dtype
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


def _text(core: Core) -> str:
    return "(" + ",".join(map(str, core)) + ")"


def refused_as_outer_product(shapes: list[tuple[int, ...]], cores: list[tuple[int, ...]]) -> bool:
    """A scalar operand of a vector operand's batch shape plus an axis of length 1.

    Angles ``(N, 1)`` beside axes ``(N, 3)`` are refused as an outer product
    nobody asked for: bad input, in the catalogue of tests/test_validation.py.
    """
    batches = [s[: len(s) - len(c)] for s, c in zip(shapes, cores, strict=True) if c]
    return any(
        not c and len(s) >= 2 and s[-1] == 1 and s[:-1] in batches
        for s, c in zip(shapes, cores, strict=True)
    )


@st.composite
def calls(draw: st.DrawFn, name: str) -> Call:
    row = ROWS[name]
    form = draw(st.sampled_from(row.forms))  # other core shapes, optional operands left out
    # The named dimensions' sizes among those the function takes, then the batches.
    sizes = {d: draw(st.sampled_from(row.sizes)) for d in row.dimension_names}
    cores = [concrete(core, sizes) for _, core in form]
    signature = ",".join(_text(core) for core in cores) + "->()"
    drawn = draw(
        hnp.mutually_broadcastable_shapes(
            signature=signature, max_dims=3, max_side=3, min_side=draw(st.sampled_from([1, 0]))
        )
    )
    shapes = list(drawn.input_shapes)
    assume(not refused_as_outer_product(shapes, cores))
    dtypes = [draw(st.sampled_from([F64, F32])) for _ in form]
    values = [
        draw(operands(s, c, d, row.domain.get(n)))
        for s, c, d, (n, _) in zip(shapes, cores, dtypes, form, strict=True)
    ]
    if len(form) > 1 and form[0][1] == form[1][1] and shapes[0] == shapes[1] != ():
        # Equal and nearly equal operands: slerp's sin Ω = 0 rule and its
        # cancellation, v along the axis; one array as both (and as out=, below).
        relation = draw(st.sampled_from(["none", "same", "negated", "scaled", "nudged"]))
        p = values[0]
        with np.errstate(all="ignore"):
            if relation == "same":
                values[1] = p
            elif relation == "negated":
                values[1] = -p
            elif relation == "scaled":
                values[1] = p * p.dtype.type(draw(st.sampled_from([2.0**-60, 0.375, 3.0, 2.0**60])))
            elif relation == "nudged":
                values[1] = p + p * p.dtype.type(draw(st.sampled_from([2.0**-20, -(2.0**-50)])))
    degrees = draw(st.booleans()) if row.takes_degrees else None
    dtype = np.result_type(*values)  # Python floats are weak, as in the library
    batch = np.broadcast_shapes(*(s[: len(s) - len(c)] for s, c in zip(shapes, cores, strict=True)))

    out, aliased = None, False
    if row.out_core is not None:
        out_core = concrete(row.out_core, sizes)
        candidates = [
            view
            for a, c in zip(values, cores, strict=True)
            if isinstance(a, np.ndarray)
            and a.dtype == dtype
            and a.flags.writeable
            and a.shape[: a.ndim - len(c)] == batch
            for view in _alias_views(a, c, out_core)
        ]
        kind = draw(
            st.sampled_from(["none", "fresh", "alias"] if candidates else ["none", "fresh"])
        )
        if kind == "fresh":
            shape = batch + out_core
            out = with_layout(np.full(shape, GARBAGE, dtype=dtype), draw(layouts(len(shape))))
        elif kind == "alias":
            out, aliased = draw(st.sampled_from(candidates)), True
    return Call(row, form, values, cores, sizes, batch, dtype, degrees, out, aliased)


# ---------------------------------------------------------------- the test


def _invoke(call: Call, out: np.ndarray | None = None) -> tuple[Any, ...]:
    kwargs: dict[str, Any] = {}
    if call.degrees is not None:
        kwargs["degrees"] = call.degrees
    if out is not None:
        kwargs["out"] = out
    # Conditions (gimbal lock) warn as tests/test_euler.py checks; here only values count.
    with np.errstate(all="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        return as_tuple(call.row.call(*call.operands, **kwargs))


def _twin(call: Call) -> tuple[np.ndarray, ...]:
    # The operands as the computation sees them: in its dtype (a Python float too).
    with np.errstate(all="ignore"):
        args = [np.asarray(a).astype(call.dtype) for a in call.operands]
        kwargs = {} if call.degrees is None else {"degrees": call.degrees}
        result = call.row.call_twin(*args, **kwargs)
    return tuple(np.asarray(r) for r in as_tuple(result))


def _flat(call: Call, a: Any) -> np.ndarray:
    """``a`` in float64 with the core of each item flattened into one last axis."""
    a = np.asarray(a, dtype=F64)
    return a.reshape(*call.batch, int(np.prod(a.shape[len(call.batch) :])))


def _check_agreement(call: Call, got: tuple[Any, ...], expected: tuple[np.ndarray, ...]) -> None:
    """``got`` is ``expected`` (the twin's results) but for rounding, as any correct
    evaluation order gives.

    An element may differ from the twin's by ``ULPS`` eps times the sum of its own
    magnitude and the size that rounding scales with (the registry's bound, by
    default the largest component of the result item), plus a few subnormals.
    NaN must be where the twin has NaN, ±inf where it has ±inf, except that an
    infinity and a finite number within rounding of the overflow limit agree. Where
    the bound itself comes within 16x of overflow, an intermediate may overflow in
    one order of operations and not in another: any result will do there (as where
    the bound is infinite, which a row uses for input whose result is undefined).
    """
    row, dtype = call.row, call.dtype
    info = np.finfo(dtype)
    tol = ULPS * float(info.eps)
    floor = 4 * float(info.smallest_subnormal)
    if row.bound is not None:
        with np.errstate(
            all="ignore"
        ):  # a Python float beyond float32 becomes inf, as it does there
            args = {
                name: np.asarray(a).astype(dtype).astype(F64)
                for (name, _), a in zip(call.form, call.operands, strict=True)
            }
            if call.degrees:
                args["degrees"] = np.True_
            scales = row.bound(args, [_flat(call, e) for e in expected])
    for k, (g, e) in enumerate(zip(got, expected, strict=True)):
        g = np.asarray(g)
        want = row.result_dtypes(dtype)[k]  # the computation dtype, or bool
        assert e.dtype == want, "the twin must compute in the computation dtype"
        assert g.dtype == want
        assert g.shape == e.shape
        if row.bound is None:  # a copy or a sign change: every bit, NaN's sign included
            assert_array_equal(np.isnan(g), np.isnan(e), err_msg=f"NaN pattern of result {k}")
            assert_array_equal(np.signbit(g), np.signbit(e))
            assert_array_equal(g, e)
            continue
        g64, e64 = _flat(call, g), _flat(call, e)
        with np.errstate(all="ignore"):
            scale = np.nan_to_num(
                np.abs(np.broadcast_to(scales[k], e64.shape)), nan=0.0, posinf=np.inf
            )
            allowed = tol * (np.abs(e64) + scale) + floor
            error = np.abs(g64 - e64)
        nan_g, nan_e, inf_g, inf_e = np.isnan(g64), np.isnan(e64), np.isinf(g64), np.isinf(e64)
        same_sign = np.signbit(g64) == np.signbit(e64)
        at_overflow = np.minimum(np.abs(g64), np.abs(e64)) >= info.max * (1 - tol)
        either_inf = (inf_g | inf_e) & ~nan_g & ~nan_e
        finite = ~(nan_g | nan_e | inf_g | inf_e)
        anything_goes = scale >= info.max / 16
        problems = {
            "NaN": nan_g != nan_e,
            "infinity": either_inf & ~(same_sign & ((inf_g == inf_e) | at_overflow)),
            "value": finite & ~(error <= allowed),
        }
        for what, bad in problems.items():
            bad &= ~anything_goes
            where = np.argwhere(bad)[:5]
            assert not bad.any(), (
                f"{what} of result {k} differs from the twin at {where.tolist()}: "
                f"got {g64[bad][:5]}, twin {e64[bad][:5]}, allowed {allowed[bad][:5]}"
            )


@pytest.mark.parametrize("name", NAMES)
@settings(max_examples=EXAMPLES)
@given(data=st.data())
def test_agrees_with_its_twin(name, data):
    call = data.draw(calls(name), label="call")
    before = [np.asarray(a).tobytes() for a in call.operands]
    if call.row.refuses is not None:  # values the function refuses (negative weights)
        named = {
            n: np.asarray(a, dtype=F64) for (n, _), a in zip(call.form, call.operands, strict=True)
        }
        if (pattern := call.row.refuses(named)) is not None:
            with pytest.raises(ValueError, match=pattern):
                _invoke(call)
            return
    expected = _twin(call)

    got = _invoke(call)
    assert [np.asarray(a).tobytes() for a in call.operands] == before, "an input was modified"
    cores = [concrete(core, call.sizes) for core in call.row.result_cores]
    assert [np.shape(g) for g in got] == [call.batch + core for core in cores]
    _check_agreement(call, got, expected)

    if call.out is not None:
        # The operands as they were: an aliased out= overwrites one, and the
        # bound (which may depend on the inputs' values) is the call's own.
        operands = [np.copy(a) if isinstance(a, np.ndarray) else a for a in call.operands]
        result = _invoke(call, out=call.out)
        assert result[0] is call.out
        if not call.aliased:
            assert [np.asarray(a).tobytes() for a in call.operands] == before, (
                "an input was modified"
            )
        # The same values wherever the kernel reads and writes them.
        _check_agreement(call._replace(operands=operands), (call.out,), expected)
