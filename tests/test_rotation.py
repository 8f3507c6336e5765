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


@pytest.mark.parametrize(
    "axis",
    [
        [3e-300, -4e-300, 1e-300],
        [5e-320, 0, -2e-320],  # subnormal
        [1e300, 2e300, -2e300],
        [1.7e308, -1.7e308, 1.7e308],  # ‖axis‖² and ‖axis‖ beyond DBL_MAX
        [1, 1e-200, -1e-180],  # components far apart
        [1e150, -3e149, 2e149],  # inside the range that needs no rescaling for a norm
        [2e-154, 1e-154, -3e-154],
    ],
)
@pytest.mark.parametrize("angle", [2.1, 1e-5, 1e-150])
def test_rodrigues_takes_any_axis_length(axis, angle):
    # Only the axis's direction counts, however far its length is from 1: no
    # overflow, and no underflow but where the exact product of two components
    # (u_y u_z of the axis with components far apart) lies below the range.
    v = [0.3, -1.2, 2.0]
    underflow = "ignore" if axis[1] == 1e-200 or angle == 1e-150 else "raise"
    with np.errstate(over="raise", invalid="raise", divide="raise", under=underflow):
        got = qn.rodrigues(v, axis, angle)
    assert oracle.ulp_error(got, oracle.rodrigues(v, axis, angle), np.float64) <= 4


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


# ---------------------------------------------------------------- from_two_vectors

Rotation = pytest.importorskip("scipy.spatial.transform").Rotation
stats = pytest.importorskip("scipy.stats")


def unit_rows(v):
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def exact_angle(a, b):
    """The angle between the float vectors a and b at 50 digits: atan2(‖a × b‖, a·b)."""
    with mpmath.workdps(50):
        a, b = [mpmath.mpf(float(x)) for x in a], [mpmath.mpf(float(x)) for x in b]
        return mpmath.atan2(mpmath.norm(oracle.cross(a, b)), oracle.dot(a, b))


def exact_normal(a, b):
    """(a × b) / ‖a × b‖ at 50 digits, rounded to float64."""
    with mpmath.workdps(50):
        a, b = [mpmath.mpf(float(x)) for x in a], [mpmath.mpf(float(x)) for x in b]
        n = oracle.cross(a, b)
        return np.array([float(c / mpmath.norm(n)) for c in n])


def test_from_two_vectors_takes_a_onto_b(rng):
    a = rng.normal(size=(500, 3)) * 10.0 ** rng.uniform(-5, 5, (500, 1))
    b = rng.normal(size=(500, 3)) * 10.0 ** rng.uniform(-5, 5, (500, 1))
    q = qn.from_two_vectors(a, b)
    assert_allclose(np.linalg.norm(q, axis=-1), 1, rtol=1e-15)
    assert_allclose(qn.rotate(q, unit_rows(a)), unit_rows(b), atol=1e-15)
    # the axis is perpendicular to both: the shortest arc, in the plane of a and b
    u = q[:, 1:]
    assert np.abs(np.sum(u * unit_rows(a), axis=-1)).max() < 1e-15
    assert np.abs(np.sum(u * unit_rows(b), axis=-1)).max() < 1e-15
    assert (q[:, 0] >= 0).all()  # θ ≤ π: cos θ/2 ≥ 0


def test_from_two_vectors_in_float32(rng):
    a, b = rng.normal(size=(2, 300, 3)).astype(np.float32)
    q = qn.from_two_vectors(a, b)
    assert q.dtype == np.float32
    assert_allclose(qn.rotate(q, unit_rows(a).astype(np.float32)), unit_rows(b), atol=2e-6)


def test_from_two_vectors_turns_by_the_angle_between_them(rng):
    a, b = rng.normal(size=(2, 100, 3))
    got = qn.angle(qn.from_two_vectors(a, b))
    expected = [float(exact_angle(x, y)) for x, y in zip(a, b, strict=True)]
    assert_allclose(got, expected, rtol=1e-15, atol=0)


