"""Tests of the rigid-motion object ``quaternio.DualQuaternion``.

Mirrors ``src/quaternio/_dual_quaternion.py``: construction and its errors, the
immutable storage (``DualQuaternionBase``, ``_core/dual_quaternion_type.cpp``),
the constructors, views, indexing, composition, motion of points, text,
pickling, the C fast paths, and (in the last section, for the functions of
``quaternio.dual`` that are written beside this object) interpolation, means,
blends, screws and exponential coordinates.

Where mathematics is involved the expected values come from the lecture's 4x4
homogeneous matrices ``[R t; 0 1]`` written out in ``tests/reference.py``
(products of matrices for composition, ``H @ (p, 1)`` for points) or from SciPy's
``RigidTransform`` where this SciPy has it, never from quaternio itself.
Separately, every method is checked to return exactly what the function of
``quaternio.dual`` returns: the object layer adds no mathematics.
"""

from __future__ import annotations

import copy
import inspect
import pickle
from decimal import Decimal
from fractions import Fraction

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal
from reference import homogeneous
from test_fast_paths import TRIALS, assert_identical, outcome, sprinkle

import quaternio as qn
from quaternio import DualQuaternion, Quaternion, _gufuncs, dual


def motion_matrix(q: np.ndarray, t: np.ndarray) -> np.ndarray:
    """The lecture's H = [R t; 0 0 0 1] for the rotation q / ‖q‖ and the translation t."""
    h = homogeneous(q)
    h[..., :3, 3] = t
    return h


def random_motions(rng: np.random.Generator, shape: tuple[int, ...] = ()):
    """Rotations (not unit: the object normalizes them) and translations of ``shape``."""
    q = rng.normal(size=(*shape, 4))
    t = rng.normal(scale=3.0, size=(*shape, 3))
    return q, t


def read_only(a: np.ndarray) -> np.ndarray:
    a.flags.writeable = False
    return a


@pytest.fixture
def rigid_transform():
    """SciPy's RigidTransform; the tests that use it skip on SciPy before 1.16."""
    transform = pytest.importorskip("scipy.spatial.transform")
    if not hasattr(transform, "RigidTransform"):
        pytest.skip("this SciPy has no RigidTransform")
    return transform.RigidTransform


SHIFT = DualQuaternion([1.0, 0.0, 0.0, 0.0, -0.0, 0.5, 1.0, 1.5])  # translation (1, 2, 3)


# ---------------------------------------------------------------- construction


@pytest.mark.parametrize("shape", [(), (3,), (2, 5)])
def test_from_array(shape):
    data = np.arange(8.0 * int(np.prod(shape))).reshape(*shape, 8)
    dq = DualQuaternion(data)
    assert dq.shape == shape
    assert dq.array.shape == (*shape, 8)
    assert_array_equal(dq.array, data)


def test_from_nested_list_and_from_another():
    dq = DualQuaternion([[1, 0, 0, 0, 0, 1, 2, 3]])
    assert dq.shape == (1,)
    assert dq.array.dtype == np.float64
    assert dq.array.tolist() == [[1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 2.0, 3.0]]
    again = DualQuaternion(dq)
    assert again == dq
    assert again is not dq


@pytest.mark.parametrize(
    ("data", "dtype"),
    [
        (np.ones(8, dtype=np.float32), np.float32),
        (np.ones(8, dtype=np.float16), np.float32),
        (np.ones(8, dtype=np.int32), np.float64),
        (np.ones(8, dtype=bool), np.float64),
        ([1.0] * 8, np.float64),
    ],
)
def test_default_dtype(data, dtype):
    assert DualQuaternion(data).array.dtype == dtype


@pytest.mark.parametrize("dtype", [np.float32, np.float64, "float32", "f8"])
def test_dtype_keyword(dtype):
    dq = DualQuaternion(np.arange(16.0).reshape(2, 8), dtype=dtype)
    assert dq.array.dtype == np.dtype(dtype)
    assert DualQuaternion(dq, dtype=dtype).array.dtype == np.dtype(dtype)


@pytest.mark.parametrize("dtype", [np.int32, np.complex128, np.float16, object])
def test_bad_dtype_keyword(dtype):
    with pytest.raises(TypeError, match="dtype must be float32 or float64"):
        DualQuaternion(np.ones(8), dtype=dtype)


@pytest.mark.parametrize("value", [np.ones(4), np.ones((2, 7)), 1.0, [[1.0] * 8, [1.0] * 4]])
def test_bad_shape_names_the_argument(value):
    with pytest.raises(ValueError, match=r"dq must|dq must have shape \(\.\.\., 8\)"):
        DualQuaternion(value)


@pytest.mark.parametrize(
    ("value", "error", "message"),
    [
        (None, TypeError, "dq must be array_like"),
        (np.ones(8, dtype=complex), TypeError, "dq must hold real numbers"),
        (["a"] * 8, TypeError, "dq must hold real numbers"),
        (Quaternion(1, 0, 0, 0), ValueError, r"dq must have shape \(\.\.\., 8\)"),
    ],
)
def test_unsupported_values(value, error, message):
    with pytest.raises(error, match=message):
        DualQuaternion(value)


@pytest.mark.skipif(np.dtype(np.longdouble).itemsize <= 8, reason="long double is double here")
def test_long_double_is_refused():
    with pytest.raises(TypeError, match="float32 or float64"):
        DualQuaternion(np.zeros(8, dtype=np.longdouble))


def test_the_value_is_positional_only_and_alone():
    with pytest.raises(TypeError):
        DualQuaternion(dq=np.ones(8))  # type: ignore[call-arg]
    with pytest.raises(TypeError):
        DualQuaternion(np.ones(4), np.ones(4))  # type: ignore[call-arg]
    with pytest.raises(TypeError):
        DualQuaternion()  # type: ignore[call-arg]


