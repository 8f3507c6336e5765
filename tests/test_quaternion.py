"""Tests of the object layer: ``quaternio.Quaternion`` and the constants ``i, j, k``.

Where mathematics is involved the expected values come from references written out
here from the textbook formulas (the Hamilton product component by component, the
inverse as conjugate over squared norm, the rotation as the sandwich product), never
from quaternio itself. Separately, every method is checked to return exactly what the
corresponding module function returns: the object layer adds no mathematics.
"""

from __future__ import annotations

import copy
import math
import operator
import pickle
import re
from decimal import Decimal
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp
from numpy.testing import assert_allclose, assert_array_equal
from reference import BASIS_TABLE, hamilton, homogeneous, inverse, norm, sandwich

import quaternio as qn
from quaternio import Quaternion

# The references are the textbook formulas in tests/reference.py, never quaternio.


def matrix_ref(q):
    return homogeneous(q)[..., :3, :3]


def assert_close(actual, expected, scale=1.0, rtol=1e-12):
    np.testing.assert_allclose(actual, expected, rtol=rtol, atol=rtol * scale)


# ---------------------------------------------------------------- strategies

# Magnitudes in [1e-6, 100] or zero: scale-related accuracy (underflow, overflow) is the
# business of the module functions' tests, not of the object layer's.
component = st.floats(-100, 100, allow_nan=False, allow_infinity=False).filter(
    lambda v: v == 0 or abs(v) >= 1e-6
)
quadruple = st.tuples(component, component, component, component)
# quaternions far enough from zero to be inverted or to stand for a rotation
invertible = quadruple.filter(lambda c: math.fsum(v * v for v in c) > 1e-2)
real = st.one_of(
    st.integers(-1000, 1000),
    st.floats(-1e3, 1e3, allow_nan=False, allow_infinity=False),
)
batch_shapes = hnp.array_shapes(min_dims=1, max_dims=3, max_side=4)


def quaternion_arrays(shape):
    return hnp.arrays(np.float64, (*shape, 4), elements=component)


# ---------------------------------------------------------------- construction


def test_four_scalars():
    q = Quaternion(1, 2, -3, 0.5)
    assert q.shape == ()
    assert q.array.shape == (4,)
    assert q.array.dtype == np.float64
    assert q.array.tolist() == [1.0, 2.0, -3.0, 0.5]


def test_four_broadcastable_arrays():
    w = np.array([[1.0], [2.0]])  # (2, 1)
    x = np.array([10.0, 20.0, 30.0])  # (3,)
    q = Quaternion(w, x, 0, 7)
    assert q.shape == (2, 3)
    expected = np.empty((2, 3, 4))
    expected[..., 0] = [[1.0], [2.0]]
    expected[..., 1] = [10.0, 20.0, 30.0]
    expected[..., 2] = 0.0
    expected[..., 3] = 7.0
    np.testing.assert_array_equal(q.array, expected)


def test_four_components_that_do_not_broadcast():
    with pytest.raises(ValueError, match=r"w, x, y and z do not broadcast together"):
        Quaternion([1.0, 2.0], [1.0, 2.0, 3.0], 0, 0)


@pytest.mark.parametrize("shape", [(4,), (1, 4), (3, 4), (2, 3, 4), (0, 4)])
def test_from_array(shape):
    data = np.arange(math.prod(shape), dtype=np.float64).reshape(shape)
    q = Quaternion(data)
    assert q.shape == shape[:-1]
    np.testing.assert_array_equal(q.array, data)


def test_from_nested_list():
    q = Quaternion([[1, 2, 3, 4], [5, 6, 7, 8]])
    assert q.shape == (2,)
    assert q.array.dtype == np.float64
    assert q.array.tolist() == [[1.0, 2.0, 3.0, 4.0], [5.0, 6.0, 7.0, 8.0]]


def test_from_text():
    q = Quaternion("1 + 2i - 3j + 0.5k")
    assert q.array.tolist() == [1.0, 2.0, -3.0, 0.5]
    assert q.array.dtype == np.float64


@pytest.mark.parametrize(
    ("value", "expected"),
    [
        (3, 3.0),
        (-2.5, -2.5),
        (np.float64(1.25), 1.25),
        (np.int16(-7), -7.0),
        (True, 1.0),
        (Fraction(1, 4), 0.25),
    ],
)
def test_from_real(value, expected):
    q = Quaternion(value)
    assert q.shape == ()
    assert q.array.dtype == np.float64
    assert q.array.tolist() == [expected, 0.0, 0.0, 0.0]


def test_from_float32_real_stays_float32():
    q = Quaternion(np.float32(0.1))
    assert q.array.dtype == np.float32
    assert q.array[0] == np.float32(0.1)
    assert q.array[1:].tolist() == [0.0, 0.0, 0.0]


def test_from_other_quaternion():
    p = Quaternion([[1.0, 2.0, 3.0, 4.0], [5.0, 6.0, 7.0, 8.0]])
    q = Quaternion(p)
    assert q is not p
    assert q.shape == p.shape
    np.testing.assert_array_equal(q.array, p.array)
    q32 = Quaternion(Quaternion(1, 2, 3, 4, dtype=np.float32))
    assert q32.array.dtype == np.float32


@pytest.mark.parametrize(
    ("make", "dtype"),
    [
        (lambda: Quaternion(1, 2, 3, 4), np.float64),
        (lambda: Quaternion(np.float32(1), 2, 3.5, 4), np.float32),
        (lambda: Quaternion(np.float32(1), np.float64(2), 3, 4), np.float64),
        (lambda: Quaternion(np.arange(4, dtype=np.float32)), np.float32),
        (lambda: Quaternion(np.arange(4, dtype=np.float16)), np.float32),
        (lambda: Quaternion(np.arange(4, dtype=np.int32)), np.float64),
        (lambda: Quaternion(np.ones(4, dtype=bool)), np.float64),
        (lambda: Quaternion(np.arange(4, dtype=np.uint8)), np.float64),
        (lambda: Quaternion(np.float16(1)), np.float32),
        (lambda: Quaternion("1 + 2i"), np.float64),
    ],
)
def test_default_dtype(make, dtype):
    assert make().array.dtype == dtype


@pytest.mark.parametrize("dtype", [np.float32, np.float64, "float32", "f8", float])
@pytest.mark.parametrize(
    "args",
    [(1, 2, 3, 4), ([1, 2, 3, 4],), ("1 + 2i + 3j + 4k",), (1,), (Quaternion(1, 2, 3, 4),)],
)
def test_dtype_keyword(dtype, args):
    q = Quaternion(*args, dtype=dtype)
    assert q.array.dtype == np.dtype(dtype)
    assert q.w == 1.0


def test_dtype_keyword_converts_down_and_up():
    q32 = Quaternion(np.float64(0.1), 0, 0, 0, dtype=np.float32)
    assert q32.array[0] == np.float32(0.1)
    q64 = Quaternion(np.array([np.float32(0.1), 0, 0, 0], dtype=np.float32), dtype=np.float64)
    assert q64.array.dtype == np.float64
    assert q64.array[0] == np.float64(np.float32(0.1))


@pytest.mark.parametrize("dtype", [np.int32, np.int64, np.float16, np.complex128, object, bool])
@pytest.mark.parametrize("args", [(1, 2, 3, 4), ([1, 2, 3, 4],), ("1",), (2.0,)])
def test_bad_dtype_keyword(dtype, args):
    with pytest.raises(TypeError, match="dtype must be float32 or float64"):
        Quaternion(*args, dtype=dtype)


@pytest.mark.parametrize("args", [(), (1, 2), (1, 2, 3), (1, 2, 3, 4, 5)])
def test_wrong_number_of_arguments(args):
    with pytest.raises(TypeError, match=rf"takes one value or the four .*got {len(args)} arg"):
        Quaternion(*args)


@pytest.mark.parametrize(
    "value",
    [[1, 2, 3], np.zeros((2, 3)), np.zeros((4, 3)), np.zeros(5), np.array(2.0), []],
)
def test_bad_shape(value):
    with pytest.raises(ValueError, match=r"must have shape \(\.\.\., 4\); got shape"):
        Quaternion(value)


def test_ragged_input():
    with pytest.raises(ValueError, match="could not convert"):
        Quaternion([[1, 2, 3, 4], [1, 2]])


@pytest.mark.parametrize(
    ("args", "message"),
    [
        ((1j,), "complex"),
        ((np.complex128(1 + 2j),), "complex"),
        ((np.array([1, 2, 3, 4], dtype=complex),), "complex"),
        ((1, 2, 3, 1j), "complex"),
        ((None,), "None"),
        ((1, None, 3, 4), "None"),
        ((["a", "b", "c", "d"],), "real numbers"),
        ((b"1 + 2i",), "real numbers"),
        ((1, 2, 3, "4"), "real numbers"),
        ((np.array([1, 2, 3, 4], dtype=object),), "real numbers"),
    ],
)
def test_unsupported_values(args, message):
    with pytest.raises(TypeError, match=message):
        Quaternion(*args)


@pytest.mark.skipif(np.dtype(np.longdouble).itemsize <= 8, reason="long double is double here")
def test_long_double_array_is_refused():
    with pytest.raises(TypeError, match="float32 or float64"):
        Quaternion(np.zeros(4, dtype=np.longdouble))


def test_constructing_from_a_users_array_copies_it():
    data = np.array([[1.0, 2.0, 3.0, 4.0], [5.0, 6.0, 7.0, 8.0]])
    q = Quaternion(data)
    data[0, 0] = 100.0
    assert q.array[0, 0] == 1.0
    assert data.flags.writeable  # the user's array is left alone
    data32 = data.astype(np.float32)
    q32 = Quaternion(data32)
    data32[1, 3] = -1.0
    assert q32.array[1, 3] == 8.0
    assert not np.shares_memory(q32.array, data32)


def test_constructing_from_users_components_copies_them():
    w = np.array([1.0, 2.0])
    x = np.array([3.0, 4.0])
    q = Quaternion(w, x, 0.0, 0.0)
    w[0] = 100.0
    x[1] = -100.0
    assert q.array.tolist() == [[1.0, 3.0, 0.0, 0.0], [2.0, 4.0, 0.0, 0.0]]
    assert w.flags.writeable


def test_constructing_from_a_read_only_array():
    data = np.array([1.0, 2.0, 3.0, 4.0])
    data.flags.writeable = False
    assert Quaternion(data).array.tolist() == [1.0, 2.0, 3.0, 4.0]


