"""Axis-angle, matrices and scalar-last storage: round trips, formulas and hard angles."""

from __future__ import annotations

import inspect
import warnings

import mpmath
import numpy as np
import oracle
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose, assert_array_equal
from reference import homogeneous, same_rotation_distance, versor
from strategies import angles, nonzero_quaternions, random_axes, random_unit_quaternions, unit_axes

import quaternio as qn

EPS = np.finfo(np.float64).eps

# Identities on one item per example: a few hundred examples say what they can;
# a larger CI budget belongs to the batched fuzzing of the kernels (test_fuzz.py).
identity = settings(max_examples=min(settings().max_examples, 200))


# ---------------------------------------------------------------- axis-angle


@identity
@given(unit_axes, angles)
def test_from_axis_angle_matches_the_half_angle_formula(axis, angle):
    assert_allclose(qn.from_axis_angle(axis, angle), versor(axis, angle), rtol=0, atol=4 * EPS)


def test_from_axis_angle_normalizes_the_axis():
    assert_allclose(qn.from_axis_angle([0, 0, 5], np.pi), [0, 0, 0, 1], atol=1e-16)
    huge = qn.from_axis_angle([1e300, 1e300, 0], np.pi)
    assert_allclose(huge, [0, np.sqrt(0.5), np.sqrt(0.5), 0], atol=1e-16)
    tiny = qn.from_axis_angle([1e-300, 0, 0], np.pi)
    assert_allclose(tiny, [0, 1, 0, 0], atol=1e-16)


def test_from_axis_angle_zero_axis():
    with np.errstate(all="raise"):
        assert_array_equal(qn.from_axis_angle([0, 0, 0], 0.0), [1, 0, 0, 0])
    with pytest.warns(RuntimeWarning, match="invalid value"):
        assert np.isnan(qn.from_axis_angle([0, 0, 0], 0.1)).all()
    with np.errstate(invalid="raise"), pytest.raises(FloatingPointError):
        qn.from_axis_angle([0, 0, 0], 0.1)


@pytest.mark.parametrize("bad", [[np.inf, 0, 0], [np.nan, 0, 0]])
def test_from_axis_angle_non_finite_axis_is_nan(bad):
    with np.errstate(invalid="ignore"):
        assert np.isnan(qn.from_axis_angle(bad, 0.5)).all()


def test_from_axis_angle_nan_is_quiet():
    with np.errstate(all="raise"):
        assert np.isnan(qn.from_axis_angle([1e300, np.nan, 0], 0.5)).all()
        assert np.isnan(qn.from_axis_angle([0, 0, 0], np.nan)).all()
        assert np.isnan(qn.rodrigues([1, 2, 3], [0, 0, 0], np.nan)).all()


def test_from_axis_angle_axis_longer_than_the_float_range():
    with np.errstate(all="raise"):
        q = qn.from_axis_angle([1.7e308] * 3, 1.0)
    expected = versor([1, 1, 1], 1.0)
    assert_allclose(q, expected, rtol=0, atol=4 * EPS)


@pytest.mark.parametrize("dtype", [np.uint8, np.int8, np.int16, np.float16, np.bool_])
def test_degrees_convert_at_the_computation_precision(dtype):
    angle = np.array(90 if dtype is not np.bool_ else True, dtype=dtype)
    radians = np.deg2rad(angle.astype(np.float64))
    got = qn.from_axis_angle([0.0, 0.0, 1.0], angle, degrees=True)
    assert got.dtype == np.float64
    assert_allclose(got, versor([0, 0, 1], radians), rtol=0, atol=EPS)


def test_from_axis_angle_non_finite_angle_is_nan():
    with np.errstate(invalid="ignore"):
        assert np.isnan(qn.from_axis_angle([0, 0, 1], np.inf)).all()
    assert np.isnan(qn.from_axis_angle([0, 0, 1], np.nan)).all()


@identity
@given(unit_axes, st.floats(0, np.pi))
def test_to_axis_angle_inverts_from_axis_angle(axis, angle):
    with np.errstate(under="ignore"):  # sin(θ/2) û of a subnormal θ
        got_axis, got_angle = qn.to_axis_angle(qn.from_axis_angle(axis, angle))
    assert 0 <= got_angle <= np.pi
    # Relative accuracy at every angle (the half-angle's sine and the vector
    # part's length keep it), down to a few subnormal steps for subnormal angles.
    tiny = np.finfo(np.float64).smallest_subnormal
    assert got_angle == pytest.approx(angle, rel=8 * EPS, abs=16 * tiny)
    if angle > 1e-6:
        u = axis / np.linalg.norm(axis)
        assert_allclose(got_axis, u, atol=16 * EPS / np.sin(angle / 2))


def test_to_axis_angle_folds_the_sign_into_the_axis():
    # -q is the same rotation: 3π/2 about z is π/2 about -z
    q = qn.from_axis_angle([0, 0, 1], 1.5 * np.pi)
    axis, angle = qn.to_axis_angle(q)
    assert angle == pytest.approx(np.pi / 2, abs=4 * EPS)
    assert_allclose(axis, [0, 0, -1], atol=4 * EPS)
    assert_allclose(qn.to_axis_angle(-q)[0], axis, atol=4 * EPS)