def test_from_two_vectors_is_scipys_align_vectors_for_one_pair(rng):
    a, b = rng.normal(size=(2, 200, 3))
    for x, y, q in zip(a, b, qn.from_two_vectors(a, b), strict=True):
        rotation, _ = Rotation.align_vectors([y], [x])  # the R with y ≈ R x
        assert same_rotation_distance(q, qn.from_xyzw(rotation.as_quat())) < 1e-14


@pytest.mark.parametrize("delta", [1e-8, 1e-12, 1e-14, 1e-15])
def test_from_two_vectors_stays_accurate_when_b_is_nearly_minus_a(rng, delta):
    # b = −a turned by about delta: θ = π − delta. The axis is a × b, which the
    # float inputs fix exactly; the exact angle and normal come from mpmath.
    a = rng.normal(size=(20, 3))
    b = -a + delta * np.cross(a, rng.normal(size=(20, 3)))
    q = qn.from_two_vectors(a, b)
    for x, y, got in zip(a, b, q, strict=True):
        theta = exact_angle(x, y)
        with mpmath.workdps(50):
            cos_half = float(mpmath.cos(theta / 2))  # the sine of (π − θ)/2
        assert cos_half > 0  # the rounded inputs are not antiparallel
        assert abs(got[0] - cos_half) <= 4 * np.spacing(cos_half)
        assert abs(float(qn.angle(got)) - float(theta)) <= 4e-16
        assert_allclose(unit_rows(got[1:]), exact_normal(x, y), atol=4e-16)
    if delta <= 1e-12:
        # ... where the textbook q = normalize(1 + â·b̂, â × b̂) has nothing left of w
        ua, ub = unit_rows(a), unit_rows(b)
        naive = qn.normalize(
            np.concatenate([1 + np.sum(ua * ub, -1, keepdims=True), np.cross(ua, ub)], -1)
        )
        with mpmath.workdps(50):
            cos_half = np.array(
                [float(mpmath.cos(exact_angle(x, y) / 2)) for x, y in zip(a, b, strict=True)]
            )
        assert (np.abs(naive[:, 0] - cos_half) > 10 * cos_half).any()


def test_from_two_vectors_of_parallel_vectors_is_the_identity():
    for a, b in [(X, X), ([1, 2, 3], [2, 4, 6]), ([-1e300, 0, 5e299], [-2.0, 0, 1.0])]:
        assert_array_equal(np.abs(qn.from_two_vectors(a, b)), [1, 0, 0, 0])  # exactly


@pytest.mark.parametrize(
    ("a", "axis"),
    [
        (X, Z),  # |a| smallest along y (first of y, z): x × y = z
        (-X, Z),
        (Y, Z),  # smallest along x: y × x = −z, made positive
        (-Y, Z),
        (Z, Y),  # smallest along x: z × x = y
        (-Z, Y),
        ([1.0, 2.0, 3.0], [0.0, 3.0, -2.0] / np.sqrt(13)),  # smallest along x: a × x
        ([3.0, -1.0, 2.0], [2.0, 0.0, -3.0] / np.sqrt(13)),  # along y: a × y = (−2, 0, 3), turned
        ([-1.0, 2.0, 0.5], [2.0, 1.0, 0.0] / np.sqrt(5)),  # along z: a × z = (2, 1, 0)
    ],
)
def test_from_two_vectors_of_antiparallel_vectors_is_the_documented_half_turn(a, axis):
    a = np.asarray(a)
    for scale in (1.0, 2.0**-1000, 2.0**1000):  # exact scalings: still antiparallel
        q = qn.from_two_vectors(a * scale, -3 * a)
        assert q[0] == 0
        assert_allclose(q[1:], axis, atol=1e-16)
        assert abs(np.dot(q[1:], a)) < 1e-15
        assert_allclose(qn.rotate(q, a), -a, atol=1e-15)


