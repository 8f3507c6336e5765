"""The C fast paths for single items give exactly what the gufuncs give.

Two paths skip NumPy's ufunc machinery for one item: the module functions on
float ndarrays of exactly the core shape (``_core/single.hpp``), and ``*``, ``/``
and ``rotate`` on single ``Quaternion`` objects (``_core/quaternion_type.cpp``).
Both are optimizations only. Here each is compared, bit for bit and warning for
warning, with the gufunc called directly on the same numbers (as a batch of one
where needed), over random values mixed with zeros, infinities, NaN, subnormals
and values near the overflow limit, so that the paths that fall back on IEEE
flags are exercised too.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest
from registry import NAMES, ROWS, SCALARS, SIZE, Row, Sub, concrete, single_path

import quaternio as qn
from quaternio import Quaternion, _gufuncs
from quaternio._validation import prepare

SPECIAL = [0.0, -0.0, np.inf, -np.inf, np.nan, 5e-324, -1e-310, 1e300, -3e307, 1e-300]
TRIALS = 60


def sprinkle(rng: np.random.Generator, a: np.ndarray, dtype: Any) -> np.ndarray:
    """``a`` as ``dtype`` with about a third of its entries replaced by special values."""
    a = np.array(a, dtype=np.float64)
    mask = rng.random(a.shape) < 0.3
    a[mask] = rng.choice(SPECIAL, size=int(mask.sum()))
    with np.errstate(over="ignore"):  # 1e300 becomes inf in float32, on purpose
        return a.astype(dtype)


def outcome(call: Callable[[], Any]) -> tuple[Any, list[tuple[type, str]]]:
    """What ``call()`` returns and the warnings it gives, all recorded."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        result = call()
    return result, [(w.category, str(w.message)) for w in caught]


def assert_identical(got: Any, expected: Any) -> None:
    """Same Python types, shapes, dtypes and bits, the sign of zero included.

    NaN counts as one value: which NaN an operation produces (its sign and
    payload) depends on the order the compiler gave the instructions, and IEEE
    754 gives it no meaning.
    """
    got_items = got if isinstance(got, tuple) else (got,)
    expected_items = expected if isinstance(expected, tuple) else (expected,)
    assert len(got_items) == len(expected_items)
    for g, e in zip(got_items, expected_items, strict=True):
        assert type(g) is type(e)
        g, e = np.asarray(g), np.asarray(e)
        assert (g.shape, g.dtype) == (e.shape, e.dtype)
        nan = np.isnan(e)
        assert (np.isnan(g) == nan).all()
        assert g[~nan].tobytes() == e[~nan].tobytes()


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
@pytest.mark.parametrize("name", NAMES)
def test_module_functions_on_one_item_match_the_gufunc(rng, name, dtype):
    row = ROWS[name]
    with np.errstate(all="ignore"):
        for trial in range(TRIALS):
            args = row.sample(rng, ())
            if trial % 2:
                args = [sprinkle(rng, a, dtype) for a in args]
            args = [np.asarray(a, dtype=dtype) for a in args]
            if row.refuses is not None and (
                pattern := row.refuses(dict(zip(row.operands, args, strict=True)))
            ):  # values the function refuses (negative weights): the gufunc gives NaN
                with pytest.raises(ValueError, match=pattern):
                    row.call(*args)
                continue
            # The gufunc on a batch of one, then the batch axis dropped, is the reference.
            batch = [a[np.newaxis] for a in args]
            expected = ufunc_item(row.call_gufunc, batch)
            with np.errstate(all="warn"):
                got, got_warnings = outcome(lambda args=args: row.call(*args))
                _, expected_warnings = gufunc_outcome(row, batch)
            assert_identical(got, expected)
            assert got_warnings == expected_warnings


def gufunc_outcome(row: Row, batch: list[Any]) -> tuple[Any, list[tuple[type, str]]]:
    """The gufunc's result and warnings, with the conditions its kernel reported
    as the UserWarnings the module functions give for them."""
    _gufuncs.take_conditions()
    result, caught = outcome(lambda: row.call_gufunc(*batch))
    conditions = [(UserWarning, message) for message in _gufuncs.take_conditions() or ()]
    return result, caught + conditions


def ufunc_item(ufunc: np.ufunc, batch: list[Any]) -> Any:
    """The gufunc on a batch of one, the batch axis dropped from each result."""
    result = ufunc(*batch)
    return tuple(r[0] for r in result) if isinstance(result, tuple) else result[0]


@pytest.mark.parametrize("name", NAMES)
def test_module_functions_raise_under_errstate_as_the_gufunc_does(name):
    row = ROWS[name]
    sizes = {name: SIZE for name in row.dimension_names}
    args = [np.full(concrete(core, sizes), np.inf) for _, core in row.form]
    with np.errstate(all="raise"):
        try:
            row.call_gufunc(*[a[np.newaxis] for a in args])
        except FloatingPointError:
            with pytest.raises(FloatingPointError):
                row.call(*args)
        else:
            row.call(*args)  # must not raise either


