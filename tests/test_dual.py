"""quaternio.dual: rigid motions as unit dual quaternions, against independent references.

The references: SciPy's ``RigidTransform`` (an independent implementation of
the same convention, SciPy 1.16 and later: the tests that use it skip where it
is missing, the others run everywhere), the lecture's homogeneous transform
``H = [R t; 0 0 0 1]`` built here from its closed form and composed, inverted
and applied as 4x4 matrices, and the algebraic identities of dual quaternions.
Dual quaternions ``dq`` and ``−dq`` are the same motion, so values taken from
elsewhere are compared up to that sign. The mathematics of the registry's
generic tests (layouts, dtypes, fuzz against the twins, accuracy in ULPs
against mpmath) is in their own modules.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal
from strategies import random_unit_quaternions

import quaternio as qn
from quaternio import dual

N = 4000
IDENTITY = np.array([1.0, 0, 0, 0, 0, 0, 0, 0])


@pytest.fixture
def rigid():
    """SciPy's RigidTransform; the test is skipped where SciPy has none (before 1.16)."""
    transform = pytest.importorskip("scipy.spatial.transform")
    if not hasattr(transform, "RigidTransform"):
        pytest.skip("this SciPy has no RigidTransform")
    return transform.RigidTransform


def lecture_h(q, t):
    """The lecture's H of the unit quaternion q / ‖q‖ = (q0, q1, q2, q3), with t as
    its last column: the closed form, entry by entry."""
    q = np.asarray(q, dtype=float)
    q0, q1, q2, q3 = np.moveaxis(q / np.linalg.norm(q, axis=-1, keepdims=True), -1, 0)
    h = np.zeros((*q.shape[:-1], 4, 4))
    h[..., 0, :3] = np.stack(
        [q0**2 + q1**2 - q2**2 - q3**2, 2 * (q1 * q2 - q0 * q3), 2 * (q1 * q3 + q0 * q2)], -1
    )
    h[..., 1, :3] = np.stack(
        [2 * (q1 * q2 + q0 * q3), q0**2 - q1**2 + q2**2 - q3**2, 2 * (q2 * q3 - q0 * q1)], -1
    )
    h[..., 2, :3] = np.stack(
        [2 * (q1 * q3 - q0 * q2), 2 * (q2 * q3 + q0 * q1), q0**2 - q1**2 - q2**2 + q3**2], -1
    )
    h[..., :3, 3] = t
    h[..., 3, 3] = 1
    return h


def random_motions(rng, n=N, scale=1.0):
    """Non-unit rotations q (any norm) and translations t, and their dual quaternions."""
    q = rng.normal(size=(n, 4)) * 10.0 ** rng.uniform(-3, 3, (n, 1))
    t = rng.normal(size=(n, 3)) * scale
    return q, t, dual.from_rotation_translation(q, t)


def general_dual_quaternions(rng, n=N):
    """Any r ≠ 0 and any d: neither unit nor r ⟂ d, as every function accepts."""
    return rng.normal(size=(n, 8)) * 10.0 ** rng.uniform(-3, 3, (n, 1))


def up_to_sign(a, b):
    """Per item, the distance from a to the nearer of ±b."""
    a, b = np.asarray(a), np.asarray(b)
    return np.minimum(np.abs(a - b).max(axis=-1), np.abs(a + b).max(axis=-1))


def apply_h(h, p):
    """H (p, 1), the point part."""
    return np.einsum("...ij,...j->...i", h[..., :3, :3], p) + h[..., :3, 3]


# ---------------------------------------------------------------- the nine: from/to_rotation_translation,
# mul, conj, inv, normalize, transform, to_homogeneous, from_homogeneous

# ------------------------------------------------ against SciPy's RigidTransform


def scipy_transforms(rigid, q, t):
    from scipy.spatial.transform import Rotation

    return rigid.from_components(t, Rotation.from_quat(q, scalar_first=True))


def test_from_rotation_translation_is_scipys_dual_quat(rigid, rng):
    q, t, dq = random_motions(rng)
    expected = scipy_transforms(rigid, q, t).as_dual_quat(scalar_first=True)
    assert up_to_sign(dq, expected).max() < 1e-14 * 4