@pytest.mark.parametrize("scale", [1e-300, 1e-160, 1e160, 1e300])
def test_from_two_vectors_of_extreme_vectors(rng, scale):
    a, b = rng.normal(size=(2, 50, 3))
    expected = qn.from_two_vectors(a, b)
    assert_allclose(qn.from_two_vectors(a * scale, b), expected, atol=4e-16)
    assert_allclose(qn.from_two_vectors(a * scale, b * scale), expected, atol=4e-16)
    assert_allclose(qn.from_two_vectors(a * scale, b / scale), expected, atol=4e-16)


def test_from_two_vectors_of_a_zero_or_infinite_vector_is_nan_with_a_warning():
    for a, b in [(np.zeros(3), X), (X, np.zeros(3)), ([np.inf, 0, 0], X), (X, [1, -np.inf, 0])]:
        with pytest.warns(RuntimeWarning, match="invalid"):
            assert np.isnan(qn.from_two_vectors(a, b)).all()
    with np.errstate(all="raise"):  # NaN propagates quietly
        assert np.isnan(qn.from_two_vectors([np.nan, 0, 0], X)).all()


# ---------------------------------------------------------------- look_at


def glu_look_at(eye, center, up):
    """gluLookAt's view matrix, as its manual page writes it."""
    f = unit_rows(np.subtract(center, eye))
    s = unit_rows(np.cross(f, unit_rows(up)))
    u = np.cross(s, f)
    m = np.eye(4)
    m[0, :3], m[1, :3], m[2, :3] = s, u, -f
    return m @ np.block([[np.eye(3), -np.reshape(eye, (3, 1))], [np.zeros((1, 3)), 1]])


def test_look_at_is_the_inverse_of_glu_look_at(rng):
    for _ in range(200):
        eye, center, up = rng.normal(size=(3, 3))
        q = qn.look_at(center - eye, up)  # OpenGL's camera: −z forward, y up
        camera_to_world = glu_look_at(eye, center, up)[:3, :3].T
        assert_allclose(qn.to_matrix(q), camera_to_world, atol=2e-15)


def test_look_at_with_z_forward(rng):
    # +z forward, y up (Unity, and a right-handed x = y × z): columns x, y, z of R
    # are u × f, u, f with f the forward direction and u up's part perpendicular to it.
    forward, up = rng.normal(size=(2, 200, 3))
    q = qn.look_at(forward, up, forward_axis=[0, 0, 1], up_axis=[0, 1, 0])
    f = unit_rows(forward)
    u = unit_rows(up - np.sum(up * f, -1, keepdims=True) * f)
    expected = np.stack([np.cross(u, f), u, f], axis=-1)
    assert_allclose(qn.to_matrix(q), expected, atol=2e-15)


def test_look_at_takes_the_axes_where_promised(rng):
    forward, up = rng.normal(size=(2, 300, 3)) * 10.0 ** rng.uniform(-3, 3, (2, 300, 1))
    forward_axis = rng.normal(size=(300, 3))
    up_axis = np.cross(forward_axis, rng.normal(size=(300, 3)))  # perpendicular to it
    q = qn.look_at(forward, up, forward_axis, up_axis)
    f = unit_rows(forward)
    assert_allclose(qn.rotate(q, unit_rows(forward_axis)), f, atol=2e-15)
    # up_axis goes into the half-plane of forward and up, on up's side
    r = qn.rotate(q, unit_rows(up_axis))
    assert np.abs(np.sum(r * f, -1)).max() < 2e-15
    assert_allclose(np.cross(f, r), unit_rows(np.cross(f, up)), atol=2e-15)
    assert (np.sum(r * up, -1) > 0).all()
    # right-handed: the body's side axis forward_axis × up_axis goes to f × r
    side = qn.rotate(q, unit_rows(np.cross(forward_axis, up_axis)))
    assert_allclose(side, np.cross(f, r), atol=2e-15)
    assert_allclose(np.linalg.det(qn.to_matrix(q)), 1, atol=1e-14)