@pytest.mark.parametrize("scalar", [float, np.float64, np.float32])
@pytest.mark.parametrize("dtype", [np.float32, np.float64])
@pytest.mark.parametrize("name", [n for n in NAMES if () in ROWS[n].cores])
def test_scalar_operands_keep_numpys_promotion(rng, name, dtype, scalar):
    # A Python float is weak (it takes the arrays' dtype), a NumPy scalar is not.
    row = ROWS[name]
    args = [
        scalar(0.375) if core == () else np.asarray(a, dtype=dtype)
        for a, (_, core) in zip(row.sample(rng, ()), row.form, strict=True)
    ]
    batch = [a[np.newaxis] if isinstance(a, np.ndarray) else a for a in args]
    expected = ufunc_item(row.call_gufunc, batch)
    assert_identical(row.call(*args), expected)
    # ... whose dtype is the one the validating path picks for the same inputs.
    operands = [(n, a, core) for a, (n, core) in zip(args, row.form, strict=True)]
    assert expected.dtype == row.result_dtypes(prepare(*operands).dtype)[0]


def test_module_function_single_path_declines_what_it_does_not_cover():
    # Mixed dtypes, lists, byte-swapped and unaligned arrays: None, so the general
    # path decides (promotion, conversion, validation).
    q64 = np.array([1.0, 2.0, 3.0, 4.0])
    q32 = q64.astype(np.float32)
    unaligned = np.frombuffer(b"\0" + q64.tobytes(), dtype=np.float64, offset=1)
    mul = _gufuncs.mul
    assert single_path(mul, (q64, q32)) is None
    assert single_path(mul, ([1.0, 2.0, 3.0, 4.0], q64)) is None
    assert single_path(mul, (q64.astype(">f8"), q64)) is None
    assert single_path(mul, (unaligned, q64)) is None
    assert single_path(mul, (q64[np.newaxis], q64)) is None
    assert single_path(mul, (q64,)) is None  # wrong operand count
    assert single_path(mul, "not a tuple") is None
    np.testing.assert_array_equal(single_path(mul, (q64, q64)), qn.mul(q64, q64))
    # ... and the module function still gives NumPy's promotion for them.
    assert qn.mul(q64, q32).dtype == np.float64
    assert qn.mul(q32, q32).dtype == np.float32
    np.testing.assert_array_equal(qn.mul(q64.astype(">f8"), unaligned), qn.mul(q64, q64))


@pytest.mark.parametrize("name", NAMES)
def test_single_path_declines_scalars_and_subclasses_in_any_slot(rng, name):
    # Scalars (NumPy, Python, 0-d arrays) where the core shape is not (), and ndarray
    # subclasses anywhere: the path must not read them as items, only say None.
    row = ROWS[name]
    for dtype in (np.float64, np.float32):
        args = [a.astype(dtype) for a in row.sample(rng, ())]
        for k, (_, core) in enumerate(row.form):
            others = [*args[:k], None, *args[k + 1 :]]
            wrong = [*(SCALARS.values() if core else []), args[k].view(Sub)]
            for value in wrong:
                others[k] = value
                assert single_path(row.gufunc, row.gufunc_inputs(others)) is None, (
                    row.name,
                    k,
                    value,
                )


# ---------------------------------------------------------------- Quaternion objects


def random_quaternion(rng: np.random.Generator, dtype: Any, special: bool) -> np.ndarray:
    q = rng.normal(size=4)
    return sprinkle(rng, q, dtype) if special else q.astype(dtype)


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
@pytest.mark.parametrize("op", ["mul", "truediv"])
def test_single_products_match_the_gufunc(rng, dtype, op):
    for trial in range(4 * TRIALS):
        a = random_quaternion(rng, dtype, special=trial % 2 == 1)
        b = random_quaternion(rng, dtype, special=trial % 3 == 1)
        p, q = Quaternion(a), Quaternion(b)

        def reference(a=a, b=b):
            if op == "mul":
                return _gufuncs.mul(a[np.newaxis], b[np.newaxis])[0]
            return _gufuncs.mul(a[np.newaxis], _gufuncs.inv(b[np.newaxis]))[0]

        with np.errstate(all="warn"):
            got, got_warnings = outcome(lambda p=p, q=q: p * q if op == "mul" else p / q)
            expected, expected_warnings = outcome(reference)
        assert type(got) is Quaternion
        assert got.shape == ()
        assert_identical(got.array, expected)
        assert got_warnings == expected_warnings


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_single_rotate_matches_the_gufunc(rng, dtype):
    for trial in range(4 * TRIALS):
        q = random_quaternion(rng, dtype, special=trial % 2 == 1)
        v = rng.normal(size=3)
        v = sprinkle(rng, v, dtype) if trial % 3 == 1 else v.astype(dtype)
        with np.errstate(all="warn"):
            got, got_warnings = outcome(lambda q=q, v=v: Quaternion(q).rotate(v))
            expected, expected_warnings = outcome(
                lambda q=q, v=v: _gufuncs.rotate(q[np.newaxis], v[np.newaxis])[0]
            )
        assert_identical(got, expected)
        assert got_warnings == expected_warnings


