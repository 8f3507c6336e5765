"""Every public function over every memory layout, dtype and kind of operand.

Broadcasting, ``out=``, strided / transposed / reversed / broadcast (zero-stride)
views, zero-length batches, dtype rules, and operands that are lists, tuples,
scalars or ndarray subclasses. The result of each is compared with the same
function applied to plain contiguous arrays (single items where the layout is
the point), whose mathematics the other test modules check against independent
references. The functions come from the registry (``tests/registry.py``), which
these tests also check.
"""

from __future__ import annotations

import types
from typing import Any

import numpy as np
import pytest
from numpy.testing import assert_array_equal
from registry import (
    NAMES,
    ROWS,
    SCALARS,
    SIZE,
    Form,
    Row,
    Sub,
    as_tuple,
    concrete,
    parse_signature,
    public,
    public_functions,
)

import quaternio as qn

F32, F64 = np.dtype(np.float32), np.dtype(np.float64)

# ---------------------------------------------------------------- the registry


def test_every_public_function_has_a_row():
    assert public_functions() == set(ROWS)
    for name, row in ROWS.items():
        assert row.function is public(name)
        assert row.gufunc.nin == len(row.input_names)
        assert row.gufunc.nout == len(row.result_cores)
        # out= on every function: one array, or a tuple of one per result
        assert row.accepts_out


def test_signatures_with_named_dimensions_are_parsed():
    assert parse_signature("(4),(3)->(3)") == (((4,), (3,)), ((3,),))
    assert parse_signature("(4)->(3),()") == (((4,),), ((3,), ()))
    assert parse_signature("(n,4),(n)->(4)") == ((("n", 4), ("n",)), ((4,),))
    assert parse_signature("(m, m),(m,n) -> (m,n)") == ((("m", "m"), ("m", "n")), (("m", "n"),))
    with pytest.raises(ValueError, match=r"unsupported core dimension 'n\?'"):
        parse_signature("(n?,4)->(4)")


def test_rows_sample_named_dimensions():
    # A row for a function of the kind still to come: a weighted mean of n quaternions.
    def mean(q, weights=None, *, out=None):
        raise NotImplementedError

    stand_in: Any = types.SimpleNamespace(
        signature="(n,4),(n)->(4)", nin=2, nout=1, types=["ff->f", "dd->d"]
    )
    row = Row(mean, stand_in, twin=mean)
    assert row.operands == ("q", "weights")
    assert row.optional == {"weights"}
    assert (row.takes_out, row.takes_degrees, row.out_core) == (True, False, (4,))
    assert row.dimension_names == ("n",)
    assert row.size_choices() == [{"n": 3}, {"n": 1}, {"n": 0}]
    assert row.forms == ((("q", ("n", 4)), ("weights", ("n",))), (("q", ("n", 4)),))
    rng = np.random.default_rng(0)
    for sizes in row.size_choices():
        shapes = [a.shape for a in row.sample(rng, [(5, 1), (3,)], sizes=sizes)]
        assert shapes == [(5, 1, sizes["n"], 4), (3, sizes["n"])]
    assert concrete(row.out_core, {"n": 0}) == (4,)


# ---------------------------------------------------------------- helpers


def item_by_item(
    row: Row, form: Form, args: list[np.ndarray], batch: tuple[int, ...]
) -> tuple[Any, ...]:
    """The function applied to each broadcast item separately, stacked."""
    batches = [a.shape[: a.ndim - len(core)] for a, (_, core) in zip(args, form, strict=True)]
    items = []
    for index in np.ndindex(*batch):
        single = []
        for a, b in zip(args, batches, strict=True):
            view = np.broadcast_to(a, batch + a.shape[len(b) :])
            single.append(np.array(view[index]))  # a contiguous copy; 0-d stays 0-d
        items.append([np.asarray(r) for r in as_tuple(row.call(*single))])
    return tuple(
        np.array([item[k] for item in items]).reshape(batch + items[0][k].shape)
        for k in range(len(items[0]))
    )