# ---------------------------------------------------------------- immutability


def test_array_is_read_only():
    q = Quaternion([[1.0, 2.0, 3.0, 4.0], [5.0, 6.0, 7.0, 8.0]])
    assert not q.array.flags.writeable
    with pytest.raises(ValueError, match="read-only"):
        q.array[0, 0] = 5.0
    assert q.array[0, 0] == 1.0


@pytest.mark.parametrize("batch", [(), (2,)])
def test_the_array_slot_is_set_once(batch):
    # It was reassignable: afterwards .array showed one quaternion while `*`
    # computed with the inline copy of another.
    q = Quaternion(np.zeros((*batch, 4)))
    other = np.array([5.0, 6.0, 7.0, 8.0])
    other.flags.writeable = False
    with pytest.raises(AttributeError, match="set once"):
        q._q = other
    assert q.array.tolist() == np.zeros((*batch, 4)).tolist()
    if not batch:
        assert (q * Quaternion(1.0)).array.tolist() == [0.0, 0.0, 0.0, 0.0]


def test_the_array_slot_refuses_memory_someone_else_can_write():
    refused = "memory no one else can write"
    data = np.array([[1.0, 2.0, 3.0, 4.0]])
    view = data.view()
    view.flags.writeable = False  # read-only itself, but data can still change it
    buffer = np.frombuffer(bytearray(64), dtype=np.float64).reshape(2, 4)  # a bytearray's
    single = np.array([1.0, 2.0, 3.0, 4.0])
    single.flags.writeable = False  # its own memory, but the flag can be set back
    for value in (view, buffer, single, view[0]):
        q = Quaternion.__new__(Quaternion)
        with pytest.raises(TypeError, match=refused):
            q._q = value
    immutable = np.frombuffer(bytes(32), dtype=np.float64)
    q = Quaternion.__new__(Quaternion)
    q._q = immutable  # a single item over bytes is accepted
    assert q == Quaternion(0.0)


@pytest.mark.parametrize(
    "make",
    [
        lambda: Quaternion(1.0, 2.0, 3.0, 4.0),
        lambda: Quaternion(1.0, 2.0, 3.0, 4.0) * Quaternion(0.5, 0.0, 0.0, 1.0),  # made in C
        lambda: Quaternion(np.float32([1, 2, 3, 4])),
    ],
    ids=["constructed", "fast product", "float32"],
)
def test_a_single_quaternions_memory_cannot_be_made_writeable(make):
    # Its inline copy (what `*` computes with) must never differ from .array: the
    # memory is immutable, not only flagged read-only (the owner's flag could be
    # set back, through .base).
    q = make()
    before = q.array.tolist()
    for array in (q.array, q.array.base):
        with pytest.raises((ValueError, AttributeError)):
            array.flags.writeable = True
    assert q.array.tolist() == before


def test_a_quaternion_never_shares_memory_with_its_input():
    data = np.array([[1.0, 2.0, 3.0, 4.0]])
    q = Quaternion(data)
    assert not np.shares_memory(q.array, data)
    data[0, 0] = 9.0
    assert q.array[0, 0] == 1.0


def test_rotate_takes_its_vector_positionally_as_its_signature_says():
    import inspect

    signature = inspect.signature(Quaternion.rotate)
    assert [p.kind for p in signature.parameters.values()] == [
        inspect.Parameter.POSITIONAL_ONLY,
        inspect.Parameter.POSITIONAL_ONLY,
    ]
    with pytest.raises(TypeError):
        Quaternion(1.0).rotate(v=[1.0, 0.0, 0.0])


@pytest.mark.parametrize("name", ["w", "x", "y", "z", "scalar", "vector"])
def test_component_views_of_a_batch_are_read_only(name):
    q = Quaternion(np.arange(8.0).reshape(2, 4))
    view = getattr(q, name)
    with pytest.raises(ValueError, match="read-only"):
        view[...] = 0.0
    assert q.array.tolist() == [[0.0, 1.0, 2.0, 3.0], [4.0, 5.0, 6.0, 7.0]]


@pytest.mark.parametrize("name", ["w", "x", "y", "z", "scalar", "vector", "array", "shape"])
def test_properties_cannot_be_set(name):
    q = Quaternion(1, 2, 3, 4)
    with pytest.raises(AttributeError):
        setattr(q, name, 0)
    assert q.array.tolist() == [1.0, 2.0, 3.0, 4.0]


def test_no_new_attributes():
    q = Quaternion(1, 2, 3, 4)
    with pytest.raises(AttributeError):
        q.extra = 1


def test_unhashable():
    with pytest.raises(TypeError, match="unhashable"):
        hash(Quaternion(1, 2, 3, 4))


def test_results_are_read_only():
    p = Quaternion(1, 2, 3, 4)
    results = [
        p + p, p - p, p * p, p / p, p + 1, 1 - p, 2 * p, p / 2, 2 / p, -p, p.conj(),
        p.inverse(), p.normalized(), Quaternion.identity(), Quaternion.identity(3),
        Quaternion.from_axis_angle([0, 0, 1], 1.0), Quaternion.from_matrix(np.eye(3)),
        Quaternion(np.zeros((3, 4)))[1:],
    ]  # fmt: skip
    for result in results:
        assert isinstance(result, Quaternion)
        assert not result.array.flags.writeable


# ---------------------------------------------------------------- other constructors


@pytest.mark.parametrize(
    ("shape", "expected"),
    [((), ()), (3, (3,)), ((2, 3), (2, 3)), ([2], (2,)), (np.int64(2), (2,)), ((0,), (0,))],
)
def test_identity(shape, expected):
    q = Quaternion.identity(shape)
    assert q.shape == expected
    assert q.array.dtype == np.float64
    reference = np.zeros((*expected, 4))
    reference[..., 0] = 1.0
    np.testing.assert_array_equal(q.array, reference)


def test_identity_default_is_single():
    q = Quaternion.identity()
    assert q.shape == ()
    assert q == 1
    assert q == Quaternion(1, 0, 0, 0)


def axis_angle_ref(axis, angle):
    axis = np.asarray(axis, dtype=np.float64)
    unit = axis / np.linalg.norm(axis, axis=-1, keepdims=True)
    half = np.asarray(angle, dtype=np.float64)[..., None] / 2
    return np.concatenate([np.cos(half), np.sin(half) * unit], axis=-1)


@given(
    st.tuples(component, component, component).filter(lambda a: math.hypot(*a) > 1e-3),
    st.floats(-10, 10),
)
def test_from_axis_angle(axis, angle):
    q = Quaternion.from_axis_angle(axis, angle)
    assert q.shape == ()
    assert_close(q.array, axis_angle_ref(axis, angle))
    np.testing.assert_array_equal(q.array, qn.from_axis_angle(axis, angle))


def test_from_axis_angle_degrees():
    q = Quaternion.from_axis_angle([0, 0, 2], 90, degrees=True)
    s = math.sqrt(0.5)
    assert_close(q.array, [s, 0, 0, s])
    radians = Quaternion.from_axis_angle([0, 0, 2], math.pi / 2)
    assert q.isclose(radians, rtol=0, atol=1e-15)
    np.testing.assert_array_equal(q.array, qn.from_axis_angle([0, 0, 2], 90, degrees=True))


def test_from_axis_angle_batch():
    axes = np.array([[1.0, 0, 0], [0, 1, 0], [0, 0, 1]])
    angles = np.array([0.1, 0.2, 0.3])
    q = Quaternion.from_axis_angle(axes, angles)
    assert q.shape == (3,)
    assert_close(q.array, axis_angle_ref(axes, angles))


def test_from_axis_angle_zero_axis_warns():
    with pytest.warns(RuntimeWarning):
        q = Quaternion.from_axis_angle([0, 0, 0], 1.0)
    assert np.isnan(q.array).all()


@pytest.mark.parametrize(
    ("matrix", "expected"),
    [
        (np.eye(3), [1, 0, 0, 0]),
        # 90 degrees about z: x -> y, y -> -x
        ([[0, -1, 0], [1, 0, 0], [0, 0, 1]], [math.sqrt(0.5), 0, 0, math.sqrt(0.5)]),
        # 180 degrees about x
        (np.diag([1, -1, -1]), [0, 1, 0, 0]),
        # 180 degrees about y
        (np.diag([-1, 1, -1]), [0, 0, 1, 0]),
        # 90 degrees about x: y -> z, z -> -y
        ([[1, 0, 0], [0, 0, -1], [0, 1, 0]], [math.sqrt(0.5), math.sqrt(0.5), 0, 0]),
    ],
)
def test_from_matrix_known(matrix, expected):
    q = Quaternion.from_matrix(matrix)
    assert q.shape == ()
    assert q.isclose(Quaternion(expected), rtol=0, atol=1e-15, rotation=True)
    np.testing.assert_array_equal(q.array, qn.from_matrix(matrix))


def test_from_matrix_homogeneous():
    h = np.eye(4)
    h[:3, :3] = [[0, -1, 0], [1, 0, 0], [0, 0, 1]]
    h[:3, 3] = [5, 6, 7]
    s = math.sqrt(0.5)
    assert Quaternion.from_matrix(h).isclose(Quaternion(s, 0, 0, s), rtol=0, atol=1e-15)


@given(invertible)
def test_from_matrix_of_reference_matrix(c):
    q = Quaternion.from_matrix(matrix_ref(c))
    assert q.isclose(Quaternion(c).normalized(), rtol=0, atol=1e-9, rotation=True)


def test_from_matrix_batch_and_bad_shape():
    q = Quaternion.from_matrix(np.broadcast_to(np.eye(3), (2, 5, 3, 3)))
    assert q.shape == (2, 5)
    assert (q == 1).all()
    with pytest.raises(ValueError, match=r"m must have shape \(\.\.\., 3, 3\) or \(\.\.\., 4, 4\)"):
        Quaternion.from_matrix(np.eye(2))


# ---------------------------------------------------------------- constants


def test_constants_values():
    assert isinstance(qn.i, Quaternion)
    assert qn.i.array.tolist() == [0.0, 1.0, 0.0, 0.0]
    assert qn.j.array.tolist() == [0.0, 0.0, 1.0, 0.0]
    assert qn.k.array.tolist() == [0.0, 0.0, 0.0, 1.0]
    for unit in (qn.i, qn.j, qn.k):
        assert unit.array.dtype == np.float64
        assert unit.shape == ()
        assert not unit.array.flags.writeable