def test_look_at_defaults_are_opengls_and_keep_float32(rng):
    forward, up = rng.normal(size=(2, 20, 3))
    assert_array_equal(qn.look_at(forward, up), qn.look_at(forward, up, [0, 0, -1], [0, 1, 0]))
    assert qn.look_at(forward.astype(np.float32), up.astype(np.float32)).dtype == np.float32
    # looking down −z with y up is no rotation
    assert_array_equal(qn.look_at([0, 0, -5], [0, 2, 0]), [1, 0, 0, 0])


def test_look_at_counts_up_axis_by_its_part_perpendicular_to_forward_axis(rng):
    forward, up = rng.normal(size=(2, 20, 3))
    tilted = qn.look_at(forward, up, [0, 0, -1], [0, 1, 0.75])
    assert_allclose(tilted, qn.look_at(forward, up), atol=1e-15)


def test_look_at_of_degenerate_frames_is_nan_with_a_warning():
    cases = [
        ([1, 2, 3], [2, 4, 6], None, None),  # up parallel to forward
        ([1, 2, 3], [-1, -2, -3], None, None),
        ([0, 0, 0], [0, 1, 0], None, None),  # no forward
        ([1, 0, 0], [0, 0, 0], None, None),  # no up
        ([np.inf, 0, 0], [0, 1, 0], None, None),
        ([1, 0, 0], [0, 1, 0], [0, 1, 0], [0, 2, 0]),  # up_axis parallel to forward_axis
    ]
    for forward, up, forward_axis, up_axis in cases:
        with pytest.warns(RuntimeWarning, match="invalid"):
            assert np.isnan(qn.look_at(forward, up, forward_axis, up_axis)).all()
    with np.errstate(all="raise"):
        assert np.isnan(qn.look_at([np.nan, 0, 1], [0, 1, 0])).all()


# ---------------------------------------------------------------- angle, angle_between


def test_angle_is_scipys_magnitude(rng):
    q = random_unit_quaternions(rng, 1000)
    assert_allclose(qn.angle(q), Rotation.from_quat(qn.to_xyzw(q)).magnitude(), atol=1e-15)
    assert_array_equal(qn.angle(q), qn.angle(-q))
    assert_allclose(qn.angle(q * 1e-200), qn.angle(q), rtol=1e-15)
    assert_allclose(qn.angle(q, degrees=True), np.rad2deg(qn.angle(q)), rtol=1e-15)


def test_angle_keeps_tiny_and_near_half_turn_angles():
    for theta in (1e-300, 1e-20, 1e-8, np.pi - 1e-8, np.pi):
        q = oracle.rounded(oracle.from_axis_angle([1, 2, 3], theta), np.float64)
        assert oracle.ulp_error(qn.angle(q), oracle.angle(q), np.float64) <= 2


def test_angle_of_zero_is_nan_with_a_warning():
    with pytest.warns(RuntimeWarning, match="invalid"):
        assert np.isnan(qn.angle([0.0, 0, 0, 0]))
    assert qn.angle([5.0, 0, 0, 0]) == 0


def test_angle_between_is_scipys(rng):
    p, q = random_unit_quaternions(rng, 1000), random_unit_quaternions(rng, 1000)
    rp, rq = Rotation.from_quat(qn.to_xyzw(p)), Rotation.from_quat(qn.to_xyzw(q))
    assert_allclose(qn.angle_between(p, q), (rp.inv() * rq).magnitude(), atol=2e-15)