def test_to_axis_angle_of_the_identity_is_documented():
    with np.errstate(all="raise"):
        axis, angle = qn.to_axis_angle([1, 0, 0, 0])
        assert_array_equal(axis, [1, 0, 0])
        assert angle == 0
        axis, angle = qn.to_axis_angle([-3, 0, 0, 0])
        assert_array_equal(axis, [1, 0, 0])
        assert angle == 0


def test_to_axis_angle_of_zero_is_nan():
    with pytest.warns(RuntimeWarning, match="invalid value"):
        axis, angle = qn.to_axis_angle([0, 0, 0, 0])
    assert np.isnan(axis).all()
    assert np.isnan(angle)


@pytest.mark.parametrize(
    "q", [[np.nan, 1, 0, 0], [1, np.nan, 0, 0], [1e300, 1e300, np.nan, 0], [np.nan, np.inf, 0, 0]]
)
def test_to_axis_angle_nan_is_all_nan_and_quiet(q):
    with np.errstate(all="raise"):
        axis, angle = qn.to_axis_angle(q)
    assert np.isnan(axis).all()
    assert np.isnan(angle)


@pytest.mark.parametrize("q", [[0, np.inf, 0, 0], [np.inf, 0, 0, 0], [-np.inf, 1, 2, 3]])
def test_to_axis_angle_of_infinite_components_is_nan_with_a_warning(q):
    with pytest.warns(RuntimeWarning, match="invalid value"):
        axis, angle = qn.to_axis_angle(q)
    assert np.isnan(axis).all()
    assert np.isnan(angle)


@pytest.mark.parametrize(
    ("q", "axis", "angle"),
    [
        ([1, 1e-200, 0, 0], [1, 0, 0], 2e-200),  # the vector part is rescaled on its own
        ([1e-300, 0, 1e-300, 0], [0, 1, 0], np.pi / 2),
        ([1, 1.7e308, 1.7e308, 1.7e308], np.full(3, np.sqrt(1 / 3)), np.pi),  # |u| > DBL_MAX
        ([-1e300, 0, 0, 1e300], [0, 0, -1], np.pi / 2),
    ],
)
def test_to_axis_angle_at_extreme_magnitudes(q, axis, angle):
    with np.errstate(over="raise", invalid="raise", divide="raise"):
        got_axis, got_angle = qn.to_axis_angle(q)
    assert_allclose(got_axis, axis, rtol=0, atol=4 * EPS)
    assert float(got_angle) == pytest.approx(angle, rel=4 * EPS)


@pytest.mark.parametrize(
    "q",
    [
        np.array(
            [-4.941119063599138e260, 3.412508901117532e-256, -4.2539937265941585e-245, -5.73e-100]
        ),
        np.array([4.3042223e31, -5.809881e-09, 1.4289785e-10, 4.926813e-10], dtype=np.float32),
        np.array([1e300, 0, 3e-300, 4e-300]),  # the angle underflows to 0: the axis stays
    ],
)
def test_to_axis_angle_keeps_a_vector_part_far_smaller_than_w(q):
    # Rescaled together with w, such a vector part would turn subnormal or zero
    # and lose its direction; it is measured on its own scale.
    with np.errstate(over="raise", invalid="raise", divide="raise"):
        axis, angle = qn.to_axis_angle(q)
    exact_axis, exact_angle = oracle.to_axis_angle(q)
    assert oracle.ulp_error(axis, exact_axis, q.dtype, each=True) <= 3.5
    assert oracle.ulp_error(angle, [exact_angle], q.dtype, each=True) <= 3.5


def test_to_axis_angle_in_degrees():
    _, angle = qn.to_axis_angle(qn.from_axis_angle([1, 1, 0], 135, degrees=True), degrees=True)
    assert angle == pytest.approx(135, abs=1e-12)


@pytest.mark.parametrize("angle", [1e-12, 1e-9, 1e-7, np.pi - 1e-7, np.pi - 1e-9, np.pi])
def test_to_axis_angle_is_accurate_near_zero_and_pi(angle):
    # The exact angle of the float quaternion, from mpmath at 50 digits.
    q = qn.from_axis_angle([1, -2, 0.5], angle)
    with mpmath.workdps(50):
        w, x, y, z = (mpmath.mpf(float(c)) for c in q)
        exact = 2 * mpmath.atan2(mpmath.sqrt(x * x + y * y + z * z), abs(w))
    _, got = qn.to_axis_angle(q)
    assert float(got) == pytest.approx(float(exact), rel=4 * EPS)


def test_to_axis_angle_accepts_non_unit_quaternions(rng):
    q = random_unit_quaternions(rng, 200)
    axis1, angle1 = qn.to_axis_angle(q)
    axis2, angle2 = qn.to_axis_angle(q * rng.uniform(1e-3, 1e3, size=(200, 1)))
    assert_allclose(angle2, angle1, atol=1e-14)
    assert_allclose(axis2, axis1, atol=1e-12)


# ---------------------------------------------------------------- rotation vectors


@identity
@given(unit_axes, angles)
def test_from_rotvec_is_the_versor_of_its_axis_and_length(axis, angle):
    axis = axis / np.linalg.norm(axis)
    got = qn.from_rotvec(axis * angle)
    assert same_rotation_distance(got, versor(axis, angle)) < 8 * EPS * (1 + abs(angle))