def test_i_times_j_is_k():
    assert qn.i * qn.j == qn.k
    assert (qn.i * qn.j) is not qn.k


@pytest.mark.parametrize(
    ("a", "b", "product"),
    [
        ("i", "i", -1),
        ("j", "j", -1),
        ("k", "k", -1),
        ("i", "j", "k"),
        ("j", "k", "i"),
        ("k", "i", "j"),
        ("j", "i", "-k"),
        ("k", "j", "-i"),
        ("i", "k", "-j"),
    ],
)
def test_hamilton_table(a, b, product):
    def unit(name):
        if isinstance(name, int):
            return Quaternion(name)
        return -getattr(qn, name[1]) if name.startswith("-") else getattr(qn, name)

    assert getattr(qn, a) * getattr(qn, b) == unit(product)


def test_ijk_is_minus_one():
    assert qn.i * qn.j * qn.k == -1
    assert qn.i * qn.j * qn.k == Quaternion(-1, 0, 0, 0)


def test_building_from_constants():
    q = 1 + 2 * qn.i + 3 * qn.j + 4 * qn.k
    assert isinstance(q, Quaternion)
    assert q == Quaternion(1, 2, 3, 4)
    assert q.array.tolist() == [1.0, 2.0, 3.0, 4.0]
    assert 0.5 - qn.k * 2 == Quaternion(0.5, 0, 0, -2)


# ---------------------------------------------------------------- properties


def test_components_of_a_single_quaternion_are_floats():
    q = Quaternion(1, 2, -3, 0.5)
    for name, value in zip("wxyz", [1.0, 2.0, -3.0, 0.5], strict=True):
        got = getattr(q, name)
        assert type(got) is float
        assert got == value
    assert type(q.scalar) is float
    assert q.scalar == 1.0
    q32 = Quaternion(1, 2, -3, 0.5, dtype=np.float32)
    assert type(q32.x) is float
    assert q32.x == 2.0


def test_components_of_a_batch_are_arrays():
    data = np.arange(24.0).reshape(2, 3, 4)
    q = Quaternion(data)
    for index, name in enumerate("wxyz"):
        got = getattr(q, name)
        assert isinstance(got, np.ndarray)
        assert got.shape == (2, 3)
        np.testing.assert_array_equal(got, data[..., index])
    np.testing.assert_array_equal(q.scalar, data[..., 0])


def test_vector():
    single = Quaternion(1, 2, -3, 0.5)
    assert single.vector.shape == (3,)
    assert single.vector.tolist() == [2.0, -3.0, 0.5]
    data = np.arange(24.0).reshape(2, 3, 4)
    batch = Quaternion(data)
    assert batch.vector.shape == (2, 3, 3)
    np.testing.assert_array_equal(batch.vector, data[..., 1:])


def test_shape_and_array():
    assert Quaternion(1, 2, 3, 4).shape == ()
    q = Quaternion(np.zeros((2, 5, 4), dtype=np.float32))
    assert q.shape == (2, 5)
    assert isinstance(q.shape, tuple)
    assert q.array.shape == (2, 5, 4)
    assert q.array.dtype == np.float32


def test_array_protocol_default_returns_values():
    q = Quaternion([[1.0, 2.0, 3.0, 4.0], [5.0, 6.0, 7.0, 8.0]])
    a = np.asarray(q)
    assert a.shape == (2, 4)
    assert a.dtype == np.float64
    assert a.tolist() == [[1.0, 2.0, 3.0, 4.0], [5.0, 6.0, 7.0, 8.0]]
    # whatever is handed out without a copy must not let the quaternion be changed
    if not a.flags.writeable:
        with pytest.raises(ValueError, match="read-only"):
            a[0, 0] = 9.0
    else:
        assert not np.shares_memory(a, q.array)


def test_array_protocol_copy_true():
    q = Quaternion(1.0, 2.0, 3.0, 4.0)
    a = np.array(q, copy=True)
    assert a.flags.writeable
    assert not np.shares_memory(a, q.array)
    a[0] = 100.0
    assert q.w == 1.0


def test_array_protocol_copy_false_same_dtype():
    q = Quaternion(1.0, 2.0, 3.0, 4.0)
    a = np.array(q, copy=False)
    assert a.tolist() == [1.0, 2.0, 3.0, 4.0]
    assert np.shares_memory(a, q.array)
    assert not a.flags.writeable


def test_array_protocol_dtype():
    q = Quaternion(0.1, 2.0, 3.0, 4.0)
    a = np.asarray(q, dtype=np.float32)
    assert a.dtype == np.float32
    assert a[0] == np.float32(0.1)
    b = np.array(Quaternion(1, 2, 3, 4, dtype=np.float32), dtype=np.float64)
    assert b.dtype == np.float64
    assert b.tolist() == [1.0, 2.0, 3.0, 4.0]


def test_array_protocol_dtype_without_copy_is_refused():
    q = Quaternion(1.0, 2.0, 3.0, 4.0)
    with pytest.raises(ValueError, match="float32"):
        np.array(q, dtype=np.float32, copy=False)


def test_array_protocol_called_directly():
    q = Quaternion(1.0, 2.0, 3.0, 4.0)
    assert q.__array__().tolist() == [1.0, 2.0, 3.0, 4.0]
    assert q.__array__(np.float32).dtype == np.float32
    copied = q.__array__(copy=True)
    assert copied.flags.writeable
    assert not np.shares_memory(copied, q.array)


def test_numpy_functions_see_the_components():
    q = Quaternion([[1.0, 2.0, 3.0, 4.0], [5.0, 6.0, 7.0, 8.0]])
    assert np.sum(np.asarray(q)) == 36.0
    assert qn.norm(q).tolist() == pytest.approx([math.sqrt(30), math.sqrt(174)])


# ---------------------------------------------------------------- len, indexing, iteration


def test_len():
    assert len(Quaternion(np.zeros((5, 4)))) == 5
    assert len(Quaternion(np.zeros((2, 7, 4)))) == 2
    assert len(Quaternion(np.zeros((0, 4)))) == 0


def test_len_of_single_quaternion():
    with pytest.raises(TypeError, match="single quaternion"):
        len(Quaternion(1, 2, 3, 4))


@pytest.fixture
def batch():
    return Quaternion(np.arange(24.0).reshape(2, 3, 4))


DATA = np.arange(24.0).reshape(2, 3, 4)


@pytest.mark.parametrize(
    ("key", "shape", "expected"),
    [
        (0, (3,), DATA[0]),
        (-1, (3,), DATA[-1]),
        ((1, 2), (), DATA[1, 2]),
        ((0, -1), (), DATA[0, -1]),
        (slice(None, None, -1), (2, 3), DATA[::-1]),
        ((slice(None), 1), (2,), DATA[:, 1]),
        ((Ellipsis, 1), (2,), DATA[:, 1]),
        ((1, Ellipsis), (3,), DATA[1]),
        (Ellipsis, (2, 3), DATA),
        ((), (2, 3), DATA),
        (None, (1, 2, 3), DATA[None]),
        ((Ellipsis, None), (2, 3, 1), DATA[:, :, None]),
        ([1, 0, 1], (3, 3), DATA[[1, 0, 1]]),
        ((np.array([0, 1]), np.array([2, 0])), (2,), DATA[[0, 1], [2, 0]]),
        (np.array([True, False]), (1, 3), DATA[[0]]),
        (
            np.array([[True, False, True], [False, False, True]]),
            (3,),
            DATA[[0, 0, 1], [0, 2, 2]],
        ),
    ],
)
def test_indexing(batch, key, shape, expected):
    item = batch[key]
    assert isinstance(item, Quaternion)
    assert item.shape == shape
    np.testing.assert_array_equal(item.array, expected)
    assert not item.array.flags.writeable


@pytest.mark.parametrize(
    "key",
    [
        (0, 0, 0),
        (0, 0, slice(None)),
        (slice(None), slice(None), slice(None)),
        (Ellipsis, 0, 0, 0),
        (0, Ellipsis, 0, 0),
        (None, 0, 0, 0),
        np.zeros((2, 3, 4), dtype=bool),
    ],
)
def test_indexing_that_reaches_the_component_axis(batch, key):
    with pytest.raises(IndexError, match="too many indices"):
        batch[key]


def test_index_out_of_range(batch):
    with pytest.raises(IndexError):
        batch[2]
    with pytest.raises(IndexError):
        batch[0, 3]


def test_indexing_a_single_quaternion():
    # The component axis is never indexed: IndexError, as for a 0-d array.
    q = Quaternion(1, 2, 3, 4)
    with pytest.raises(IndexError, match="single quaternion"):
        q[0]


def test_a_scalar_bool_index_adds_an_axis_as_in_numpy(batch):
    assert batch[0, 0, True].shape == np.zeros((2, 3))[0, 0, True].shape
    assert batch[True].shape == (1, 2, 3)


def test_indexing_copies(batch):
    item = batch[0]
    assert not np.shares_memory(item.array, batch.array)


def test_iteration(batch):
    items = list(batch)
    assert len(items) == 2
    for item, expected in zip(items, DATA, strict=True):
        assert isinstance(item, Quaternion)
        assert item.shape == (3,)
        np.testing.assert_array_equal(item.array, expected)
    singles = list(Quaternion(DATA[0]))
    assert [s.shape for s in singles] == [(), (), ()]
    assert [s.w for s in singles] == [0.0, 4.0, 8.0]
    assert list(Quaternion(np.zeros((0, 4)))) == []


def test_iterating_a_single_quaternion():
    with pytest.raises(TypeError, match="single quaternion"):
        iter(Quaternion(1, 2, 3, 4))  # fails at iter(), not at the first next()


@pytest.mark.parametrize(
    "duplicate", [lambda q: pickle.loads(pickle.dumps(q)), copy.copy, copy.deepcopy]
)
def test_pickled_and_copied_quaternions_stay_immutable(duplicate):
    q = Quaternion(np.arange(8.0, dtype=np.float32).reshape(2, 4))
    twin = duplicate(q)
    assert isinstance(twin, Quaternion)
    assert twin.array.dtype == np.float32
    np.testing.assert_array_equal(twin.array, q.array)
    assert not twin.array.flags.writeable
    with pytest.raises(ValueError, match="WRITEABLE"):
        twin.array.flags.writeable = True