def test_angle_between_is_a_metric_on_rotations(rng):
    p, q, r = (random_unit_quaternions(rng, 500) for _ in range(3))
    d = qn.angle_between(p, q)
    assert ((d >= 0) & (d <= np.pi)).all()
    assert_allclose(qn.angle_between(q, p), d, atol=1e-15)
    assert_allclose(qn.angle_between(-3 * p, q / 7), d, atol=1e-15)  # of the rotations
    assert (qn.angle_between(p, q) <= qn.angle_between(p, r) + qn.angle_between(r, q) + 1e-14).all()
    assert_array_equal(qn.angle_between(p, p), 0)
    assert_array_equal(qn.angle_between(p, -p), 0)
    # the rotation from p to p·d is d, by its angle
    d = qn.from_axis_angle(random_axes(rng, 500), rng.uniform(0, np.pi, 500))
    assert_allclose(qn.angle_between(p, qn.mul(p, d)), qn.angle(d), atol=2e-15)


@pytest.mark.parametrize("theta", [1e-5, 1e-10, 1e-14])
def test_angle_between_nearly_equal_rotations_keeps_relative_accuracy(rng, theta):
    # The exact angle between the float inputs, from mpmath. Through the plain
    # Hamilton product the vector part is rounded to about 1e-16, all of a 1e-14 angle.
    p = random_unit_quaternions(rng, 30) * 10.0 ** rng.uniform(-3, 3, (30, 1))
    q = qn.mul(p, qn.from_axis_angle(random_axes(rng, 30), theta))
    got = qn.angle_between(p, q)
    for a, b, g in zip(p, q, got, strict=True):
        assert oracle.ulp_error(g, oracle.angle_between(a, b), np.float64) <= 4


def test_angle_between_of_zero_is_nan_with_a_warning():
    with pytest.warns(RuntimeWarning, match="invalid"):
        assert np.isnan(qn.angle_between([0.0, 0, 0, 0], [1.0, 0, 0, 0]))
    with pytest.warns(RuntimeWarning, match="invalid"):
        assert np.isnan(qn.angle_between([1.0, 0, 0, 0], [np.inf, 0, 0, 0]))
    with np.errstate(all="raise"):
        assert np.isnan(qn.angle_between([1.0, np.nan, 0, 0], [1.0, 0, 0, 0]))


# ---------------------------------------------------------------- approx_equal


def test_approx_equal_is_scipys(rng):
    p = random_unit_quaternions(rng, 400)
    d = qn.from_axis_angle(random_axes(rng, 400), 10.0 ** rng.uniform(-10, 0, 400))
    q = qn.mul(p, d)
    rp, rq = Rotation.from_quat(qn.to_xyzw(p)), Rotation.from_quat(qn.to_xyzw(q))
    for atol, degrees in [(None, False), (1e-6, False), (1e-3, True), (0.5, False), (20, True)]:
        got = qn.approx_equal(p, q, atol, degrees=degrees)
        assert got.dtype == np.bool_
        assert_array_equal(got, rp.approx_equal(rq, atol, degrees=degrees))


def test_approx_equal_compares_rotations_strictly():
    q = qn.from_axis_angle([1, 2, 3], 0.25)
    assert qn.approx_equal(q, -2 * q)
    assert qn.approx_equal(q, q)
    assert type(qn.approx_equal(q, q)) is np.bool_
    assert not qn.approx_equal(q, q, 0.0)  # angle < atol, as SciPy: nothing is below 0
    near = qn.from_axis_angle([0, 0, 1], 0.5e-8)
    assert qn.approx_equal(near, [1, 0, 0, 0])  # the default: 1e-8 radians
    assert not qn.approx_equal(qn.from_axis_angle([0, 0, 1], 2e-8), [1, 0, 0, 0])
    assert qn.approx_equal(near, [1, 0, 0, 0], degrees=True)  # still 1e-8 radians
    turn = qn.from_axis_angle([0, 0, 1], 10, degrees=True)
    assert_array_equal(
        qn.approx_equal(turn, [1, 0, 0, 0], [9, 11, -1, np.inf], degrees=True),
        [False, True, False, True],
    )
    assert qn.approx_equal(turn.astype(np.float32), [1, 0, 0, 0], 0.2).dtype == np.bool_