def test_to_rotation_translation_reads_scipys_dual_quat(rigid, rng):
    # Any r ≠ 0 and d: SciPy normalizes as normalize documents (unit r, d ⟂ r).
    dq = general_dual_quaternions(rng)
    tf = rigid.from_dual_quat(dq, scalar_first=True)
    q, t = dual.to_rotation_translation(dq)
    expected_t, rotation = tf.as_components()
    assert up_to_sign(q, rotation.as_quat(scalar_first=True)).max() < 1e-14
    assert_allclose(t, expected_t, rtol=1e-12, atol=1e-12 * np.abs(expected_t).max())
    assert up_to_sign(dual.normalize(dq), tf.as_dual_quat(scalar_first=True)).max() < 1e-12


def test_mul_is_scipys_composition(rigid, rng):
    _, _, a = random_motions(rng)
    _, _, b = random_motions(rng)
    ta, tb = (rigid.from_dual_quat(x, scalar_first=True) for x in (a, b))
    expected = (ta * tb).as_dual_quat(scalar_first=True)
    assert up_to_sign(dual.normalize(dual.mul(a, b)), expected).max() < 1e-13


def test_inv_and_conj_are_scipys_inverse(rigid, rng):
    dq = dual.normalize(general_dual_quaternions(rng))
    expected = rigid.from_dual_quat(dq, scalar_first=True).inv().as_dual_quat(scalar_first=True)
    assert up_to_sign(dual.inv(dq), expected).max() < 1e-13
    assert up_to_sign(dual.conj(dq), expected).max() < 1e-13


def test_transform_is_scipys_apply(rigid, rng):
    dq = general_dual_quaternions(rng)
    tf = rigid.from_dual_quat(dq, scalar_first=True)
    p = rng.normal(size=(N, 3)) * 10
    assert_allclose(dual.transform(dq, p), tf.apply(p), rtol=0, atol=1e-12)
    # One transform broadcast over many points.
    assert_allclose(dual.transform(dq[0], p), tf[0].apply(p), rtol=0, atol=1e-12)


def test_homogeneous_matrices_are_scipys(rigid, rng):
    dq = general_dual_quaternions(rng)
    tf = rigid.from_dual_quat(dq, scalar_first=True)
    h = tf.as_matrix()
    assert_allclose(dual.to_homogeneous(dq), h, rtol=0, atol=1e-12)
    expected = rigid.from_matrix(h).as_dual_quat(scalar_first=True)
    assert up_to_sign(dual.from_homogeneous(h), expected).max() < 1e-13


# ------------------------------------------------ against the lecture's 4x4 matrices


def test_to_homogeneous_is_the_lectures_h(rng):
    q, t, dq = random_motions(rng)
    assert_allclose(dual.to_homogeneous(dq), lecture_h(q, t), rtol=0, atol=1e-14 * 8)
    assert_allclose(dual.to_homogeneous(dq), qn.to_homogeneous(q, t), rtol=0, atol=1e-14 * 8)


def test_mul_composes_as_the_matrices_do(rng):
    qa, ta, a = random_motions(rng)
    qb, tb, b = random_motions(rng)
    expected = lecture_h(qa, ta) @ lecture_h(qb, tb)
    assert_allclose(dual.to_homogeneous(dual.mul(a, b)), expected, rtol=0, atol=1e-13)
    # Not commutative: the other order is another motion.
    other = dual.to_homogeneous(dual.mul(b, a))
    assert np.abs(other - expected).max(axis=(-2, -1)).min() > 1e-6


def test_mul_of_any_dual_quaternions_composes_their_motions(rng):
    # Non-unit, d not ⟂ r: each is read as normalize makes it, and products
    # of such read as the composition.
    a, b = general_dual_quaternions(rng), general_dual_quaternions(rng)
    expected = dual.to_homogeneous(a) @ dual.to_homogeneous(b)
    assert_allclose(dual.to_homogeneous(dual.mul(a, b)), expected, rtol=0, atol=1e-12)


def test_inv_is_the_inverse_matrix(rng):
    q, t, dq = random_motions(rng, scale=10)
    expected = np.linalg.inv(lecture_h(q, t))
    assert_allclose(dual.to_homogeneous(dual.inv(dq)), expected, rtol=0, atol=1e-13)
    assert_allclose(dual.to_homogeneous(dual.conj(dq)), expected, rtol=0, atol=1e-13)
    general = general_dual_quaternions(rng)
    expected = np.linalg.inv(dual.to_homogeneous(general))
    assert_allclose(dual.to_homogeneous(dual.inv(general)), expected, rtol=0, atol=1e-11)