@pytest.mark.parametrize("angle", [0.0, 1e-310, 1e-300, 1e-160, 1e-20, 1e-8, 1e-3, 1.0, 3.0, 100.0])
def test_from_rotvec_is_accurate_at_every_length(angle):
    # r = θ (0.6, 0, 0.8) against the oracle. Relative accuracy in the vector part
    # (tiny angles keep every digit, down to subnormal r, where one subnormal step
    # is all the result has); cos(θ/2) inherits the rounding of θ = ‖r‖, an
    # absolute error of a few ulps of 1 (θ/2 of them for θ = 100).
    with np.errstate(under="ignore"):
        rotvec = np.array([0.6, 0.0, 0.8]) * angle
        got = qn.from_rotvec(rotvec)
    exact = oracle.rounded(oracle.from_rotvec(rotvec), np.float64)
    tiny = np.finfo(np.float64).smallest_subnormal
    assert_allclose(got[1:], exact[1:], rtol=4 * EPS, atol=tiny)
    assert_allclose(got[0], exact[0], rtol=0, atol=max(2, angle / 2) * EPS)


def test_from_rotvec_of_zero_is_the_identity():
    with np.errstate(all="raise"):
        assert_array_equal(qn.from_rotvec([0.0, 0.0, 0.0]), [1, 0, 0, 0])
        assert_array_equal(qn.from_rotvec([-0.0, 0.0, -0.0]), [1, 0, 0, 0])


def test_from_rotvec_huge_components_do_not_overflow():
    # θ = 5e300 is a meaningless angle but a finite one: the result is a unit quaternion.
    q = qn.from_rotvec([3e300, 0.0, 4e300])
    assert np.isfinite(q).all()
    assert float(qn.norm(q)) == pytest.approx(1.0, rel=4 * EPS)


def test_from_rotvec_non_finite_is_nan():
    with np.errstate(invalid="ignore"):
        assert np.isnan(qn.from_rotvec([np.inf, 0, 0])).all()
    with pytest.warns(RuntimeWarning, match="invalid"):
        qn.from_rotvec([np.inf, 0, 0])
    assert np.isnan(qn.from_rotvec([np.nan, 0, 0])).all()  # quietly


def test_from_rotvec_in_degrees():
    got = qn.from_rotvec([0, 0, 90], degrees=True)
    assert_allclose(got, [np.sqrt(0.5), 0, 0, np.sqrt(0.5)], rtol=0, atol=2 * EPS)
    f32 = qn.from_rotvec(np.array([0, 0, 90], dtype=np.float32), degrees=True)
    assert f32.dtype == np.float32


@identity
@given(nonzero_quaternions())
def test_to_rotvec_is_axis_times_angle(q):
    axis, angle = qn.to_axis_angle(q)
    # the product of a unit vector and an angle, to a few roundings of each component
    assert_allclose(qn.to_rotvec(q), axis * angle, rtol=4 * EPS, atol=0)


def test_to_rotvec_inverts_from_rotvec(rng):
    rotvec = rng.normal(size=(500, 3))
    rotvec *= rng.uniform(0, np.pi, size=(500, 1)) / np.linalg.norm(rotvec, axis=-1, keepdims=True)
    assert_allclose(qn.to_rotvec(qn.from_rotvec(rotvec)), rotvec, rtol=0, atol=16 * EPS)


def test_to_rotvec_folds_sign_and_handles_identity_and_zero():
    q = qn.from_rotvec([0.0, 0.0, 1.0])
    assert_allclose(qn.to_rotvec(-q), [0, 0, 1], atol=4 * EPS)
    assert_array_equal(qn.to_rotvec([2.0, 0, 0, 0]), [0, 0, 0])
    assert_allclose(qn.to_rotvec([0, 0, 0, 1], degrees=True), [0, 0, 180], atol=1e-12)
    out = np.empty(3, dtype=np.float32)
    assert qn.to_rotvec([0, 0, 0, 1], degrees=True, out=out) is out
    assert_allclose(out, [0, 0, 180], atol=1e-4)
    with pytest.warns(RuntimeWarning, match="invalid"):
        assert np.isnan(qn.to_rotvec([0.0, 0, 0, 0])).all()


# ---------------------------------------------------------------- matrices


@identity
@given(nonzero_quaternions())
def test_to_matrix_is_the_lectures_matrix(q):
    assert_allclose(qn.to_matrix(q), homogeneous(q)[:3, :3], rtol=0, atol=8 * EPS)


@identity
@given(nonzero_quaternions())
def test_to_matrix_is_orthonormal_with_determinant_one(q):
    m = qn.to_matrix(q)
    assert_allclose(m @ m.T, np.eye(3), atol=16 * EPS)
    assert np.linalg.det(m) == pytest.approx(1, abs=16 * EPS)


@identity
@given(nonzero_quaternions(), nonzero_quaternions())
def test_matrix_of_product_is_product_of_matrices(p, q):
    assert_allclose(qn.to_matrix(qn.mul(p, q)), qn.to_matrix(p) @ qn.to_matrix(q), atol=32 * EPS)


