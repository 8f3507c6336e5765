"""Against SciPy's Rotation, an independent implementation, through from_xyzw / to_xyzw."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose
from reference import same_rotation_distance
from strategies import random_axes, random_unit_quaternions

import quaternio as qn

Rotation = pytest.importorskip("scipy.spatial.transform").Rotation
N = 2000


def as_rotation(q):
    return Rotation.from_quat(qn.to_xyzw(q))


def test_mul_is_composition(rng):
    p, q = random_unit_quaternions(rng, N), random_unit_quaternions(rng, N)
    expected = qn.from_xyzw((as_rotation(p) * as_rotation(q)).as_quat())
    assert same_rotation_distance(qn.mul(p, q), expected).max() < 1e-14


def test_rotate_is_apply(rng):
    q, v = random_unit_quaternions(rng, N), rng.normal(size=(N, 3))
    assert_allclose(qn.rotate(q, v), as_rotation(q).apply(v), atol=1e-14)


def test_to_matrix_is_as_matrix(rng):
    q = random_unit_quaternions(rng, N)
    assert_allclose(qn.to_matrix(q), as_rotation(q).as_matrix(), atol=1e-15)


def test_from_matrix_is_from_matrix(rng):
    m = Rotation.random(N, random_state=1).as_matrix()
    expected = qn.from_xyzw(Rotation.from_matrix(m).as_quat())
    assert same_rotation_distance(qn.from_matrix(m), expected).max() < 1e-14


def test_from_matrix_near_pi_matches_scipy(rng):
    axis = random_axes(rng, N)
    rotvec = axis * (np.pi - rng.uniform(0, 1e-7, size=(N, 1)))
    m = Rotation.from_rotvec(rotvec).as_matrix()
    expected = qn.from_xyzw(Rotation.from_matrix(m).as_quat())
    assert same_rotation_distance(qn.from_matrix(m), expected).max() < 1e-14


def test_from_axis_angle_is_from_rotvec(rng):
    axis, angle = random_axes(rng, N), rng.uniform(-np.pi, np.pi, N)
    expected = qn.from_xyzw(Rotation.from_rotvec(axis * angle[:, None]).as_quat())
    assert same_rotation_distance(qn.from_axis_angle(axis, angle), expected).max() < 1e-15


def test_to_axis_angle_is_as_rotvec(rng):
    q = random_unit_quaternions(rng, N)
    axis, angle = qn.to_axis_angle(q)
    assert_allclose(axis * angle[:, None], as_rotation(q).as_rotvec(), atol=1e-13)


def test_from_rotvec_is_from_rotvec(rng):
    rotvec = rng.normal(size=(N, 3)) * rng.uniform(0, 3, size=(N, 1))
    expected = qn.from_xyzw(Rotation.from_rotvec(rotvec).as_quat())
    assert same_rotation_distance(qn.from_rotvec(rotvec), expected).max() < 1e-15


def test_to_rotvec_is_as_rotvec(rng):
    q = random_unit_quaternions(rng, N)
    assert_allclose(qn.to_rotvec(q), as_rotation(q).as_rotvec(), atol=1e-13)


def test_slerp_is_scipy_slerp(rng):
    slerp = pytest.importorskip("scipy.spatial.transform").Slerp
    p, q = random_unit_quaternions(rng, N), random_unit_quaternions(rng, N)
    t = rng.uniform(0, 1, N)
    expected = np.array(
        [
            slerp([0.0, 1.0], Rotation.from_quat(qn.to_xyzw(np.stack([a, b]))))(s).as_quat()
            for a, b, s in zip(p[:200], q[:200], t[:200], strict=True)
        ]
    )
    got = qn.slerp(p[:200], q[:200], t[:200])
    assert same_rotation_distance(got, qn.from_xyzw(expected)).max() < 1e-13


def test_degrees_match(rng):
    axis = random_axes(rng, 100)
    degrees = rng.uniform(-180, 180, 100)
    expected = qn.from_xyzw(Rotation.from_rotvec(axis * degrees[:, None], degrees=True).as_quat())
    got = qn.from_axis_angle(axis, degrees, degrees=True)
    assert same_rotation_distance(got, expected).max() < 1e-15