def test_approx_equal_with_nan_is_false():
    with np.errstate(all="raise"):
        assert not qn.approx_equal([np.nan, 0, 0, 0], [1.0, 0, 0, 0])
        assert not qn.approx_equal([1.0, 0, 0, 0], [1.0, 0, 0, 0], np.nan)
    with pytest.warns(RuntimeWarning, match="invalid"):  # the zero quaternion is no rotation
        assert not qn.approx_equal([0.0, 0, 0, 0], [0.0, 0, 0, 0], np.inf)


def test_approx_equal_bad_input_names_the_argument():
    with pytest.raises(ValueError, match=r"^p, q and atol do not broadcast together"):
        qn.approx_equal([[1, 0, 0, 0]] * 2, [1, 0, 0, 0], [0.1, 0.2, 0.3])
    with pytest.raises(TypeError, match=r"^atol must hold real numbers"):
        qn.approx_equal([1, 0, 0, 0], [1, 0, 0, 0], "0.1")
    with pytest.raises(ValueError, match=r"^q must have shape"):
        qn.approx_equal([1, 0, 0, 0], [1, 0, 0])


# ---------------------------------------------------------------- random, identity


def test_random_shapes_and_dtypes():
    assert qn.random().shape == (4,)
    assert qn.random(5).shape == (5, 4)
    assert qn.random((2, 3)).shape == (2, 3, 4)
    assert qn.random(np.int64(2)).shape == (2, 4)
    assert qn.random(0).shape == (0, 4)
    for dtype in (np.float32, np.float64, "float32", np.dtype(np.float64)):
        q = qn.random(100, rng=1, dtype=dtype)
        assert q.dtype == np.dtype(dtype)
        tol = 1e-6 if q.dtype == np.float32 else 1e-15
        assert_allclose(np.linalg.norm(q.astype(float), axis=-1), 1, rtol=tol)


def test_random_is_reproducible():
    assert_array_equal(qn.random(10, rng=42), qn.random(10, rng=42))
    assert_array_equal(qn.random(10, rng=np.random.default_rng(42)), qn.random(10, rng=42))
    assert_array_equal(qn.random(10, rng=np.uint8(42)), qn.random(10, rng=42))
    generator = np.random.default_rng(42)
    first, second = qn.random(10, rng=generator), qn.random(10, rng=generator)  # advanced
    assert not np.array_equal(first, second)
    assert not np.array_equal(qn.random(10, rng=42), qn.random(10, rng=43))
    assert not np.array_equal(qn.random(10), qn.random(10))  # fresh entropy
    assert_array_equal(qn.random(10, 7, np.float32), qn.random(10, 7, np.float32))


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_random_is_uniform_on_so3(dtype):
    # Haar measure: the angle has the CDF (θ − sin θ)/π, the axis is uniform on the
    # sphere (its z component uniform on [−1, 1], Archimedes; its azimuth uniform).
    n = 50_000
    q = qn.random(n, rng=2024, dtype=dtype).astype(np.float64)
    theta = qn.angle(q)
    assert stats.kstest(theta, lambda t: (t - np.sin(t)) / np.pi).pvalue > 0.01
    axis, _ = qn.to_axis_angle(q)
    assert stats.kstest(axis[:, 2], stats.uniform(-1, 2).cdf).pvalue > 0.01
    azimuth = np.arctan2(axis[:, 1], axis[:, 0])
    assert stats.kstest(azimuth, stats.uniform(-np.pi, 2 * np.pi).cdf).pvalue > 0.01
    # ... and the test can tell: an angle uniform on [0, π] is far from it
    assert stats.kstest(np.linspace(0, np.pi, n), lambda t: (t - np.sin(t)) / np.pi).pvalue < 1e-6
    # as drawn, not made canonical: w has either sign
    assert 0.45 < np.mean(q[:, 0] < 0) < 0.55


