"""rotate and rodrigues: the lecture's worked example and the three equal ways to rotate."""

from __future__ import annotations

import mpmath
import numpy as np
import oracle
import pytest
from hypothesis import given, settings
from numpy.testing import assert_allclose, assert_array_equal
from reference import homogeneous, rodrigues, same_rotation_distance, sandwich, versor
from strategies import (
    angles,
    nonzero_quaternions,
    random_axes,
    random_unit_quaternions,
    unit_axes,
    vectors,
)

import quaternio as qn

X, Y, Z = np.eye(3)

# Identities on one item per example: a few hundred examples say what they can;
# a larger CI budget belongs to the batched fuzzing of the kernels (test_fuzz.py).
identity = settings(max_examples=min(settings().max_examples, 200))


# ---------------------------------------------------------------- the worked example


def test_worked_example_by_rodrigues():
    # x' = 0 x + (1 - 0)(x . z) z + 1 (z cross x) = y
    assert_allclose(qn.rodrigues(X, Z, np.pi / 2), Y, atol=1e-15)


def test_worked_example_by_quaternion_sandwich():
    q = qn.from_axis_angle(Z, np.pi / 2)
    assert_allclose(q, [np.cos(np.pi / 4), 0, 0, np.sin(np.pi / 4)], atol=1e-16)
    assert_allclose(qn.rotate(q, X), Y, atol=1e-15)


def test_worked_example_by_homogeneous_transform():
    h = qn.to_homogeneous(qn.from_axis_angle(Z, np.pi / 2))
    assert_allclose(h @ [1, 0, 0, 1], [0, 1, 0, 1], atol=1e-15)


def test_worked_example_in_degrees():
    assert_allclose(qn.rodrigues(X, Z, 90, degrees=True), Y, atol=1e-15)
    assert_allclose(qn.rotate(qn.from_axis_angle(Z, 90, degrees=True), X), Y, atol=1e-15)


# ---------------------------------------------------------------- three methods agree


@pytest.mark.parametrize(("dtype", "tol"), [(np.float64, 1e-14), (np.float32, 2e-6)])
def test_three_methods_agree_on_random_rotations(rng, dtype, tol):
    n = 5000
    axis = (rng.normal(size=(n, 3)) * rng.uniform(0.1, 10, size=(n, 1))).astype(dtype)
    angle = rng.uniform(-2 * np.pi, 2 * np.pi, size=n).astype(dtype)
    v = rng.normal(size=(n, 3)).astype(dtype)
    by_rodrigues = qn.rodrigues(v, axis, angle)
    q = qn.from_axis_angle(axis, angle)
    by_sandwich = qn.rotate(q, v)
    by_matrix = (qn.to_homogeneous(q) @ np.concatenate([v, np.ones((n, 1), dtype)], -1)[..., None])[
        ..., :3, 0
    ]
    for result in (by_rodrigues, by_sandwich, by_matrix):
        assert result.dtype == dtype
    size = np.linalg.norm(v.astype(np.float64), axis=-1, keepdims=True)
    assert_allclose(by_sandwich, by_rodrigues, rtol=0, atol=tol * size.max())
    assert_allclose(np.abs(by_matrix - by_rodrigues) / size, 0, atol=tol)
    assert_allclose(np.abs(by_sandwich - by_rodrigues) / size, 0, atol=tol)
    # and all three against the lecture's formulas in float64
    exact = rodrigues(v, axis, angle)
    assert_allclose(np.abs(by_rodrigues - exact) / size, 0, atol=tol)
    assert_allclose(np.abs(by_sandwich - sandwich(versor(axis, angle), v)) / size, 0, atol=tol)


@identity
@given(nonzero_quaternions(), vectors)
def test_rotate_is_the_sandwich_product_for_any_nonzero_q(q, v):
    scale = max(float(np.linalg.norm(v)), 1.0)
    assert_allclose(qn.rotate(q, v), sandwich(q, v), rtol=0, atol=64 * np.finfo(float).eps * scale)


@identity
@given(nonzero_quaternions(), vectors)
def test_rotate_equals_the_matrix(q, v):
    scale = max(float(np.linalg.norm(v)), 1.0)
    assert_allclose(
        qn.rotate(q, v), qn.to_matrix(q) @ v, rtol=0, atol=16 * np.finfo(float).eps * scale
    )
    assert_allclose(
        homogeneous(q)[:3, :3] @ v, qn.to_matrix(q) @ v, atol=16 * np.finfo(float).eps * scale
    )