def test_truth_value():
    assert bool(Quaternion(0, 0, 1e-300, 0))
    assert not bool(Quaternion(0, 0, 0, 0))
    assert not bool(Quaternion(-0.0, 0, 0, 0))
    with pytest.raises(ValueError, match="ambiguous"):
        bool(Quaternion(np.ones((2, 4))))


def test_the_array_cannot_be_made_writeable_again():
    q = Quaternion(1, 2, 3, 4)
    for array in (q.array, np.asarray(q), q.vector):
        with pytest.raises(ValueError, match="WRITEABLE"):
            array.flags.writeable = True
    assert q == Quaternion(1, 2, 3, 4)


@pytest.mark.skipif(np.dtype(np.longdouble).itemsize <= 8, reason="long double is double here")
def test_long_double_scalar_is_refused_like_an_array():
    with pytest.raises(TypeError, match="float32 or float64"):
        Quaternion(np.longdouble(2))


# ---------------------------------------------------------------- algebra with quaternions


@given(quadruple, quadruple)
def test_add_sub(a, b):
    p, q = Quaternion(a), Quaternion(b)
    assert (p + q).array.tolist() == [u + v for u, v in zip(a, b, strict=True)]
    assert (p - q).array.tolist() == [u - v for u, v in zip(a, b, strict=True)]


@given(quadruple, quadruple)
def test_mul_is_hamilton_product(a, b):
    p, q = Quaternion(a), Quaternion(b)
    product = p * q
    assert isinstance(product, Quaternion)
    assert product.shape == ()
    assert_close(product.array, hamilton(a, b), scale=norm(a) * norm(b))
    np.testing.assert_array_equal(product.array, qn.mul(p.array, q.array))


@given(quadruple, invertible)
def test_div_is_right_division(a, b):
    p, q = Quaternion(a), Quaternion(b)
    quotient = p / q
    expected = hamilton(a, inverse(b))
    assert_close(quotient.array, expected, scale=norm(a) / norm(b), rtol=1e-10)
    np.testing.assert_array_equal(quotient.array, qn.mul(p.array, qn.inv(q.array)))
    # and it undoes the product from the right
    assert (quotient * q).isclose(p, rtol=1e-9, atol=1e-9 * norm(a))


@given(st.data())
def test_batch_algebra(data):
    shape = data.draw(batch_shapes)
    a = data.draw(quaternion_arrays(shape))
    b = data.draw(quaternion_arrays(shape[-1:]))  # broadcasts against a
    p, q = Quaternion(a), Quaternion(b)
    assert (p * q).shape == shape
    assert_close((p * q).array, hamilton(a, b), scale=1e4)
    np.testing.assert_array_equal((q * p).array, qn.mul(b, a))
    np.testing.assert_array_equal((p + q).array, a + b)
    np.testing.assert_array_equal((p - q).array, a - b)


def test_batches_that_do_not_broadcast():
    p = Quaternion(np.ones((2, 4)))
    q = Quaternion(np.ones((3, 4)))
    for op in (operator.add, operator.sub, operator.eq):
        with pytest.raises(ValueError, match="do not broadcast"):
            op(p, q)
    for op in (operator.mul, operator.truediv):
        with pytest.raises(ValueError, match="do not broadcast"):
            op(p, q)


def test_mul_is_not_commutative():
    p = Quaternion(1, 2, 3, 4)
    q = Quaternion(-2, 0.5, 1, 3)
    assert p * q != q * p
    assert (p * q).array.tolist() == hamilton([1, 2, 3, 4], [-2, 0.5, 1, 3]).tolist()
    assert (q * p).array.tolist() == hamilton([-2, 0.5, 1, 3], [1, 2, 3, 4]).tolist()


def test_float32_algebra_stays_float32():
    p = Quaternion(1, 2, 3, 4, dtype=np.float32)
    q = Quaternion(0.5, -1, 2, 0.25, dtype=np.float32)
    for result in (p + q, p - q, p * q, p / q, -p, p + 1, p * 2.0, p / 2, 2 / p, 1 - p):
        assert result.array.dtype == np.float32
    assert (p * Quaternion(1, 0, 0, 0)).array.dtype == np.float64  # float64 operand wins


def test_division_by_the_zero_quaternion_warns():
    zero = Quaternion(0, 0, 0, 0)
    with pytest.warns(RuntimeWarning):
        result = Quaternion(1, 2, 3, 4) / zero
    assert np.isnan(result.array).all()
    with pytest.warns(RuntimeWarning):
        result = 1 / zero
    assert np.isnan(result.array).all()
    with np.errstate(invalid="ignore", divide="ignore"):
        assert np.isnan(zero.inverse().array).all()


# ---------------------------------------------------------------- algebra with real scalars


@given(quadruple, real)
def test_real_scalar_arithmetic(c, r):
    q = Quaternion(c)
    w, x, y, z = c
    expected = {
        "q + r": [w + r, x, y, z],
        "r + q": [r + w, x, y, z],
        "q - r": [w - r, x, y, z],
        "r - q": [r - w, -x, -y, -z],
        "q * r": [w * r, x * r, y * r, z * r],
        "r * q": [r * w, r * x, r * y, r * z],
    }
    results = {
        "q + r": q + r,
        "r + q": r + q,
        "q - r": q - r,
        "r - q": r - q,
        "q * r": q * r,
        "r * q": r * q,
    }
    for name, result in results.items():
        assert isinstance(result, Quaternion), name
        assert result.array.dtype == np.float64, name
        assert result.array.tolist() == expected[name], name


@given(quadruple, real.filter(lambda r: abs(r) >= 1e-3))
def test_division_by_a_real(c, r):
    result = Quaternion(c) / r
    assert result.array.tolist() == [v / r for v in c]


@given(invertible, real)
def test_real_divided_by_quaternion(c, r):
    q = Quaternion(c)
    result = r / q
    assert isinstance(result, Quaternion)
    assert_close(result.array, r * inverse(c), scale=abs(r) / norm(c) + 1e-300, rtol=1e-10)
    np.testing.assert_array_equal(result.array, qn.inv(q.array) * r)


@pytest.mark.parametrize(
    "scalar",
    [np.float64(2.5), np.float32(2.5), np.int64(3), np.int8(-2), np.uint16(4), 2, 2.5, True],
)
def test_numpy_and_python_scalars_on_either_side(scalar):
    q = Quaternion(1, 2, 3, 4)
    s = float(scalar)
    for result, expected in [
        (scalar * q, [s, 2 * s, 3 * s, 4 * s]),
        (q * scalar, [s, 2 * s, 3 * s, 4 * s]),
        (scalar + q, [1 + s, 2, 3, 4]),
        (q + scalar, [1 + s, 2, 3, 4]),
        (q / scalar, [1 / s, 2 / s, 3 / s, 4 / s]),
    ]:
        assert isinstance(result, Quaternion)
        assert result.array.tolist() == expected


@pytest.mark.parametrize("scalar", [np.float64(2.5), np.float32(2.5), np.int64(3), np.int8(-2)])
def test_numpy_scalars_subtracting(scalar):
    q = Quaternion(1, 2, 3, 4)
    s = float(scalar)
    assert (q - scalar).array.tolist() == [1 - s, 2, 3, 4]
    left = scalar - q
    assert isinstance(left, Quaternion)
    assert left.array.tolist() == [s - 1, -2, -3, -4]


@pytest.mark.parametrize("scalar", [np.uint8(3), np.uint64(3)])
def test_subtracting_an_unsigned_numpy_integer(scalar):
    q = Quaternion(1, 2, 3, 4)
    assert (q - scalar).array.tolist() == [-2.0, 2.0, 3.0, 4.0]


def test_unsigned_numpy_integer_on_the_left_of_minus():
    q = Quaternion(1, 2, 3, 4)
    assert (np.uint8(3) - q).array.tolist() == [2.0, -2.0, -3.0, -4.0]


@pytest.mark.parametrize(
    ("op", "expected"),
    [
        (lambda q, r: q + r, [1.5, 2, 3, 4]),
        (lambda q, r: r + q, [1.5, 2, 3, 4]),
        (lambda q, r: q - r, [0.5, 2, 3, 4]),
        (lambda q, r: r - q, [-0.5, -2, -3, -4]),
        (lambda q, r: q * r, [0.5, 1, 1.5, 2]),
        (lambda q, r: r * q, [0.5, 1, 1.5, 2]),
        (lambda q, r: q / r, [2, 4, 6, 8]),
    ],
)
def test_fraction_operand(op, expected):
    result = op(Quaternion(1, 2, 3, 4), Fraction(1, 2))
    assert result.array.dtype == np.float64
    assert result.array.tolist() == expected


def test_negation_and_plus():
    q = Quaternion(1, -2, 0, 4)
    negated = -q
    assert negated.array.tolist() == [-1.0, 2.0, -0.0, -4.0]
    assert np.signbit(negated.array[2])
    assert (-negated) == q
    assert (+q) == q
    assert isinstance(+q, Quaternion)


# ---------------------------------------------------------------- unsupported operands

BINARY = [operator.add, operator.sub, operator.mul, operator.truediv]
UNSUPPORTED = [
    1j,
    np.complex128(1 + 1j),
    "1",
    "1 + 2i",
    None,
    np.array([1.0, 2.0, 3.0, 4.0]),
    np.array(2.0),
    np.float64([2.0]),
    [1, 2, 3, 4],
    (1, 2, 3, 4),
    Decimal("1.5"),
    object(),
    np.timedelta64(1, "s"),
]


@pytest.mark.parametrize("op", BINARY, ids=lambda op: op.__name__)
@pytest.mark.parametrize("other", UNSUPPORTED, ids=repr)
def test_unsupported_operand_on_the_right(op, other):
    with pytest.raises(TypeError):
        op(Quaternion(1, 2, 3, 4), other)


@pytest.mark.parametrize("op", BINARY, ids=lambda op: op.__name__)
@pytest.mark.parametrize("other", UNSUPPORTED, ids=repr)
def test_unsupported_operand_on_the_left(op, other):
    with pytest.raises(TypeError):
        op(other, Quaternion(1, 2, 3, 4))


@pytest.mark.parametrize("other", UNSUPPORTED, ids=repr)
def test_unsupported_operand_with_a_batch(other):
    q = Quaternion(np.zeros((3, 4)))
    with pytest.raises(TypeError):
        q * other
    with pytest.raises(TypeError):
        other + q


# ---------------------------------------------------------------- abs and norm