def test_random_bad_arguments_are_named():
    for bad in ("seed", 1.5, np.random.RandomState(0), [1, 2], True):
        with pytest.raises(
            TypeError, match=r"^rng must be None, an int seed or a numpy\.random\.Generator; got"
        ):
            qn.random(rng=bad)
    with pytest.raises(ValueError, match=r"^rng must be a non-negative int seed; got -1$"):
        qn.random(rng=-1)
    for bad in (np.float16, np.int64, complex, "f16", "no such dtype", [1]):
        with pytest.raises(ValueError, match=r"^dtype must be float32 or float64; got"):
            qn.random(dtype=bad)
    for bad in (1.5, "3", (2, 1.0), True, (2, True), None):
        with pytest.raises(TypeError, match=r"^shape must be an int or a tuple of ints; got"):
            qn.random(bad)
    with pytest.raises(ValueError, match=r"^shape must not be negative; got \(2, -1\)$"):
        qn.random((2, -1))


def test_identity():
    assert_array_equal(qn.identity(), [1, 0, 0, 0])
    assert qn.identity().dtype == np.float64
    a = qn.identity((2, 3), dtype=np.float32)
    assert a.shape == (2, 3, 4)
    assert a.dtype == np.float32
    assert_array_equal(a, np.broadcast_to([1, 0, 0, 0], (2, 3, 4)))
    assert qn.identity(0).shape == (0, 4)
    b = qn.identity(3)
    b[0, 1] = 5  # a fresh writeable array
    assert_array_equal(qn.identity(3), np.tile([1.0, 0, 0, 0], (3, 1)))
    assert_array_equal(qn.angle(qn.identity(4)), 0)
    with pytest.raises(ValueError, match=r"^dtype must be float32 or float64; got <class 'int'>$"):
        qn.identity(dtype=int)
    with pytest.raises(ValueError, match=r"^shape must not be negative; got -2$"):
        qn.identity(-2)
    with pytest.raises(TypeError, match=r"^shape must be an int or a tuple of ints"):
        qn.identity("2")


# The constructors take out= too: the result is written there, in out's dtype.
CONSTRUCTORS = [
    (
        "identity",
        lambda out: qn.identity((2, 3), out=out),
        lambda dtype: qn.identity((2, 3), dtype),
    ),
    (
        "random",
        lambda out: qn.random((2, 3), rng=5, out=out),
        lambda dtype: qn.random((2, 3), 5, dtype),
    ),
]


@pytest.mark.parametrize(("name", "into", "allocating"), CONSTRUCTORS)
@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_constructors_write_into_out(name, into, allocating, dtype):
    out = np.full((2, 3, 4), 7, dtype=dtype)
    assert into(out) is out
    assert_array_equal(out, allocating(dtype))
    strided = np.full((2, 3, 8), 7, dtype=dtype)[..., ::2]  # not contiguous
    assert into(strided) is strided
    assert_array_equal(strided, allocating(dtype))


@pytest.mark.parametrize(("name", "into", "allocating"), CONSTRUCTORS)
def test_constructors_refuse_bad_out(name, into, allocating):
    read_only = np.zeros((2, 3, 4))
    read_only.flags.writeable = False
    cases = [
        (np.empty((3, 4)), ValueError, r"^out must have shape \(2, 3, 4\); got shape \(3, 4\)$"),
        (
            np.empty((2, 3, 4), dtype=np.int64),
            TypeError,
            r"^out must have dtype float32 or float64",
        ),
        ([[0.0] * 4] * 3, TypeError, r"^out must be a numpy.ndarray; got list$"),
        (read_only, ValueError, r"^out is read-only$"),
    ]
    for out, error, pattern in cases:
        with pytest.raises(error, match=pattern):
            into(out)
