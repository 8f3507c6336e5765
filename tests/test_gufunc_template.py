"""The loop template (``_core/gufunc.hpp``, ``registry.hpp``) on its own.

What the toolkit's functions will need, exercised through the test-only
gufuncs of ``quaternio._gufuncs._testing`` (``_core/testing.cpp``) and judged
against plain NumPy: signatures derived from the kernels' types, variable-length
core dimensions (inputs and outputs, shared and distinct names), per-gufunc
parameters through the loop data, bool and int64 operands, and the condition
channel that becomes a ``UserWarning``. Also: every public gufunc's signature
is the one its Python function documents and checks.
"""

from __future__ import annotations

import threading
import warnings

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal

import quaternio as qn
from quaternio import _gufuncs
from quaternio._validation import call, core_shapes, signature_of, warn_conditions

T = _gufuncs._testing


@pytest.mark.parametrize(
    ("ufunc", "signature"),
    [
        (_gufuncs.mul, "(4),(4)->(4)"),
        (_gufuncs.norm, "(4)->()"),
        (_gufuncs.rotate, "(4),(3)->(3)"),
        (_gufuncs.rodrigues, "(3),(3),()->(3)"),
        (_gufuncs.to_axis_angle, "(4)->(3),()"),
        (_gufuncs.to_matrix, "(4)->(3,3)"),
        (_gufuncs.to_homogeneous, "(4),(3)->(4,4)"),
        (_gufuncs.from_matrix, "(3,3)->(4)"),
        (T.weighted_sum, "(n,4),(n)->(4)"),
        (T.running_sum, "(n,4)->(n,4)"),
        (T.two_lengths, "(m),(n,3)->()"),
        (T.component, "(4),()->()"),
    ],
)
def test_signatures_are_derived_from_the_kernel_types(ufunc, signature):
    # Written out here from the kernels' parameter types (Quat -> (4), Vec3 -> (3),
    # T -> (), Mat3 -> (3,3), Rows<V, 'n'> -> (n, ...)), not read from the build.
    assert ufunc.signature == signature


def test_core_shapes_parse_fixed_and_named_dimensions():
    assert core_shapes("(4),(3)->(3)") == (((4,), (3,)), ((3,),))
    assert core_shapes("(n,4),(n)->(4),()") == ((("n", 4), ("n",)), ((4,), ()))
    assert core_shapes("(m),(n,3)->()") == ((("m",), ("n", 3)), ((),))
    # NumPy keeps no signature for scalar cores: a plain ufunc.
    assert T.report_negative.signature is None
    assert signature_of(T.report_negative) == "()->()"


def test_each_loop_has_the_operand_types_of_its_kernel():
    i64 = np.dtype(np.int64).char  # "l" or "q", by platform
    assert T.component.types == [f"f{i64}->f", f"d{i64}->d"]  # q, an int64 index -> one component
    assert T.has_nan.types == ["f->?", "d->?"]  # a bool output
    assert T.largest_of.types == [f"f->{i64}f", f"d->{i64}d"]  # an int64 output beside a float one
    assert _gufuncs.mul.types == ["ff->f", "dd->d"]


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
@pytest.mark.parametrize("n", [0, 1, 5])
def test_variable_length_inputs_share_a_named_dimension(rng, dtype, n):
    q = rng.normal(size=(3, n, 4)).astype(dtype)
    w = rng.normal(size=(2, 1, n)).astype(dtype)
    got = T.weighted_sum(q, w)
    assert got.shape == (2, 3, 4)
    assert got.dtype == dtype
    expected = np.einsum("bni,abn->abi", q.astype(np.float64), w.astype(np.float64))
    assert_allclose(got, expected, rtol=1e-5 if dtype == np.float32 else 1e-12, atol=1e-5)


def test_variable_length_inputs_in_any_layout(rng):
    q = rng.normal(size=(6, 4, 8))[::2, :, ::2]  # strided in every axis
    w = rng.normal(size=(4, 3))[:, 0][::-1]  # reversed
    assert_allclose(T.weighted_sum(q, w), np.einsum("bni,n->bi", q, w), rtol=1e-12)


def test_named_dimensions_that_disagree_are_refused_by_numpy():
    with pytest.raises(ValueError, match="mismatch"):
        T.weighted_sum(np.ones((3, 4)), np.ones(2))