def test_constructing_copies_the_users_array():
    data = np.arange(16.0).reshape(2, 8)
    dq = DualQuaternion(data)
    data[0, 0] = 100.0
    assert dq.array[0, 0] == 0.0
    assert data.flags.writeable
    assert not np.shares_memory(dq.array, data)
    single = np.arange(8.0)
    read_only(single)
    assert DualQuaternion(single).array.tolist() == list(range(8))


# ---------------------------------------------------------------- immutability


def test_array_is_read_only():
    dq = DualQuaternion(np.ones((2, 8)))
    with pytest.raises(ValueError, match="read-only"):
        dq.array[0, 0] = 5.0
    assert dq.array[0, 0] == 1.0


@pytest.mark.parametrize("batch", [(), (2,)])
def test_the_array_slot_is_set_once(batch):
    dq = DualQuaternion(np.zeros((*batch, 8)))
    other = read_only(np.ones(8))
    with pytest.raises(AttributeError, match="_dq is set once"):
        dq._dq = other
    with pytest.raises(AttributeError, match="cannot delete _dq"):
        del dq._dq
    assert dq.array.tolist() == np.zeros((*batch, 8)).tolist()
    if not batch:  # the inline copy, which `*` computes with, is the same one
        assert (dq * DualQuaternion.identity()).array.tolist() == [0.0] * 8


def test_the_array_slot_checks_what_it_is_given():
    data = np.ones((1, 8))
    view = read_only(data.view())  # read-only itself, but data can still change it
    bad_values = [
        "1",
        np.ones(8),  # writeable
        read_only(np.ones(4)),
        read_only(np.ones(8, dtype=np.int64)),
        read_only(np.ones(8, dtype=">f8")),
        read_only(np.ones(8)),  # its own memory, but the flag can be set back
        view,
        np.frombuffer(bytearray(128), dtype=np.float64).reshape(2, 8),  # a bytearray's
    ]
    for bad in bad_values:
        fresh = DualQuaternion.__new__(DualQuaternion)
        with pytest.raises(TypeError, match=r"_dq must be a native float32 or float64 array"):
            fresh._dq = bad
    fresh = DualQuaternion.__new__(DualQuaternion)
    fresh._dq = np.frombuffer(bytes(64), dtype=np.float64)  # a single one over bytes
    assert fresh == DualQuaternion(np.zeros(8))
    with pytest.raises(AttributeError):
        DualQuaternion.__new__(DualQuaternion).array  # noqa: B018  (never initialised)


@pytest.mark.parametrize(
    "make",
    [
        lambda: DualQuaternion(np.arange(8.0)),
        lambda: SHIFT * SHIFT,  # made in C
        lambda: DualQuaternion(np.arange(8, dtype=np.float32)),
        lambda: DualQuaternion(np.arange(16.0).reshape(2, 8))[1],
    ],
    ids=["constructed", "fast product", "float32", "indexed"],
)
def test_a_single_ones_memory_cannot_be_made_writeable(make):
    # Its inline copy (what `*` and transform() compute with) must never differ
    # from .array: the memory is immutable, not only flagged read-only.
    dq = make()
    before = dq.array.tolist()
    assert dq.array is dq.array  # made once, then kept
    for array in (dq.array, dq.array.base, np.asarray(dq)):
        with pytest.raises((ValueError, AttributeError)):
            array.flags.writeable = True
    assert dq.array.tolist() == before


def test_a_batchs_memory_cannot_be_made_writeable():
    # A view of a read-only array; only its owner, dq.array.base, could be set
    # back (as for a Quaternion batch, which has no inline copy to go stale).
    dq = DualQuaternion(np.zeros((2, 8)))
    for array in (dq.array, np.asarray(dq), dq[1:].array):
        with pytest.raises(ValueError, match="WRITEABLE"):
            array.flags.writeable = True


@pytest.mark.parametrize("name", ["array", "shape", "real", "dual", "rotation", "translation"])
def test_properties_cannot_be_set(name):
    dq = DualQuaternion(np.arange(8.0))
    with pytest.raises(AttributeError):
        setattr(dq, name, 0)
    assert dq.array.tolist() == list(range(8))


def test_no_new_attributes_and_unhashable():
    dq = DualQuaternion.identity()
    with pytest.raises(AttributeError):
        dq.extra = 1  # type: ignore[attr-defined]
    with pytest.raises(TypeError, match="unhashable"):
        hash(dq)


def test_views_of_a_batch_are_read_only_or_fresh(rng):
    dq = DualQuaternion.from_rotation_translation(*random_motions(rng, (3,)))
    for view in (dq.real.array, dq.dual.array, dq.rotation.array):
        with pytest.raises(ValueError, match="read-only"):
            view[...] = 0.0
        assert not np.shares_memory(view, dq.array)
    # a computed result, as Quaternion.to_rotvec's: a fresh array of its own
    translation = dq.translation
    translation[...] = 0.0
    assert not np.shares_memory(translation, dq.array)
    assert (dq.translation != 0).any()


def test_results_are_read_only(rng):
    dq = DualQuaternion.from_rotation_translation(*random_motions(rng))
    results = [
        dq * dq, dq.inverse(), dq.conj(), dq.normalize(), DualQuaternion.identity(),
        DualQuaternion.identity(3), DualQuaternion.from_homogeneous(np.eye(4)),
        DualQuaternion(np.zeros((3, 8)))[1:], dq.rotation, dq.real, dq.dual,
    ]  # fmt: skip
    for result in results:
        assert not result.array.flags.writeable


def test_dual_quaternion_base_is_not_instantiable():
    with pytest.raises(TypeError, match="DualQuaternionBase is not instantiable"):
        _gufuncs.DualQuaternionBase()


# ---------------------------------------------------------------- constructors


