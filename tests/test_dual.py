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

import math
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
    with pytest.raises(TypeError, match=r"^out must be a tuple of 2 arrays, one for each result"):
        dual.to_rotation_translation(IDENTITY, out=np.empty(4))  # type: ignore[call-overload]
    with pytest.raises(ValueError, match=r"^out\[1\] must have shape \(3,\); got shape \(4,\)$"):
        dual.to_rotation_translation(IDENTITY, out=(np.empty(4), np.empty(4)))


# ---------------------------------------------------------------- screws, exponential coordinates, sclerp
# to_exp_coords / from_exp_coords against SciPy's RigidTransform (skipped where
# SciPy has none) and the 4x4 matrix exponential; to_screw / from_screw against
# Chasles' construction; sclerp's endpoints, half steps, pure translations and
# rotations, its fixed screw axis and SciPy's a (a⁻¹ b)ᵗ; degenerate input.


def screw_test_motions(rng, n, *, near=True):
    """Unit dual quaternions: random rotations (a third near the identity, a third
    near half-turns) and translations of length 10^-3 .. 10^3."""
    q = rng.normal(size=(n, 4))
    if near:
        third = n // 3
        q[:third, 1:] *= 10.0 ** rng.uniform(-9, -1, (third, 1))
        q[third : 2 * third, 0] *= 10.0 ** rng.uniform(-9, -1, third)
    t = rng.normal(size=(n, 3)) * 10.0 ** rng.uniform(-3, 3, (n, 1))
    return qn.dual.from_rotation_translation(q, t)


def same_motion(a, b, atol):
    """a is b or −b (the same motion), to atol in every component."""
    a, b = np.broadcast_arrays(a, b)
    error = np.minimum(np.abs(a - b).max(axis=-1), np.abs(a + b).max(axis=-1))
    assert error.max() <= atol, error.max()


def skew(v):
    x, y, z = np.moveaxis(v, -1, 0)
    zero = np.zeros_like(x)
    return np.stack(
        [np.stack([zero, -z, y], -1), np.stack([z, zero, -x], -1), np.stack([-y, x, zero], -1)], -2
    )


def matrix_exponential(xi):
    """The 4x4 matrix exponential of [S ρ; 0 0], by its Taylor series after scaling
    and squaring (in float64, far below the tolerances used)."""
    tau = np.zeros((*xi.shape[:-1], 4, 4))
    tau[..., :3, :3] = skew(xi[..., :3])
    tau[..., :3, 3] = xi[..., 3:]
    squarings = 8
    a = tau / 2.0**squarings
    term, total = (
        np.broadcast_to(np.eye(4), a.shape).copy(),
        np.broadcast_to(np.eye(4), a.shape).copy(),
    )
    for k in range(1, 20):
        term = term @ a / k
        total = total + term
    for _ in range(squarings):
        total = total @ total
    return total


def test_exp_coords_agree_with_scipy(rng, rigid):
    dq = screw_test_motions(rng, 5000)
    expected = rigid.from_dual_quat(dq, scalar_first=True).as_exp_coords()
    got = qn.dual.to_exp_coords(dq)
    scale = 1 + np.abs(expected).max(axis=-1, keepdims=True)
    # SciPy's matrix route to the rotation vector near θ = π loses digits: 1e-9 there.
    assert np.abs(got - expected).max(axis=-1, initial=0).max() < 1e-8 * scale.max()
    near_pi = np.linalg.norm(expected[:, :3], axis=-1) > np.pi - 1e-6
    assert_allclose(got[~near_pi], expected[~near_pi], rtol=0, atol=1e-12 * scale.max())
    # −dq is the same motion: the same coordinates.
    assert_array_equal(qn.dual.to_exp_coords(-dq), got)


def test_from_exp_coords_agrees_with_scipy(rng, rigid):
    xi = rng.normal(size=(5000, 6)) * np.array([1, 1, 1, 10, 10, 10])
    xi[:1000, :3] *= 10.0 ** rng.uniform(-12, -2, (1000, 1))  # small rotations
    expected = rigid.from_exp_coords(xi)
    got = qn.dual.from_exp_coords(xi)
    assert_allclose(qn.dual.to_homogeneous(got), expected.as_matrix(), rtol=0, atol=1e-12)
    same_motion(got, expected.as_dual_quat(scalar_first=True), 1e-12)


def test_sclerp_agrees_with_scipys_power(rng, rigid):
    a, b = screw_test_motions(rng, 2000), screw_test_motions(rng, 2000)
    t = rng.uniform(-0.5, 1.5, 2000)
    ta, tb = (rigid.from_dual_quat(x, scalar_first=True) for x in (a, b))
    relative = (ta.inv() * tb).as_exp_coords()
    keep = np.linalg.norm(relative[:, :3], axis=-1) < np.pi - 1e-6  # the shorter path is determined
    expected = ta * rigid.from_exp_coords(relative * t[:, None])
    got = qn.dual.sclerp(a, b, t)
    assert_allclose(
        qn.dual.to_homogeneous(got)[keep], expected.as_matrix()[keep], rtol=0, atol=1e-9
    )