@given(quadruple)
def test_abs_is_the_norm(c):
    q = Quaternion(c)
    n = abs(q)
    assert type(n) is float
    assert n == pytest.approx(math.hypot(*c), rel=1e-14, abs=0)
    assert q.norm() == n
    assert n == float(qn.norm(q.array))


def test_norm_examples():
    assert abs(Quaternion(1, 2, 2, 4)) == 5.0
    assert Quaternion(0, 3, 0, 4).norm() == 5.0
    assert abs(Quaternion(0, 0, 0, 0)) == 0.0
    # the length, not its square
    assert abs(Quaternion(2, 0, 0, 0)) == 2.0


def test_norm_of_a_batch():
    data = np.array([[1.0, 2.0, 2.0, 4.0], [0.0, 3.0, 0.0, 4.0], [0.0, 0.0, 0.0, 0.0]])
    q = Quaternion(data)
    n = abs(q)
    assert isinstance(n, np.ndarray)
    assert n.tolist() == [5.0, 5.0, 0.0]
    np.testing.assert_array_equal(q.norm(), qn.norm(data))


# ---------------------------------------------------------------- equality


def test_equality_is_exact():
    q = Quaternion(1, 2, 3, 4)
    assert q == Quaternion(1.0, 2.0, 3.0, 4.0)
    assert type(q == q) is bool
    assert type(q != q) is bool
    assert (q != Quaternion(1, 2, 3, 4)) is False
    for index in range(4):
        changed = [1.0, 2.0, 3.0, 4.0]
        changed[index] = np.nextafter(changed[index], np.inf)
        assert (q == Quaternion(changed)) is False
        assert q != Quaternion(changed)


def test_equality_ieee_rules():
    assert Quaternion(0.0, 0.0, 0.0, 0.0) == Quaternion(-0.0, -0.0, -0.0, -0.0)
    nan = Quaternion(np.nan, 0, 0, 0)
    assert (nan == nan) is False
    assert nan != nan
    assert Quaternion(np.inf, 0, 0, 0) == Quaternion(np.inf, 0, 0, 0)


def test_equality_between_dtypes():
    assert Quaternion(1, 2, 3, 4, dtype=np.float32) == Quaternion(1, 2, 3, 4)
    # 0.1 in float32 is not 0.1 in float64
    assert Quaternion(0.1, 0, 0, 0, dtype=np.float32) != Quaternion(0.1, 0, 0, 0)


def test_equality_with_reals():
    assert Quaternion(3, 0, 0, 0) == 3
    assert Quaternion(3, 0, 0, 0) == 3.0
    assert Quaternion(3, 0, 0, 0) == np.float64(3)
    assert operator.eq(3, Quaternion(3, 0, 0, 0)) is True  # reflected
    assert Quaternion(3, 1, 0, 0) != 3
    assert Quaternion(3, 0, 0, 1e-300) != 3
    assert Quaternion(2.5, 0, 0, 0) != 3
    assert type(Quaternion(3) == 3) is bool


def test_equality_with_float64_scalar_is_exact():
    q = Quaternion(np.float32(0.1))
    assert q != Quaternion(np.float64(0.1))  # holds
    assert q != np.float64(0.1)


def test_equality_of_batches():
    p = Quaternion([[1.0, 2.0, 3.0, 4.0], [5.0, 6.0, 7.0, 8.0], [0.0, 0.0, 0.0, 1.0]])
    q = Quaternion([[1.0, 2.0, 3.0, 4.0], [5.0, 6.0, 7.0, 9.0], [0.0, 0.0, 0.0, 1.0]])
    eq = p == q
    assert isinstance(eq, np.ndarray)
    assert eq.dtype == np.bool_
    assert eq.tolist() == [True, False, True]
    assert (p != q).tolist() == [False, True, False]
    # broadcasting a single quaternion
    assert (p == Quaternion(5, 6, 7, 8)).tolist() == [False, True, False]
    assert (Quaternion(np.zeros((2, 3, 4))) == 0).shape == (2, 3)
    assert (Quaternion(np.zeros((2, 3, 4))) == 0).all()


@pytest.mark.parametrize("other", ["1", None, 1j, np.array([1.0, 2.0, 3.0, 4.0]), [1, 2, 3, 4]])
def test_equality_with_unsupported(other):
    q = Quaternion(1, 2, 3, 4)
    assert (q == other) is False
    assert (q != other) is True


# ---------------------------------------------------------------- methods


@given(quadruple)
def test_conj(c):
    q = Quaternion(c)
    w, x, y, z = c
    assert q.conj().array.tolist() == [w, -x, -y, -z]
    np.testing.assert_array_equal(q.conj().array, qn.conj(q.array))


@given(invertible)
def test_inverse(c):
    q = Quaternion(c)
    result = q.inverse()
    assert_close(result.array, inverse(c), scale=1 / norm(c), rtol=1e-12)
    np.testing.assert_array_equal(result.array, qn.inv(q.array))
    assert (q * result).isclose(1, rtol=0, atol=1e-12)
    assert (result * q).isclose(1, rtol=0, atol=1e-12)


def test_inverse_example():
    assert Quaternion(0, 2, 0, 0).inverse() == Quaternion(0, -0.5, 0, 0)
    assert Quaternion(1, 1, 1, 1).inverse() == Quaternion(0.25, -0.25, -0.25, -0.25)


def test_inverse_of_zero_warns():
    with pytest.warns(RuntimeWarning):
        result = Quaternion(0, 0, 0, 0).inverse()
    assert np.isnan(result.array).all()


@given(invertible)
def test_normalized(c):
    q = Quaternion(c)
    unit = q.normalized()
    assert_close(unit.array, np.asarray(c) / norm(c))
    assert abs(unit) == pytest.approx(1.0, abs=1e-15)
    np.testing.assert_array_equal(unit.array, qn.normalize(q.array))


def test_normalized_of_zero_warns():
    with pytest.warns(RuntimeWarning):
        unit = Quaternion(0, 0, 0, 0).normalized()
    assert np.isnan(unit.array).all()


@given(invertible, st.tuples(component, component, component))
def test_rotate(c, v):
    q = Quaternion(c)
    rotated = q.rotate(v)
    assert isinstance(rotated, np.ndarray)
    assert rotated.shape == (3,)
    assert_close(rotated, sandwich(c, v), scale=np.linalg.norm(v) + 1, rtol=1e-10)
    np.testing.assert_array_equal(rotated, qn.rotate(q.array, v))


def test_rotate_quarter_turn_about_z():
    q = Quaternion.from_axis_angle([0, 0, 1], math.pi / 2)
    assert_close(q.rotate([1, 0, 0]), [0, 1, 0])
    assert_close(q.rotate([0, 1, 0]), [-1, 0, 0])
    assert_close(q.rotate([0, 0, 1]), [0, 0, 1])
    # a non-unit quaternion rotates by its direction
    assert_close((3 * q).rotate([1, 0, 0]), [0, 1, 0])


def test_rotate_batches():
    q = Quaternion.from_axis_angle([0, 0, 1], np.array([0.0, math.pi / 2, math.pi]))
    v = np.array([1.0, 0.0, 0.0])
    assert_close(q.rotate(v), [[1, 0, 0], [0, 1, 0], [-1, 0, 0]])
    many = np.arange(15.0).reshape(5, 3)
    single = Quaternion(1, 2, 3, 4)
    assert single.rotate(many).shape == (5, 3)
    assert_close(single.rotate(many), sandwich([1, 2, 3, 4], many), scale=30)


@given(invertible)
def test_to_matrix(c):
    q = Quaternion(c)
    m = q.to_matrix()
    assert m.shape == (3, 3)
    assert_close(m, matrix_ref(c), rtol=1e-12)
    np.testing.assert_array_equal(m, qn.to_matrix(q.array))
    v = np.array([0.3, -1.2, 2.0])
    assert_close(m @ v, q.rotate(v), scale=3)


@given(invertible, st.tuples(component, component, component))
def test_to_homogeneous(c, t):
    q = Quaternion(c)
    h = q.to_homogeneous(t)
    assert h.shape == (4, 4)
    assert_close(h[:3, :3], matrix_ref(c))
    assert h[:3, 3].tolist() == list(t)
    assert h[3].tolist() == [0.0, 0.0, 0.0, 1.0]
    np.testing.assert_array_equal(h, qn.to_homogeneous(q.array, t))


def test_to_homogeneous_without_translation():
    q = Quaternion(1, 2, 3, 4)
    h = q.to_homogeneous()
    assert h[:3, 3].tolist() == [0.0, 0.0, 0.0]
    assert h[3].tolist() == [0.0, 0.0, 0.0, 1.0]
    np.testing.assert_array_equal(h, q.to_homogeneous(None))
    np.testing.assert_array_equal(h[:3, :3], q.to_matrix())
    batch = Quaternion(np.ones((2, 4))).to_homogeneous([[1, 2, 3], [4, 5, 6]])
    assert batch.shape == (2, 4, 4)
    assert batch[:, :3, 3].tolist() == [[1, 2, 3], [4, 5, 6]]


def test_to_axis_angle_known():
    axis, angle = Quaternion(0, 0, 0, 1).to_axis_angle()
    assert_close(axis, [0, 0, 1])
    assert float(angle) == pytest.approx(math.pi)
    axis, angle = Quaternion(0, 0, 0, -1).to_axis_angle(degrees=True)
    assert_close(np.abs(axis), [0, 0, 1])  # 180 degrees about -z is 180 degrees about z
    assert float(angle) == pytest.approx(180.0)
    s = math.sqrt(0.5)
    axis, angle = Quaternion(s, s, 0, 0).to_axis_angle(True)
    assert_close(axis, [1, 0, 0])
    assert float(angle) == pytest.approx(90.0)


@given(
    st.tuples(component, component, component).filter(lambda a: math.hypot(*a) > 1e-3),
    st.floats(1e-3, math.pi - 1e-3),
)
def test_to_axis_angle_round_trip(axis, angle):
    q = Quaternion(axis_angle_ref(axis, angle))
    got_axis, got_angle = q.to_axis_angle()
    assert float(got_angle) == pytest.approx(angle, abs=1e-9)
    assert_close(got_axis, np.asarray(axis) / np.linalg.norm(axis), rtol=1e-8)
    for mine, theirs in zip(q.to_axis_angle(), qn.to_axis_angle(q.array), strict=True):
        np.testing.assert_array_equal(mine, theirs)
    _, degrees = q.to_axis_angle(degrees=True)
    assert float(degrees) == pytest.approx(math.degrees(angle), abs=1e-7)