def test_transform_is_h_times_the_point(rng):
    q, t, dq = random_motions(rng, scale=5)
    p = rng.normal(size=(N, 3)) * 5
    assert_allclose(dual.transform(dq, p), apply_h(lecture_h(q, t), p), rtol=0, atol=1e-13)
    # One motion over many points, many motions over one point.
    h = lecture_h(q, t)
    assert_allclose(dual.transform(dq[0], p), apply_h(h[0], p), rtol=0, atol=1e-13)
    assert_allclose(dual.transform(dq, p[0]), apply_h(h, p[0]), rtol=0, atol=1e-13)
    assert dual.transform(dq[:, None], p[:7]).shape == (N, 7, 3)


def test_from_homogeneous_reads_the_lectures_h(rng):
    q, t, dq = random_motions(rng, scale=5)
    got = dual.from_homogeneous(lecture_h(q, t))
    assert up_to_sign(got, dq).max() < 1e-14 * 8
    assert (got[:, 0] >= 0).all()  # the rotation as from_matrix reads it: w ≥ 0
    _, t_back = dual.to_rotation_translation(got)
    assert_allclose(t_back, t, rtol=0, atol=1e-13)
    assert_array_equal(got[:, :4], qn.from_matrix(lecture_h(q, t)))


def test_from_homogeneous_of_a_matrix_near_a_rotation_is_its_nearest_rotation(rng):
    q, t, _ = random_motions(rng, 200)
    h = lecture_h(q, t)
    h[:, :3, :3] *= 1.5  # a scaled rotation: from_matrix gives the rotation
    got = dual.from_homogeneous(h)
    assert_allclose(got[:, :4], qn.from_matrix(h[:, :3, :3]), rtol=0, atol=1e-15)
    assert_allclose(dual.to_rotation_translation(got)[1], t, rtol=0, atol=1e-13)


# ------------------------------------------------ properties


def test_inv_times_dq_is_the_identity(rng):
    dq = general_dual_quaternions(rng)
    ones = np.broadcast_to(IDENTITY, dq.shape)
    assert_allclose(dual.mul(dual.inv(dq), dq), ones, rtol=0, atol=1e-14 * 8)
    assert_allclose(dual.mul(dq, dual.inv(dq)), ones, rtol=0, atol=1e-14 * 8)


def test_normalize_makes_unit_dual_quaternions_of_the_same_motion(rng):
    dq = general_dual_quaternions(rng)
    unit = dual.normalize(dq)
    r, d = unit[:, :4], unit[:, 4:]
    assert_allclose(np.linalg.norm(r, axis=-1), 1, rtol=0, atol=4e-16)
    assert np.abs(np.sum(r * d, axis=-1)).max() < 1e-15 * np.abs(d).max()
    # dq conj(dq) = ‖r‖² + ε 2 (r·d): 1 for a unit dual quaternion.
    assert_allclose(
        dual.mul(unit, dual.conj(unit)), np.broadcast_to(IDENTITY, dq.shape), atol=1e-15 * 4
    )
    assert_allclose(dual.normalize(unit), unit, rtol=0, atol=4e-16 * np.abs(unit).max())
    # The same rotation (the sign kept) and the same translation.
    (q, t), (q1, t1) = dual.to_rotation_translation(dq), dual.to_rotation_translation(unit)
    assert_allclose(q1, q, rtol=0, atol=1e-15)
    assert_allclose(t1, t, rtol=1e-14, atol=1e-14)
    assert_allclose(r, qn.normalize(dq[:, :4]), rtol=0, atol=4e-16)


def test_normalize_drops_the_part_of_d_along_r(rng):
    _, _, dq = random_motions(rng)
    along = rng.normal(size=(N, 1)) * dq[:, :4]
    changed = np.concatenate([dq[:, :4], dq[:, 4:] + along], axis=-1)
    assert_allclose(dual.normalize(changed), dq, rtol=0, atol=1e-14 * 8)
    assert_allclose(dual.to_homogeneous(changed), dual.to_homogeneous(dq), rtol=0, atol=1e-14 * 8)