def test_from_exp_coords_is_the_matrix_exponential(rng):
    xi = rng.normal(size=(500, 6)) * 2
    xi[:100, :3] *= 1e-9
    xi[100:150, :3] = 0  # pure translations
    got = qn.dual.to_homogeneous(qn.dual.from_exp_coords(xi))
    assert_allclose(got, matrix_exponential(xi), rtol=0, atol=1e-11)
    # The rotation is exp(φ/2), from_rotvec's (w ≥ 0 for θ ≤ π).
    assert_allclose(
        qn.dual.from_exp_coords(xi)[:, :4], qn.from_rotvec(xi[:, :3]), rtol=0, atol=1e-15
    )


def test_exp_coords_round_trip(rng):
    dq = screw_test_motions(rng, 3000)
    same_motion(qn.dual.from_exp_coords(qn.dual.to_exp_coords(dq)), dq, 1e-12 * 1e3)
    phi = rng.normal(size=(3000, 3))
    phi *= rng.uniform(0, np.pi - 1e-3, (3000, 1)) / np.linalg.norm(phi, axis=-1, keepdims=True)
    xi = np.concatenate([phi, rng.normal(size=(3000, 3))], axis=-1)
    assert_allclose(qn.dual.to_exp_coords(qn.dual.from_exp_coords(xi)), xi, rtol=0, atol=1e-11)


def test_exp_coords_of_pure_translations_and_rotations_are_exact():
    t = np.array([[0.5, -2.0, 3.0], [1e-300, 0, 0], [1e300, 0, 0]])
    xi = qn.dual.to_exp_coords(qn.dual.from_rotation_translation([1, 0, 0, 0], t))
    assert_array_equal(xi, np.concatenate([np.zeros_like(t), t], axis=-1))
    dq = qn.dual.from_exp_coords(np.concatenate([np.zeros_like(t), t], axis=-1))
    assert_array_equal(qn.dual.to_rotation_translation(dq)[1], t)
    assert_array_equal(qn.dual.from_exp_coords(np.zeros(6)), [1, 0, 0, 0, 0, 0, 0, 0])
    assert_array_equal(qn.dual.to_exp_coords([1, 0, 0, 0, 0, 0, 0, 0]), np.zeros(6))
    rotation = qn.from_rotvec([0.3, -0.2, 0.1])
    xi = qn.dual.to_exp_coords(qn.dual.from_rotation_translation(rotation, [0, 0, 0]))
    assert_array_equal(xi[3:], [0, 0, 0])
    assert_allclose(xi[:3], [0.3, -0.2, 0.1], rtol=1e-15)


@pytest.mark.parametrize(
    "theta", [0.0, 1e-300, 1e-200, 1e-30, 1e-8, 1e-4, 0.2499, 0.25, 0.2501, 1.0, 3.0]
)
def test_exp_coords_near_angle_zero_are_the_series(theta):
    # V⁻¹ t and V ρ against their power series (no 0/0, no cancellation) for
    # a rotation about z and a translation with parts along and across it.
    phi = np.array([0.0, 0.0, theta])
    rho = np.array([1.0, -2.0, 0.5])
    # V ρ for φ = θ e_z: (1 − cos θ)/θ² and (θ − sin θ)/θ³ by their series.
    k1 = sum((-1) ** n * theta ** (2 * n) / math.factorial(2 * n + 2) for n in range(12))
    k2 = sum((-1) ** n * theta ** (2 * n) / math.factorial(2 * n + 3) for n in range(12))
    s = skew(phi)
    t = (np.eye(3) + k1 * s + k2 * s @ s) @ rho
    dq = qn.dual.from_exp_coords(np.concatenate([phi, rho]))
    # (the alternating series itself rounds to a few ε at θ ≥ 1)
    tol = 4e-16 if theta < 1 else 1e-14
    assert_allclose(qn.dual.to_rotation_translation(dq)[1], t, rtol=tol, atol=tol)
    xi = qn.dual.to_exp_coords(dq)
    assert_allclose(xi, np.concatenate([phi, rho]), rtol=1e-15, atol=1e-15)


def test_exp_coords_at_a_half_turn():
    # θ = π: cot(θ/2) = 0, k = 1/π²; the rotation vector has length π.
    dq = qn.dual.from_rotation_translation([0, 0, 0, 1], [1, 2, 3])
    xi = qn.dual.to_exp_coords(dq)
    t = np.array([1.0, 2.0, 3.0])
    phi = np.array([0, 0, np.pi])
    expected = t - np.cross(phi, t) / 2 + (phi @ t) * phi / np.pi**2 - t * 0  # a = 0
    expected = -np.cross(phi, t) / 2 + (phi @ t) * phi / np.pi**2
    assert_allclose(xi, np.concatenate([phi, expected]), rtol=0, atol=1e-15)
    same_motion(qn.dual.from_exp_coords(xi), dq, 1e-15)


