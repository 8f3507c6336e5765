"""Around the outer-product rule and the hints for objects (the refusals themselves are
in the bad-input catalogue of ``tests/test_validation.py``).

A scalar operand (an angle, ``t``) shaped ``batch + (1,)`` beside a vector or
quaternion operand of batch ``batch`` is refused; what the rule leaves alone must
keep working: the broadcast of one angle ``(1,)`` to one axis ``(3,)``, one angle
per axis, and the outer product asked for with ``axis[None]``. The hint for a SciPy
``Rotation`` must be right: following it gives SciPy's rotation.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

import quaternio as qn
from quaternio import Quaternion

Z = [0.0, 0.0, 1.0]


def about_z(angle: float) -> list[float]:
    """The lecture's (cos θ/2, sin θ/2 û) for û = ẑ."""
    return [math.cos(angle / 2), 0.0, 0.0, math.sin(angle / 2)]


def test_one_angle_of_shape_1_beside_one_axis_is_an_ordinary_broadcast():
    # No batch beside it: the rule needs one, so (1,) beside (3,) is one item, shape (1, 4).
    for angle in (np.array([0.7]), [0.7], np.array([0.7], np.float32)):
        q = qn.from_axis_angle(Z, angle)
        assert q.shape == (1, 4)
        assert_allclose(q[0], about_z(0.7), rtol=0, atol=1e-7)
    assert qn.slerp(np.array([1.0, 0, 0, 0]), about_z(1.0), np.array([0.5])).shape == (1, 4)


def test_one_angle_per_axis_and_an_angle_column_beside_one_axis_still_work():
    angles = np.linspace(0.0, 1.0, 5)
    q = qn.from_axis_angle(np.tile(Z, (5, 1)), angles)
    assert_allclose(q, [about_z(a) for a in angles], rtol=0, atol=1e-15)
    # a column of angles beside a single axis: the batch (5, 1) is the angles' own
    column = qn.from_axis_angle(Z, angles[:, None])
    assert column.shape == (5, 1, 4)
    assert_allclose(column[:, 0], q, rtol=0, atol=0)


def test_the_fix_the_message_names_does_what_it_says():
    axes = np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    angles = np.array([[0.3], [0.6], [0.9]])
    with pytest.raises(ValueError, match=r"pass angle\[\.\.\., 0\]"):
        qn.from_axis_angle(axes, angles)
    per_item = qn.from_axis_angle(axes, angles[..., 0])
    assert per_item.shape == (3, 4)
    assert_allclose(per_item[0], about_z(0.3), rtol=0, atol=1e-15)
    outer = qn.from_axis_angle(axes[None], angles)  # every angle with every axis
    assert outer.shape == (3, 3, 4)
    for i, (angle,) in enumerate(angles):
        for j, axis in enumerate(axes):
            expected = [math.cos(angle / 2), *(math.sin(angle / 2) * axis)]
            assert_allclose(outer[i, j], expected, rtol=0, atol=1e-15)


def test_dask_operands_of_known_shapes_are_refused_before_computing():
    da = pytest.importorskip("dask.array")
    axes, angles = da.ones((6, 3), chunks=2), da.ones((6, 1), chunks=2)
    with pytest.raises(ValueError, match=r"^angle has shape \(6, 1\), the batch shape \(6,\)"):
        qn.from_axis_angle(axes, angles)
    with pytest.raises(ValueError, match=r"^t has shape \(6, 1\), the batch shape \(6,\) of p"):
        qn.slerp(da.ones((6, 4), chunks=2), np.ones(4), angles)
    lazy = qn.from_axis_angle(axes, angles[:, 0])  # the fix stays lazy
    assert lazy.shape == (6, 4)
    assert_allclose(lazy.compute(), qn.from_axis_angle(np.ones((6, 3)), np.ones(6)))


def test_quaternions_and_lists_of_them_pass_to_module_functions():
    a, b = Quaternion(1.0, 2.0, 3.0, 4.0), Quaternion(0.0, 1.0, 0.0, 0.0)
    stacked = np.stack([a.array, b.array])
    assert_allclose(qn.conj(a), [1.0, -2.0, -3.0, -4.0], rtol=0, atol=0)
    assert_allclose(qn.conj([a, b]), qn.conj(stacked), rtol=0, atol=0)
    assert_allclose(qn.mul(a, (a, b)), qn.mul(a.array, stacked), rtol=0, atol=0)
    assert qn.conj(Quaternion(np.ones((2, 4), np.float32))).dtype == np.float32


def test_the_hint_for_a_scipy_rotation_gives_scipys_rotation():
    from scipy.spatial.transform import Rotation

    r = Rotation.from_rotvec([[0.1, -0.7, 0.4], [1.2, 0.3, -0.2]])
    with pytest.raises(TypeError, match=r"pass qn\.from_xyzw\(r\.as_quat\(\)\)$"):
        qn.rotate(r, [1.0, 2.0, 3.0])
    v = np.array([1.0, 2.0, 3.0])
    assert_allclose(qn.rotate(qn.from_xyzw(r.as_quat()), v), r.apply(v), rtol=0, atol=1e-14)
    one = Rotation.concatenate([r[0], r[1]])
    assert_allclose(qn.from_xyzw(one.as_quat()), qn.from_xyzw(r.as_quat()), rtol=0, atol=0)