def test_to_homogeneous_layout(rng):
    q = random_unit_quaternions(rng, 10)
    t = rng.normal(size=(10, 3))
    h = qn.to_homogeneous(q, t)
    assert h.shape == (10, 4, 4)
    assert_allclose(h[:, :3, :3], qn.to_matrix(q), rtol=0, atol=4 * EPS)
    assert_array_equal(h[:, :3, 3], t)
    assert_array_equal(h[:, 3], np.broadcast_to([0, 0, 0, 1], (10, 4)))
    assert_allclose(qn.to_homogeneous(q), homogeneous(q), atol=8 * EPS)


def test_to_homogeneous_rotates_then_translates(rng):
    q = random_unit_quaternions(rng, 50)
    t = rng.normal(size=(50, 3))
    v = rng.normal(size=(50, 3))
    h = qn.to_homogeneous(q, t)
    moved = np.einsum("nij,nj->ni", h, np.concatenate([v, np.ones((50, 1))], axis=1))
    assert_allclose(moved[:, :3], qn.rotate(q, v) + t, atol=1e-14)
    assert_array_equal(moved[:, 3], 1)


def test_to_homogeneous_broadcasts_one_translation():
    h = qn.to_homogeneous(np.tile([1.0, 0, 0, 0], (3, 1)), [1, 2, 3])
    assert_array_equal(h[:, :3, 3], [[1, 2, 3]] * 3)


@identity
@given(nonzero_quaternions())
def test_from_matrix_inverts_to_matrix(q):
    u = q / np.linalg.norm(q)
    got = qn.from_matrix(qn.to_matrix(q))
    assert got[0] >= 0
    assert same_rotation_distance(got, u) <= 16 * EPS


@pytest.mark.parametrize(
    "angle",
    [0.0, 1e-12, 1e-7, 1e-3, 0.5, np.pi / 2, np.pi - 1e-3, np.pi - 1e-7, np.pi - 1e-12, np.pi],
)
def test_from_matrix_is_accurate_at_every_angle(rng, angle):
    axis = random_axes(rng, 2000)
    q = qn.from_axis_angle(axis, angle)
    got = qn.from_matrix(qn.to_matrix(q))
    assert (got[:, 0] >= 0).all()
    assert same_rotation_distance(got, q).max() <= 8 * EPS


def test_from_matrix_reads_the_rotation_block_of_a_homogeneous_matrix(rng):
    # Only the upper-left 3x3 block is read: whatever the last row and column
    # hold, the result is that of the block alone.
    q = random_unit_quaternions(rng, 20)
    h = qn.to_homogeneous(q, rng.normal(size=(20, 3)))
    h[:, 3, :] = rng.normal(size=(20, 4))
    assert_array_equal(qn.from_matrix(h), qn.from_matrix(np.ascontiguousarray(h[:, :3, :3])))
    assert same_rotation_distance(qn.from_matrix(h), q).max() <= 8 * EPS


# ---------------------------------------------------------------- from_matrix of other matrices


def rotation_angle_between(p, q):
    """The angle of the rotation taking unit quaternion q to p (accurate near 0)."""
    p, q = np.asarray(p, dtype=float), np.asarray(q, dtype=float)
    minus, plus = np.linalg.norm(p - q, axis=-1), np.linalg.norm(p + q, axis=-1)
    return 4 * np.arctan2(np.minimum(minus, plus), np.maximum(minus, plus))


def scipy_orthogonalizes() -> bool:
    """Whether SciPy's from_matrix replaces a non-rotation by its nearest rotation
    (1.17 on, when it gained assume_valid); earlier ones read any matrix as given."""
    from scipy.spatial.transform import Rotation

    return "assume_valid" in inspect.signature(Rotation.from_matrix).parameters


requires_scipy_orthogonalizing = pytest.mark.skipif(
    not scipy_orthogonalizes(), reason="SciPy before 1.17 neither repairs nor rejects matrices"
)


def scipy_from_matrix(m):
    """SciPy's quaternion (scalar first) of m, or of its nearest rotation (SVD).

    Before SciPy 1.17 the SVD step, U Vᵀ, is taken here, as SciPy 1.17 takes it."""
    from scipy.spatial.transform import Rotation

    m = np.asarray(m, dtype=float)
    if not scipy_orthogonalizes():
        u, _, vt = np.linalg.svd(m)
        m = u @ vt
    return qn.from_xyzw(Rotation.from_matrix(m).as_quat())


def polar_reference(m):
    """The rotation nearest to m from NumPy's SVD (U Vᵀ; m with det > 0), as a
    quaternion by Bar-Itzhack's method in NumPy: the eigenvector of the largest
    eigenvalue of his symmetric 4x4 K of U Vᵀ. Independent of the kernel's
    Newton iteration and Shepperd's formula alike."""
    u, _, vt = np.linalg.svd(np.asarray(m, dtype=float))
    r = u @ vt
    assert (np.linalg.det(r) > 0).all()
    (m00, m01, m02), (m10, m11, m12), (m20, m21, m22) = (
        [r[..., i, j] for j in range(3)] for i in range(3)
    )
    k = np.stack(
        [
            np.stack([m00 + m11 + m22, m21 - m12, m02 - m20, m10 - m01], -1),
            np.stack([m21 - m12, m00 - m11 - m22, m01 + m10, m02 + m20], -1),
            np.stack([m02 - m20, m01 + m10, m11 - m00 - m22, m12 + m21], -1),
            np.stack([m10 - m01, m02 + m20, m12 + m21, m22 - m00 - m11], -1),
        ],
        -2,
    )
    _, vectors = np.linalg.eigh(k)
    return vectors[..., :, -1]