def chasles(axis, angle, pitch, moment, x):
    """R (x − p) + p + pitch l about the line (l, m) through p = l × m."""
    p = np.cross(axis, moment)
    turned = qn.rotate(qn.from_axis_angle(axis, angle), x - p)
    return turned + p + pitch[..., None] * axis


def test_screws_are_chasles_motions(rng):
    dq = screw_test_motions(rng, 3000)
    axis, angle, pitch, moment = qn.dual.to_screw(dq)
    assert_allclose(np.linalg.norm(axis, axis=-1), 1, rtol=0, atol=1e-15)
    assert ((angle >= 0) & (angle <= np.pi)).all()
    size = 1 + np.linalg.norm(moment, axis=-1)
    assert (np.abs(np.sum(axis * moment, axis=-1)) <= 1e-14 * size).all()
    x = rng.normal(size=(3000, 3)) * 10
    scale = 1 + size[:, None] + np.abs(pitch)[:, None]
    assert (
        np.abs(qn.dual.transform(dq, x) - chasles(axis, angle, pitch, moment, x)) < 1e-11 * scale
    ).all()
    # The angle is the rotation's, the pitch the translation along the axis.
    q, t = qn.dual.to_rotation_translation(dq)
    assert_allclose(angle, qn.angle(q), rtol=1e-12, atol=1e-15)
    assert_allclose(pitch, np.sum(t * axis, axis=-1), rtol=0, atol=1e-12 * np.abs(t).max())


def test_screw_round_trip(rng):
    dq = screw_test_motions(rng, 3000)
    same_motion(qn.dual.from_screw(*qn.dual.to_screw(dq)), dq, 1e-9)
    axis = rng.normal(size=(3000, 3))
    axis /= np.linalg.norm(axis, axis=-1, keepdims=True)
    angle = rng.uniform(0.01, np.pi - 0.01, 3000)
    pitch = rng.normal(size=3000)
    moment = np.cross(rng.normal(size=(3000, 3)), axis)
    for got, want in zip(
        qn.dual.to_screw(qn.dual.from_screw(axis, angle, pitch, moment)),
        (axis, angle, pitch, moment),
        strict=True,
    ):
        assert_allclose(got, want, rtol=0, atol=1e-12)


def test_from_screw_normalizes_the_axis_and_drops_the_moment_along_it(rng):
    axis = rng.normal(size=(100, 3))
    unit = axis / np.linalg.norm(axis, axis=-1, keepdims=True)
    angle, pitch = rng.normal(size=100), rng.normal(size=100)
    moment = np.cross(rng.normal(size=(100, 3)), unit)
    expected = qn.dual.from_screw(unit, angle, pitch, moment)
    along = rng.normal(size=(100, 1)) * unit
    assert_allclose(
        qn.dual.from_screw(3 * axis, angle, pitch, moment + along), expected, rtol=0, atol=1e-14
    )
    # The result is a unit dual quaternion: ‖r‖ = 1 and r · d = 0.
    assert_allclose(np.linalg.norm(expected[:, :4], axis=-1), 1, atol=1e-15)
    assert np.abs(np.sum(expected[:, :4] * expected[:, 4:], axis=-1)).max() < 1e-15 * 10


def test_screws_of_degenerate_motions():
    # Pure translation: no rotation axis; the axis along t, pitch ‖t‖, moment 0.
    axis, angle, pitch, moment = qn.dual.to_screw(
        qn.dual.from_rotation_translation([1, 0, 0, 0], [0, 3, 4])
    )
    assert_allclose(axis, [0, 0.6, 0.8], rtol=1e-15)
    assert angle == 0
    assert pitch == 5
    assert_array_equal(moment, [0, 0, 0])
    # Identity: the axis of to_axis_angle, all else 0.
    axis, angle, pitch, moment = qn.dual.to_screw([1, 0, 0, 0, 0, 0, 0, 0])
    assert_array_equal(axis, [1, 0, 0])
    assert angle == 0
    assert pitch == 0
    assert_array_equal(moment, [0, 0, 0])
    # Half-turn about the line x = 1, y = 0 (along z), rising 5.
    dq = qn.dual.from_rotation_translation([0, 0, 0, 1], [2, 0, 5])
    axis, angle, pitch, moment = qn.dual.to_screw(dq)
    assert angle == np.pi
    assert_array_equal(axis, [0, 0, 1])
    assert pitch == 5
    assert_allclose(moment, np.cross([1, 0, 0], [0, 0, 1]), atol=1e-15)
    # A pure translation is a screw of angle 0 about any axis along t.
    dq = qn.dual.from_screw([0, 0, 1], 0, 2, [1, 2, 0])
    assert_allclose(dq, [1, 0, 0, 0, 0, 0, 0, 1], atol=0)