def test_variable_length_outputs_are_written_through_the_view(rng):
    q = rng.normal(size=(2, 5, 4))
    assert_allclose(T.running_sum(q), np.cumsum(q, axis=-2), rtol=1e-12)
    out = np.full((2, 5, 4), np.nan)[:, ::-1]  # a reversed out= is written where it points
    T.running_sum(q, out=out)
    assert_allclose(out, np.cumsum(q, axis=-2), rtol=1e-12)
    assert T.running_sum(np.ones((0, 4))).shape == (0, 4)


def test_two_named_dimensions_beside_a_fixed_one(rng):
    a = rng.normal(size=(2, 3))
    v = rng.normal(size=(7, 3))
    assert_allclose(T.two_lengths(a, v), a.sum(axis=-1) * v.sum(), rtol=1e-12)


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_one_kernel_serves_gufuncs_with_different_parameters(rng, dtype):
    q = rng.normal(size=(4, 4)).astype(dtype)
    assert_array_equal(T.twice(q), q * dtype(2))  # exact: multiplication by 2 and 3
    assert_array_equal(T.thrice(q), q * dtype(3))
    # The single-item fast path reads the same parameters.
    assert_array_equal(_gufuncs.single[T.thrice]((("q", q[0]),)), q[0] * dtype(3))


def test_int64_and_bool_operands():
    q = np.array([[1.0, 2.0, 3.0, 4.0], [5.0, np.nan, 7.0, 8.0]])
    index = np.array([[0], [3]], dtype=np.int64)  # broadcast against q's batch of 2
    assert_array_equal(T.component(q, index), [[1.0, 5.0], [4.0, 8.0]])
    assert np.isnan(T.component(q[0], 4))
    assert np.isnan(T.component(q[0], -1))
    result = T.has_nan(q)
    assert result.dtype == np.bool_
    assert_array_equal(result, [False, True])


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_int64_results(dtype):
    q = np.array(
        [[1.0, 4.0, 3.0, 4.0], [-5.0, -6.0, -7.0, -8.0], [0.0, 1.0, 2.0, 3.0]], dtype=dtype
    )
    index, value = T.largest_of(q)
    assert index.dtype == np.int64
    assert value.dtype == dtype
    assert_array_equal(index, [1, 0, 3])  # the first of equal ones
    assert_array_equal(value, [4.0, -5.0, 3.0])
    # Through call (by the type signature, as for bool results), and strided or
    # transposed batches: the same.
    index, value = call(T.largest_of, None, ("q", q.T.copy().T[::-1]))
    assert index.dtype == np.int64
    assert_array_equal(index, [3, 0, 1])
    index, value = call(T.largest_of, None, ("q", q.astype(np.float64).tolist()))
    assert_array_equal(index, [1, 0, 3])


def report_negative(x):
    """As a typed function would be written: one call of ``call``."""
    return call(T.report_negative, None, ("x", x))


@pytest.mark.parametrize(
    "x",
    [np.array([1.0, -2.0, 3.0]), np.float64(-2.0), np.array(-2.0), -2.0, [1, -2]],
    ids=["batch", "NumPy scalar", "0-d", "Python float", "list"],
)
def test_conditions_become_user_warnings_at_the_callers_line(x):
    # Every path of call: the one-item path (which declines a call whose kernel
    # reported), the direct gufunc call and the validated one.
    with pytest.warns(UserWarning, match="a test condition was reported") as caught:
        result = report_negative(x)
    assert_array_equal(result, x)
    assert [w.filename for w in caught] == [__file__]
    assert _gufuncs.take_conditions() is None  # each report is taken once


def test_no_condition_no_warning_and_none_left_behind():
    T.report_negative(np.array([-1.0]))  # a direct use of the gufunc leaves a report
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert_array_equal(report_negative(np.array([1.0, 2.0])), [1.0, 2.0])
        assert report_negative(np.float64(3.0)) == 3.0
        warn_conditions(1)
    assert _gufuncs.take_conditions() is None


def test_conditions_belong_to_the_thread_that_raised_them():
    seen: list[list[str]] = []

    def worker() -> None:
        T.report_negative(np.array([-1.0]))
        seen.append(_gufuncs.take_conditions())

    thread = threading.Thread(target=worker)
    thread.start()
    thread.join()
    assert seen == [["a test condition was reported"]]
    assert _gufuncs.take_conditions() is None  # this thread reported nothing