def check_same(result: Any, expected: tuple[Any, ...]) -> None:
    got = as_tuple(result)
    assert len(got) == len(expected)
    for g, e in zip(got, expected, strict=True):
        assert np.shape(g) == np.shape(e)
        assert_array_equal(g, e)


def result_shapes(row: Row, batch: tuple[int, ...], sizes: dict[str, int]) -> list[tuple[int, ...]]:
    sizes = {name: SIZE for name in row.dimension_names} | sizes  # as row.sample makes them
    return [(*batch, *concrete(core, sizes)) for core in row.result_cores]


# ---------------------------------------------------------------- layouts


@pytest.mark.parametrize("name", NAMES)
def test_broadcasting(rng, name):
    row = ROWS[name]
    for form in row.forms:
        for sizes in row.size_choices():
            batches = [(5, 1), (3,), (1, 3), (1,), ()][: len(form)]
            args = row.sample(rng, batches, form=form, sizes=sizes)
            batch = np.broadcast_shapes(*batches)
            check_same(row.call(*args), item_by_item(row, form, args, batch))


def test_mul_broadcasts_5_1_with_3():
    p = np.ones((5, 1, 4))
    q = np.ones((3, 4))
    assert qn.mul(p, q).shape == (5, 3, 4)


@pytest.mark.parametrize("name", NAMES)
def test_single_items_have_no_batch_axes(rng, name):
    row = ROWS[name]
    for form in row.forms:
        for sizes in row.size_choices():
            results = as_tuple(row.call(*row.sample(rng, (), form=form, sizes=sizes)))
            assert [np.shape(r) for r in results] == result_shapes(row, (), sizes)


def strided_views(a: np.ndarray) -> dict[str, np.ndarray]:
    """The same values as ``a``, in other memory layouts."""
    spread = np.zeros((a.shape[0] * 2, *a.shape[1:]))
    spread[::2] = a
    padded = np.zeros((*a.shape[:-1], a.shape[-1] * 2))
    padded[..., ::2] = a  # non-unit stride inside the core dimension
    reversed_ = np.ascontiguousarray(a[::-1])[::-1]
    return {
        "every-other": spread[::2],
        "core-stride-2": padded[..., ::2],
        "fortran": np.asfortranarray(a),
        "reversed": reversed_,
        "transposed-core": np.ascontiguousarray(np.swapaxes(a, -1, -2)).swapaxes(-1, -2)
        if a.ndim >= 3
        else np.asfortranarray(a),
    }


@pytest.mark.parametrize(
    "layout", ["every-other", "core-stride-2", "fortran", "reversed", "transposed-core"]
)
@pytest.mark.parametrize("name", NAMES)
def test_non_contiguous_inputs(rng, name, layout):
    row = ROWS[name]
    args = row.sample(rng, (6,))
    expected = as_tuple(row.call(*args))
    views = [strided_views(a)[layout] for a in args]
    for v, a in zip(views, args, strict=True):
        assert_array_equal(v, a)
    check_same(row.call(*views), expected)


@pytest.mark.parametrize("name", NAMES)
def test_zero_stride_broadcast_inputs(rng, name):
    row = ROWS[name]
    singles = row.sample(rng, ())
    wide = [np.broadcast_to(a, (7, *a.shape)) for a in singles]
    one = as_tuple(row.call(*singles))
    check_same(row.call(*wide), tuple(np.broadcast_to(r, (7, *np.shape(r))) for r in one))


@pytest.mark.parametrize("name", NAMES)
def test_zero_length_batches(rng, name):
    row = ROWS[name]
    for form in row.forms:
        sizes = row.size_choices()[0]
        results = as_tuple(row.call(*row.sample(rng, (0,), form=form, sizes=sizes)))
        assert [r.shape for r in results] == result_shapes(row, (0,), sizes)
        results = as_tuple(row.call(*row.sample(rng, (2, 0), form=form, sizes=sizes)))
        assert all(r.shape[:2] == (2, 0) for r in results)


WITH_OUT = [name for name in NAMES if ROWS[name].takes_out]