def test_degenerate_input_gives_nan_with_a_warning():
    with pytest.warns(RuntimeWarning, match="invalid"):
        xi = qn.dual.to_exp_coords(np.zeros(8))
    assert np.isnan(xi).all()
    with pytest.warns(RuntimeWarning, match="invalid"):
        result = qn.dual.to_screw(np.zeros(8))
    assert all(np.isnan(r).all() for r in result)
    with pytest.warns(RuntimeWarning, match="invalid"):
        dq = qn.dual.from_screw([0, 0, 0], 1, 1, [0, 0, 0])
    assert np.isnan(dq).all()
    with pytest.warns(RuntimeWarning, match="invalid"):
        dq = qn.dual.sclerp(np.zeros(8), [1, 0, 0, 0, 0, 0, 0, 0], 0.5)
    assert np.isnan(dq).all()
    # NaN input: NaN out, quietly (as NumPy).
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert np.isnan(qn.dual.to_exp_coords(np.full(8, np.nan))).all()
        assert np.isnan(qn.dual.from_exp_coords(np.full(6, np.nan))).all()
        assert np.isnan(qn.dual.sclerp(np.full(8, np.nan), [1, 0, 0, 0, 0, 0, 0, 0], 0.5)).all()


def test_sclerp_endpoints(rng):
    a, b = screw_test_motions(rng, 2000), screw_test_motions(rng, 2000)
    assert_allclose(qn.dual.sclerp(a, b, 0), qn.dual.normalize(a), rtol=0, atol=1e-15)
    same_motion(qn.dual.sclerp(a, b, 1), b, 1e-9)
    # Non-unit input is read as normalize() makes it unit.
    scaled = a * rng.uniform(0.1, 10, (2000, 1))
    assert_allclose(
        qn.dual.sclerp(scaled, 3 * b, 0.3), qn.dual.sclerp(a, b, 0.3), rtol=0, atol=1e-9
    )


def test_two_half_steps_make_the_whole_step(rng):
    # With m = sclerp(a, b, 1/2): the half step a⁻¹ m taken twice from a reaches b
    # (m (a⁻¹ m) = ±b), extrapolating from a through m to t = 2 reaches b, and the
    # second half from m to b is the first's continuation: sclerp(m, b, 1/2) =
    # sclerp(a, b, 3/4).
    a, b = screw_test_motions(rng, 2000), screw_test_motions(rng, 2000)
    m = qn.dual.sclerp(a, b, 0.5)
    same_motion(qn.dual.mul(m, qn.dual.mul(qn.dual.conj(a), m)), b, 1e-9)
    same_motion(qn.dual.sclerp(a, m, 2), b, 1e-9)
    same_motion(qn.dual.sclerp(m, b, 0.5), qn.dual.sclerp(a, b, 0.75), 1e-9)


def test_sclerp_of_a_pure_translation_is_linear_in_t(rng):
    q = rng.normal(size=(500, 4))
    ta, tb = rng.normal(size=(500, 3)), rng.normal(size=(500, 3)) * 100
    a, b = qn.dual.from_rotation_translation(q, ta), qn.dual.from_rotation_translation(q, tb)
    t = rng.uniform(-2, 3, 500)
    rotation, translation = qn.dual.to_rotation_translation(qn.dual.sclerp(a, b, t))
    assert_allclose(rotation, qn.normalize(q), rtol=0, atol=1e-15)
    assert_allclose(translation, ta + t[:, None] * (tb - ta), rtol=0, atol=1e-12)


def test_sclerp_of_pure_rotations_is_slerp(rng):
    p, q = rng.normal(size=(2, 2000, 4))
    zero = np.zeros(3)
    a, b = qn.dual.from_rotation_translation(p, zero), qn.dual.from_rotation_translation(q, zero)
    t = rng.uniform(-0.5, 1.5, 2000)
    got = qn.dual.sclerp(a, b, t)
    assert_allclose(got[:, :4], qn.slerp(p, q, t), rtol=0, atol=1e-14)
    assert_array_equal(qn.dual.to_rotation_translation(got)[1] == 0, True)


def test_sclerp_keeps_one_screw_axis(rng):
    # Every point of the path is a times a screw motion about one fixed line, by
    # t times the relative angle and pitch (0 < t ≤ 1: angles stay below π).
    a, b = screw_test_motions(rng, 300, near=False), screw_test_motions(rng, 300, near=False)
    axis, angle, pitch, moment = qn.dual.to_screw(qn.dual.mul(qn.dual.conj(a), b))
    keep = angle < np.pi - 1e-3
    for t in (0.1, 0.5, 0.9):
        step = qn.dual.mul(qn.dual.conj(a), qn.dual.sclerp(a, b, t))
        got = qn.dual.to_screw(step)
        scale = 1 + np.linalg.norm(moment, axis=-1) + np.abs(pitch)
        assert_allclose(got[0][keep], axis[keep], atol=1e-9)
        assert_allclose(got[1][keep], t * angle[keep], atol=1e-12)
        assert (np.abs(got[2] - t * pitch)[keep] < 1e-9 * scale[keep]).all()
        assert (np.abs(got[3] - moment)[keep] < 1e-9 * scale[keep, None]).all()