@identity
@given(unit_axes, angles, vectors)
def test_rodrigues_equals_rotation_by_the_versor(axis, angle, v):
    scale = max(float(np.linalg.norm(v)), 1.0)
    expected = qn.rotate(qn.from_axis_angle(axis, angle), v)
    assert_allclose(
        qn.rodrigues(v, axis, angle), expected, rtol=0, atol=32 * np.finfo(float).eps * scale
    )


def test_rotation_preserves_length_and_the_axis(rng):
    axis = random_axes(rng, 1000)
    angle = rng.uniform(-np.pi, np.pi, 1000)
    v = rng.normal(size=(1000, 3))
    q = qn.from_axis_angle(axis, angle)
    assert_allclose(
        np.linalg.norm(qn.rotate(q, v), axis=-1), np.linalg.norm(v, axis=-1), rtol=1e-14
    )
    assert_allclose(qn.rotate(q, axis), axis, atol=1e-15)
    assert_allclose(qn.rodrigues(axis, axis, angle), axis, atol=1e-15)


def test_composition_applies_the_right_factor_first(rng):
    p, q = qn.normalize(rng.normal(size=(2, 50, 4)))
    v = rng.normal(size=(50, 3))
    assert_allclose(qn.rotate(qn.mul(p, q), v), qn.rotate(p, qn.rotate(q, v)), atol=1e-14)


def test_one_quaternion_rotates_many_vectors(rng):
    q = qn.from_axis_angle([1, 2, 3], 0.7)
    v = rng.normal(size=(7, 5, 3))
    assert_allclose(qn.rotate(q, v), v @ qn.to_matrix(q).T, atol=1e-14)


# ---------------------------------------------------------------- rodrigues edge cases


def test_rodrigues_keeps_accuracy_for_tiny_angles():
    # For v = x̂ about û = (x̂ + ẑ)/√2 the z component of v' is (1 − cos θ)/2 exactly:
    # about 2.5e-19 for θ = 1e-9, which 1 − cos θ in floating point rounds to 0.
    theta = 1e-9
    with mpmath.workdps(50):
        exact = float((1 - mpmath.cos(mpmath.mpf(theta))) / 2)
    assert qn.rodrigues(X, [1, 0, 1], theta)[2] == pytest.approx(exact, rel=1e-14)


def test_rodrigues_with_zero_axis_and_zero_angle_is_identity():
    with np.errstate(all="raise"):
        assert_array_equal(qn.rodrigues([1, 2, 3], [0, 0, 0], 0.0), [1, 2, 3])


def test_rodrigues_with_zero_axis_and_nonzero_angle_is_nan():
    with pytest.warns(RuntimeWarning, match="invalid value"):
        assert np.isnan(qn.rodrigues([1, 2, 3], [0, 0, 0], 0.5)).all()


def test_rotate_by_zero_quaternion_is_nan_and_follows_errstate():
    with pytest.warns(RuntimeWarning):
        assert np.isnan(qn.rotate([0, 0, 0, 0], [1, 2, 3])).all()
    with np.errstate(all="raise"), pytest.raises(FloatingPointError):
        qn.rotate([0, 0, 0, 0], [1, 2, 3])


@pytest.mark.parametrize("scale", [1e-300, 1e-200, 1e200, 1e300])
def test_rotate_by_extreme_quaternions(scale):
    q = qn.from_axis_angle(Z, np.pi / 2) * scale
    with np.errstate(over="raise", invalid="raise", divide="raise"):
        assert_allclose(qn.rotate(q, X), Y, atol=1e-15)
        assert_allclose(qn.to_matrix(q) @ X, Y, atol=1e-15)


@pytest.mark.parametrize(
    ("q_scale", "v_scale"), [(1e150, 1e10), (1e-150, 1e-30), (1e100, 1e200), (1e-100, 1e-200)]
)
def test_rotate_intermediates_never_overflow(q_scale, v_scale):
    # A non-unit q is normalized before the product, so |q|² |v| never appears.
    q = qn.from_axis_angle(X, np.pi / 2) * q_scale
    with np.errstate(over="raise", invalid="raise", divide="raise"):
        assert_allclose(qn.rotate(q, Y * v_scale), Z * v_scale, rtol=0, atol=1e-15 * v_scale)