def test_identity():
    assert DualQuaternion.identity().array.tolist() == [1.0] + [0.0] * 7
    batch = DualQuaternion.identity((2, 3), dtype=np.float32)
    assert batch.shape == (2, 3)
    assert batch.array.dtype == np.float32
    assert (batch.array == [1, 0, 0, 0, 0, 0, 0, 0]).all()
    assert DualQuaternion.identity(4).shape == (4,)
    with pytest.raises(ValueError, match="dtype"):
        DualQuaternion.identity(dtype=np.int64)


def test_from_rotation_translation_is_the_module_function(rng):
    q, t = random_motions(rng, (5,))
    dq = DualQuaternion.from_rotation_translation(q, t)
    assert_array_equal(dq.array, dual.from_rotation_translation(q, t))
    # a Quaternion is taken as its array
    from_object = DualQuaternion.from_rotation_translation(Quaternion(q), t)
    assert_array_equal(from_object.array, dq.array)
    assert_allclose(dq.to_homogeneous(), motion_matrix(q, t), rtol=1e-12, atol=1e-12)


def test_from_rotation_translation_errors_name_the_argument():
    with pytest.raises(ValueError, match="q must have shape"):
        DualQuaternion.from_rotation_translation([1, 0, 0], [0, 0, 0])
    with pytest.raises(ValueError, match="t must have shape"):
        DualQuaternion.from_rotation_translation([1, 0, 0, 0], [0, 0])
    with pytest.raises(TypeError, match="t must be array_like"):
        DualQuaternion.from_rotation_translation([1, 0, 0, 0], None)


def test_from_homogeneous(rng):
    q, t = random_motions(rng, (4,))
    h = motion_matrix(q, t)
    dq = DualQuaternion.from_homogeneous(h)
    assert_array_equal(dq.array, dual.from_homogeneous(h))
    assert_allclose(dq.to_homogeneous(), h, rtol=1e-12, atol=1e-12)
    assert_allclose(dq.translation, t, rtol=1e-12, atol=1e-12)
    with pytest.raises(ValueError, match="h must have shape"):
        DualQuaternion.from_homogeneous(np.eye(3))


# ---------------------------------------------------------------- views


def test_parts_rotation_and_translation(rng):
    q, t = random_motions(rng, (2, 3))
    dq = DualQuaternion.from_rotation_translation(q, t)
    assert isinstance(dq.real, Quaternion)
    assert isinstance(dq.dual, Quaternion)
    assert_array_equal(dq.real.array, dq.array[..., :4])
    assert_array_equal(dq.dual.array, dq.array[..., 4:])
    rotation, translation = dual.to_rotation_translation(dq.array)
    assert isinstance(dq.rotation, Quaternion)
    assert_array_equal(dq.rotation.array, rotation)
    assert_array_equal(dq.translation, translation)
    got_q, got_t = dq.to_rotation_translation()
    assert isinstance(got_q, Quaternion)
    assert_array_equal(got_q.array, rotation)
    assert_array_equal(got_t, translation)
    # the independent reading: the unit rotation and the translation given
    assert_allclose(dq.rotation.array, q / np.linalg.norm(q, axis=-1, keepdims=True), atol=1e-15)
    assert_allclose(dq.translation, t, rtol=1e-13, atol=1e-13)


def test_single_views():
    assert SHIFT.shape == ()
    assert SHIFT.translation.tolist() == [1.0, 2.0, 3.0]
    assert SHIFT.rotation == Quaternion(1, 0, 0, 0)
    assert SHIFT.real == Quaternion(1, 0, 0, 0)
    assert SHIFT.dual == Quaternion(-0.0, 0.5, 1.0, 1.5)


def test_array_protocol():
    data = np.arange(16.0).reshape(2, 8)
    dq = DualQuaternion(data)
    assert np.asarray(dq) is dq.array
    assert_array_equal(np.array(dq), data)
    assert np.array(dq).flags.writeable  # np.array copies
    assert np.asarray(dq, dtype=np.float32).dtype == np.float32
    with pytest.raises(ValueError, match="cannot give a float32 view"):
        dq.__array__(np.float32, copy=False)


def test_len_index_iterate():
    data = np.arange(48.0).reshape(2, 3, 8)
    dq = DualQuaternion(data)
    assert len(dq) == 2
    assert dq[1].shape == (3,)
    assert_array_equal(dq[1, 2].array, data[1, 2])
    assert_array_equal(dq[:, -1].array, data[:, -1])
    assert_array_equal(dq[..., 0].array, data[:, 0])
    assert dq[None].shape == (1, 2, 3)
    assert_array_equal(dq[[1, 0]].array, data[[1, 0]])
    assert_array_equal(dq[np.array([False, True])].array, data[[1]])
    assert not np.shares_memory(dq[0].array, dq.array)
    items = list(dq)
    assert [item.shape for item in items] == [(3,), (3,)]
    assert [s.array.tolist() for s in dq[0]] == data[0].tolist()
    assert list(DualQuaternion(np.zeros((0, 8)))) == []


def test_indexing_errors():
    dq = DualQuaternion(np.zeros((2, 3, 8)))
    for key in [(0, 0, 0), (Ellipsis, 0, 0, 0), np.zeros((2, 3, 8), dtype=bool)]:
        with pytest.raises(IndexError, match="too many indices"):
            dq[key]
    with pytest.raises(IndexError):
        dq[2]
    single = DualQuaternion.identity()
    with pytest.raises(IndexError, match="single dual quaternion"):
        single[0]
    with pytest.raises(TypeError, match="single dual quaternion"):
        len(single)
    with pytest.raises(TypeError, match="single dual quaternion"):
        iter(single)


def test_truth_value():
    assert bool(DualQuaternion.identity())
    assert bool(DualQuaternion([0, 0, 0, 0, 0, 0, 0, 1e-300]))
    assert not bool(DualQuaternion(np.zeros(8)))
    with pytest.raises(ValueError, match="ambiguous"):
        bool(DualQuaternion.identity(2))


