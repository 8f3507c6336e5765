"""Every public function over every memory layout and dtype.

Broadcasting, ``out=``, strided / transposed / reversed / broadcast (zero-stride)
views, zero-length batches and dtype rules. The result of each layout is compared
with the same function applied to plain contiguous single items, whose
mathematics the other test modules check against independent references.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, NamedTuple

import numpy as np
import pytest
from numpy.testing import assert_array_equal

import quaternio as qn


class Spec(NamedTuple):
    function: Callable[..., Any]
    cores: tuple[tuple[int, ...], ...]  # the core shape of each input
    out_core: tuple[int, ...] | None  # None: no out= (several results)


SPECS = {
    "mul": Spec(qn.mul, ((4,), (4,)), (4,)),
    "conj": Spec(qn.conj, ((4,),), (4,)),
    "norm": Spec(qn.norm, ((4,),), ()),
    "normalize": Spec(qn.normalize, ((4,),), (4,)),
    "inv": Spec(qn.inv, ((4,),), (4,)),
    "rotate": Spec(qn.rotate, ((4,), (3,)), (3,)),
    "rodrigues": Spec(qn.rodrigues, ((3,), (3,), ()), (3,)),
    "slerp": Spec(qn.slerp, ((4,), (4,), ()), (4,)),
    "from_axis_angle": Spec(qn.from_axis_angle, ((3,), ()), (4,)),
    "to_axis_angle": Spec(qn.to_axis_angle, ((4,),), None),
    "from_rotvec": Spec(qn.from_rotvec, ((3,),), (4,)),
    "to_rotvec": Spec(qn.to_rotvec, ((4,),), (3,)),
    "to_matrix": Spec(qn.to_matrix, ((4,),), (3, 3)),
    "to_homogeneous": Spec(qn.to_homogeneous, ((4,), (3,)), (4, 4)),
    "from_matrix": Spec(qn.from_matrix, ((3, 3),), (4,)),
    "from_xyzw": Spec(qn.from_xyzw, ((4,),), (4,)),
    "to_xyzw": Spec(qn.to_xyzw, ((4,),), (4,)),
}
NAMES = sorted(SPECS)


def test_every_public_function_is_covered():
    public = {name for name in qn.__all__ if callable(getattr(qn, name)) and name != "Quaternion"}
    assert public == set(SPECS)


def make_input(rng: np.random.Generator, core: tuple[int, ...], batch: tuple[int, ...]) -> Any:
    if core == (3, 3):  # from_matrix wants rotation matrices
        return qn.to_matrix(rng.normal(size=(*batch, 4)))
    return rng.normal(size=(*batch, *core))


def as_tuple(result: Any) -> tuple[np.ndarray, ...]:
    return (
        tuple(np.asarray(r) for r in result) if isinstance(result, tuple) else (np.asarray(result),)
    )


def item_by_item(
    spec: Spec, args: list[np.ndarray], batch: tuple[int, ...]
) -> tuple[np.ndarray, ...]:
    """The function applied to each broadcast item separately, stacked."""
    batches = [a.shape[: a.ndim - len(core)] for a, core in zip(args, spec.cores, strict=True)]
    items = []
    for index in np.ndindex(*batch):
        single = []
        for a, b in zip(args, batches, strict=True):
            view = np.broadcast_to(a, batch + a.shape[len(b) :])
            single.append(np.array(view[index]))  # a contiguous copy; 0-d stays 0-d
        items.append(as_tuple(spec.function(*single)))
    return tuple(
        np.array([item[k] for item in items]).reshape(batch + items[0][k].shape)
        for k in range(len(items[0]))
    )


def check_same(result: Any, expected: tuple[np.ndarray, ...]) -> None:
    got = as_tuple(result)
    assert len(got) == len(expected)
    for g, e in zip(got, expected, strict=True):
        assert g.shape == e.shape
        assert_array_equal(g, e)


@pytest.mark.parametrize("name", NAMES)
def test_broadcasting(rng, name):
    spec = SPECS[name]
    batches = [(5, 1), (3,), (1, 3)][: len(spec.cores)]
    args = [make_input(rng, c, b) for c, b in zip(spec.cores, batches, strict=False)]
    batch = np.broadcast_shapes(*batches)
    check_same(spec.function(*args), item_by_item(spec, args, batch))


def test_mul_broadcasts_5_1_with_3():
    p = np.ones((5, 1, 4))
    q = np.ones((3, 4))
    assert qn.mul(p, q).shape == (5, 3, 4)


@pytest.mark.parametrize("name", NAMES)
def test_single_items_have_no_batch_axes(rng, name):
    spec = SPECS[name]
    args = [make_input(rng, c, ()) for c in spec.cores]
    shapes = [r.shape for r in as_tuple(spec.function(*args))]
    expected = [spec.out_core] if spec.out_core is not None else [(3,), ()]
    assert shapes == expected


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
    spec = SPECS[name]
    args = [make_input(rng, c, (6,)) for c in spec.cores]
    expected = as_tuple(spec.function(*args))
    views = [strided_views(a)[layout] for a in args]
    for v, a in zip(views, args, strict=True):
        assert_array_equal(v, a)
    check_same(spec.function(*views), expected)


@pytest.mark.parametrize("name", NAMES)
def test_zero_stride_broadcast_inputs(rng, name):
    spec = SPECS[name]
    singles = [make_input(rng, c, ()) for c in spec.cores]
    wide = [np.broadcast_to(a, (7, *a.shape)) for a in singles]
    one = as_tuple(spec.function(*singles))
    check_same(spec.function(*wide), tuple(np.broadcast_to(r, (7, *r.shape)) for r in one))


@pytest.mark.parametrize("name", NAMES)
def test_zero_length_batches(rng, name):
    spec = SPECS[name]
    args = [make_input(rng, c, (0,)) for c in spec.cores]
    expected = [(0, *spec.out_core)] if spec.out_core is not None else [(0, 3), (0,)]
    assert [r.shape for r in as_tuple(spec.function(*args))] == expected
    args = [make_input(rng, c, (2, 0)) for c in spec.cores]
    assert all(r.shape[:2] == (2, 0) for r in as_tuple(spec.function(*args)))


@pytest.mark.parametrize("name", [n for n in NAMES if SPECS[n].out_core is not None])
def test_out_is_written_and_returned(rng, name):
    spec = SPECS[name]
    args = [make_input(rng, c, (4, 3)) for c in spec.cores]
    expected = as_tuple(spec.function(*args))
    out = np.full((4, 3, *spec.out_core), np.nan)
    result = spec.function(*args, out=out)
    assert result is out
    assert_array_equal(out, expected[0])


@pytest.mark.parametrize("name", [n for n in NAMES if SPECS[n].out_core is not None])
def test_out_may_be_a_non_contiguous_view(rng, name):
    spec = SPECS[name]
    args = [make_input(rng, c, (5,)) for c in spec.cores]
    expected = as_tuple(spec.function(*args))[0]
    storage = np.zeros((10, *spec.out_core))
    spec.function(*args, out=storage[::2])
    assert_array_equal(storage[::2], expected)
    assert_array_equal(storage[1::2], 0)


@pytest.mark.parametrize("name", ["conj", "normalize", "inv", "from_xyzw", "to_xyzw"])
def test_out_may_alias_the_input(rng, name):
    spec = SPECS[name]
    q = rng.normal(size=(8, 4))
    expected = spec.function(q)
    spec.function(q, out=q)
    assert_array_equal(q, expected)


def test_mul_out_may_alias_either_input(rng):
    p, q = rng.normal(size=(2, 8, 4))
    expected = qn.mul(p, q)
    qn.mul(p, q, out=p)
    assert_array_equal(p, expected)


@pytest.mark.parametrize("name", NAMES)
def test_inputs_are_never_modified(rng, name):
    spec = SPECS[name]
    args = [make_input(rng, c, (9,)) for c in spec.cores]
    copies = [a.copy() for a in args]
    spec.function(*args)
    for a, c in zip(args, copies, strict=True):
        assert_array_equal(a, c)


# ---------------------------------------------------------------- dtypes


@pytest.mark.parametrize("name", NAMES)
@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_dtype_is_kept(rng, name, dtype):
    spec = SPECS[name]
    args = [make_input(rng, c, (3,)).astype(dtype) for c in spec.cores]
    for r in as_tuple(spec.function(*args)):
        assert r.dtype == dtype


@pytest.mark.parametrize("name", NAMES)
def test_float32_results_are_float32_accurate(rng, name):
    spec = SPECS[name]
    args = [make_input(rng, c, (50,)) for c in spec.cores]
    f64 = as_tuple(spec.function(*args))
    f32 = as_tuple(spec.function(*[a.astype(np.float32) for a in args]))
    for a, b in zip(f32, f64, strict=True):
        scale = max(float(np.abs(b).max()), 1.0)
        np.testing.assert_allclose(a, b, rtol=0, atol=5e-6 * scale)


@pytest.mark.parametrize("dtype", [np.int8, np.int16, np.int64, np.uint8, np.bool_])
def test_integers_and_bools_compute_in_float64(dtype):
    q = np.array([1, 0, 1, 0], dtype=dtype)
    assert qn.mul(q, q).dtype == np.float64
    assert qn.norm(q).dtype == np.float64
    assert (
        qn.from_axis_angle(np.array([0, 0, 1], dtype=dtype), np.array(1, dtype=dtype)).dtype
        == np.float64
    )


def test_lists_and_python_numbers_compute_in_float64():
    assert qn.mul([1, 0, 0, 0], [0, 1, 0, 0]).dtype == np.float64
    assert qn.from_axis_angle([0, 0, 1], 1).dtype == np.float64


def test_float16_computes_in_float32():
    assert qn.conj(np.ones(4, dtype=np.float16)).dtype == np.float32


def test_mixed_float32_and_float64_compute_in_float64():
    assert qn.mul(np.ones(4, np.float32), np.ones(4, np.float64)).dtype == np.float64


def test_python_scalars_do_not_promote_float32():
    axis = np.array([0, 0, 1], dtype=np.float32)
    assert qn.from_axis_angle(axis, 0.5).dtype == np.float32
    assert qn.from_axis_angle(axis, 90, degrees=True).dtype == np.float32
    assert qn.rodrigues(axis, axis, 0.5).dtype == np.float32


def test_float64_result_into_float32_out():
    out = np.empty(4, dtype=np.float32)
    qn.mul(np.ones(4), np.ones(4), out=out)
    assert_array_equal(out, [-2, 2, 2, 2])