@pytest.mark.parametrize("name", WITH_OUT)
def test_out_is_written_and_returned(rng, name):
    row = ROWS[name]
    for form in row.forms:
        args = row.sample(rng, (4, 3), form=form)
        expected = as_tuple(row.call(*args))
        out = np.full(result_shapes(row, (4, 3), {})[0], np.nan)
        result = row.call(*args, out=out)
        assert result is out
        assert_array_equal(out, expected[0])


@pytest.mark.parametrize("name", WITH_OUT)
def test_out_may_be_a_non_contiguous_view(rng, name):
    row = ROWS[name]
    args = row.sample(rng, (5,))
    expected = as_tuple(row.call(*args))[0]
    storage = np.zeros((10, *expected.shape[1:]))
    row.call(*args, out=storage[::2])
    assert_array_equal(storage[::2], expected)
    assert_array_equal(storage[1::2], 0)


@pytest.mark.parametrize(
    "name", [n for n in WITH_OUT if ROWS[n].out_core in dict(ROWS[n].form).values()]
)
def test_out_may_alias_an_input(rng, name):
    # Each item is read whole before its result is written, so out= may be an input.
    row = ROWS[name]
    for k, (_, core) in enumerate(row.form):
        if core != row.out_core:
            continue
        args = row.sample(rng, (8,))
        expected = row.call(*args)
        row.call(*args, out=args[k])
        assert_array_equal(args[k], expected)


@pytest.mark.parametrize("name", NAMES)
def test_inputs_are_never_modified(rng, name):
    row = ROWS[name]
    args = row.sample(rng, (9,))
    copies = [a.copy() for a in args]
    row.call(*args)
    for a, c in zip(args, copies, strict=True):
        assert_array_equal(a, c)


# ---------------------------------------------------------------- kinds of operands


def kinds(value: np.ndarray, core: tuple[Any, ...], kind: str) -> list[tuple[Any, np.ndarray]]:
    """``(operand of this kind, the plain ndarray it stands for)`` pairs for one slot.

    ``value`` is a valid single item for the slot; lists and tuples stand for
    arrays, an ndarray subclass for its plain view, a scalar for its 0-d array.
    """
    if kind == "list":
        # The reversed item (all axes: a rotation matrix stays one, det included).
        batch = np.stack([value, np.flip(value) if value.ndim else -value])
        return [(batch.tolist(), batch)]
    if kind == "tuple":
        return [(tuple(value.tolist()), value)] if value.ndim else []
    if kind == "np.matrix":
        two_d = np.broadcast_to(value, (2,) * (2 - value.ndim) + value.shape).copy()
        two_d.flat[0] += 1  # not every row the same
        return [(np.asmatrix(two_d), two_d)]
    if kind == "subclass":
        batch = np.stack([value, value])
        return [(value.view(Sub), value), (batch.view(Sub), batch)]
    assert kind == "scalar"
    return [(s, np.asarray(s)) for s in SCALARS.values()] if not core else []


def difference(got: Any, expected: Any) -> str | None:
    """How ``got`` differs from ``expected`` in type, shape, dtype or values, or None."""
    if type(got) is not type(expected):
        return f"a {type(got).__name__}, not a {type(expected).__name__}"
    if (np.shape(got), got.dtype) != (np.shape(expected), expected.dtype):
        return f"{got.dtype} {np.shape(got)}, not {expected.dtype} {np.shape(expected)}"
    if not np.array_equal(got, expected, equal_nan=True):
        return "other values"
    return None


