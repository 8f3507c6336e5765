"""Dask arrays go through every function lazily and compute the same numbers as NumPy."""

from __future__ import annotations

import re

import numpy as np
import pytest
from numpy.testing import assert_array_equal
from registry import NAMES, ROWS, SIZE, as_tuple, concrete

import quaternio as qn

da = pytest.importorskip("dask.array")
dask = pytest.importorskip("dask")


def refuse_to_compute(*args, **kwargs):
    raise AssertionError("a quaternio call computed a Dask array; it must stay lazy")


def lazy(a: np.ndarray) -> object:
    return da.from_array(a, chunks=(10, *a.shape[1:]))


def check_lazy_call(function, operands, kwargs, expected) -> None:
    with dask.config.set(scheduler=refuse_to_compute):
        results = as_tuple(function(*operands, **kwargs))
    assert all(isinstance(r, da.Array) for r in results)
    computed = dask.compute(*results)
    assert len(computed) == len(expected)
    for got, want in zip(computed, expected, strict=True):
        assert got.dtype == want.dtype
        assert_array_equal(got, want)


@pytest.mark.parametrize("name", NAMES)
def test_lazy_and_equal_to_numpy(rng, name):
    row = ROWS[name]
    options = [{}, {"degrees": True}] if row.takes_degrees else [{}]
    for form in row.forms:
        arrays = row.sample(rng, (40,), form=form)
        for kwargs in options:
            expected = as_tuple(row.call(*arrays, **kwargs))
            check_lazy_call(row.call, [lazy(a) for a in arrays], kwargs, expected)
    # Dask in any one slot, NumPy single items in the others, broadcast against it
    if len(row.form) > 1:
        for k in range(len(row.form)):
            arrays = row.sample(rng, [(40,) if i == k else () for i in range(len(row.form))])
            operands = [lazy(a) if i == k else a for i, a in enumerate(arrays)]
            check_lazy_call(row.call, operands, {}, as_tuple(row.call(*arrays)))


@pytest.mark.parametrize("name", NAMES)
def test_bad_shapes_and_out_are_caught_before_dask_runs(rng, name):
    row = ROWS[name]
    with dask.config.set(scheduler=refuse_to_compute):
        for k, (operand, core) in enumerate(row.form):
            if not core or not isinstance(core[-1], int):
                continue
            arrays = [lazy(a) for a in row.sample(rng, (10,))]
            sizes = {name: SIZE for name in row.dimension_names}
            arrays[k] = da.zeros((10, *concrete(core[:-1], sizes), core[-1] + 1), chunks=5)
            shapes = re.escape(row.accepted_shapes(operand))
            with pytest.raises(
                ValueError, match=rf"^{operand} must have shape {shapes}; got shape"
            ):
                row.call(*arrays)
    if row.takes_out:
        arrays = row.sample(rng, (10,))
        out = np.empty_like(row.call(*arrays))
        with pytest.raises(TypeError, match="out= is not supported with Dask"):
            row.call(*[lazy(a) for a in arrays], out=out)


def test_float32_stays_float32(rng):
    q = da.from_array(rng.normal(size=(20, 4)).astype(np.float32), chunks=(5, 4))
    assert qn.normalize(q).dtype == np.float32
    assert qn.normalize(q).compute().dtype == np.float32


def test_python_scalars_stay_weak_in_every_chunk(rng):
    # The chunks are computed in the dtype the lazy array declares: a Python
    # float beside a float32 Dask array must not make them float64.
    p = rng.normal(size=(20, 4)).astype(np.float32)
    lazy_result = qn.slerp(da.from_array(p, chunks=(5, 4)), p[::-1], 0.25)
    assert lazy_result.dtype == np.float32
    computed = lazy_result.compute()
    assert computed.dtype == np.float32
    assert_array_equal(computed, qn.slerp(p, p[::-1], 0.25))


def test_core_axis_split_over_chunks_is_rechunked(rng):
    q = rng.normal(size=(12, 4))
    lazy = da.from_array(q, chunks=(6, 2))
    assert_array_equal(qn.conj(lazy).compute(), qn.conj(q))


def test_degrees_on_dask(rng):
    axis = da.from_array(rng.normal(size=(10, 3)), chunks=(5, 3))
    angle = da.from_array(rng.uniform(0, 360, size=10), chunks=5)
    expected = qn.from_axis_angle(axis.compute(), np.deg2rad(angle.compute()))
    np.testing.assert_allclose(qn.from_axis_angle(axis, angle, degrees=True).compute(), expected)