def test_sclerp_broadcasts(rng):
    a = screw_test_motions(rng, 1)[0]
    b = screw_test_motions(rng, 5)
    t = np.linspace(0, 1, 3)[:, None]
    got = qn.dual.sclerp(a, b, t)
    assert got.shape == (3, 5, 8)
    for i in range(3):
        for j in range(5):
            assert_array_equal(got[i, j], qn.dual.sclerp(a, b[j], t[i, 0]))


@pytest.mark.parametrize(
    ("function", "operands"),
    [
        (qn.dual.to_exp_coords, ("dq",)),
        (qn.dual.from_exp_coords, ("xi",)),
        (qn.dual.to_screw, ("dq",)),
        (qn.dual.from_screw, ("axis", "angle", "pitch", "moment")),
        (qn.dual.sclerp, ("a", "b", "t")),
    ],
)
def test_float32_stays_float32_and_near_float64(rng, function, operands):
    sizes = {"dq": 8, "xi": 6, "axis": 3, "moment": 3, "a": 8, "b": 8}
    values = []
    for name in operands:
        if name in ("dq", "a", "b"):
            values.append(screw_test_motions(rng, 50, near=False) * 0.5)
        elif name in sizes:
            values.append(rng.normal(size=(50, sizes[name])))
        else:
            values.append(rng.uniform(0, 1, 50))
    got = function(*(v.astype(np.float32) for v in values))
    want = function(*(v.astype(np.float32).astype(np.float64) for v in values))
    for g, w in zip(
        got if isinstance(got, tuple) else (got,),
        want if isinstance(want, tuple) else (want,),
        strict=True,
    ):
        assert g.dtype == np.float32
        scale = 1 + np.abs(w).max()
        assert np.abs(g - w).max() < 1e-4 * scale


def test_bad_input_names_the_argument():
    dq = [1, 0, 0, 0, 0, 0, 0, 0]
    with pytest.raises(ValueError, match=r"^dq must have shape \(\.\.\., 8\)"):
        qn.dual.to_exp_coords([1, 0, 0, 0])
    with pytest.raises(ValueError, match=r"^xi must have shape \(\.\.\., 6\)"):
        qn.dual.from_exp_coords(np.zeros(8))
    with pytest.raises(ValueError, match=r"^dq must have shape"):
        qn.dual.to_screw(np.zeros((2, 7)))
    with pytest.raises(ValueError, match=r"^moment must have shape \(\.\.\., 3\)"):
        qn.dual.from_screw([0, 0, 1], 1, 1, [0, 0])
    with pytest.raises(ValueError, match=r"^b must have shape \(\.\.\., 8\)"):
        qn.dual.sclerp(dq, dq[:7], 0.5)
    with pytest.raises(TypeError, match=r"^t must hold real numbers"):
        qn.dual.sclerp(dq, dq, 0.5j)
    with pytest.raises(ValueError, match=r"^t and a do not broadcast|broadcast"):
        qn.dual.sclerp(np.zeros((2, 8)), dq, [0.5, 0.25, 0.75])
    with pytest.raises(TypeError, match=r"^pitch must be array_like"):
        qn.dual.from_screw([0, 0, 1], 1, None, [0, 0, 0])


# ---------------------------------------------------------------- blend and mean
# dual.blend against closed forms (one motion repeated, pure translations, the
# screw midpoint as the principal square root of the relative 4x4 transform)
# and its symmetries; dual.mean against SciPy's RigidTransform.mean (where SciPy
# has it) and against quaternio.mean with NumPy's weighted mean of translations.


def _random_motions(rng, shape, scale=3.0):
    """Rotations q (any norm) and translations t, with H = [R(q) t; 0 1] from the
    quaternion family (no dual kernel involved)."""
    q = rng.normal(size=(*shape, 4))
    t = scale * rng.normal(size=(*shape, 3))
    return q, t, qn.to_homogeneous(q, t)