def test_method_results_on_float32():
    q = Quaternion(1, 2, 3, 4, dtype=np.float32)
    for result in (q.conj(), q.inverse(), q.normalized()):
        assert result.array.dtype == np.float32
    assert q.rotate(np.array([1.0, 0.0, 0.0], dtype=np.float32)).dtype == np.float32
    assert q.to_matrix().dtype == np.float32
    assert q.to_homogeneous().dtype == np.float32
    assert type(q.norm()) is float


# ---------------------------------------------------------------- isclose


def test_isclose_tolerances():
    q = Quaternion(1, 2, 3, 4)
    nudged = Quaternion(1 + 1e-9, 2, 3, 4)
    assert q.isclose(nudged)
    assert not q.isclose(nudged, rtol=0, atol=1e-12)
    assert q.isclose(Quaternion(1.05, 2, 3, 4), rtol=0.1, atol=0)
    assert not q.isclose(Quaternion(1.05, 2, 3, 4), rtol=0.01, atol=0)
    assert q.isclose(Quaternion(1.05, 2, 3, 4), 0.0, 0.06)  # positional rtol, atol
    assert type(q.isclose(q)) is bool


def test_isclose_with_array_like_and_text():
    q = Quaternion(1, 2, 3, 4)
    assert q.isclose([1, 2, 3, 4])
    assert q.isclose(np.array([1.0, 2.0, 3.0, 4.0 + 1e-12]))
    assert q.isclose("1 + 2i + 3j + 4k")
    assert Quaternion(2).isclose(2)
    assert not q.isclose([1, 2, 3, 5])


def test_isclose_rotation():
    q = Quaternion.from_axis_angle([1, 0, 0], 0.5)
    assert not q.isclose(-q)
    assert q.isclose(-q, rotation=True)
    assert q.isclose(q, rotation=True)
    assert not q.isclose(q.conj(), rotation=True)
    # mixed signs across components are not a sign flip of the whole quaternion
    assert not Quaternion(1, 2, 3, 4).isclose(Quaternion(-1, 2, 3, 4), rotation=True)


def test_isclose_batch():
    p = Quaternion([[1.0, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]])
    q = Quaternion([[1.0, 0, 0, 0], [0, -1, 0, 0], [0, 0, 0, 1]])
    close = p.isclose(q)
    assert isinstance(close, np.ndarray)
    assert close.tolist() == [True, False, False]
    assert p.isclose(q, rotation=True).tolist() == [True, True, False]
    assert p.isclose(Quaternion(1, 0, 0, 0)).tolist() == [True, False, False]


def test_isclose_nan_is_never_close():
    nan = Quaternion(np.nan, 0, 0, 0)
    assert not nan.isclose(nan)
    assert not nan.isclose(nan, rotation=True)


# ---------------------------------------------------------------- exp, log, power; MRPs


@given(quadruple)
def test_exp_log_and_power_are_the_module_functions(c):
    q = Quaternion(c)
    with np.errstate(all="ignore"):  # the zero quaternion's log is −inf, as it should be
        np.testing.assert_array_equal(q.exp().array, qn.exp(q.array))
        np.testing.assert_array_equal(q.log().array, qn.log(q.array))
        np.testing.assert_array_equal(q.power(0.3).array, qn.power(q.array, 0.3))
        np.testing.assert_array_equal((q**0.3).array, qn.power(q.array, 0.3))
        # An integer power is the product of its factors (then the inverse).
        np.testing.assert_array_equal((q**3).array, qn.mul(q.array, qn.mul(q.array, q.array)))
        np.testing.assert_array_equal((q**-2).array, qn.inv(qn.mul(q.array, q.array)))


def test_exp_and_log_closed_forms():
    # exp(kπ/2) = k; log of the unit quaternion (cos θ, sin θ n) is (0, θ n); exp of a
    # real is the real exponential, the complex plane's (w + xi) is NumPy's.
    assert Quaternion(0, 0, 0, math.pi / 2).exp().isclose(Quaternion(0, 0, 0, 1), atol=1e-15)
    theta = 0.7
    unit = Quaternion(math.cos(theta), 0, math.sin(theta), 0)
    assert unit.log().isclose(Quaternion(0, 0, theta, 0), rtol=0, atol=1e-15)
    assert Quaternion(2.0).exp() == Quaternion(math.exp(2.0))
    z = complex(-1.5, 0.25)
    expected = np.log(z)
    assert (
        Quaternion(z.real, z.imag, 0, 0)
        .log()
        .isclose(Quaternion(expected.real, expected.imag, 0, 0), rtol=1e-15)
    )


@given(quadruple)
def test_integer_power_two_is_the_product(c):
    q = Quaternion(c)
    assert q**2 == q * q  # exactly, as pow(x, 2) = x x


def test_power_operator():
    assert qn.i**2 == -1
    assert qn.j**2 == qn.k**2 == Quaternion(-1.0)
    q = Quaternion(1, 2, 3, 4)
    assert q**1 == q
    assert q**0 == 1
    assert (q**0.5 * q**0.5).isclose(q, rtol=1e-14)
    assert (q**-1).isclose(q.inverse(), rtol=1e-14)
    assert (q ** Fraction(1, 2)) == q**0.5
    assert (q ** np.float32(0.5)).array.dtype == np.float64  # NumPy's promotion, as `*`
    small = Quaternion(1, 2, 3, 4, dtype=np.float32)
    assert (small**0.5).array.dtype == np.float32
    assert (small**2).array.dtype == np.float32


def test_power_of_a_batch_takes_an_array_of_exponents():
    q = Quaternion(np.tile([0.0, 0, 0, 1], (3, 1)))  # k: kᵗ = (cos tπ/2, 0, 0, sin tπ/2)
    t = np.array([0.0, 1.0, 0.5])
    expected = np.stack([np.cos(t * np.pi / 2), 0 * t, 0 * t, np.sin(t * np.pi / 2)], axis=-1)
    result = q.power(t)
    assert result.shape == (3,)
    np.testing.assert_allclose(result.array, expected, rtol=0, atol=1e-15)
    assert (q**0.5).shape == (3,)


@pytest.mark.parametrize("other", [*UNSUPPORTED, 1j, np.array([2.0, 3.0])], ids=repr)
def test_power_operator_refuses_what_is_not_a_real_scalar(other):
    with pytest.raises(TypeError):
        Quaternion(1, 2, 3, 4) ** other
    with pytest.raises(TypeError):
        other ** Quaternion(1, 2, 3, 4)


def test_from_mrp_and_to_mrp():
    # p = n̂ tan(θ/4): a quarter turn about x has p = (tan π/8, 0, 0).
    p = [math.tan(math.pi / 8), 0, 0]
    q = Quaternion.from_mrp(p)
    assert q.isclose(Quaternion(math.cos(math.pi / 4), math.sin(math.pi / 4), 0, 0), atol=1e-15)
    np.testing.assert_array_equal(q.array, qn.from_mrp(p))
    np.testing.assert_array_equal(q.to_mrp(), qn.to_mrp(q.array))
    np.testing.assert_allclose(q.to_mrp(), p, rtol=0, atol=1e-16)
    np.testing.assert_array_equal((-q).to_mrp(), q.to_mrp())
    batch = Quaternion.from_mrp(np.zeros((2, 3)))
    assert batch.shape == (2,)
    assert (batch == Quaternion.identity(2)).all()
    assert batch.to_mrp().shape == (2, 3)
    assert isinstance(Quaternion.from_mrp(p), Quaternion)


def test_exp_log_power_mrp_on_float32():
    q = Quaternion(0.5, 1, -2, 0.25, dtype=np.float32)
    for result in (q.exp(), q.log(), q.power(0.5), Quaternion.from_mrp(q.array[1:])):
        assert result.array.dtype == np.float32
    assert q.to_mrp().dtype == np.float32


# ---------------------------------------------------------------- rotations from vectors, angles
# Each method returns what its module function returns (their mathematics is
# tested in test_rotation.py); here: the wrapping, single items and batches.


def test_from_two_vectors_and_look_at_are_the_module_functions(rng):
    a, b = rng.normal(size=(2, 5, 3))
    q = Quaternion.from_two_vectors(a, b)
    assert isinstance(q, Quaternion)
    assert q.shape == (5,)
    np.testing.assert_array_equal(q.array, qn.from_two_vectors(a, b))
    single = Quaternion.from_two_vectors(a[0], b[0])
    assert single.shape == ()
    np.testing.assert_array_equal(single.array, qn.from_two_vectors(a[0], b[0]))
    np.testing.assert_array_equal(Quaternion.look_at(a, b).array, qn.look_at(a, b))
    z_forward = Quaternion.look_at(a, b, [0, 0, 1], up_axis=[0, -1, 0])
    np.testing.assert_array_equal(z_forward.array, qn.look_at(a, b, [0, 0, 1], [0, -1, 0]))
    assert not z_forward.array.flags.writeable


def test_random_and_identity_constructors():
    q = Quaternion.random((2, 3), rng=5, dtype=np.float32)
    assert q.shape == (2, 3)
    assert q.array.dtype == np.float32
    np.testing.assert_array_equal(q.array, qn.random((2, 3), rng=5, dtype=np.float32))
    assert Quaternion.random(rng=5).shape == ()
    assert not q.array.flags.writeable
    assert Quaternion.identity(2, dtype=np.float32).array.dtype == np.float32
    with pytest.raises(ValueError, match=r"^dtype must be float32 or float64"):
        Quaternion.identity(dtype=np.int32)
    with pytest.raises(TypeError, match=r"^rng must be"):
        Quaternion.random(rng="seed")


def test_angle_and_angle_between(rng):
    p = Quaternion(rng.normal(size=(4, 4)))
    q = Quaternion(rng.normal(size=(4, 4)))
    np.testing.assert_array_equal(p.angle(), qn.angle(p.array))
    np.testing.assert_array_equal(p.angle(degrees=True), qn.angle(p.array, degrees=True))
    np.testing.assert_array_equal(p.angle_between(q), qn.angle_between(p.array, q.array))
    np.testing.assert_array_equal(p.angle_between(q.array), qn.angle_between(p.array, q.array))
    np.testing.assert_array_equal(
        p.angle_between(q, degrees=True), qn.angle_between(p.array, q.array, degrees=True)
    )
    single = Quaternion.from_axis_angle([0, 0, 1], 0.5)
    assert type(single.angle()) is float
    assert single.angle() == float(qn.angle(single.array))
    assert type(single.angle_between(Quaternion.identity())) is float
    assert p[0].angle_between([1, 0, 0, 0]) == p[0].angle()