@pytest.mark.parametrize(
    "v",
    [
        [1.0, -2.0, 0.5],
        (1.0, -2.0, 0.5),
        [1, -2, 3],
        [True, False, True],
        [2**60, 0, 1],  # beyond 2^53: converted by NumPy, not the fast path
        [1.0, 2.0],
        [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
        np.array([1, 2, 3]),
        np.array([1.0, 2.0, 3.0], dtype=np.float32),
        np.arange(6.0)[::2],
    ],
)
@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_rotate_converts_vectors_as_the_module_function_does(v, dtype):
    q = Quaternion(0.5, -0.5, 0.25, 1.0, dtype=dtype)
    try:
        expected = qn.rotate(q.array[np.newaxis], np.asarray(v)[np.newaxis])[0]
    except ValueError:
        with pytest.raises(ValueError, match="v must have shape"):
            q.rotate(v)
        return
    assert_identical(q.rotate(v), expected)


def test_mixed_dtypes_and_batches_take_the_general_path():
    p32 = Quaternion(1, 2, 3, 4, dtype=np.float32)
    p64 = Quaternion(1, 2, 3, 4)
    batch = Quaternion(np.ones((2, 4)))
    assert (p32 * p64).array.dtype == np.float64
    assert (p64 / p32).array.dtype == np.float64
    assert (p64 * batch).shape == (2,)
    assert (batch / p64).shape == (2,)
    assert (2 * p64).array.tolist() == [2, 4, 6, 8]
    np.testing.assert_array_equal((p64 * batch).array, qn.mul(p64.array, batch.array))


def test_inline_storage_gives_a_frozen_array():
    q = Quaternion(1, 2, 3, 4) * Quaternion(1, 0, 0, 0)  # made by the fast path
    assert q.array is q.array  # made once, then kept
    assert not q.array.flags.writeable
    with pytest.raises(ValueError, match="read-only"):
        q.array[0] = 5.0
    with pytest.raises(ValueError, match="cannot set WRITEABLE flag"):
        q.array.flags.writeable = True
    assert q.array.tolist() == [1, 2, 3, 4]


def read_only(a: np.ndarray) -> np.ndarray:
    a.flags.writeable = False
    return a


def test_the_array_slot_checks_what_it_is_given():
    fresh = Quaternion.__new__(Quaternion)  # as the constructor sees it, before setting it
    bad_values = [
        "1 + 2i",
        read_only(np.ones(3)),
        read_only(np.ones(4, dtype=np.int64)),
        read_only(np.ones(4, dtype=">f8")),
        np.ones(4),  # writeable: the inline copy of a single quaternion would go stale
    ]
    for bad in bad_values:
        with pytest.raises(TypeError, match=r"_q must be a native float32 or float64 array"):
            fresh._q = bad
    q = Quaternion(1, 2, 3, 4)
    with pytest.raises(AttributeError):
        del q._q
    with pytest.raises(AttributeError, match="set once"):
        q._q = read_only(np.zeros(4))
    assert q == Quaternion(1, 2, 3, 4)
    with pytest.raises(AttributeError):
        Quaternion.__new__(Quaternion).array  # noqa: B018  (never initialised)


def test_quaternion_base_is_not_instantiable():
    with pytest.raises(
        TypeError, match=r"QuaternionBase is not instantiable; use its Python subclass"
    ):
        _gufuncs.QuaternionBase()


def test_subclasses_get_what_the_general_path_gives():
    class Tagged(Quaternion):
        __slots__ = ()

    p, q = Tagged(1.0, 2.0, 3.0, 4.0), Tagged(0.5, 0.0, 0.0, 1.0)
    batch = Tagged(np.ones((2, 4)))
    for result in (p * q, p / q, batch * q, p * 2.0):
        assert type(result) is Quaternion
    np.testing.assert_array_equal((p * q).array, qn.mul(p.array, q.array))


def test_a_python_float_that_overflows_float32_is_reported_as_numpy_does():
    p = np.array([np.nan, 0, 0, 0], dtype=np.float32)  # NaN: the kernel itself stays quiet
    q = np.array([1, 0, 0, 0], dtype=np.float32)
    with np.errstate(all="raise"):
        with pytest.raises(FloatingPointError, match="overflow"):
            _gufuncs.slerp(p[np.newaxis], q[np.newaxis], 1e300)
        with pytest.raises(FloatingPointError, match="overflow"):
            qn.slerp(p, q, 1e300)
    with np.errstate(all="ignore"):
        assert qn.slerp(p, q, 1e300).dtype == np.float32
