"""The mathematics of quaternio.dual: rigid motions as unit dual quaternions."""

# ---------------------------------------------------------------- blend and mean
# dual.blend against closed forms (one motion repeated, pure translations, the
# screw midpoint as the principal square root of the relative 4x4 transform)
# and its symmetries; dual.mean against SciPy's RigidTransform.mean (where SciPy
# has it) and against quaternio.mean with NumPy's weighted mean of translations.

from __future__ import annotations

import numpy as np
import pytest

import quaternio as qn
from quaternio import dual


@pytest.fixture
def rigid_transform():
    """SciPy's RigidTransform; skips the test where SciPy predates it (1.16)."""
    transform = pytest.importorskip("scipy.spatial.transform")
    if not hasattr(transform, "RigidTransform"):
        pytest.skip("this SciPy has no RigidTransform")
    return transform.RigidTransform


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
        ([motion, np.zeros(8)], [1.0, 1.0]),  # a zero real part is no motion
    ]:
        with pytest.warns(RuntimeWarning, match="invalid value"):
            assert np.isnan(dual.blend(dqs, weights)).all()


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
def test_mean_equals_scipy_rigid_transform_mean(rigid_transform, rng, axis):
    q, t, _ = _random_motions(rng, (40, 60))
    dq = dual.from_rotation_translation(q, t) * rng.choice([-1.0, 1.0], (40, 60, 1))
    weights = rng.uniform(0, 2, (40, 60))
    transforms = rigid_transform.from_dual_quat(dq, scalar_first=True)
    for w in (None, weights):
        expected = transforms.mean(weights=w, axis=axis).as_matrix()
        got = dual.to_homogeneous(dual.mean(dq, w, axis))
        np.testing.assert_allclose(got, expected, rtol=0, atol=1e-12)


def test_mean_equals_scipy_on_thousands_of_small_sets(rigid_transform, rng):
    # 3000 sets of 5 nearby motions (weights broadcast from one per column)
    q, t, _ = _random_motions(rng, (3000, 5))
    q = qn.mul(
        qn.random(3000, rng=rng)[:, None], qn.from_rotvec(0.3 * rng.normal(size=(3000, 5, 3)))
    )
    dq = dual.from_rotation_translation(q, t)
    weights = rng.uniform(0.1, 3, 5)
    expected = rigid_transform.from_dual_quat(dq, scalar_first=True).mean(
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