# ---------------------------------------------------------------- composition


def test_product_composes_as_matrices(rng):
    # thousands of random motions, batched, against products of the lecture's matrices
    qa, ta = random_motions(rng, (2000,))
    qb, tb = random_motions(rng, (2000,))
    a = DualQuaternion.from_rotation_translation(qa, ta)
    b = DualQuaternion.from_rotation_translation(qb, tb)
    expected = motion_matrix(qa, ta) @ motion_matrix(qb, tb)
    product = a * b
    assert product.shape == (2000,)
    assert_allclose(product.to_homogeneous(), expected, rtol=1e-12, atol=1e-12)
    assert_array_equal(product.array, dual.mul(a.array, b.array))


def test_single_products_compose_as_matrices(rng):
    for _ in range(50):
        (qa, ta), (qb, tb) = random_motions(rng), random_motions(rng)
        a = DualQuaternion.from_rotation_translation(qa, ta)
        b = DualQuaternion.from_rotation_translation(qb, tb)
        expected = motion_matrix(qa, ta) @ motion_matrix(qb, tb)
        assert_allclose((a * b).to_homogeneous(), expected, rtol=1e-12, atol=1e-12)


def test_products_broadcast(rng):
    a = DualQuaternion.from_rotation_translation(*random_motions(rng, (3, 1)))
    b = DualQuaternion.from_rotation_translation(*random_motions(rng, (4,)))
    one = DualQuaternion.from_rotation_translation(*random_motions(rng))
    assert (a * b).shape == (3, 4)
    assert_array_equal((a * b).array, dual.mul(a.array, b.array))
    assert (one * b).shape == (4,)
    assert (b * one).shape == (4,)
    assert_array_equal((b * one).array, dual.mul(b.array, one.array))
    with pytest.raises(ValueError, match="broadcast"):
        b * DualQuaternion.identity(3)


def test_products_are_not_commutative():
    turn = DualQuaternion.from_rotation_translation([0, 0, 0, 1], [0, 0, 0])
    assert_allclose((SHIFT * turn).transform([1, 0, 0]), [0, 2, 3], atol=1e-15)
    assert_allclose((turn * SHIFT).transform([1, 0, 0]), [-2, -2, 3], atol=1e-15)


@pytest.mark.parametrize(
    "other",
    [2, 2.0, np.float64(2), "x", None, [1.0] * 8, np.ones(8), Quaternion(1, 0, 0, 0)],
    ids=lambda v: type(v).__name__,
)
def test_product_with_anything_else_is_a_type_error(other):
    # Python's message where nothing else is tried; a sequence's or NumPy's scalar's
    # own where Python or NumPy then tries its side.
    message = (
        None if isinstance(other, (str, list, np.ndarray, np.generic)) else "unsupported operand"
    )
    for dq in (SHIFT, DualQuaternion.identity(2)):
        with pytest.raises(TypeError, match=message):
            dq * other
        with pytest.raises(TypeError):  # the message is Python's or NumPy's
            other * dq
    for name in ("+", "-", "/", "@"):
        with pytest.raises(TypeError):
            eval(f"SHIFT {name} SHIFT", {"SHIFT": SHIFT})


def test_inverse_conj_normalize(rng):
    q, t = random_motions(rng, (100,))
    dq = DualQuaternion.from_rotation_translation(q, t)
    assert_array_equal(dq.inverse().array, dual.inv(dq.array))
    assert_array_equal(dq.conj().array, dual.conj(dq.array))
    assert_array_equal(dq.normalize().array, dual.normalize(dq.array))
    assert_allclose(
        dq.inverse().to_homogeneous(), np.linalg.inv(motion_matrix(q, t)), rtol=1e-11, atol=1e-11
    )
    assert_allclose(
        (dq * dq.inverse()).to_homogeneous(), np.broadcast_to(np.eye(4), (100, 4, 4)), atol=1e-12
    )
    scaled = DualQuaternion(3.0 * dq.array)  # the same motion, not unit
    unit = scaled.normalize()
    assert_allclose(np.linalg.norm(unit.real.array, axis=-1), 1.0, rtol=1e-15)
    assert_allclose(unit.to_homogeneous(), motion_matrix(q, t), rtol=1e-12, atol=1e-12)


def test_inverse_of_no_motion_warns():
    with pytest.warns(RuntimeWarning):
        result = DualQuaternion(np.zeros(8)).inverse()
    assert np.isnan(result.array).all()


# ---------------------------------------------------------------- points


def test_transform_is_the_matrix_on_homogeneous_points(rng):
    q, t = random_motions(rng, (1000,))
    p = rng.normal(scale=5.0, size=(1000, 3))
    dq = DualQuaternion.from_rotation_translation(q, t)
    h = motion_matrix(q, t)
    expected = (h @ np.concatenate([p, np.ones((1000, 1))], axis=-1)[..., None])[..., :3, 0]
    got = dq.transform(p)
    assert got.shape == (1000, 3)
    assert_allclose(got, expected, rtol=1e-12, atol=1e-12)
    assert_array_equal(got, dual.transform(dq.array, p))
    for k in range(0, 1000, 97):  # the single fast path too
        assert_allclose(dq[k].transform(p[k]), expected[k], rtol=1e-12, atol=1e-12)


def test_transform_broadcasts(rng):
    one = DualQuaternion.from_rotation_translation(*random_motions(rng))
    many = DualQuaternion.from_rotation_translation(*random_motions(rng, (4,)))
    points = rng.normal(size=(5, 1, 3))
    assert one.transform(points).shape == (5, 1, 3)
    assert many.transform(points).shape == (5, 4, 3)
    assert many.transform([1.0, 2.0, 3.0]).shape == (4, 3)
    assert_array_equal(many.transform(points), dual.transform(many.array, points))
    with pytest.raises(ValueError, match="points must have shape"):
        one.transform([1.0, 2.0])
    with pytest.raises(ValueError, match="broadcast"):
        many.transform(np.ones((3, 3)))
    with pytest.raises(TypeError, match="points must be array_like"):
        one.transform(None)