def test_from_matrix_of_scipys_cases():
    # SciPy's own tests of Rotation.from_matrix: a scaled rotation, a shear
    # (nearest rotation 26.57° about z), a reflection and a singular matrix.
    rz = np.array([[0.0, -1, 0], [1, 0, 0], [0, 0, 1]])
    assert_allclose(qn.from_matrix(0.5 * rz), [np.sqrt(0.5), 0, 0, np.sqrt(0.5)], atol=2 * EPS)
    shear = np.array([[1.0, 1, 0], [0, 1, 0], [0, 0, 1]])
    got = qn.from_matrix(shear)
    assert rotation_angle_between(got, scipy_from_matrix(shear)) < 1e-15
    # The nearest rotation to [[1, 1], [0, 1]] turns by atan(1/2) about z.
    half = np.arctan(0.5) / 2
    assert_allclose(got, [np.cos(half), 0, 0, -np.sin(half)], atol=2 * EPS)
    for bad in (np.diag([-1.0, 1, 1]), np.diag([0.0, 1, 1])):
        with pytest.warns(RuntimeWarning, match="invalid value"):
            assert np.isnan(qn.from_matrix(bad)).all()


@requires_scipy_orthogonalizing
def test_from_matrix_rejects_what_scipy_rejects():
    # SciPy raises ValueError for det ≤ 0; quaternio gives NaN with the invalid
    # flag instead (it never inspects values), an error under errstate.
    from scipy.spatial.transform import Rotation

    cases = [np.diag([-1.0, 1, 1]), np.diag([0.0, 1, 1]), -np.eye(3), np.zeros((3, 3))]
    cases.append(np.array([[1.0, 2, 3], [4, 5, 6], [7, 8, 10]]))  # det −3
    for m in cases:
        with pytest.raises(ValueError, match="determinant"):
            Rotation.from_matrix(m)
        with np.errstate(invalid="raise"), pytest.raises(FloatingPointError, match="invalid"):
            qn.from_matrix(m)
        with np.errstate(invalid="ignore"):
            assert np.isnan(qn.from_matrix(m)).all()


def test_from_matrix_flags_only_the_items_that_are_not_rotations(rng):
    m = qn.to_matrix(random_unit_quaternions(rng, 6))
    m[2] = np.diag([1.0, -1, 1])
    m[4] = 3 * m[4]
    with pytest.warns(RuntimeWarning, match="invalid value"):
        got = qn.from_matrix(m)
    bad = np.isnan(got).any(axis=-1)
    assert_array_equal(bad, [False, False, True, False, False, False])
    assert np.isnan(got[2]).all()
    assert rotation_angle_between(got[~bad], scipy_from_matrix(m[~bad])).max() < 1e-15


@pytest.mark.parametrize(
    "kind", ["noise 1e-4", "noise 1e-8", "noise 1e-12", "scaled 1.001", "scaled 0.5", "sheared"]
)
def test_from_matrix_gives_the_nearest_rotation(rng, kind):
    n = 4000
    m = qn.to_matrix(random_unit_quaternions(rng, n))
    if kind.startswith("noise"):
        m = m + rng.normal(scale=float(kind.split()[1]), size=m.shape)
    elif kind.startswith("scaled"):
        m = m * float(kind.split()[1])
    else:  # singular values within [1/3, 3]: well conditioned
        u, _, vt = np.linalg.svd(rng.normal(size=(n, 3, 3)))
        u[..., 2] *= np.sign(np.linalg.det(u))[..., None]
        vt[..., 2, :] *= np.sign(np.linalg.det(vt))[..., None]
        m = u @ (rng.uniform(1 / 3, 3, size=(n, 3, 1)) * vt)
    with np.errstate(all="raise"):  # no flag: these are all rotations, or near one
        got = qn.from_matrix(m)
    assert (got[:, 0] >= 0).all()
    assert_allclose(np.linalg.norm(got, axis=-1), 1, atol=4 * EPS)
    # Within 1e-12 of a rotation a matrix is read as it is, by quaternio and
    # SciPy alike (their tests differ by a small factor): an error of that order.
    tolerance = 4e-12 if kind == "noise 1e-12" else 1e-13
    assert rotation_angle_between(got, scipy_from_matrix(m)).max() < tolerance
    assert rotation_angle_between(got, polar_reference(m)).max() < tolerance


@pytest.mark.parametrize("scale", [1e-300, 1e-100, 1e100, 1e300])
def test_from_matrix_of_a_scaled_rotation_at_extreme_scales(rng, scale):
    q = random_unit_quaternions(rng, 500)
    got = qn.from_matrix(scale * qn.to_matrix(q))
    assert rotation_angle_between(got, q).max() < 1e-14