@pytest.mark.parametrize(("q_scale", "v_scale"), [(1e15, 1e10), (1e-14, 1e-16)])
def test_rotate_intermediates_never_overflow_in_float32(q_scale, v_scale):
    q = (qn.from_axis_angle(X, np.pi / 2) * q_scale).astype(np.float32)
    v = (Y * v_scale).astype(np.float32)
    with np.errstate(over="raise", invalid="raise", divide="raise"):
        assert_allclose(qn.rotate(q, v), Z * v_scale, rtol=0, atol=1e-6 * v_scale)


def test_valid_input_raises_no_floating_point_flag(rng):
    q = rng.normal(size=(1000, 4))
    v = rng.normal(size=(1000, 3))
    with np.errstate(all="raise"):
        qn.rotate(q, v)
        qn.rodrigues(v, v[::-1], rng.normal(size=1000))


# ---------------------------------------------------------------- slerp


def angle_between(p, q):
    """The rotation angle of p⁻¹ q for unit p, q: 2 atan2(‖u‖, |w|)."""
    d = qn.mul(qn.conj(p), q)
    return 2 * np.arctan2(np.linalg.norm(d[..., 1:], axis=-1), np.abs(d[..., 0]))


def test_slerp_endpoints_and_unit_result(rng):
    p, q = random_unit_quaternions(rng, 300), random_unit_quaternions(rng, 300)
    assert_allclose(qn.slerp(p, q, 0.0), p, atol=4e-16)
    assert same_rotation_distance(qn.slerp(p, q, 1.0), q).max() < 4e-16
    t = rng.uniform(-1, 2, 300)
    assert_allclose(np.linalg.norm(qn.slerp(p, q, t), axis=-1), 1, rtol=2e-15)


def test_slerp_turns_at_a_constant_rate_on_the_shorter_arc(rng):
    p, q = random_unit_quaternions(rng, 300), random_unit_quaternions(rng, 300)
    total = angle_between(p, q)  # in [0, π]: the shorter way round
    for t in (0.1, 0.25, 0.5, 0.9):
        r = qn.slerp(p, q, t)
        assert_allclose(angle_between(p, r), t * total, atol=1e-13)
        assert_allclose(angle_between(r, q), (1 - t) * total, atol=1e-13)


def test_slerp_is_the_lectures_geodesic():
    # Halfway from the identity to 90° about z is 45° about z, for q and for -q.
    q = versor(Z, np.pi / 2)
    assert_allclose(qn.slerp([1, 0, 0, 0], q, 0.5), versor(Z, np.pi / 4), atol=4e-16)
    assert_allclose(qn.slerp([1, 0, 0, 0], -q, 0.5), versor(Z, np.pi / 4), atol=4e-16)


def test_slerp_normalizes_its_inputs(rng):
    p, q = random_unit_quaternions(rng, 100), random_unit_quaternions(rng, 100)
    t = rng.uniform(0, 1, 100)
    scaled = qn.slerp(p * 1e200, q * 1e-200, t)
    assert_allclose(scaled, qn.slerp(p, q, t), atol=1e-15)


@pytest.mark.parametrize("ulps", [0, 1, 4, 1000, 10**6])
@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_slerp_of_nearly_equal_rotations_is_accurate(ulps, dtype):
    # q is p with its z component moved by `ulps` steps of its own spacing: the
    # same quaternion (0), the nearest distinct one (1), and on to rotations
    # about 1e-11 (float64) or 1e-2 (float32) apart. For the nearest, p·q rounds
    # to 1 and Ω is at the limit of resolution. The oracle interpolates the float
    # inputs exactly.
    p = versor([0.6, 0.0, 0.8], 0.3).astype(dtype)
    q = p.copy()
    q[3] = p[3] + ulps * np.spacing(p[3])
    if ulps:  # distinct rotations, even after correctly rounded normalization
        assert not np.array_equal(
            oracle.rounded(oracle.normalize(p), dtype), oracle.rounded(oracle.normalize(q), dtype)
        )
    for t in (0.25, 0.5, 1.5):
        got = qn.slerp(p, q, dtype(t))
        assert oracle.ulp_error(got, oracle.slerp(p, q, t), dtype) <= 4


def test_slerp_of_the_zero_quaternion_is_nan_with_a_warning():
    with pytest.warns(RuntimeWarning, match="invalid"):
        assert np.isnan(qn.slerp([0.0, 0, 0, 0], [1.0, 0, 0, 0], 0.5)).all()
    assert np.isnan(qn.slerp([1.0, 0, 0, 0], [1.0, 0, 0, 0], np.nan)).all()