def test_approx_equal(rng):
    p = Quaternion(rng.normal(size=(3, 4)))
    q = Quaternion(-2 * p.array)
    np.testing.assert_array_equal(p.approx_equal(q), [True, True, True])
    for atol, degrees in [(None, False), (0.1, False), (30.0, True)]:
        other = Quaternion(rng.normal(size=(3, 4)))
        np.testing.assert_array_equal(
            p.approx_equal(other, atol, degrees=degrees),
            qn.approx_equal(p.array, other.array, atol, degrees=degrees),
        )
    single = Quaternion.from_axis_angle([1, 0, 0], 1e-9)
    assert single.approx_equal(Quaternion.identity()) is True
    assert single.approx_equal([1, 0, 0, 0], 1e-10) is False


# ---------------------------------------------------------------- canonical and rotation vectors


def test_canonical_rotvec_methods_call_the_module_functions(rng):
    q = rng.normal(size=(5, 4))
    q[0, 0] = 0.0  # a half-turn: SciPy's tie-break on x
    assert_array_equal(Quaternion(q).canonical().array, qn.canonical(q))
    assert (Quaternion(q).canonical().array[:, 0] >= 0).all()
    r = rng.normal(size=(5, 3))
    assert_array_equal(Quaternion.from_rotvec(r).array, qn.from_rotvec(r))
    assert_array_equal(
        Quaternion.from_rotvec(r, degrees=True).array, qn.from_rotvec(r, degrees=True)
    )
    assert_array_equal(Quaternion(q).to_rotvec(), qn.to_rotvec(q))
    assert_array_equal(Quaternion(q).to_rotvec(degrees=True), qn.to_rotvec(q, degrees=True))
    # The rotation vector of a quarter turn about z, both ways.
    quarter = Quaternion.from_rotvec([0, 0, 90], degrees=True)
    assert_allclose(quarter.rotate([1, 0, 0]), [0, 1, 0], atol=1e-15)
    assert_allclose(quarter.to_rotvec(), [0, 0, np.pi / 2], rtol=1e-15)


# ---------------------------------------------------------------- integer and real powers

BASIS = {0: (1, 0, 0, 0), 1: (0, 1, 0, 0), 2: (0, 0, 1, 0), 3: (0, 0, 0, 1)}


def exact_product(p, q):
    """The Hamilton product in Python integers, from the lecture's basis table."""
    r = [0, 0, 0, 0]
    for (m, n), (sign, index) in BASIS_TABLE.items():
        r[index] += sign * p[m] * q[n]
    return tuple(r)


def exact_power(q, n):
    """q ** n (n >= 0) in Python integers or Fractions: n factors q."""
    r = (1, 0, 0, 0)
    for _ in range(n):
        r = exact_product(r, q)
    return r


def test_squares_of_the_units_are_minus_one():
    # The lecture: i² = j² = k² = −1, and i³ = −i, i⁴ = 1, i⁻¹ = −i.
    for unit in (qn.i, qn.j, qn.k):
        assert (unit**2).array.tolist() == [-1.0, 0.0, 0.0, 0.0]
        assert unit**2 == -1
        assert unit**3 == -unit
        assert unit**4 == 1
        assert unit**-1 == -unit
        assert unit**-2 == -1
        assert unit**0 == 1


@pytest.mark.parametrize(("m", "n"), list(BASIS_TABLE))
def test_powers_follow_the_basis_table(m, n):
    # (e_m e_n)^k for the sixteen products of the table: ±e_index to the k.
    sign, index = BASIS_TABLE[(m, n)]
    product = Quaternion(*BASIS[m]) * Quaternion(*BASIS[n])
    expected = Quaternion(*(sign * c for c in BASIS[index]))
    for k in range(-3, 6):
        expected_power = Quaternion(*(float(c) for c in exact_power(expected.array.astype(int), k)))
        if k < 0:  # a unit's inverse is its conjugate: exact
            expected_power = Quaternion(
                *(float(c) for c in exact_power((expected.conj().array).astype(int), -k))
            )
        assert (product**k).array.tolist() == expected_power.array.tolist(), (m, n, k)


@pytest.mark.parametrize("seed", range(5))
def test_integer_powers_of_integer_quaternions_are_exact(seed):
    rng = np.random.default_rng(seed)
    for _ in range(40):
        c = tuple(int(v) for v in rng.integers(-9, 10, size=4))
        q = Quaternion(*c)
        for n in range(13):  # |q|^12 <= 18^12 < 2^53: every product is exact
            expected = exact_power(c, n)
            assert (q**n).array.tolist() == [float(v) for v in expected], (c, n)
            assert (q ** float(n)) == q**n  # an integral float is the same power
            assert (q ** np.int64(n)) == q**n


@pytest.mark.parametrize("seed", range(3))
def test_negative_integer_powers_are_the_inverse_of_the_product(seed):
    rng = np.random.default_rng(seed)
    for _ in range(40):
        c = tuple(int(v) for v in rng.integers(-9, 10, size=4))
        if c == (0, 0, 0, 0):
            continue
        for n in range(1, 8):
            power = exact_power(c, n)
            norm2 = sum(v * v for v in power)
            expected = [
                float(Fraction(v * s, norm2)) for v, s in zip(power, (1, -1, -1, -1), strict=True)
            ]
            np.testing.assert_allclose((Quaternion(*c) ** -n).array, expected, rtol=4e-16, atol=0)


def test_integer_power_of_a_batch_and_of_float32():
    c = np.array([[1, 2, 3, 4], [0, 0, 0, 1], [-2, 1, 0, 5]], dtype=np.float32)
    q = Quaternion(c)
    cubed = q**3
    assert cubed.shape == (3,)
    assert cubed.array.dtype == np.float32
    expected = [exact_power(tuple(int(v) for v in row), 3) for row in c]
    assert cubed.array.tolist() == [[float(v) for v in row] for row in expected]
    assert (q**0).array.tolist() == [[1, 0, 0, 0]] * 3


def test_real_powers_are_the_power_function():
    q = Quaternion.from_axis_angle([0, 0, 1], 1.0)
    np.testing.assert_array_equal((q**0.5).array, qn.power(q.array, 0.5))
    np.testing.assert_array_equal((q**-0.25).array, qn.power(q.array, -0.25))
    assert (q**0.5).isclose(Quaternion.from_axis_angle([0, 0, 1], 0.5), rtol=0, atol=1e-15)


def test_a_real_base_to_a_quaternion():
    # b ** q = exp(q ln b) = b^w (cos(|u| ln b) + sin(|u| ln b) u/|u|), ln b real.
    q = Quaternion(0.5, 1.0, -2.0, 0.25)
    u = np.array([1.0, -2.0, 0.25])
    theta = np.linalg.norm(u) * math.log(2)
    expected = 2**0.5 * np.concatenate([[math.cos(theta)], math.sin(theta) * u / np.linalg.norm(u)])
    np.testing.assert_allclose((2**q).array, expected, rtol=1e-14)
    assert (2 ** Quaternion(3.0)).isclose(Quaternion(8.0), rtol=1e-15)
    assert (1**q) == 1
    assert (2 ** Quaternion(3, 0, 0, 0, dtype=np.float32)).array.dtype == np.float32


@pytest.mark.parametrize("base", [0, -2, -0.5, 0.0, float("nan")])
def test_a_base_that_is_not_positive_is_refused(base):
    with pytest.raises(ValueError, match=r"b \*\* q takes a real base b > 0"):
        base ** Quaternion(1, 2, 3, 4)


@pytest.mark.parametrize(
    ("exponent", "hint"),
    [
        (Quaternion(1, 2, 3, 4), r"\(p\.log\(\) \* q\)\.exp\(\)"),
        (np.array([1.0, 2.0]), r"q\.power\(t\)"),
        (1j, r"Quaternion\(a, b, 0, 0\)"),
        ("2", r"Quaternion\(text\)"),
    ],
    ids=repr,
)
def test_power_refusals_say_what_to_write(exponent, hint):
    with pytest.raises(TypeError, match=r"q \*\* t takes a real exponent t.*" + hint):
        Quaternion(1, 2, 3, 4) ** exponent


# ---------------------------------------------------------------- operands refused, and what to write

QUATERNION = Quaternion(1, 2, 3, 4)
REFUSED = [
    # (operand, a pattern of what the message must say besides what is supported)
    (np.ones(4), r"make it a Quaternion \(.*Quaternion\(arr\).*\) or call the module functions"),
    (np.ones((3, 4)), r"for an array of quaternions, shape \(\.\.\., 4\)"),
    (np.float64([2.0]), r"call the module functions on arrays"),
    (np.array(2.0), r"a 0-d array .*float\(x\)"),
    ([1, 2, 3, 4], r"Quaternion\(values\)"),
    ((1, 2, 3, 4), r"Quaternion\(values\)"),
    ("1 + 2i", r"the constructor reads text: .*Quaternion\(text\)"),
    (1j, r"the complex number a \+ bi is the quaternion Quaternion\(a, b, 0, 0\)"),
    (np.complex128(1 + 1j), r"Quaternion\(a, b, 0, 0\)"),
    (Decimal("1.5"), r"float\(value\)"),
    (np.timedelta64(1, "s"), r"float\(value\)"),
    (None, r"\(int, float, a NumPy integer or float scalar\)$"),
    (object(), r"\(int, float, a NumPy integer or float scalar\)$"),
]
SYMBOLS = {operator.add: "+", operator.sub: "-", operator.mul: "*", operator.truediv: "/"}
IN_PLACE = {operator.add: operator.iadd, operator.sub: operator.isub,
            operator.mul: operator.imul, operator.truediv: operator.itruediv}  # fmt: skip


def refusal(symbol, left, right):
    return (
        rf"^unsupported operand types for {re.escape(symbol)}: '{left}' and '{right}'\. "
        rf"Quaternion's {re.escape(symbol)} takes another Quaternion or a real scalar"
    )