def test_transform_takes_its_points_positionally():
    signature = inspect.signature(DualQuaternion.transform)
    assert [p.kind for p in signature.parameters.values()] == [
        inspect.Parameter.POSITIONAL_ONLY,
        inspect.Parameter.POSITIONAL_ONLY,
    ]
    with pytest.raises(TypeError):
        SHIFT.transform(points=[1.0, 0.0, 0.0])  # type: ignore[call-arg]


def test_float32_stays_float32(rng):
    q, t = random_motions(rng, (3,))
    dq = DualQuaternion.from_rotation_translation(q.astype(np.float32), t.astype(np.float32))
    assert dq.array.dtype == np.float32
    single = dq[0]
    p32 = np.array([1.0, 2.0, 3.0], dtype=np.float32)
    for result in (
        dq * dq, single * single, dq.inverse(), dq.conj(), dq.normalize(), dq[1:],
        DualQuaternion(dq), pickle.loads(pickle.dumps(dq)),
    ):  # fmt: skip
        assert result.array.dtype == np.float32
    for array in (
        dq.transform(p32), single.transform(p32), dq.translation, dq.to_homogeneous(),
        dq.rotation.array, dq.real.array, single.to_rotation_translation()[1],
    ):  # fmt: skip
        assert array.dtype == np.float32
    # a list is an array of float64 (only scalars are weak), as in the module function
    assert single.transform([1.0, 2.0, 3.0]).dtype == np.float64
    # float32 against float64: NumPy's promotion
    assert (single * SHIFT).array.dtype == np.float64
    assert single.transform(np.ones(3)).dtype == np.float64


# ---------------------------------------------------------------- equality


def test_equality_is_exact_and_element_wise():
    same, nudged = (
        DualQuaternion([1, 0, 0, 0, 0, 0.5, 1, 1.5]),
        SHIFT.array + np.array([0] * 7 + [1e-15]),
    )
    assert same == SHIFT  # -0.0 == 0.0
    assert (same != SHIFT) is False
    assert DualQuaternion(nudged) != SHIFT
    batch = DualQuaternion(np.stack([SHIFT.array, np.zeros(8)]))
    assert (batch == SHIFT).tolist() == [True, False]
    assert (batch != SHIFT).tolist() == [False, True]
    assert DualQuaternion(np.full(8, np.nan)) != DualQuaternion(np.full(8, np.nan))
    single32 = DualQuaternion(SHIFT, dtype=np.float32)
    assert single32 == SHIFT  # the numbers are exact in float32
    assert (SHIFT == "x") is False
    array, quaternion = SHIFT.array, Quaternion(1, 0, 0, 0)
    assert (array == SHIFT) is False  # an array is no DualQuaternion
    assert quaternion != SHIFT
    with pytest.raises(ValueError, match="do not broadcast"):
        DualQuaternion.identity(2) == DualQuaternion.identity(3)  # noqa: B015


def test_isclose():
    nudged = DualQuaternion(SHIFT.array + 1e-10)
    assert SHIFT.isclose(nudged)
    assert not SHIFT.isclose(nudged, rtol=0, atol=1e-12)
    assert SHIFT.isclose(SHIFT.array.tolist())
    assert type(SHIFT.isclose(SHIFT)) is bool
    negated = DualQuaternion(-SHIFT.array)
    assert not SHIFT.isclose(negated)
    assert SHIFT.isclose(negated, motion=True)
    assert_allclose(negated.to_homogeneous(), SHIFT.to_homogeneous())  # the same motion
    batch = DualQuaternion(np.stack([SHIFT.array, -SHIFT.array]))
    assert batch.isclose(SHIFT).tolist() == [True, False]
    assert batch.isclose(SHIFT, motion=True).tolist() == [True, True]
    assert not DualQuaternion(np.full(8, np.nan)).isclose(np.full(8, np.nan))
    with pytest.raises(ValueError, match="dq must have shape"):
        SHIFT.isclose([1, 0, 0, 0])


# ---------------------------------------------------------------- text and pickling


SPECIAL_SINGLES = [
    SHIFT,
    DualQuaternion([0.1, -0.2, 1e-300, 5e-324, 1e300, -0.0, 1 / 3, 2.0]),
    DualQuaternion([0.1, -0.2, 1e-30, 1e-45, 3e38, -0.0, 1 / 3, 2.0], dtype=np.float32),
    DualQuaternion([np.inf, -np.inf, 0, 0, 0, 0, 0, 1]),
]


@pytest.mark.parametrize("dq", SPECIAL_SINGLES, ids=repr)
def test_repr_reads_back(dq):
    text = repr(dq)
    again = eval(text, {"DualQuaternion": DualQuaternion})
    assert again.array.dtype == dq.array.dtype
    assert again.array.tobytes() == dq.array.tobytes()  # the sign of zero included
    assert again == dq


def test_repr_of_nan_reads_back_as_nan():
    dq = DualQuaternion([np.nan, 0, 0, 0, 0, 0, 0, 0])
    again = eval(repr(dq), {"DualQuaternion": DualQuaternion})
    assert np.isnan(again.array[0])
    assert again.array[1:].tolist() == [0.0] * 7