def test_blend_of_one_motion_repeated_is_that_motion(rng):
    q, t, h = _random_motions(rng, (2000,))
    dq = dual.from_rotation_translation(q, t)
    k = 4
    # any signs and norms of the copies, any positive weights
    copies = (
        dq[:, None, :]
        * rng.choice([-1.0, 1.0], (2000, k, 1))
        * 10.0 ** rng.uniform(-3, 3, (2000, k, 1))
    )
    weights = rng.uniform(0.01, 5, (2000, k))
    blended = dual.blend(copies, weights)
    np.testing.assert_allclose(dual.to_homogeneous(blended), h, rtol=0, atol=1e-13 * 10)
    # unit, and with the sign of the first copy
    np.testing.assert_allclose(np.linalg.norm(blended[:, :4], axis=-1), 1, rtol=0, atol=4e-16)
    np.testing.assert_allclose(np.einsum("ni,ni->n", blended[:, :4], blended[:, 4:]), 0, atol=1e-14)
    first = np.sign(copies[:, 0, 0])[:, None]
    np.testing.assert_allclose(blended * first, dq * np.sign(dq[:, :1]), rtol=0, atol=1e-14)


def test_blend_of_pure_translations_is_the_weighted_mean_translation(rng):
    # r = 1 for all: the blend's dual part is Σ w t / 2 over Σ w, any weights with a
    # non-zero sum, negative ones too (the blend is linear: extrapolation).
    t = rng.normal(size=(500, 3, 3))
    weights = rng.normal(size=(500, 3))
    weights[np.abs(weights.sum(axis=-1)) < 0.1, 0] += 1  # a sum well away from 0
    dq = dual.from_rotation_translation([1.0, 0, 0, 0], t)
    _, got = dual.to_rotation_translation(dual.blend(dq, weights))
    expected = np.einsum("nk,nki->ni", weights, t) / weights.sum(axis=-1)[:, None]
    np.testing.assert_allclose(got, expected, rtol=1e-12, atol=1e-12 * np.abs(t).max())


def test_blend_with_equal_weights_is_the_screw_midpoint(rng):
    # The ScLERP midpoint of a and b (the motion halfway along the constant screw
    # from a to b, on the shorter path) is H_a sqrt(H_a⁻¹ H_b), the principal square
    # root of the relative transform (SciPy's sqrtm, an independent algorithm).
    from scipy.linalg import sqrtm

    q, t, h = _random_motions(rng, (300, 2))
    dq = dual.from_rotation_translation(q, t)
    relative = np.linalg.solve(h[:, 0], h[:, 1])
    angle = np.arccos(np.clip((np.trace(relative[:, :3, :3], axis1=1, axis2=2) - 1) / 2, -1, 1))
    keep = angle < 0.95 * np.pi  # the principal root is the shorter path's midpoint
    mid = np.stack([a @ np.real(sqrtm(m)) for a, m in zip(h[keep, 0], relative[keep], strict=True)])
    for weights in ([1.0, 1.0], [0.25, 0.25]):
        got = dual.to_homogeneous(dual.blend(dq[keep], weights))
        np.testing.assert_allclose(got, mid, rtol=0, atol=1e-9)
    # and it is dual.sclerp's midpoint, whatever the signs of the two
    signs = rng.choice([-1.0, 1.0], (300, 2, 1))
    blended = dual.blend(dq * signs, [1.0, 1.0])
    midpoint = dual.sclerp(dq[:, 0], dq[:, 1], 0.5)
    np.testing.assert_allclose(
        dual.to_homogeneous(blended), dual.to_homogeneous(midpoint), rtol=0, atol=1e-12
    )


def test_blend_does_not_depend_on_signs_but_the_first(rng):
    q, t, _ = _random_motions(rng, (1000, 4))
    dq = dual.from_rotation_translation(q, t)
    weights = rng.uniform(0, 1, (1000, 4))
    signs = rng.choice([-1.0, 1.0], (1000, 4, 1))
    # Negation is exact: the terms are the same, or all negated with the first.
    np.testing.assert_array_equal(
        dual.blend(dq * signs, weights), dual.blend(dq, weights) * signs[:, 0]
    )


def test_blend_is_a_rigid_motion_between_its_inputs(rng):
    # Kavan's point: blended matrices shear, blended dual quaternions stay rigid.
    q, t, h = _random_motions(rng, (1000, 3))
    weights = rng.dirichlet(np.ones(3), 1000)
    blended = dual.to_homogeneous(dual.blend(dual.from_rotation_translation(q, t), weights))
    r = blended[:, :3, :3]
    np.testing.assert_allclose(
        r @ np.swapaxes(r, 1, 2), np.broadcast_to(np.eye(3), r.shape), atol=1e-14
    )
    np.testing.assert_allclose(np.linalg.det(r), 1, atol=1e-14)
    # with weight 1 on one bone and 0 on the others, that bone's motion
    one = np.zeros((1000, 3))
    one[np.arange(1000), rng.integers(0, 3, 1000)] = 1
    chosen = np.einsum("nk,nkij->nij", one, h)
    got = dual.to_homogeneous(dual.blend(dual.from_rotation_translation(q, t), one))
    np.testing.assert_allclose(got, chosen, rtol=0, atol=1e-13)


