"""integrate and angular_velocity: against SciPy's composition and rotation
vectors, exactness of a step, the two frames, small rotations, and bad input."""

from __future__ import annotations

import mpmath
import numpy as np
import oracle
import pytest
from numpy.testing import assert_allclose
from reference import same_rotation_distance, scipy_rotation
from strategies import random_unit_quaternions

import quaternio as qn


def test_integrate_against_scipys_composition(rng):
    from scipy.spatial.transform import Rotation

    q = random_unit_quaternions(rng, (1000,))
    omega = rng.normal(size=(1000, 3))
    dt = rng.uniform(0.01, 2, 1000)
    step = Rotation.from_rotvec(omega * dt[:, None])
    body = qn.from_xyzw((scipy_rotation(q) * step).as_quat())
    world = qn.from_xyzw((step * scipy_rotation(q)).as_quat())
    assert same_rotation_distance(qn.integrate(q, omega, dt), body).max() < 1e-14
    assert same_rotation_distance(qn.integrate(q, omega, dt, "world"), world).max() < 1e-14


def test_a_constant_rate_integrates_exactly_in_any_number_of_steps(rng):
    q = random_unit_quaternions(rng, (50,))
    omega = rng.normal(size=(50, 3))
    for frame in ("body", "world"):
        stepped = q
        for _ in range(64):
            stepped = qn.integrate(stepped, omega, 1 / 64, frame)
        assert same_rotation_distance(stepped, qn.integrate(q, omega, 1.0, frame)).max() < 1e-13


def test_integrate_keeps_the_norm(rng):
    q = random_unit_quaternions(rng, (100,)) * rng.uniform(0.1, 10, (100, 1))
    r = qn.integrate(q, rng.normal(size=(100, 3)), 0.3)
    assert_allclose(np.linalg.norm(r, axis=-1), np.linalg.norm(q, axis=-1), rtol=1e-15)


def test_angular_velocity_inverts_integrate(rng):
    q = random_unit_quaternions(rng, (2000,))
    direction = rng.normal(size=(2000, 3))
    direction /= np.linalg.norm(direction, axis=-1, keepdims=True)
    dt = rng.uniform(0.01, 3, 2000)
    speed = rng.uniform(0, 0.999 * np.pi, 2000) / dt  # ‖ω‖ dt < π
    omega = direction * speed[:, None]
    for frame in ("body", "world"):
        back = qn.angular_velocity(q, qn.integrate(q, omega, dt, frame), dt, frame)
        assert_allclose(back, omega, atol=1e-13 / dt.min())


def test_angular_velocity_against_scipys_rotation_vectors(rng):
    q0, q1 = random_unit_quaternions(rng, (2, 1000)) * rng.uniform(0.1, 10, (2, 1000, 1))
    dt = rng.uniform(0.1, 2, 1000)
    body = (scipy_rotation(q0).inv() * scipy_rotation(q1)).as_rotvec() / dt[:, None]
    world = (scipy_rotation(q1) * scipy_rotation(q0).inv()).as_rotvec() / dt[:, None]
    assert_allclose(qn.angular_velocity(q0, q1, dt), body, atol=1e-14 / 0.1)
    assert_allclose(qn.angular_velocity(q0, q1, dt, frame="world"), world, atol=1e-14 / 0.1)


def test_the_world_rate_is_the_body_rate_turned_by_q0(rng):
    q0, q1 = random_unit_quaternions(rng, (2, 500))
    body = qn.angular_velocity(q0, q1, 0.5)
    assert_allclose(qn.angular_velocity(q0, q1, 0.5, "world"), qn.rotate(q0, body), atol=1e-14)


def test_angular_velocity_ignores_signs_and_norms(rng):
    q0, q1 = random_unit_quaternions(rng, (2, 300))
    omega = qn.angular_velocity(q0, q1, 0.25)
    assert_allclose(qn.angular_velocity(-3 * q0, 0.5 * q1, 0.25), omega, atol=1e-14)
    assert_allclose(qn.angular_velocity(q0, -q1, 0.25), omega, atol=1e-14)


def test_a_slow_rotation_sampled_fast_keeps_its_relative_accuracy(rng):
    # q1 = q0 turned by 1e-12 radians: the Hamilton product q0⁻¹ q1 would keep
    # only its absolute accuracy, about 1e-16, so 1e-4 of the rotation vector.
    q0 = random_unit_quaternions(rng, (100,))
    small = rng.normal(size=(100, 3)) * 1e-12
    q1 = qn.integrate(q0, small, 1.0)
    for i in range(100):
        exact = oracle.angular_velocity(q0[i], q1[i], 1.0)
        got = qn.angular_velocity(q0[i], q1[i], 1.0)
        with mpmath.workdps(oracle.DPS):
            error = max(abs(mpmath.mpf(float(g)) - e) for g, e in zip(got, exact, strict=True))
            size = max(abs(e) for e in exact)
        assert error < 1e-15 * size


def test_bad_frames_are_refused():
    q = [1.0, 0, 0, 0]
    for frame in ("Body", "inertial", 1, None):
        with pytest.raises(ValueError, match=r"frame must be 'body' or 'world'; got"):
            qn.integrate(q, [0, 0, 1], 1.0, frame)  # type: ignore[arg-type]
        with pytest.raises(ValueError, match="frame"):
            qn.angular_velocity(q, q, 1.0, frame=frame)  # type: ignore[arg-type]


def test_degenerate_input_warns():
    identity = [1.0, 0, 0, 0]
    with pytest.warns(RuntimeWarning, match="invalid value"):
        assert np.isnan(qn.angular_velocity([0.0, 0, 0, 0], identity, 1.0)).all()
    with pytest.warns(RuntimeWarning, match="divide by zero"):
        r = qn.angular_velocity(identity, qn.from_axis_angle([1, 2, 3], 0.5), 0.0)
    assert np.all(r == np.inf)
    with pytest.raises(ValueError, match="omega"):
        qn.integrate(identity, [0, 1], 1.0)


def test_quaternion_methods_call_the_functions(rng):
    q0 = random_unit_quaternions(rng, (4,))
    omega = rng.normal(size=(4, 3))
    q1 = qn.Quaternion(q0).integrate(omega, 0.5, "world")
    assert_allclose(q1.array, qn.integrate(q0, omega, 0.5, "world"))
    assert_allclose(
        qn.Quaternion(q0).angular_velocity(q1, 0.5, "world"),
        qn.angular_velocity(q0, q1.array, 0.5, "world"),
    )