def test_repr_examples():
    assert repr(SHIFT) == "DualQuaternion([1.0, 0.0, 0.0, 0.0, -0.0, 0.5, 1.0, 1.5])"
    single32 = DualQuaternion(SHIFT, dtype=np.float32)
    assert repr(single32) == (
        "DualQuaternion([1.0, 0.0, 0.0, 0.0, -0.0, 0.5, 1.0, 1.5], dtype='float32')"
    )
    assert str(SHIFT) == "(1 + 0i + 0j + 0k) + ε(-0 + 0.5i + 1j + 1.5k)"


def test_batch_repr():
    batch = DualQuaternion(np.stack([SHIFT.array, DualQuaternion.identity().array]))
    text = repr(batch)
    assert text.startswith("DualQuaternion(shape=(2,), [")
    assert "(1 + 0i + 0j + 0k) + ε(-0 + 0.5i + 1j + 1.5k)" in text
    assert "(1 + 0i + 0j + 0k) + ε(0 + 0i + 0j + 0k)" in text
    assert "dtype" not in text
    assert str(batch) == text
    big = DualQuaternion(np.arange(8.0 * 1000, dtype=np.float32).reshape(10, 100, 8))
    text = repr(big)
    assert "shape=(10, 100)" in text
    assert "dtype=float32" in text
    assert "..." in text
    assert "(0 + 1i + 2j + 3k) + ε(4 + 5i + 6j + 7k)" in text  # the first
    assert "7992" in text  # the last item begins with 7992
    assert len(text) < 1_000
    assert "shape=(0,)" in repr(DualQuaternion(np.zeros((0, 8))))


@pytest.mark.parametrize(
    "duplicate", [lambda q: pickle.loads(pickle.dumps(q)), copy.copy, copy.deepcopy]
)
@pytest.mark.parametrize("dtype", [np.float32, np.float64])
@pytest.mark.parametrize("shape", [(), (2, 3)])
def test_pickled_and_copied_stay_immutable(duplicate, dtype, shape):
    dq = DualQuaternion(np.arange(8.0 * int(np.prod(shape))).reshape(*shape, 8), dtype=dtype)
    twin = duplicate(dq)
    assert type(twin) is DualQuaternion
    assert twin.array.dtype == dtype
    assert twin.shape == shape
    assert_array_equal(twin.array, dq.array)
    with pytest.raises(ValueError, match="WRITEABLE"):
        twin.array.flags.writeable = True
    if not shape:  # the inline copy of the unpickled one is right
        assert_array_equal((twin * DualQuaternion.identity(dtype=dtype)).array, dq.array)


# ---------------------------------------------------------------- SciPy's RigidTransform


def test_against_scipy(rng, rigid_transform):
    q, t = random_motions(rng, (500,))
    p = rng.normal(size=(500, 3))
    a = DualQuaternion.from_rotation_translation(q, t)
    b = DualQuaternion.from_rotation_translation(*random_motions(rng, (500,)))
    ra = rigid_transform.from_dual_quat(a.array, scalar_first=True)
    rb = rigid_transform.from_dual_quat(b.array, scalar_first=True)
    assert_allclose(ra.as_matrix(), motion_matrix(q, t), rtol=1e-12, atol=1e-12)
    assert_allclose((a * b).to_homogeneous(), (ra * rb).as_matrix(), rtol=1e-12, atol=1e-12)
    assert_allclose(a.transform(p), ra.apply(p), rtol=1e-12, atol=1e-12)
    assert_allclose(a.inverse().to_homogeneous(), ra.inv().as_matrix(), rtol=1e-11, atol=1e-11)
    scipy_dq = ra.as_dual_quat(scalar_first=True)
    same_sign = np.sign(scipy_dq[:, :1]) == np.sign(a.array[:, :1])
    assert_allclose(a.array, np.where(same_sign, scipy_dq, -scipy_dq), rtol=1e-12, atol=1e-12)
    from_matrix = DualQuaternion.from_homogeneous(ra.as_matrix())
    assert from_matrix.isclose(a, rtol=1e-12, atol=1e-12, motion=True).all()


# ---------------------------------------------------------------- the C fast paths


def random_motion_array(rng: np.random.Generator, dtype, special: bool) -> np.ndarray:
    dq = dual.from_rotation_translation(rng.normal(size=4), rng.normal(size=3))
    return sprinkle(rng, dq, dtype) if special else dq.astype(dtype)


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_single_products_match_the_gufunc(rng, dtype):
    for trial in range(4 * TRIALS):
        a = random_motion_array(rng, dtype, special=trial % 2 == 1)
        b = random_motion_array(rng, dtype, special=trial % 3 == 1)
        x, y = DualQuaternion(a), DualQuaternion(b)
        with np.errstate(all="warn"):
            got, got_warnings = outcome(lambda x=x, y=y: x * y)
            expected, expected_warnings = outcome(
                lambda a=a, b=b: _gufuncs.dual_mul(a[np.newaxis], b[np.newaxis])[0]
            )
            module, module_warnings = outcome(lambda a=a, b=b: dual.mul(a, b))
        assert type(got) is DualQuaternion
        assert got.shape == ()
        assert_identical(got.array, expected)
        assert_identical(module, expected)
        assert got_warnings == expected_warnings == module_warnings


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_single_transform_matches_the_gufunc(rng, dtype):
    for trial in range(4 * TRIALS):
        dq = random_motion_array(rng, dtype, special=trial % 2 == 1)
        p = rng.normal(size=3)
        p = sprinkle(rng, p, dtype) if trial % 3 == 1 else p.astype(dtype)
        with np.errstate(all="warn"):
            got, got_warnings = outcome(lambda dq=dq, p=p: DualQuaternion(dq).transform(p))
            expected, expected_warnings = outcome(
                lambda dq=dq, p=p: _gufuncs.dual_transform(dq[np.newaxis], p[np.newaxis])[0]
            )
        assert_identical(got, expected)
        assert got_warnings == expected_warnings