def test_conj_is_inv_for_unit_dual_quaternions(rng):
    dq = dual.normalize(general_dual_quaternions(rng))
    assert_allclose(dual.conj(dq), dual.inv(dq), rtol=0, atol=1e-15 * 4 * np.abs(dq).max())
    assert_array_equal(dual.conj(dual.conj(dq)), dq)
    assert_array_equal(dual.conj(dq), dq * [1, -1, -1, -1, 1, -1, -1, -1])


def test_rotation_translation_round_trip(rng):
    q, t, dq = random_motions(rng, scale=100)
    q_back, t_back = dual.to_rotation_translation(dq)
    assert_allclose(q_back, qn.normalize(q), rtol=0, atol=1e-15)  # the sign kept
    assert_allclose(t_back, t, rtol=1e-14, atol=1e-12)
    again = dual.from_rotation_translation(q_back, t_back)
    assert_allclose(again, dq, rtol=0, atol=1e-12)


def test_dual_part_is_half_t_times_r(rng):
    # d = ½ (0, t) r, the Hamilton product written out independently.
    from reference import hamilton

    q, t, dq = random_motions(rng)
    expected = 0.5 * hamilton(np.concatenate([np.zeros((N, 1)), t], -1), qn.normalize(q))
    assert_allclose(dq[:, 4:], expected, rtol=0, atol=1e-15 * 8)


def test_transform_of_a_product_is_the_transforms_in_turn(rng):
    a, b = general_dual_quaternions(rng), general_dual_quaternions(rng)
    p = rng.normal(size=(N, 3))
    expected = dual.transform(a, dual.transform(b, p))
    assert_allclose(dual.transform(dual.mul(a, b), p), expected, rtol=0, atol=1e-11)


def test_minus_dq_is_the_same_motion(rng):
    dq = general_dual_quaternions(rng)
    p = rng.normal(size=(N, 3))
    assert_allclose(dual.transform(-dq, p), dual.transform(dq, p), rtol=0, atol=1e-14)
    assert_allclose(dual.to_homogeneous(-dq), dual.to_homogeneous(dq), rtol=0, atol=1e-14)
    assert_array_equal(dual.to_rotation_translation(-dq)[1], dual.to_rotation_translation(dq)[1])


def test_the_identity_and_pure_motions():
    assert_array_equal(dual.from_rotation_translation([1, 0, 0, 0], [0, 0, 0]), IDENTITY)
    p = np.array([[1.0, -2.0, 3.0]])
    assert_array_equal(dual.transform(IDENTITY, p), p)
    shift = dual.from_rotation_translation([1, 0, 0, 0], [1, 2, 3])
    assert_array_equal(dual.transform(shift, p), p + np.array([1, 2, 3]))
    assert_array_equal(dual.to_homogeneous(shift)[:3, 3], [1, 2, 3])
    assert_array_equal(dual.inv(shift), dual.from_rotation_translation([1, 0, 0, 0], [-1, -2, -3]))
    turn = dual.from_rotation_translation([0, 0, 0, 1], [0, 0, 0])  # half-turn about z
    assert_array_equal(dual.transform(turn, p), [[-1.0, 2.0, 3.0]])


# ------------------------------------------------ degenerate input