def test_from_matrix_of_a_noisy_homogeneous_matrix_uses_its_block(rng):
    q = random_unit_quaternions(rng, 200)
    h = qn.to_homogeneous(q, rng.normal(size=(200, 3)))
    h[:, :3, :3] += rng.normal(scale=1e-6, size=(200, 3, 3))
    h[:, 3, :] = rng.normal(size=(200, 4))
    got = qn.from_matrix(h)
    assert rotation_angle_between(got, polar_reference(h[:, :3, :3])).max() < 1e-13


def test_from_matrix_of_rotations_takes_shepperds_formula_alone(rng):
    # Within the tolerance (rotations orthogonal to rounding, at every angle) the
    # check changes nothing: the result is that of assume_valid=True, bit for bit.
    for dtype in (np.float64, np.float32):
        m = qn.to_matrix(random_unit_quaternions(rng, 2000).astype(dtype))
        assert_array_equal(qn.from_matrix(m), qn.from_matrix(m, assume_valid=True))
        cast = qn.to_matrix(random_unit_quaternions(rng, 2000)).astype(dtype)
        assert_array_equal(qn.from_matrix(cast), qn.from_matrix(cast, assume_valid=True))


def test_from_matrix_tolerance_of_a_rotation():
    # A rotation with 1e-13 added to one entry is read as it is (Shepperd's
    # formula, as assume_valid=True), with 1e-11 replaced by its nearest
    # rotation; in float32 (2^-18 of deviation) 1e-7 is within, 1e-4 is not.
    # Either way the result is SciPy's nearest rotation to the path's accuracy.
    theta = 0.3
    c, s = np.cos(theta), np.sin(theta)
    rz = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
    for dtype, within, beyond in [(np.float64, 1e-13, 1e-11), (np.float32, 1e-7, 1e-4)]:
        for size, shepperd in [(within, True), (beyond, False)]:
            m = rz.copy()
            m[0, 0] += size  # a stretch along the rotated x axis, mostly
            m = m.astype(dtype)
            got = qn.from_matrix(m)
            same = np.array_equal(got, qn.from_matrix(m, assume_valid=True))
            assert same == shepperd, (dtype, size)
            assert got.dtype == dtype
            tolerance = 1e-12 if dtype is np.float64 else 1e-6
            assert rotation_angle_between(got, scipy_from_matrix(m)) < tolerance


def test_from_matrix_float32_of_noisy_matrices(rng):
    # float32 computes in float32: the nearest rotation to float32 rounding.
    m = qn.to_matrix(random_unit_quaternions(rng, 2000))
    m = (m + rng.normal(scale=1e-3, size=m.shape)).astype(np.float32)
    got = qn.from_matrix(m)
    assert got.dtype == np.float32
    assert_allclose(np.linalg.norm(got, axis=-1), 1, atol=4 * np.finfo(np.float32).eps)
    assert rotation_angle_between(got, polar_reference(m)).max() < 2e-6


@requires_scipy_orthogonalizing
def test_from_matrix_assume_valid_reads_shepperds_formula(rng):
    # As SciPy's assume_valid=True: no check, no repair, no flag; a unit
    # quaternion whatever the matrix (without a meaning if it is no rotation).
    from scipy.spatial.transform import Rotation

    rz = np.array([[0.0, -1, 0], [1, 0, 0], [0, 0, 1]])
    shear = np.array([[1.0, 1, 0], [0, 1, 0], [0, 0, 1]])
    for m in (0.5 * rz, shear, np.diag([-1.0, 1, 1]), np.zeros((3, 3)) + 1e-3):
        with np.errstate(all="raise"):
            got = qn.from_matrix(m, assume_valid=True)
        assert_allclose(np.linalg.norm(got), 1, atol=2 * EPS)
        assert got[0] >= 0
    # 0.5 Rz(90°): the trace is the largest diagonal term, so the vector is
    # (1 + tr, m21 − m12, m02 − m20, m10 − m01) = (1.5, 0, 0, 1), normalized: 67°.
    assert_allclose(qn.from_matrix(0.5 * rz, assume_valid=True), [1.5, 0, 0, 1] / np.sqrt(3.25))
    expected = qn.from_xyzw(Rotation.from_matrix(shear, assume_valid=True).as_quat())
    assert rotation_angle_between(qn.from_matrix(shear, assume_valid=True), expected) < 1e-15
    q = random_unit_quaternions(rng, 100)
    got = qn.from_matrix(qn.to_matrix(q), assume_valid=True)
    assert rotation_angle_between(got, q).max() < 1e-15
    with np.errstate(invalid="ignore"):
        assert np.isnan(qn.from_matrix(np.full((3, 3), np.nan), assume_valid=True)).all()


def test_quaternion_from_matrix_passes_assume_valid_on():
    from quaternio import Quaternion

    rz = np.array([[0.0, -1, 0], [1, 0, 0], [0, 0, 1]])
    assert_array_equal(Quaternion.from_matrix(0.5 * rz).array, qn.from_matrix(0.5 * rz))
    assert_array_equal(
        Quaternion.from_matrix(0.5 * rz, assume_valid=True).array,
        qn.from_matrix(0.5 * rz, assume_valid=True),
    )
    with pytest.warns(RuntimeWarning, match="invalid value"):
        assert np.isnan(Quaternion.from_matrix(np.diag([1.0, 1, -1])).array).all()