def test_fast_paths_raise_under_errstate_as_the_gufunc_does():
    zero = DualQuaternion(np.zeros(8))  # no motion: NaN and the invalid flag
    with np.errstate(invalid="raise"):
        with pytest.raises(FloatingPointError):
            _gufuncs.dual_transform(zero.array[np.newaxis], np.ones((1, 3)))
        with pytest.raises(FloatingPointError):
            zero.transform([1.0, 2.0, 3.0])
    huge = DualQuaternion([1e300] * 8)
    with np.errstate(over="raise"), pytest.raises(FloatingPointError):
        huge * huge


@pytest.mark.parametrize(
    "p",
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
        np.float64(1.0),
    ],
)
@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_transform_converts_points_as_the_module_function_does(p, dtype):
    dq = DualQuaternion.from_rotation_translation([0.5, -0.5, 0.25, 1.0], [1, 2, 3])
    dq = DualQuaternion(dq, dtype=dtype)
    try:
        expected = dual.transform(dq.array[np.newaxis], np.asarray(p)[np.newaxis])[0]
    except ValueError:
        with pytest.raises(ValueError, match="points must have shape"):
            dq.transform(p)
        return
    assert_identical(dq.transform(p), expected)


def test_mixed_dtypes_and_batches_take_the_general_path():
    a32 = DualQuaternion(SHIFT, dtype=np.float32)
    batch = DualQuaternion.identity(2)
    assert (a32 * SHIFT).array.dtype == np.float64
    assert (SHIFT * a32).array.dtype == np.float64
    assert (SHIFT * batch).shape == (2,)
    assert_array_equal((SHIFT * batch).array, dual.mul(SHIFT.array, batch.array))
    assert_array_equal(batch.transform([1.0, 0.0, 0.0]), [[1.0, 0.0, 0.0]] * 2)


def test_subclasses_get_what_the_general_path_gives():
    class Tagged(DualQuaternion):
        __slots__ = ()

    a, b = Tagged(SHIFT), Tagged(DualQuaternion.identity())
    for result in (a * b, a * SHIFT, SHIFT * a, Tagged(np.ones((2, 8))) * a, a.inverse()):
        assert type(result) is DualQuaternion
    assert_array_equal((a * b).array, dual.mul(a.array, b.array))
    assert_array_equal(a.transform([1.0, 0.0, 0.0]), [2.0, 2.0, 3.0])


# ---------------------------------------------------------------- methods on functions written beside this object
# sclerp, blend, mean, to_screw/from_screw, to_exp_coords/from_exp_coords are
# functions of quaternio.dual written in parallel with this object; each test
# here runs once its function exists (before that it skips), and checks the
# method against the function and against a closed form or SciPy.


def needs(*names: str) -> pytest.MarkDecorator:
    missing = [name for name in names if not hasattr(qn.dual, name)]
    return pytest.mark.skipif(bool(missing), reason=f"quaternio.dual has no {', '.join(missing)}")


@needs("sclerp")
def test_sclerp(rng):
    a = DualQuaternion.from_rotation_translation(*random_motions(rng, (3,)))
    b = DualQuaternion.from_rotation_translation(*random_motions(rng, (3,)))
    t = np.array([0.0, 0.25, 1.0])
    got = a.sclerp(b, t)
    assert type(got) is DualQuaternion
    assert_array_equal(got.array, qn.dual.sclerp(a.array, b.array, t))
    assert_array_equal(a.sclerp(b.array, t).array, got.array)
    assert got[0].isclose(a[0], atol=1e-12, motion=True)
    assert got[2].isclose(b[2], atol=1e-12, motion=True)
    # a pure translation moves linearly in t
    start = DualQuaternion.identity()
    half = start.sclerp(SHIFT, 0.5)
    assert_allclose(half.translation, [0.5, 1.0, 1.5], rtol=1e-15)


@needs("blend", "sclerp")
def test_blend(rng):
    a = DualQuaternion.from_rotation_translation(*random_motions(rng))
    b = DualQuaternion.from_rotation_translation(*random_motions(rng))
    pair = DualQuaternion(np.stack([a.array, b.array]))
    got = DualQuaternion.blend(pair, [0.5, 0.5])
    assert type(got) is DualQuaternion
    assert_array_equal(got.array, qn.dual.blend(pair.array, [0.5, 0.5]))
    assert_array_equal(DualQuaternion.blend(pair.array, [0.5, 0.5]).array, got.array)
    assert got.isclose(a.sclerp(b, 0.5), atol=1e-9, motion=True)
    signs = DualQuaternion(np.stack([a.array, -a.array, a.array]))
    assert DualQuaternion.blend(signs, [0.2, 0.3, 0.5]).isclose(a, atol=1e-12, motion=True)


@needs("mean")
def test_mean(rng, rigid_transform):
    q, t = random_motions(rng, (2, 5))
    dq = DualQuaternion.from_rotation_translation(q, t)
    got = dq.mean()
    assert type(got) is DualQuaternion
    assert got.shape == ()
    assert_array_equal(got.array, qn.dual.mean(dq.array, None, None))
    assert dq.mean(axis=1).shape == (2,)
    weights = rng.random((2, 5))
    assert_array_equal(dq.mean(weights, 1).array, qn.dual.mean(dq.array, weights, 1))
    expected = rigid_transform.from_dual_quat(dq.array.reshape(-1, 8), scalar_first=True).mean()
    assert_allclose(got.to_homogeneous(), expected.as_matrix(), rtol=1e-10, atol=1e-10)