@pytest.mark.parametrize("op", BINARY, ids=lambda op: op.__name__)
@pytest.mark.parametrize(("other", "hint"), REFUSED, ids=lambda v: repr(v)[:20])
@pytest.mark.parametrize("q", [QUATERNION, Quaternion(np.ones((2, 4)))], ids=["single", "batch"])
def test_refusals_say_what_is_supported_and_what_to_write(op, other, hint, q):
    symbol, name = SYMBOLS[op], type(other).__name__
    with pytest.raises(TypeError, match=refusal(symbol, "Quaternion", name) + ".*" + hint):
        op(q, other)
    with pytest.raises(TypeError, match=refusal(symbol, name, "Quaternion") + ".*" + hint):
        op(other, q)
    before = q
    with pytest.raises(TypeError, match=refusal(symbol, "Quaternion", name) + ".*" + hint):
        IN_PLACE[op](before, other)
    assert before is q


def test_refused_arrays_name_the_module_function_in_order():
    arr = np.ones(4)
    with pytest.raises(
        TypeError, match=r"\(q \* Quaternion\(arr\)\).*\(qn\.mul\(q\.array, arr\)\)"
    ):
        QUATERNION * arr
    with pytest.raises(
        TypeError, match=r"\(Quaternion\(arr\) \* q\).*\(qn\.mul\(arr, q\.array\)\)"
    ):
        arr * QUATERNION
    with pytest.raises(TypeError, match=r"qn\.mul\(arr, qn\.inv\(q\.array\)\)"):
        arr / QUATERNION
    with pytest.raises(TypeError, match=r"\(q\.array - arr\)"):
        QUATERNION - arr
    with pytest.raises(TypeError, match=r"Quaternion\(q\.array \* r\[\.\.\., None\]\)"):
        QUATERNION * np.ones(3)


@pytest.mark.parametrize("op", BINARY, ids=lambda op: op.__name__)
def test_an_array_cannot_hold_quaternions_in_place(op):
    arr = np.ones((2, 4))
    symbol = SYMBOLS[op]
    with pytest.raises(
        TypeError,
        match=rf"^a NumPy ndarray cannot hold Quaternion results in place \({re.escape(symbol)}= "
        rf"or out=\); for an array arr of quaternions.*Quaternion\(arr\) {re.escape(symbol)} q",
    ):
        IN_PLACE[op](arr, QUATERNION)
    assert arr.tolist() == [[1.0] * 4] * 2
    with pytest.raises(TypeError, match="cannot hold Quaternion results in place"):
        np.multiply(arr, QUATERNION, out=arr)


def test_ufuncs_on_a_quaternion_say_what_to_use():
    with pytest.raises(
        TypeError, match=r"NumPy's ufunc 'sqrt' .*does not apply to a Quaternion.*q\.array"
    ):
        np.sqrt(QUATERNION)
    with pytest.raises(TypeError, match="does not apply to a Quaternion"):
        np.add.reduce(Quaternion(np.ones((3, 4))))


def test_numpy_ufuncs_with_the_quaternion_on_both_sides_are_its_operators():
    # np.add(q, q) reaches __array_ufunc__ with the same object on both sides: it is
    # q + q (by the lecture, componentwise), not a refusal.
    q = Quaternion(1, 2, 3, 4)
    assert np.add(q, q) == Quaternion(2, 4, 6, 8)
    assert np.subtract(q, q) == Quaternion(0, 0, 0, 0)
    # q q: w = 1 - 4 - 9 - 16, u = 2 w u (u × u = 0).
    assert np.multiply(q, q) == Quaternion(-28, 4, 6, 8)
    assert np.equal(q, q) is True


def test_numpy_out_and_keywords_are_refused_by_what_they_name():
    q = Quaternion(1, 2, 3, 4)
    with pytest.raises(TypeError, match=r"^a NumPy ndarray cannot hold Quaternion results"):
        np.multiply(q, 2.0, out=np.empty(4))
    with pytest.raises(TypeError, match=r"keyword arguments \(dtype\) do not apply"):
        np.multiply(np.float64(2), q, dtype=np.float64)
    # out=None is no in-place write: the operator answers.
    assert np.multiply(np.float64(2), q, out=None) == Quaternion(2, 4, 6, 8)


def test_dask_operands_of_the_operators_point_to_the_module_functions():
    da = pytest.importorskip("dask.array")
    q = Quaternion(1, 2, 3, 4)
    x = da.ones((6, 4), chunks=(3, 4))
    for apply, fix in (
        (lambda: q * x, r"qn\.mul\(q\.array, x\)"),
        (lambda: x * q, r"qn\.mul\(x, q\.array\)"),
        (lambda: q / x, r"qn\.mul\(q\.array, qn\.inv\(x\)\)"),
        (lambda: x + q, r"x \+ q\.array"),
    ):
        with pytest.raises(TypeError, match=r"holds its numbers in memory.*stay lazy \(" + fix):
            apply()


def test_numpy_scalars_and_comparisons_still_work_from_the_left():
    q = Quaternion(1, 2, 3, 4)
    assert np.float64(2) * q == Quaternion(2, 4, 6, 8)
    assert np.int64(1) + q == Quaternion(2, 2, 3, 4)
    assert np.float64(1) - q == Quaternion(0, -2, -3, -4)
    assert (np.float32(2) * Quaternion(q, dtype=np.float32)).array.dtype == np.float32
    assert (np.ones(4) == q) is False
    assert (np.ones(4) != q) is True


def test_a_rotation_and_a_motion_are_refused_with_the_way_to_combine_them():
    dq = qn.DualQuaternion.identity()
    hint = r"DualQuaternion\.from_rotation_translation\(q, \[0, 0, 0\]\)"
    for op in BINARY:
        with pytest.raises(
            TypeError, match=refusal(SYMBOLS[op], "Quaternion", "DualQuaternion") + ".*" + hint
        ):
            op(QUATERNION, dq)
    for op in (operator.add, operator.sub, operator.truediv):  # dq has none of these
        with pytest.raises(
            TypeError, match=refusal(SYMBOLS[op], "DualQuaternion", "Quaternion") + ".*" + hint
        ):
            op(dq, QUATERNION)
    with pytest.raises(TypeError, match=r"DualQuaternion's \* composes two rigid motions.*" + hint):
        dq * QUATERNION


def test_a_type_of_its_own_still_gets_its_reflected_operator():
    class Scale:
        def __rmul__(self, other):
            return "Scale.__rmul__"

        def __radd__(self, other):
            return "Scale.__radd__"

    assert QUATERNION * Scale() == "Scale.__rmul__"
    assert QUATERNION + Scale() == "Scale.__radd__"
    with pytest.raises(
        TypeError,
        match=refusal("/", "Quaternion", "Scale")
        + r" \(int, float, a NumPy integer or float scalar\)$",
    ):
        QUATERNION / Scale()


# ---------------------------------------------------------------- the units keep float32

UNITS = [qn.i, qn.j, qn.k]


@pytest.mark.parametrize("op", BINARY, ids=lambda op: op.__name__)
@pytest.mark.parametrize("unit", UNITS, ids=["i", "j", "k"])
@pytest.mark.parametrize("shape", [(), (3,)])
def test_units_keep_float32(op, unit, shape):
    c = np.broadcast_to(np.array([1.5, -2.25, 3.0, 0.5]), (*shape, 4))
    q32 = Quaternion(c, dtype=np.float32)
    unit_ref = unit.array.astype(int)
    for result, left, right in ((op(q32, unit), c, unit_ref), (op(unit, q32), unit_ref, c)):
        assert result.array.dtype == np.float32
        # The same numbers as in float64 (exact in float32 here, but for 1/q).
        if op is operator.mul:
            expected = hamilton(left, right)
        elif op is operator.truediv:
            expected = hamilton(left, inverse(right))
        else:
            expected = op(np.asarray(left, dtype=float), np.asarray(right, dtype=float))
        expected = np.broadcast_to(expected, (*shape, 4))
        if op is operator.truediv:  # 1/q32 rounds in float32
            np.testing.assert_allclose(result.array, expected, rtol=2e-7)
        else:
            assert result.array.tolist() == expected.tolist()
    assert (q32 == unit) is False if not shape else not (q32 == unit).any()


def test_real_one_keeps_float32_and_other_float64_quaternions_promote():
    q32 = Quaternion(1.5, -2.25, 3.0, 0.5, dtype=np.float32)
    for result in (
        q32 * 1,
        1 * q32,
        q32 / 1,
        1 / q32,
        q32 + 1,
        1 + q32,
        q32 - 1,
        1 - q32,
        q32 * 1.0,
    ):
        assert result.array.dtype == np.float32
    assert (q32 * qn.i * qn.j * qn.k).array.dtype == np.float32
    assert q32 * qn.i * qn.j * qn.k == -q32  # ijk = −1
    assert Quaternion(0, 0, 1, 0, dtype=np.float32) == qn.j
    # A float64 quaternion equal to i, not the constant, follows NumPy's promotion.
    assert (q32 * Quaternion(0.0, 1.0, 0.0, 0.0)).array.dtype == np.float64


# ---------------------------------------------------------------- Dask arrays are refused


def test_dask_arrays_are_refused_without_computing_them():
    da = pytest.importorskip("dask.array")
    computed = []

    def block(x):
        computed.append(x.shape)
        return x

    x = da.map_blocks(block, da.ones((6, 4), chunks=(3, 4)), meta=np.empty((0, 0)))
    message = (
        r"^Quaternion holds its numbers in memory and would compute a Dask array at once; "
        r"call the module functions on the Dask arrays instead, which stay lazy "
        r"\(qn\.mul\(p, q\), qn\.rotate\(q, v\), qn\.slerp\(p, q, t\), \.\.\.\), "
        r"or compute it first \(Quaternion\(x\.compute\(\)\)\)$"
    )
    for make in (
        lambda: Quaternion(x),
        lambda: Quaternion(x[:, 0], x[:, 1], x[:, 2], x[:, 3]),
        lambda: Quaternion(x[:, 0], 0, 0, 0),
        lambda: Quaternion(x, dtype=np.float32),
        lambda: Quaternion.from_rotvec(x[:, :3]),
        lambda: Quaternion.identity().slerp(x, 0.5),
        lambda: Quaternion(np.ones((6, 4))) * Quaternion(x),
    ):
        with pytest.raises(TypeError, match=message):
            make()
    assert computed == []
    # The module functions take the Dask array and stay lazy.
    product = qn.mul(x, x)
    assert hasattr(product, "__dask_graph__")
    assert computed == []