def _no_floating_point_warning(call):
    """call(), which must raise no IEEE flag that NumPy reports by default (all
    but underflow, which NumPy ignores: tiny results may be subnormal or 0)."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with np.errstate(all="raise", under="ignore"):
            return call()


ZERO_REAL = np.array([0.0, 0, 0, 0, 1, 2, 3, 4])
READERS = {
    "to_rotation_translation": lambda dq: np.concatenate(dual.to_rotation_translation(dq), axis=-1),
    "inv": dual.inv,
    "normalize": dual.normalize,
    "transform": lambda dq: dual.transform(dq, [1.0, 2, 3]),
    "to_homogeneous": lambda dq: dual.to_homogeneous(dq)[..., :3, :].reshape(
        *np.shape(dq)[:-1], 12
    ),
}


@pytest.mark.parametrize("name", list(READERS))
def test_a_zero_real_part_is_no_motion(name):
    with pytest.warns(RuntimeWarning, match="invalid value"):
        got = READERS[name](ZERO_REAL)
    assert np.isnan(got).all()
    # Batched too, beside ordinary items that stay as they are.
    batch = np.stack([IDENTITY, ZERO_REAL, IDENTITY])
    with pytest.warns(RuntimeWarning, match="invalid value"):
        got = READERS[name](batch)
    assert np.isnan(got[1]).all()
    assert not np.isnan(got[[0, 2]]).any()


def test_to_homogeneous_of_no_motion_keeps_its_last_row():
    with pytest.warns(RuntimeWarning):
        h = dual.to_homogeneous(ZERO_REAL)
    assert_array_equal(h[3], [0, 0, 0, 1])


def test_from_rotation_translation_of_a_zero_quaternion():
    with pytest.warns(RuntimeWarning, match="invalid value"):
        got = dual.from_rotation_translation([0, 0, 0, 0], [1, 2, 3])
    assert np.isnan(got).all()


def test_mul_and_conj_are_algebra_for_any_input():
    # No motion is read: a zero real part is a value like any other.
    assert_array_equal(_no_floating_point_warning(lambda: dual.mul(ZERO_REAL, IDENTITY)), ZERO_REAL)
    assert_array_equal(
        _no_floating_point_warning(lambda: dual.conj(ZERO_REAL)),
        [0, -0.0, -0.0, -0.0, 1, -2, -3, -4],
    )


@pytest.mark.parametrize(
    "last_row",
    [[0, 0, 0, 2], [0, 0, 0, 0], [0, 0, 1e-300, 1], [1, 0, 0, 1], [0, 0, 0, -1], [0, 0, 0, np.inf]],
)
def test_from_homogeneous_refuses_a_last_row_that_is_not_0001(last_row):
    h = qn.to_homogeneous([1.0, 2, 3, 4], [1, 2, 3])
    h[3] = last_row
    with pytest.warns(RuntimeWarning, match="invalid value"):
        got = dual.from_homogeneous(h)
    assert np.isnan(got).all()
    batch = np.stack([qn.to_homogeneous([1.0, 2, 3, 4], [1, 2, 3]), h])
    with pytest.warns(RuntimeWarning, match="invalid value"):
        got = dual.from_homogeneous(batch)
    assert np.isnan(got[1]).all()
    assert not np.isnan(got[0]).any()


def test_from_homogeneous_accepts_negative_zeros_in_the_last_row():
    h = qn.to_homogeneous([1.0, 2, 3, 4], [1, 2, 3])
    expected = dual.from_homogeneous(h)
    h[3, :3] = -0.0
    assert_array_equal(_no_floating_point_warning(lambda: dual.from_homogeneous(h)), expected)


@pytest.mark.parametrize("column", [0, 1, 2, 3])
def test_from_homogeneous_of_a_nan_last_row_is_quietly_nan(column):
    h = qn.to_homogeneous([1.0, 2, 3, 4], [1, 2, 3])
    h[3, column] = np.nan
    got = _no_floating_point_warning(lambda: dual.from_homogeneous(h))
    assert np.isnan(got).all()


def test_from_homogeneous_of_a_reflection_is_nan():
    h = qn.to_homogeneous([1.0, 2, 3, 4], [1, 2, 3])
    h[:3, :3] *= -1
    with pytest.warns(RuntimeWarning, match="invalid value"):
        assert np.isnan(dual.from_homogeneous(h)).all()


def test_nan_input_is_quietly_nan():
    nan = np.full(8, np.nan)
    for name, reader in READERS.items():
        assert np.isnan(_no_floating_point_warning(lambda reader=reader: reader(nan))).all(), name


@pytest.mark.parametrize("scale", [1e300, 1e150, 1e-150, 1e-300, 2.0**-1040])
def test_huge_and_tiny_dual_quaternions_are_the_same_motion(rng, scale):
    # dq and s dq are one motion for any s > 0: every reading of it must come
    # out the same, without overflow or underflow, down to subnormal s.
    dq = general_dual_quaternions(rng, 200)
    dq /= np.abs(dq).max(axis=-1, keepdims=True)
    scaled = dq * scale
    q, t = dual.to_rotation_translation(dq)
    qs, ts = _no_floating_point_warning(lambda: dual.to_rotation_translation(scaled))
    tolerance = 1e-9 if scale < 1e-307 else 1e-13  # subnormal input has fewer digits
    assert_allclose(qs, q, rtol=0, atol=tolerance)
    assert_allclose(ts, t, rtol=tolerance, atol=tolerance * np.abs(t).max())
    assert_allclose(
        dual.normalize(scaled),
        dual.normalize(dq),
        rtol=0,
        atol=tolerance * np.abs(dual.normalize(dq)).max(),
    )
    p = rng.normal(size=(200, 3))
    transformed = _no_floating_point_warning(lambda: dual.transform(scaled, p))
    assert_allclose(
        transformed, dual.transform(dq, p), rtol=0, atol=tolerance * 10 * np.abs(t).max()
    )
    h = _no_floating_point_warning(lambda: dual.to_homogeneous(scaled))
    assert_allclose(h, dual.to_homogeneous(dq), rtol=0, atol=tolerance * 10 * np.abs(t).max())


def test_huge_dual_part_beside_a_large_real_part():
    # r = 1e150, d = 1e300: t = 2e150. (Rescaling r alone let d r̄ overflow.)
    dq = np.array([1e150, 0, 0, 0, 0, 1e300, 0, 0])
    q, t = _no_floating_point_warning(lambda: dual.to_rotation_translation(dq))
    assert_array_equal(q, [1, 0, 0, 0])
    assert_allclose(t, [2e150, 0, 0], rtol=1e-15)
    assert_allclose(
        _no_floating_point_warning(lambda: dual.normalize(dq)),
        [1, 0, 0, 0, 0, 1e150, 0, 0],
        rtol=1e-15,
    )
    assert_allclose(
        _no_floating_point_warning(lambda: dual.transform(dq, [1.0, 0, 0])),
        [2e150, 0, 0],
        rtol=1e-15,
    )


def test_a_subnormal_real_part_with_a_zero_dual_part_is_the_rotation_alone():
    dq = np.array([5e-324, 0, 0, 0, 0, 0, 0, 0])
    assert_array_equal(_no_floating_point_warning(lambda: dual.normalize(dq)), IDENTITY)
    q, t = _no_floating_point_warning(lambda: dual.to_rotation_translation(dq))
    assert_array_equal(q, [1, 0, 0, 0])
    assert_array_equal(t, [0, 0, 0])


@pytest.mark.parametrize("t", [[1.7e308, 1.7e308, 0], [1e300, -1e300, 1e300], [1e-300, 0, 5e-324]])
def test_from_rotation_translation_of_huge_and_tiny_translations(rng, t):
    # |d| = |t| / 2: representable for every finite t, so no overflow anywhere.
    q = random_unit_quaternions(rng, 50)
    dq = _no_floating_point_warning(lambda: dual.from_rotation_translation(q, t))
    assert np.isfinite(dq).all()
    assert_allclose(
        np.linalg.norm(dq[:, 4:] / 1e300, axis=-1) * 1e300,
        np.linalg.norm(np.asarray(t) / 1e300) * 0.5e300,
        rtol=1e-14,
    )
    if np.abs(t).max() < 1e308:
        back = _no_floating_point_warning(lambda: dual.to_rotation_translation(dq)[1])
        assert_allclose(
            back, np.broadcast_to(t, back.shape), rtol=1e-14, atol=1e-14 * np.abs(t).max()
        )


def test_huge_points_and_translations_transform_without_overflow(rng):
    q = random_unit_quaternions(rng, 50)
    dq = dual.from_rotation_translation(q, [1e300, 0, 0])
    p = np.array([1e300, 0, 0])
    got = _no_floating_point_warning(lambda: dual.transform(dq, p))
    expected = qn.rotate(q, p) + np.array([1e300, 0, 0])
    assert_allclose(got, expected, rtol=0, atol=1e286)


def test_inv_of_huge_and_tiny_dual_quaternions(rng):
    dq = general_dual_quaternions(rng, 200)
    for scale in (1e150, 1e-150):
        got = _no_floating_point_warning(lambda scale=scale: dual.inv(dq * scale))
        assert_allclose(
            got * scale, dual.inv(dq), rtol=1e-13, atol=1e-13 * np.abs(dual.inv(dq)).max()
        )


# ------------------------------------------------ dtypes and bad input


F32_CALLS = {
    "from_rotation_translation": lambda x: dual.from_rotation_translation(x[:4], x[4:7]),
    "to_rotation_translation": lambda x: dual.to_rotation_translation(x),
    "mul": lambda x: dual.mul(x, x),
    "conj": dual.conj,
    "inv": dual.inv,
    "normalize": dual.normalize,
    "transform": lambda x: dual.transform(x, x[:3]),
    "to_homogeneous": dual.to_homogeneous,
    "from_homogeneous": lambda x: dual.from_homogeneous(dual.to_homogeneous(x)),
}


@pytest.mark.parametrize("name", list(F32_CALLS))
def test_float32_in_float32_out(name):
    x = np.array([1.0, 2, 3, 4, 5, 6, 7, 8], dtype=np.float32)
    got = F32_CALLS[name](x)
    for result in got if isinstance(got, tuple) else (got,):
        assert result.dtype == np.float32
    got64 = F32_CALLS[name](x.astype(np.float64))
    for a, b in zip(
        got if isinstance(got, tuple) else (got,),
        got64 if isinstance(got64, tuple) else (got64,),
        strict=True,
    ):
        assert_allclose(a, b, rtol=1e-6, atol=1e-6 * np.abs(b).max())


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (
            lambda: dual.mul(np.ones(7), IDENTITY),
            r"^a must have shape \(\.\.\., 8\); got shape \(7,\)$",
        ),
        (
            lambda: dual.mul(IDENTITY, np.ones(4)),
            r"^b must have shape \(\.\.\., 8\); got shape \(4,\)$",
        ),
        (
            lambda: dual.conj(np.ones((2, 4))),
            r"^dq must have shape \(\.\.\., 8\); got shape \(2, 4\)$",
        ),
        (lambda: dual.inv(np.ones(9)), r"^dq must have shape \(\.\.\., 8\)"),
        (lambda: dual.normalize([1.0, 0, 0, 0]), r"^dq must have shape \(\.\.\., 8\)"),
        (lambda: dual.to_rotation_translation(np.ones(6)), r"^dq must have shape \(\.\.\., 8\)"),
        (
            lambda: dual.to_homogeneous(np.eye(4)),
            r"^dq must have shape \(\.\.\., 8\); got shape \(4, 4\)$",
        ),
        (
            lambda: dual.transform(IDENTITY, np.ones(4)),
            r"^points must have shape \(\.\.\., 3\); got shape \(4,\)$",
        ),
        (lambda: dual.transform(np.ones(4), np.ones(3)), r"^dq must have shape \(\.\.\., 8\)"),
        (
            lambda: dual.from_rotation_translation(np.ones(3), np.ones(3)),
            r"^q must have shape \(\.\.\., 4\)",
        ),
        (
            lambda: dual.from_rotation_translation(np.ones(4), np.ones(4)),
            r"^t must have shape \(\.\.\., 3\)",
        ),
        (
            lambda: dual.from_homogeneous(np.eye(3)),
            r"^h must have shape \(\.\.\., 4, 4\); got shape \(3, 3\)$",
        ),
        (lambda: dual.from_homogeneous(np.ones(16)), r"^h must have shape \(\.\.\., 4, 4\)"),
        (
            lambda: dual.mul(np.ones((2, 8)), np.ones((3, 8))),
            r"^a and b do not broadcast together: shapes \(2, 8\), \(3, 8\)$",
        ),
        (
            lambda: dual.transform(np.ones((2, 8)), np.ones((3, 3))),
            r"^dq and points do not broadcast together: shapes \(2, 8\), \(3, 3\)$",
        ),
    ],
)
def test_bad_shapes_name_the_argument(call, message):
    with pytest.raises(ValueError, match=message):
        call()


def test_bad_dtypes_and_out_name_the_argument():
    with pytest.raises(TypeError, match=r"^dq must hold real numbers"):
        dual.normalize(IDENTITY.astype(complex))
    with pytest.raises(TypeError, match=r"^points must hold real numbers"):
        dual.transform(IDENTITY, ["a", "b", "c"])
    with pytest.raises(ValueError, match=r"^out must have shape \(8,\); got shape \(4,\)$"):
        dual.mul(IDENTITY, IDENTITY, out=np.empty(4))
    with pytest.raises(TypeError, match=r"unexpected keyword argument 'out'"):
        dual.to_rotation_translation(IDENTITY, out=np.empty(4))  # type: ignore[call-arg]