@needs("to_screw", "from_screw")
def test_screw(rng):
    dq = DualQuaternion.from_rotation_translation(*random_motions(rng, (4,)))
    axis, angle, pitch, moment = dq.to_screw()
    for mine, theirs in zip((axis, angle, pitch, moment), qn.dual.to_screw(dq.array), strict=True):
        assert_array_equal(mine, theirs)
    again = DualQuaternion.from_screw(axis, angle, pitch, moment)
    assert type(again) is DualQuaternion
    assert_array_equal(again.array, qn.dual.from_screw(axis, angle, pitch, moment))
    assert again.isclose(dq, atol=1e-10, motion=True).all()
    # a half-turn about the z axis through (1, 0, 0), with no slide: a closed form
    turn = DualQuaternion.from_homogeneous(
        [[-1, 0, 0, 2], [0, -1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]
    )
    axis, angle, pitch, moment = turn.to_screw()
    assert_allclose(np.abs(axis), [0, 0, 1], atol=1e-15)
    assert float(angle) == pytest.approx(np.pi)
    assert float(pitch) == pytest.approx(0.0, abs=1e-15)
    assert_allclose(np.cross([1, 0, 0], axis), moment, atol=1e-15)  # moment = point × axis


@needs("to_exp_coords", "from_exp_coords")
def test_exp_coords(rng, rigid_transform):
    dq = DualQuaternion.from_rotation_translation(*random_motions(rng, (6,)))
    xi = dq.to_exp_coords()
    assert xi.shape == (6, 6)
    assert_array_equal(xi, qn.dual.to_exp_coords(dq.array))
    scipy = rigid_transform.from_dual_quat(dq.array, scalar_first=True)
    assert_allclose(xi, scipy.as_exp_coords(), rtol=1e-10, atol=1e-10)
    again = DualQuaternion.from_exp_coords(xi)
    assert type(again) is DualQuaternion
    assert_array_equal(again.array, qn.dual.from_exp_coords(xi))
    assert again.isclose(dq, atol=1e-10, motion=True).all()


# ---------------------------------------------------------------- refusals that teach

PRODUCT_REFUSED = [
    # (operand, what the message must say besides what `*` takes)
    (Quaternion(1, 0, 0, 0), r"DualQuaternion\.from_rotation_translation\(q, \[0, 0, 0\]\)"),
    (np.ones(8), r"DualQuaternion\(arr\).*quaternio\.dual\.mul.*dq\.transform\(points\)"),
    ([1.0] * 8, r"DualQuaternion\(arr\)"),
    (2, r"no rigid motion; scale the array: dq\.array \* s"),
    (2.0, r"dq\.array \* s"),
    (np.float64(2), r"dq\.array \* s"),
    # Every real number, as Quaternion's operators take them (numbers.Number).
    (Fraction(1, 2), r"dq\.array \* s"),
    (Decimal(2), r"dq\.array \* s"),
    (None, None),  # nothing more to say
    ("x", None),
]


@pytest.mark.parametrize(("other", "hint"), PRODUCT_REFUSED, ids=lambda v: repr(v)[:20])
@pytest.mark.parametrize("dq", [SHIFT, DualQuaternion.identity(2)], ids=["single", "batch"])
def test_product_refusals_say_what_to_write(other, hint, dq):
    name = type(other).__name__
    supported = (
        "DualQuaternion's \\* composes two rigid motions and takes only another DualQuaternion"
    )
    hint = "$" if hint is None else f"; .*{hint}"
    with pytest.raises(
        TypeError,
        match=rf"^unsupported operand types for \*: 'DualQuaternion' and '{name}'\. {supported}{hint}",
    ):
        dq * other
    if isinstance(other, Quaternion):
        return  # Quaternion's own refusal answers `q * dq` (tests/test_quaternion.py)
    with pytest.raises(
        TypeError,
        match=rf"^unsupported operand types for \*: '{name}' and 'DualQuaternion'\. {supported}{hint}",
    ):
        other * dq
    moved = dq
    with pytest.raises(TypeError, match=supported):
        moved *= other
    assert moved is dq


def test_dask_operands_of_the_product_point_to_the_module_functions():
    da = pytest.importorskip("dask.array")
    x = da.ones((6, 8), chunks=(3, 8))
    for product, call in (
        (lambda: SHIFT * x, r"quaternio\.dual\.mul\(dq\.array, x\)"),
        (lambda: x * SHIFT, r"quaternio\.dual\.mul\(x, dq\.array\)"),
    ):
        with pytest.raises(TypeError, match=r"holds its numbers in memory.*stay lazy \(" + call):
            product()


def test_an_array_cannot_hold_motions_in_place():
    arr = np.ones(8)
    with pytest.raises(
        TypeError,
        match=r"^a NumPy ndarray cannot hold DualQuaternion results in place \(\*= or out=\); "
        r"for an array of motions arr, shape \(\.\.\., 8\), quaternio\.dual\.mul\(arr, dq\.array, out=arr\)",
    ):
        arr *= SHIFT
    assert arr.tolist() == [1.0] * 8
    with pytest.raises(TypeError, match="does not apply to a DualQuaternion"):
        np.sqrt(SHIFT)
    assert (np.ones(8) == SHIFT) is False


def test_dask_arrays_are_refused():
    da = pytest.importorskip("dask.array")
    message = (
        r"^DualQuaternion holds its numbers in memory and would compute a Dask array at once; "
        r"call the module functions on the Dask arrays instead, which stay lazy "
        r"\(quaternio\.dual\.mul\(a, b\), quaternio\.dual\.transform\(dq, points\), \.\.\.\), "
        r"or compute it first \(DualQuaternion\(x\.compute\(\)\)\)$"
    )
    x = da.from_array(np.array([[1.0, 0, 0, 0, 0, 0, 0, 0]] * 4), chunks=2)
    with pytest.raises(TypeError, match=message):
        DualQuaternion(x)
    with pytest.raises(TypeError, match=message):
        DualQuaternion.from_homogeneous(da.from_array(np.eye(4)))
    with pytest.raises(TypeError, match=message):
        SHIFT.sclerp(x, 0.5)
    assert hasattr(dual.mul(x, x), "__dask_graph__")