def test_conditions_in_dask_chunks_warn_when_computed():
    da = pytest.importorskip("dask.array")
    x = da.from_array(np.array([1.0, -2.0, 3.0, -4.0]), chunks=2)
    lazy = call(T.report_negative, None, ("x", x))
    with pytest.warns(UserWarning, match="a test condition was reported"):
        result = lazy.compute(scheduler="synchronous")
    assert_array_equal(result, [1.0, -2.0, 3.0, -4.0])
    # A report left by another call in the computing thread is not the chunk's.
    T.report_negative(np.array([-1.0]))
    positive = call(T.report_negative, None, ("x", da.from_array(np.array([1.0, 2.0]))))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        positive.compute(scheduler="synchronous")


def test_bool_inputs_read_any_non_zero_byte_as_true():
    q = np.array([1.0, 2.0, 3.0, 4.0])
    mask = np.array([0, 1, 2, 255], dtype=np.uint8).view(np.bool_)  # bytes NumPy may hold
    assert_array_equal(T.negate_where(q, mask), [q, -q, -q, -q])


def test_the_testing_submodule_imports_and_pickles():
    import pickle

    import quaternio._gufuncs._testing as testing

    assert testing.twice is T.twice
    with warnings.catch_warnings():
        # Where a ufunc has no __module__ (NumPy 2.0), pickle searches sys.modules
        # for it, and touching some of NumPy's private modules warns.
        warnings.simplefilter("ignore", DeprecationWarning)
        assert pickle.loads(pickle.dumps(T.weighted_sum)) is T.weighted_sum
        assert pickle.loads(pickle.dumps(_gufuncs.mul)) is _gufuncs.mul


def test_the_python_layer_reads_named_dimensions_from_the_signature():
    with pytest.raises(
        ValueError, match="q and w must have the same length along their dimension n"
    ):
        call(T.weighted_sum, None, ("q", [[1.0, 0, 0, 0]] * 3), ("w", [1.0, 2.0]))
    with pytest.raises(ValueError, match=r"q must have shape \(\.\.\., n, 4\); got shape \(3, 3\)"):
        call(T.weighted_sum, None, ("q", np.ones((3, 3))), ("w", np.ones(3)))
    out = np.empty((2, 4))
    with pytest.raises(ValueError, match=r"out must have shape \(3, 4\)"):
        call(T.running_sum, out, ("q", np.ones((3, 4)).tolist()))
    got = call(T.weighted_sum, None, ("q", np.ones((3, 4)).tolist()), ("w", [1, 2, 3]))
    assert_array_equal(got, [6.0, 6.0, 6.0, 6.0])


def test_named_dimensions_through_dask(rng):
    da = pytest.importorskip("dask.array")
    q = rng.normal(size=(10, 5, 4))
    w = rng.normal(size=(5,))
    lazy = call(T.weighted_sum, None, ("q", da.from_array(q, chunks=(3, 5, 4))), ("w", w))
    assert isinstance(lazy, da.Array)
    assert_allclose(lazy.compute(), np.einsum("bni,n->bi", q, w), rtol=1e-12)


def test_a_staged_kernel_runs_its_first_stage_once_where_its_first_input_is_broadcast():
    # stage_count gives each item the number of first stages run when it was computed.
    x = np.zeros(50)
    once = T.stage_count(np.ones(3), x)  # a broadcast over x: stride 0
    assert np.all(once == once[0])
    each = T.stage_count(np.ones((50, 3)), x)  # one a per item
    assert_array_equal(np.diff(each), np.ones(49))
    assert each[0] == once[0] + 1
    # Broadcast, but not as the first input's stride-0 loop (x strided): once per item.
    strided = T.stage_count(np.ones(3), np.zeros(100)[::2])
    assert_array_equal(np.diff(strided), np.ones(49))


def test_canonical_is_reachable_from_every_layer():
    # The function added through the four touch points: kernel, table row,
    # typed function, test registry row.
    assert _gufuncs.canonical.signature == "(4)->(4)"
    assert "canonical" in qn.__all__
    assert_array_equal(qn.canonical([-1.0, 2.0, 0.0, 0.0]), [1.0, -2.0, -0.0, -0.0])