def test_from_matrix_nearly_singular_with_positive_determinant():
    # Singular values 1, 1, 1e-300: det > 0, the nearest rotation is unique.
    with np.errstate(all="raise", under="ignore"):  # tiny products underflow harmlessly
        assert_allclose(qn.from_matrix(np.diag([1.0, 1, 1e-300])), [1, 0, 0, 0], atol=EPS)
        rz = np.array([[0.0, -1, 0], [1, 0, 0], [0, 0, 1]])
        got = qn.from_matrix(rz @ np.diag([1e-300, 1.0, 1.0]))
        assert_allclose(got, [np.sqrt(0.5), 0, 0, np.sqrt(0.5)], atol=2 * EPS)
    # A determinant that underflows even after rescaling (1e-400) is 0: NaN.
    with np.errstate(invalid="ignore", under="ignore"):
        assert np.isnan(qn.from_matrix(np.diag([1.0, 1e-200, 1e-200]))).all()


def test_from_matrix_of_ill_conditioned_matrices_terminates(rng):
    # Singular values down to 1e-250: the iteration stops (after a bounded number
    # of steps) with a unit quaternion, or NaN where rounding made det ≤ 0.
    u, _, vt = np.linalg.svd(rng.normal(size=(300, 3, 3)))
    s = 10.0 ** -rng.uniform(0, 250, size=(300, 3))
    s[:, 0] = 1
    m = u @ (s[..., None] * vt)
    with np.errstate(all="ignore"):
        got = qn.from_matrix(m)
    finite = np.isfinite(got).all(axis=-1)
    assert (np.isnan(got[~finite])).all()
    assert_allclose(np.linalg.norm(got[finite], axis=-1), 1, atol=4 * EPS)
    assert finite.mean() > 0.3


def test_from_matrix_nan_propagates_quietly():
    with np.errstate(all="raise"):
        assert np.isnan(qn.from_matrix(np.full((3, 3), np.nan))).all()


# ---------------------------------------------------------------- scalar-last storage


def test_xyzw_reorder():
    assert_array_equal(qn.from_xyzw([1, 2, 3, 4]), [4, 1, 2, 3])
    assert_array_equal(qn.to_xyzw([4, 1, 2, 3]), [1, 2, 3, 4])


def test_xyzw_round_trip(rng):
    a = rng.normal(size=(6, 5, 4))
    assert_array_equal(qn.to_xyzw(qn.from_xyzw(a)), a)
    assert_array_equal(qn.from_xyzw(a), a[..., [3, 0, 1, 2]])


@pytest.mark.parametrize("function", [qn.to_matrix, qn.to_homogeneous])
def test_rotation_matrix_of_zero_raises_invalid_alone(function):
    # As normalize and every other function of the zero quaternion: NaN with the
    # invalid flag, not a division by zero first (it raised both).
    with np.errstate(divide="raise", invalid="ignore"):
        m = function(np.zeros(4))
    assert np.isnan(m[:3, :3]).all()
    with pytest.raises(FloatingPointError, match="invalid"), np.errstate(invalid="raise"):
        function(np.zeros((2, 4)))


def test_from_matrix_of_infinite_or_nan_entries_is_all_nan():
    for bad in (np.inf, -np.inf, np.nan):
        for where in [(0, 0), (1, 2), (2, 2)]:
            m = np.eye(3)
            m[where] = bad
            with np.errstate(invalid="ignore"):
                assert np.isnan(qn.from_matrix(m)).all(), (bad, where)
    opposite = np.diag([np.inf, -np.inf, 1.0])  # a NaN trace
    with np.errstate(invalid="ignore"):
        assert np.isnan(qn.from_matrix(opposite)).all()


def test_from_matrix_of_an_np_matrix_is_a_plain_array():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", PendingDeprecationWarning)  # np.matrix itself warns
        m = np.asmatrix(np.eye(3))
    q = qn.from_matrix(m)
    assert type(q) is np.ndarray
    assert q.shape == (4,)
    assert_array_equal(q, [1.0, 0.0, 0.0, 0.0])


# ---------------------------------------------------------------- modified Rodrigues parameters
# p = n̂ tan(θ/4); SciPy's from_mrp / as_mrp are the reference (scalar last there).


def _scipy_rotation():
    return pytest.importorskip("scipy.spatial.transform").Rotation


def test_from_mrp_matches_scipy(rng):
    rotation = _scipy_rotation()
    p = rng.normal(size=(4000, 3)) * 10.0 ** rng.uniform(-3, 3, (4000, 1))
    expected = qn.from_xyzw(rotation.from_mrp(p).as_quat(canonical=False))
    assert_allclose(qn.from_mrp(p), expected, rtol=0, atol=4 * EPS)


def test_to_mrp_matches_scipy(rng):
    rotation = _scipy_rotation()
    q = rng.normal(size=(4000, 4)) * 10.0 ** rng.uniform(-3, 3, (4000, 1))
    expected = rotation.from_quat(qn.to_xyzw(q)).as_mrp()  # SciPy normalizes first
    assert_allclose(qn.to_mrp(q), expected, rtol=0, atol=4 * EPS)