def test_blend_broadcasts_bones_over_vertices(rng):
    # skinning: k bone motions (k, 8) against the (n, k) weights of n vertices
    q, t, _ = _random_motions(rng, (3,))
    bones = dual.from_rotation_translation(q, t)
    weights = rng.dirichlet(np.ones(3), 50)
    got = dual.blend(bones, weights)
    one_by_one = np.stack([dual.blend(bones, w) for w in weights])
    np.testing.assert_array_equal(got, one_by_one)
    assert got.shape == (50, 8)


def test_blend_in_float32(rng):
    q, t, _ = _random_motions(rng, (500, 4))
    dq = dual.from_rotation_translation(q, t)
    weights = rng.uniform(0.1, 1, (500, 4))
    got = dual.blend(dq.astype(np.float32), weights.astype(np.float32))
    assert got.dtype == np.float32
    exact = dual.blend(dq.astype(np.float32).astype(np.float64), weights.astype(np.float32))
    np.testing.assert_allclose(got, exact, rtol=0, atol=2e-6 * np.abs(t).max())


def test_blend_degenerate_cases_give_nan_with_a_warning():
    motion = dual.from_rotation_translation([1.0, 2, 3, 4], [1.0, 2, 3])
    for dqs, weights in [
        ([motion, motion], [0.0, 0.0]),  # no weight
        ([motion, motion], [1.0, -1.0]),  # weights that cancel
        ([motion, -motion], [1.0, -1.0]),  # the same, whatever the signs
        ([motion, motion], [np.inf, 1.0]),
        ([np.zeros(8), np.zeros(8)], [1.0, 1.0]),  # no real part at all
    ]:
        with pytest.warns(RuntimeWarning, match="invalid value"):
            assert np.isnan(dual.blend(dqs, weights)).all()


def test_blend_takes_its_inputs_as_given(rng):
    # Bones are unit, normalized once, not per vertex: a motion times c > 0 counts
    # as that motion with c times its weight.
    dq = dual.from_rotation_translation(rng.normal(size=(300, 2, 4)), rng.normal(size=(300, 2, 3)))
    weights = rng.uniform(0.1, 1, (300, 2))
    c = rng.uniform(0.5, 2, (300, 1))
    scaled = dq * np.concatenate([np.ones_like(c), c], axis=-1)[..., None]
    np.testing.assert_allclose(
        dual.blend(scaled, weights),
        dual.blend(dq, weights * np.concatenate([np.ones_like(c), c], axis=-1)),
        rtol=0,
        atol=1e-13,
    )


def test_blend_refuses_bad_input():
    dqs = np.tile(dual.from_rotation_translation([1.0, 0, 0, 0], [1.0, 2, 3]), (3, 4, 1))
    with pytest.raises(
        ValueError,
        match=r"^dqs and weights must have the same length along their dimension k; got 4 and 5$",
    ):
        dual.blend(dqs, np.ones((3, 5)))
    with pytest.raises(
        ValueError, match=r"^weights must have shape \(\.\.\., k\); got shape \(\)$"
    ):
        dual.blend(dqs, 1.0)
    with pytest.raises(
        ValueError, match=r"^dqs must have shape \(\.\.\., k, 8\); got shape \(3, 4, 7\)$"
    ):
        dual.blend(dqs[..., :7], np.ones(4))
    with pytest.raises(
        ValueError, match=r"^dqs must have shape \(\.\.\., k, 8\); got shape \(8,\)$"
    ):
        dual.blend(dqs[0, 0], np.ones(1))
    with pytest.raises(ValueError, match=r"^dqs holds no motions to blend \(k = 0\)$"):
        dual.blend(dqs[:, :0], np.ones((3, 0)))
    with pytest.raises(ValueError, match=r"do not broadcast|could not be broadcast|mismatch"):
        dual.blend(dqs, np.ones((2, 4)))
    with pytest.raises(TypeError, match=r"^weights must hold real numbers"):
        dual.blend(dqs, np.ones(4, dtype=complex))
    with pytest.raises(TypeError, match=r"^dqs must be array_like of real numbers; got None$"):
        dual.blend(None, np.ones(4))
    # The gufunc itself answers k = 0 with NaN and the invalid flag.
    with pytest.warns(RuntimeWarning, match="invalid value"):
        assert np.isnan(qn._gufuncs.dual_blend(np.zeros((0, 8)), np.zeros(0))).all()


@pytest.mark.parametrize("axis", [None, 0, 1, -1, (0, 1), (1, 0)])
def test_mean_equals_scipy_rigid_transform_mean(rigid, rng, axis):
    q, t, _ = _random_motions(rng, (40, 60))
    dq = dual.from_rotation_translation(q, t) * rng.choice([-1.0, 1.0], (40, 60, 1))
    weights = rng.uniform(0, 2, (40, 60))
    transforms = rigid.from_dual_quat(dq, scalar_first=True)
    for w in (None, weights):
        expected = transforms.mean(weights=w, axis=axis).as_matrix()
        got = dual.to_homogeneous(dual.mean(dq, w, axis))
        np.testing.assert_allclose(got, expected, rtol=0, atol=1e-12)