# np.matrix warns that it is not recommended: it is here because users still pass it.
@pytest.mark.filterwarnings("ignore:the matrix subclass:PendingDeprecationWarning")
@pytest.mark.parametrize("kind", ["list", "tuple", "np.matrix", "subclass", "scalar"])
def test_operands_of_every_kind_in_every_slot(rng, kind):
    # The result is what the plain ndarrays give: the same values and dtype, and
    # plain ndarrays (or NumPy scalars), never a subclass of the input.
    failures = []
    for name in NAMES:
        row = ROWS[name]
        args = row.sample(rng, ())
        for k, (operand, core) in enumerate(row.form):
            for value, plain in kinds(args[k], core, kind):
                # A matrix's changed entry may leave an operand's domain (Davenport
                # axes no longer perpendicular): NaN then, on both sides alike.
                with np.errstate(invalid="ignore"):
                    expected = as_tuple(row.call(*args[:k], plain, *args[k + 1 :]))
                    got = as_tuple(row.call(*args[:k], value, *args[k + 1 :]))
                for i, (g, e) in enumerate(zip(got, expected, strict=True)):
                    if (problem := difference(g, e)) is not None:
                        what = f"{type(value).__name__} {np.shape(plain)}"
                        failures.append(f"{name}({operand}={what}) result {i}: {problem}")
    assert not failures, "\n".join(failures)


# ---------------------------------------------------------------- dtypes


@pytest.mark.parametrize("name", NAMES)
@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_dtype_is_kept(rng, name, dtype):
    row = ROWS[name]
    args = [a.astype(dtype) for a in row.sample(rng, (3,))]
    assert tuple(r.dtype for r in as_tuple(row.call(*args))) == row.result_dtypes(dtype)


@pytest.mark.parametrize("name", NAMES)
def test_float32_results_are_float32_accurate(rng, name):
    row = ROWS[name]
    args = row.sample(rng, (50,))
    f64 = as_tuple(row.call(*args))
    f32 = as_tuple(row.call(*[a.astype(np.float32) for a in args]))
    for a, b in zip(f32, f64, strict=True):
        scale = max(float(np.abs(b).max()), 1.0)
        np.testing.assert_allclose(a, b, rtol=0, atol=5e-6 * scale)


@pytest.mark.parametrize("dtype", [np.int8, np.int16, np.int64, np.uint8, np.bool_])
def test_integers_and_bools_compute_in_float64(rng, dtype):
    for row in ROWS.values():
        args = [np.abs(np.round(a)).astype(dtype) for a in row.sample(rng, (2,))]
        with np.errstate(invalid="ignore", divide="ignore"):  # zeros are degenerate input
            assert {r.dtype for r in as_tuple(row.call(*args))} == {*row.result_dtypes(F64)}


def test_lists_and_python_numbers_compute_in_float64():
    assert qn.mul([1, 0, 0, 0], [0, 1, 0, 0]).dtype == np.float64
    assert qn.from_axis_angle([0, 0, 1], 1).dtype == np.float64


def test_float16_computes_in_float32(rng):
    for row in ROWS.values():
        args = [a.astype(np.float16) for a in row.sample(rng, (2,))]
        # float16's rounding leaves Davenport axes not quite perpendicular: NaN there.
        with np.errstate(invalid="ignore"):
            assert {r.dtype for r in as_tuple(row.call(*args))} == {*row.result_dtypes(F32)}


def test_mixed_float32_and_float64_compute_in_float64(rng):
    for row in ROWS.values():
        for k in range(len(row.form)):
            args = [a.astype(np.float32) for a in row.sample(rng, (2,))]
            args[k] = args[k].astype(np.float64)
            assert {r.dtype for r in as_tuple(row.call(*args))} == {*row.result_dtypes(F64)}


def test_python_scalars_do_not_promote_float32(rng):
    for row in ROWS.values():
        for k, (_, core) in enumerate(row.form):
            if core:
                continue
            args: list[Any] = [a.astype(np.float32) for a in row.sample(rng, ())]
            for scalar in (0.5, 2):
                args[k] = scalar
                float32 = {*row.result_dtypes(F32)}
                assert {r.dtype for r in as_tuple(row.call(*args))} == float32
                if row.takes_degrees:
                    results = as_tuple(row.call(*args, degrees=True))
                    assert {r.dtype for r in results} == float32


def test_float64_result_into_float32_out():
    out = np.empty(4, dtype=np.float32)
    qn.mul(np.ones(4), np.ones(4), out=out)
    assert_array_equal(out, [-2, 2, 2, 2])