def test_mrp_of_an_axis_and_angle_is_the_axis_times_tan_quarter_angle(rng):
    axis, angle = random_axes(rng, 1000), rng.uniform(0, np.pi, 1000)
    p = axis * np.tan(angle / 4)[:, None]
    assert_allclose(qn.to_mrp(qn.from_axis_angle(axis, angle)), p, rtol=0, atol=4 * EPS)
    assert_allclose(qn.from_mrp(p), qn.from_axis_angle(axis, angle), rtol=0, atol=4 * EPS)


@identity
@given(nonzero_quaternions())
def test_to_mrp_is_the_shorter_set_and_the_same_for_minus_q_and_any_scale(q):
    p = qn.to_mrp(q)
    assert np.linalg.norm(p) <= 1 + 2 * EPS
    assert_array_equal(qn.to_mrp(-q), p)  # the canonical sign: the same arithmetic
    assert_allclose(qn.to_mrp(3.5 * q), p, rtol=0, atol=4 * EPS)


@identity
@given(nonzero_quaternions())
def test_from_mrp_inverts_to_mrp_up_to_sign(q):
    back = qn.from_mrp(qn.to_mrp(q))
    assert back[0] >= -4 * EPS  # ‖p‖ ≤ 1: a rotation by at most π, w ≥ 0 (to rounding)
    assert same_rotation_distance(back, qn.normalize(q)) < 8 * EPS


@identity
@given(unit_axes, st.floats(0.01, 100))
def test_the_shadow_set_is_the_same_rotation_the_other_way_round(axis, length):
    p = axis / np.linalg.norm(axis) * length
    shadow = -p / length**2
    q, q_shadow = qn.from_mrp(p), qn.from_mrp(shadow)
    assert_allclose(q_shadow, -q, rtol=0, atol=8 * EPS)  # the same rotation, other sign
    assert (q[0] >= 0) == (length <= 1)


def test_half_turns_have_unit_mrps_with_the_canonical_sign():
    for q, expected in [
        ([0.0, 0, 0, -1], [0, 0, 1]),
        ([0.0, -3, 4, 0], [0.6, -0.8, 0]),
        ([-0.0, 0, -2, 5], [0, 2 / np.sqrt(29), -5 / np.sqrt(29)]),
    ]:
        p = qn.to_mrp(q)
        assert_allclose(p, expected, rtol=0, atol=2 * EPS)
        assert_array_equal(qn.to_mrp(-np.array(q)), p)
        assert_allclose(qn.from_mrp(p), qn.canonical(qn.normalize(q)), rtol=0, atol=2 * EPS)


def test_from_mrp_of_huge_and_infinite_parameters_tends_to_the_full_turn():
    with np.errstate(all="raise", under="ignore"):  # 2/‖p‖ may be subnormal
        for length in (1e10, 1e200, 1e300, 1e308):
            p = np.array([1.0, -2.0, 2.0]) / 3 * length
            got = qn.from_mrp(p)
            exact = oracle.from_mrp(p)
            assert oracle.ulp_error(got, exact, np.float64) <= 3, length
            assert oracle.ulp_error(got[1:], exact[1:], np.float64, each=True) <= 5, length
        assert_array_equal(qn.from_mrp([np.inf, 0, 0]), [-1, 0, 0, 0])
        assert_array_equal(qn.from_mrp([1.0, -np.inf, 2.0]), [-1, 0, 0, 0])
        largest = np.full(3, np.finfo(np.float64).max)  # ‖p‖ itself beyond the largest float
        exact = np.array(oracle.from_mrp(largest), dtype=float)  # a subnormal vector part
        assert_allclose(qn.from_mrp(largest), exact, rtol=4 * EPS, atol=4 * 5e-324)


def test_mrps_of_tiny_rotations_keep_their_digits():
    with np.errstate(all="raise", under="ignore"):
        p = np.array([1e-300, -3e-300, 2e-305])
        assert (
            oracle.ulp_error(qn.from_mrp(p)[1:], oracle.from_mrp(p)[1:], np.float64, each=True) <= 2
        )
        q = np.array([1.0, 1e-300, -3e-300, 2e-305])
        assert oracle.ulp_error(qn.to_mrp(q), oracle.to_mrp(q), np.float64, each=True) <= 2
        q = np.array([1e300, 1e300, -1e300, 1e-300])
        assert oracle.ulp_error(qn.to_mrp(q), oracle.to_mrp(q), np.float64, each=True) <= 3


def test_to_mrp_of_zero_and_infinite_quaternions_is_nan_with_invalid():
    for q in ([0.0, 0, 0, 0], [np.inf, 0, 0, 0], [1, 0, -np.inf, 0]):
        with pytest.warns(RuntimeWarning, match="invalid"):
            assert np.isnan(qn.to_mrp(q)).all(), q
    with np.errstate(all="raise"):  # NaN stays quiet
        assert np.isnan(qn.to_mrp([np.nan, 1, 0, 0])).all()
        assert np.isnan(qn.from_mrp([np.nan, 1, 0])).all()


def test_mrp_float32_stays_float32():
    p = np.array([0.5, -0.25, 2], dtype=np.float32)
    assert qn.from_mrp(p).dtype == np.float32
    assert qn.to_mrp(qn.from_mrp(p)).dtype == np.float32
    assert_allclose(qn.to_mrp(qn.from_mrp(p)), -p / np.sum(p * p), rtol=1e-6)  # the shorter set