def test_mean_equals_scipy_on_thousands_of_small_sets(rigid, rng):
    # 3000 sets of 5 nearby motions (weights broadcast from one per column)
    q, t, _ = _random_motions(rng, (3000, 5))
    q = qn.mul(
        qn.random(3000, rng=rng)[:, None], qn.from_rotvec(0.3 * rng.normal(size=(3000, 5, 3)))
    )
    dq = dual.from_rotation_translation(q, t)
    weights = rng.uniform(0.1, 3, 5)
    expected = rigid.from_dual_quat(dq, scalar_first=True).mean(
        weights=np.broadcast_to(weights, (3000, 5)), axis=1
    )
    got = dual.mean(dq, weights, axis=1)
    np.testing.assert_allclose(dual.to_homogeneous(got), expected.as_matrix(), rtol=0, atol=1e-12)
    # and SciPy's own dual quaternion, up to sign
    theirs = expected.as_dual_quat(scalar_first=True)
    np.testing.assert_allclose(
        got * np.sign(np.einsum("ni,ni->n", got, theirs))[:, None], theirs, atol=1e-12
    )


def test_mean_is_the_mean_rotation_and_the_mean_translation(rng):
    # Everywhere (no SciPy needed): quaternio.mean of the rotations, and NumPy's
    # weighted average of the translations.
    q, t, _ = _random_motions(rng, (200, 7))
    dq = dual.from_rotation_translation(q, t) * 10.0 ** rng.uniform(-3, 3, (200, 7, 1))
    weights = rng.uniform(0, 2, (200, 7))
    rotation, translation = dual.to_rotation_translation(dual.mean(dq, weights, axis=-1))
    np.testing.assert_allclose(rotation, qn.mean(q, weights, axis=-1), rtol=0, atol=1e-14)
    expected = np.einsum("nk,nki->ni", weights, t) / weights.sum(axis=1)[:, None]
    np.testing.assert_allclose(translation, expected, rtol=0, atol=1e-13 * np.abs(t).max())
    assert (rotation[:, 0] >= 0).all()  # canonical, as quaternio.mean


def test_mean_of_one_motion_repeated_is_that_motion(rng):
    q, t, h = _random_motions(rng, (100,))
    dq = dual.from_rotation_translation(q, t)
    copies = np.repeat(dq[:, None], 6, axis=1) * rng.choice([-1.0, 1.0], (100, 6, 1))
    got = dual.mean(copies, rng.uniform(0.1, 1, (100, 6)), axis=1)
    np.testing.assert_allclose(dual.to_homogeneous(got), h, rtol=0, atol=1e-13)


def test_mean_in_float32(rng):
    q, t, _ = _random_motions(rng, (300, 5))
    dq = dual.from_rotation_translation(q, t).astype(np.float32)
    got = dual.mean(dq, axis=-1)
    assert got.dtype == np.float32
    # computed in double, rounded once
    np.testing.assert_allclose(
        got, dual.mean(dq.astype(np.float64), axis=-1), rtol=0, atol=1e-6 * np.abs(t).max()
    )


def test_mean_degenerate_cases_and_bad_input():
    dq = np.tile(dual.from_rotation_translation([1.0, 2, 3, 4], [1.0, 2, 3]), (3, 1))
    with pytest.raises(ValueError, match=r"^weights must not be negative$"):
        dual.mean(dq, [1.0, -1.0, 1.0])
    with pytest.raises(
        ValueError, match=r"^dq and weights do not broadcast together: shapes \(3, 8\), \(4,\)$"
    ):
        dual.mean(dq, np.ones(4))
    with pytest.raises(ValueError, match=r"^dq holds no motions to average along axis None$"):
        dual.mean(np.ones((0, 8)))
    with pytest.raises(ValueError, match=r"^axis 1 is out of range for 1 batch axes"):
        dual.mean(dq, axis=1)
    with pytest.raises(ValueError, match=r"^dq must have shape \(\.\.\., 8\); got shape \(3, 4\)$"):
        dual.mean(dq[:, :4])
    with pytest.raises(TypeError, match=r"^axis must be None, an int or a tuple of ints"):
        dual.mean(dq, axis=1.5)
    for weights in ([0.0, 0.0, 0.0], [np.inf, 1.0, 1.0]):
        with pytest.warns(RuntimeWarning, match="invalid value"):
            assert np.isnan(dual.mean(dq, weights)).all()
    with pytest.warns(RuntimeWarning, match="invalid value"):
        assert np.isnan(dual.mean(np.vstack([dq, np.zeros(8)]))).all()
