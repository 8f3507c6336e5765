"""Dask arrays go through every function lazily and compute the same numbers as NumPy."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_array_equal
from test_layout import NAMES, SPECS, as_tuple, make_input

import quaternio as qn

da = pytest.importorskip("dask.array")
dask = pytest.importorskip("dask")


def refuse_to_compute(*args, **kwargs):
    raise AssertionError("a quaternio call computed a Dask array; it must stay lazy")


@pytest.mark.parametrize("name", NAMES)
def test_lazy_and_equal_to_numpy(rng, name):
    spec = SPECS[name]
    arrays = [make_input(rng, core, (40,)) for core in spec.cores]
    lazy_inputs = [da.from_array(a, chunks=(10, *a.shape[1:])) for a in arrays]
    with dask.config.set(scheduler=refuse_to_compute):
        lazy = spec.function(*lazy_inputs)
    results = lazy if isinstance(lazy, tuple) else (lazy,)
    assert all(isinstance(r, da.Array) for r in results)
    computed = dask.compute(*results)
    expected = as_tuple(spec.function(*arrays))
    for got, want in zip(computed, expected, strict=True):
        assert got.dtype == want.dtype
        assert_array_equal(got, want)


def test_mixed_dask_and_numpy_operands_broadcast(rng):
    q = da.from_array(rng.normal(size=(30, 4)), chunks=(7, 4))
    v = rng.normal(size=3)
    assert_array_equal(qn.rotate(q, v).compute(), qn.rotate(q.compute(), v))


def test_float32_stays_float32(rng):
    q = da.from_array(rng.normal(size=(20, 4)).astype(np.float32), chunks=(5, 4))
    assert qn.normalize(q).dtype == np.float32
    assert qn.normalize(q).compute().dtype == np.float32


def test_core_axis_split_over_chunks_is_rechunked(rng):
    q = rng.normal(size=(12, 4))
    lazy = da.from_array(q, chunks=(6, 2))
    assert_array_equal(qn.conj(lazy).compute(), qn.conj(q))


def test_degrees_on_dask(rng):
    axis = da.from_array(rng.normal(size=(10, 3)), chunks=(5, 3))
    angle = da.from_array(rng.uniform(0, 360, size=10), chunks=5)
    expected = qn.from_axis_angle(axis.compute(), np.deg2rad(angle.compute()))
    np.testing.assert_allclose(qn.from_axis_angle(axis, angle, degrees=True).compute(), expected)


def test_bad_shape_is_caught_before_dask_runs():
    with pytest.raises(ValueError, match=r"q must have shape \(\.\.\., 4\); got shape \(10, 3\)"):
        qn.norm(da.zeros((10, 3), chunks=5))


def test_out_is_refused_for_dask():
    with pytest.raises(TypeError, match="out= is not supported with Dask"):
        qn.conj(da.zeros((4, 4), chunks=2), out=np.empty((4, 4)))
