"""The estimation family: mean and align_vectors against SciPy, closed forms and
their defining properties; their arguments, degenerate cases and errors.

The registry's generic tests (layouts, dtypes, Dask, fast paths, the fuzz against
the twins) cover ``mean(q, weights, axis=-1)`` and
``align_vectors(a, b, weights)``; here are ``axis``, the sensitivity matrix, the
special cases and the comparisons with SciPy's ``Rotation``.
"""

from __future__ import annotations

import inspect
import warnings

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal
from reference import hamilton

import quaternio as qn
from quaternio import Quaternion, _gufuncs

Rotation = pytest.importorskip("scipy.spatial.transform").Rotation

# SciPy 1.17 has N-D rotations and Rotation.mean(axis=...); 1.13 is 1-D only.
SCIPY_MEAN_AXIS = "axis" in inspect.signature(Rotation.mean).parameters
requires_scipy_mean_axis = pytest.mark.skipif(
    not SCIPY_MEAN_AXIS, reason="SciPy before 1.17 has no N-D rotations nor mean(axis=)"
)


def scipy_quaternions(rotation):
    return qn.from_xyzw(rotation.as_quat())


def rotation_distance(p, q):
    return qn.angle_between(p, q)


def noisy_sets(rng, count, size, spread=0.6):
    """``count`` sets of ``size`` rotations around random centres, random signs and norms."""
    centre = qn.random(count, rng=rng)
    axis = rng.normal(size=(count, size, 3))
    offsets = qn.from_axis_angle(axis, rng.uniform(0, spread, (count, size)))
    q = qn.mul(centre[:, None], offsets)
    return q * rng.choice([-1.0, 1.0], (count, size, 1)) * rng.uniform(0.1, 10, (count, size, 1))


# ---------------------------------------------------------------- mean


def test_mean_equals_scipys_with_weights(rng):
    q = noisy_sets(rng, 2000, 5)
    w = rng.uniform(0, 2, (2000, 5))
    got = qn.mean(q, w, axis=-1)
    expected = np.array(
        [scipy_quaternions(Rotation.from_quat(qn.to_xyzw(q[i])).mean(w[i])) for i in range(2000)]
    )
    assert rotation_distance(got, expected).max() < 1e-13
    assert (got[:, 0] >= 0).all()  # canonical
    assert_allclose(qn.norm(got), 1, rtol=0, atol=4e-16)


def test_mean_of_widely_spread_sets_equals_scipys(rng):
    # Uniformly random rotations: the eigenvalues are close, the mean poorly
    # conditioned; both solvers are backward stable, so they agree to rounding
    # over the gap.
    q = qn.random((1000, 4), rng=rng)
    got = qn.mean(q, axis=1)
    expected = np.array(
        [scipy_quaternions(Rotation.from_quat(qn.to_xyzw(q[i])).mean()) for i in range(1000)]
    )
    u = qn.normalize(q)
    values = np.linalg.eigvalsh(np.einsum("...ni,...nj->...ij", u, u))
    condition = values[:, -1] / (values[:, -1] - values[:, -2])
    assert (rotation_distance(got, expected) < 1e-14 * condition + 1e-15).all()


@requires_scipy_mean_axis
def test_mean_over_axes_equals_scipys(rng):
    q = qn.random((3, 4, 5), rng=rng)
    w = rng.uniform(0, 1, (3, 4, 5))
    rotations = Rotation.from_quat(qn.to_xyzw(q))
    for axis in [0, 1, -1, (0, 2), (-1, -3), None]:
        got = qn.mean(q, w, axis=axis)
        expected = scipy_quaternions(rotations.mean(w, axis=axis))
        assert got.shape == expected.shape
        assert rotation_distance(got, expected).max() < 1e-12, axis


def test_mean_axis_moves_the_axes_into_one_set(rng):
    q = qn.random((3, 4, 5), rng=rng)
    w = rng.uniform(0, 1, (3, 4, 5))
    # axis (0, 2): each of the 4 sets is the 15 rotations q[:, j, :]
    by_hand = qn.mean(
        np.moveaxis(q, 1, 0).reshape(4, 15, 4), np.moveaxis(w, 1, 0).reshape(4, 15), axis=-1
    )
    for axis in [(0, 2), (2, 0), (-1, 0), (0, -1)]:
        assert_allclose(qn.mean(q, w, axis=axis), by_hand, rtol=0, atol=1e-15)
    assert_allclose(qn.mean(q, w), qn.mean(q.reshape(60, 4), w.reshape(60)), rtol=0, atol=1e-15)
    assert qn.mean(q, axis=()).shape == (3, 4, 5, 4)  # nothing averaged: each its own mean
    assert_allclose(qn.mean(q, axis=()), qn.canonical(q), rtol=0, atol=4e-16)


def test_mean_weights_broadcast_against_the_batch(rng):
    q = qn.random((3, 5), rng=rng)
    w = rng.uniform(0, 1, 5)
    assert_array_equal(qn.mean(q, w, axis=1), qn.mean(q, np.broadcast_to(w, (3, 5)), axis=1))
    assert_array_equal(qn.mean(q, 4.0), qn.mean(q))  # a scalar weight: all equal
    # weights may add batch axes: (2, 1, 5) with q (3, 5) is the batch (2, 3, 5)
    w2 = rng.uniform(0, 1, (2, 1, 5))
    got = qn.mean(q, w2, axis=-1)
    assert got.shape == (2, 3, 4)
    assert_array_equal(got[1, 2], qn.mean(q[2], w2[1, 0]))


def test_mean_of_identical_rotations_whatever_the_signs(rng):
    r = qn.random(200, rng=rng)
    q = r[:, None] * rng.choice([-1.0, 1.0], (200, 7, 1)) * rng.uniform(0.5, 2, (200, 7, 1))
    got = qn.mean(q, rng.uniform(0.1, 1, (200, 7)), axis=1)
    assert_allclose(got, qn.canonical(r), rtol=0, atol=4e-16)


def test_mean_is_invariant_under_sign_flips(rng):
    q = noisy_sets(rng, 500, 6)
    w = rng.uniform(0, 1, (500, 6))
    flipped = q * rng.choice([-1.0, 1.0], (500, 6, 1))
    assert_array_equal(qn.mean(flipped, w, axis=1), qn.mean(q, w, axis=1))


def test_mean_of_two_rotations_about_one_axis_is_the_half_angle(rng):
    axis = rng.normal(size=(500, 3))
    alpha = rng.uniform(-np.pi, np.pi, 500)
    # less than a half-turn apart (at a half-turn the mean is not unique; beyond,
    # it is the half-angle rotation turned by π, the nearer to both)
    beta = alpha + rng.uniform(-0.95, 0.95, 500) * np.pi
    q = np.stack([qn.from_axis_angle(axis, alpha), qn.from_axis_angle(axis, beta)], axis=1)
    expected = qn.from_axis_angle(axis, (alpha + beta) / 2)
    assert rotation_distance(qn.mean(q, axis=1), expected).max() < 4e-15


def test_mean_with_one_dominant_weight_or_one_rotation(rng):
    q = qn.random((100, 3), rng=rng)
    assert_allclose(qn.mean(q[:, :1], axis=1), qn.canonical(q[:, 0]), rtol=0, atol=4e-16)
    w = np.array([1.0, 0.0, 0.0])
    assert_allclose(qn.mean(q, w, axis=1), qn.canonical(q[:, 0]), rtol=0, atol=4e-16)
    huge = np.array([1e300, 3e299, 1e300])  # scaled by a power of two: no overflow
    assert_allclose(qn.mean(q, huge, axis=1), qn.mean(q, huge / 1e300, axis=1), atol=1e-15)


def test_mean_of_two_close_eigenvalues_is_a_unit_vector_of_their_space():
    # q1 = 1 and q2 = i, a half-turn apart: M = diag(1, 1, 0, 0), any (cos t, sin t, 0, 0).
    got = qn.mean([[1.0, 0, 0, 0], [0, 1.0, 0, 0]])
    assert_allclose(qn.norm(got), 1, rtol=0, atol=4e-16)
    assert_array_equal(got[2:], [0, 0])


def test_mean_float32(rng):
    q = noisy_sets(rng, 100, 5).astype(np.float32)
    got = qn.mean(q, axis=1)
    assert got.dtype == np.float32
    assert rotation_distance(got, qn.mean(q.astype(np.float64), axis=1)).max() < 1e-6


def test_mean_degenerate_input_gives_nan_with_a_warning():
    q = np.array([[1.0, 0, 0, 0], [0.6, 0.8, 0, 0]])
    for weights in ([0.0, 0.0], [1.0, np.inf]):
        with pytest.warns(RuntimeWarning, match="invalid"):
            assert np.isnan(qn.mean(q, weights)).all()
    with pytest.warns(RuntimeWarning, match="invalid"):
        assert np.isnan(qn.mean([[1.0, 0, 0, 0], [0, 0, 0, 0]])).all()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert np.isnan(qn.mean([[1.0, 0, 0, 0], [np.nan, 0, 0, 0]])).all()  # quietly
    # Negative weights: a ValueError here; the gufunc itself (and Dask chunks) gives NaN.
    with pytest.warns(RuntimeWarning, match="invalid"):
        assert np.isnan(_gufuncs.mean(q, [1.0, -1.0])).all()


def test_mean_refuses_bad_arguments(rng):
    q = qn.random((3, 4), rng=rng)
    with pytest.raises(ValueError, match=r"^weights must not be negative$"):
        qn.mean(q, -np.ones((3, 4)))
    with pytest.raises(ValueError, match=r"^q and weights do not broadcast together"):
        qn.mean(q, np.ones(3))
    for axis in (2, -3, (0, 5)):
        with pytest.raises(ValueError, match=r"^axis -?\d is out of range for 2 batch axes"):
            qn.mean(q, axis=axis)
    with pytest.raises(ValueError, match=r"^axis must not repeat an axis"):
        qn.mean(q, axis=(0, -2))
    for axis in (1.0, "0", True, (0, None)):
        with pytest.raises(TypeError, match=r"^axis must be None, an int or a tuple of ints"):
            qn.mean(q, axis=axis)
    with pytest.raises(ValueError, match=r"^q holds no rotations to average"):
        qn.mean(np.zeros((0, 4)))
    with pytest.raises(ValueError, match=r"^q holds no rotations to average"):
        qn.mean(np.zeros((3, 0, 4)), axis=1)
    assert qn.mean(np.zeros((0, 3, 4)), axis=1).shape == (0, 4)  # no sets: no result
    with pytest.raises(ValueError, match=r"^q must have shape \(\.\.\., 4\); got shape \(3, 3\)"):
        qn.mean(np.ones((3, 3)))


def test_mean_out(rng):
    q = qn.random((3, 5), rng=rng)
    out = np.empty((3, 4))
    assert qn.mean(q, axis=1, out=out) is out
    assert_array_equal(out, qn.mean(q, axis=1))
    with pytest.raises(ValueError, match=r"^out must have shape \(3, 4\)"):
        qn.mean(q, axis=1, out=np.empty(4))


def test_mean_of_dask_arrays_stays_lazy(rng):
    da = pytest.importorskip("dask.array")
    q = qn.random((6, 40), rng=rng)
    w = rng.uniform(0, 1, (6, 40))
    lazy_q, lazy_w = da.from_array(q, chunks=(2, 10, 2)), da.from_array(w, chunks=(3, 10))
    for axis in (1, None, (0, 1)):
        result = qn.mean(lazy_q, lazy_w, axis=axis)
        assert isinstance(result, da.Array)
        assert_array_equal(result.compute(), qn.mean(q, w, axis=axis))
    # a negative weight in a chunk: NaN (with the invalid flag), not an error; in
    # this thread, where the errstate holds (Dask's worker threads do not inherit
    # it on every Dask version)
    bad = da.from_array(-w, chunks=(3, 10))
    with np.errstate(invalid="ignore"):
        assert np.isnan(qn.mean(lazy_q, bad, axis=1).compute(scheduler="synchronous")).all()


def test_quaternion_mean_is_the_module_function(rng):
    q = qn.random((3, 5), rng=rng)
    w = rng.uniform(0, 1, (3, 5))
    assert_array_equal(Quaternion(q).mean(w, axis=1).array, qn.mean(q, w, axis=1))
    single = Quaternion(q).mean()
    assert isinstance(single, Quaternion)
    assert single.shape == ()
    assert_array_equal(single.array, qn.mean(q))


# ---------------------------------------------------------------- align_vectors


def rotated(q, b):
    return qn.rotate(q[..., None, :], b)


def test_align_vectors_equals_scipys_on_noisy_problems(rng):
    count, n = 2000, 6
    q = qn.random(count, rng=rng)
    b = rng.normal(size=(count, n, 3))
    a = rotated(q, b) + 0.1 * rng.normal(size=(count, n, 3))
    w = rng.uniform(0.1, 2, (count, n))
    got, rssd, sensitivity = qn.align_vectors(a, b, w, return_sensitivity=True)
    expected = [
        Rotation.align_vectors(a[i], b[i], w[i], return_sensitivity=True) for i in range(count)
    ]
    assert rotation_distance(got, [scipy_quaternions(e[0]) for e in expected]).max() < 1e-13
    # SciPy's rssd is √(Σ w (|a|² + |b|²) − 2 Σ s): about half the digits of a small one
    assert_allclose(rssd, [e[1] for e in expected], rtol=1e-9)
    assert_allclose(sensitivity, [e[2] for e in expected], rtol=1e-10, atol=1e-13)
    assert (got[:, 0] >= 0).all()
    # rssd is the residual of the rotation returned
    residual = np.sqrt(np.sum(w * np.sum((a - rotated(got, b)) ** 2, -1), -1))
    assert_allclose(rssd, residual, rtol=1e-13)


def test_align_vectors_recovers_a_rotation_exactly_without_noise(rng):
    q = qn.random(3000, rng=rng)
    b = rng.normal(size=(3000, 4, 3)) * rng.uniform(0.5, 2, (3000, 4, 1))
    a = rotated(q, b)
    got, rssd = qn.align_vectors(a, b)
    # Exact but for the rounding of a (a few ulps), which the problem's
    # conditioning amplifies: 3e-16 typically, 1.1e-14 for the worst of these.
    distance = rotation_distance(got, q)
    assert np.median(distance) < 1e-15
    assert distance.max() < 5e-14
    assert rssd.max() < 1e-14
    assert_allclose(got, qn.canonical(q), rtol=0, atol=5e-14)


def test_align_vectors_recovers_a_rotation_under_noise(rng):
    count, n, sigma = 500, 50, 1e-3
    q = qn.random(count, rng=rng)
    b = rng.normal(size=(count, n, 3))
    a = rotated(q, b) + sigma * rng.normal(size=(count, n, 3))
    got, rssd, sensitivity = qn.align_vectors(a, b, return_sensitivity=True)
    # the error is about sigma / sqrt(n) per axis; rssd about sigma sqrt(3 n)
    assert rotation_distance(got, q).max() < 6 * sigma / np.sqrt(n)
    assert_allclose(rssd / (sigma * np.sqrt(3 * n)), 1, atol=0.25)
    # the sensitivity matrix, times sigma², is the covariance of the rotation vector
    # error; its trace is that of about 3 sigma² / (n (2/3) ...): compare with the errors
    errors = qn.to_rotvec(qn.mul(got, qn.conj(q)))
    predicted = np.mean(np.trace(sensitivity, axis1=1, axis2=2)) * sigma**2
    assert 0.7 < np.mean(np.sum(errors**2, -1)) / predicted < 1.4


def test_align_vectors_with_one_pair_is_the_shortest_arc(rng):
    a, b = rng.normal(size=(2, 500, 1, 3))
    q, rssd = qn.align_vectors(a, b)
    assert_array_equal(q, qn.from_two_vectors(b[:, 0], a[:, 0]))
    expected = [Rotation.align_vectors(a[i], b[i]) for i in range(500)]
    assert rotation_distance(q, [scipy_quaternions(e[0]) for e in expected]).max() < 5e-14
    assert_allclose(rssd, [e[1] for e in expected], rtol=1e-12)
    # one pair as SciPy takes it, two vectors of shape (3,)
    assert_array_equal(qn.align_vectors(a[0, 0], b[0, 0])[0], q[0])
    with pytest.raises(ValueError, match=r"^return_sensitivity=True needs two or more"):
        qn.align_vectors(a, b, return_sensitivity=True)


def test_align_vectors_with_an_infinite_weight_aligns_that_pair_exactly(rng):
    count = 500
    a, b = rng.normal(size=(2, count, 4, 3))
    w = rng.uniform(0.1, 2, (count, 4))
    w[np.arange(count), rng.integers(0, 4, count)] = np.inf
    q, rssd = qn.align_vectors(a, b, w)
    expected = [Rotation.align_vectors(a[i], b[i], w[i]) for i in range(count)]
    assert rotation_distance(q, [scipy_quaternions(e[0]) for e in expected]).max() < 1e-13
    assert_allclose(rssd, [e[1] for e in expected], rtol=1e-12)
    primary = np.isinf(w)
    unit = a[primary] / np.linalg.norm(a[primary], axis=-1, keepdims=True)
    moved = qn.rotate(q, b[primary] / np.linalg.norm(b[primary], axis=-1, keepdims=True))
    assert_allclose(moved, unit, rtol=0, atol=4e-15)
    with np.errstate(invalid="ignore"):
        _, _, sensitivity = qn.align_vectors(a, b, w, return_sensitivity=True)
    assert np.isnan(sensitivity).all()


def test_align_vectors_weights(rng):
    a, b = rng.normal(size=(2, 200, 5, 3))
    w = rng.uniform(0.1, 2, (200, 5))
    q, rssd = qn.align_vectors(a, b, w)
    q2, rssd2 = qn.align_vectors(a, b, 4 * w)  # a power of two: the same bits but rssd
    assert_array_equal(q2, q)
    assert_allclose(rssd2, 2 * rssd, rtol=1e-15)
    w[:, 0] = 0  # a zero weight is a pair left out
    q3, rssd3 = qn.align_vectors(a, b, w)
    q4, rssd4 = qn.align_vectors(a[:, 1:], b[:, 1:], w[:, 1:])
    assert rotation_distance(q3, q4).max() < 1e-14
    assert_allclose(rssd3, rssd4, rtol=1e-14)


def test_align_vectors_near_degenerate_problems(rng):
    # All vectors parallel: the turn about them is free; the one returned still
    # maps each b onto its a's direction, and SciPy's rssd is matched.
    axis_a, axis_b = rng.normal(size=(2, 100, 1, 3))
    lengths = rng.uniform(0.5, 2, (100, 4, 1))
    a, b = axis_a * lengths, axis_b * lengths
    q, rssd = qn.align_vectors(a, b)
    unit = axis_a[:, 0] / np.linalg.norm(axis_a[:, 0], axis=-1, keepdims=True)
    moved = qn.rotate(q, axis_b[:, 0] / np.linalg.norm(axis_b[:, 0], axis=-1, keepdims=True))
    assert_allclose(moved, unit, rtol=0, atol=5e-14)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # SciPy's: "not uniquely defined"
        expected = [Rotation.align_vectors(a[i], b[i])[1] for i in range(100)]
    assert_allclose(rssd, expected, rtol=1e-6, atol=1e-7)  # SciPy's rssd: √ of rounding
    # Two pairs, noise-free, 1e-3 rad apart: B's second singular value is about
    # 1e-6 of its first (the turn about them is in second order of the
    # difference), so the rotation is recovered to about eps 1e6, as any method
    # forming B can (SciPy's SVD the same; 1e-6 rad apart loses all digits).
    q = qn.random(200, rng=rng)
    first = rng.normal(size=(200, 3))
    second = first + 1e-3 * np.linalg.norm(first, axis=-1, keepdims=True) * rng.normal(
        size=(200, 3)
    )
    b = np.stack([first, second], axis=1)
    got, _ = qn.align_vectors(rotated(q, b), b)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        scipy = [
            scipy_quaternions(Rotation.align_vectors(rotated(q[i], b[i]), b[i])[0])
            for i in range(200)
        ]
    assert rotation_distance(got, q).max() < 1e-6  # (1e-10 typically)
    assert rotation_distance(scipy, q).max() > rotation_distance(got, q).max() / 100


def test_align_vectors_batches_equal_their_items(rng):
    a, b = rng.normal(size=(2, 4, 3, 5, 3))
    w = rng.uniform(0.1, 2, (3, 5))
    q, rssd, sensitivity = qn.align_vectors(a, b, w, return_sensitivity=True)
    assert q.shape == (4, 3, 4)
    assert rssd.shape == (4, 3)
    assert sensitivity.shape == (4, 3, 3, 3)
    for i, j in np.ndindex(4, 3):
        item = qn.align_vectors(a[i, j], b[i, j], w[j], return_sensitivity=True)
        assert_array_equal(q[i, j], item[0])
        assert_array_equal(rssd[i, j], item[1])
        assert_array_equal(sensitivity[i, j], item[2])
    assert_array_equal(qn.align_vectors(a, b[0], w)[0][0], q[0])  # b broadcast


def test_align_vectors_float32(rng):
    q = qn.random(100, rng=rng)
    b = rng.normal(size=(100, 6, 3))
    a = rotated(q, b) + 0.01 * rng.normal(size=(100, 6, 3))
    got, rssd = qn.align_vectors(a.astype(np.float32), b.astype(np.float32))
    assert got.dtype == rssd.dtype == np.float32
    reference, _ = qn.align_vectors(
        a.astype(np.float32).astype(float), b.astype(np.float32).astype(float)
    )
    assert_allclose(got, reference, rtol=0, atol=1.2e-7)  # rounded once from double


def test_align_vectors_degenerate_input_gives_nan_with_a_warning():
    a = np.array([[1.0, 0, 0], [0, 1, 0]])
    for weights in ([0.0, 0.0], [np.inf, np.inf]):
        with pytest.warns(RuntimeWarning, match="invalid"):
            q, rssd = qn.align_vectors(a, a, weights)
        assert np.isnan(q).all()
        assert np.isnan(rssd)
    with pytest.warns(RuntimeWarning, match="invalid"):
        q, _ = qn.align_vectors([[0.0, 0, 0]], [[1.0, 0, 0]])  # no direction to align
    assert np.isnan(q).all()
    with pytest.warns(RuntimeWarning, match="invalid"):
        q, _ = _gufuncs.align_vectors(a, a, [1.0, -1.0])
    assert np.isnan(q).all()


def test_align_vectors_refuses_bad_arguments(rng):
    a, b = rng.normal(size=(2, 4, 3))
    with pytest.raises(
        ValueError, match=r"^a and b must have the same length along their dimension n"
    ):
        qn.align_vectors(a, b[:3])
    with pytest.raises(ValueError, match=r"^a and weights must have the same length along"):
        qn.align_vectors(a, b, np.ones(3))
    with pytest.raises(ValueError, match=r"^weights must not be negative$"):
        qn.align_vectors(a, b, [1.0, 2.0, -1e-300, 1.0])
    with pytest.raises(ValueError, match=r"^weights must have shape \(\.\.\., n\); got shape \(\)"):
        qn.align_vectors(a, b, 1.0)
    with pytest.raises(
        ValueError, match=r"^b must have shape \(\.\.\., n, 3\); got shape \(4, 4\)"
    ):
        qn.align_vectors(a, np.ones((4, 4)))
    with pytest.raises(ValueError, match=r"^a, b and weights do not broadcast together"):
        qn.align_vectors(np.ones((2, 4, 3)), np.ones((3, 4, 3)))
    with pytest.raises(ValueError, match=r"^a and b hold no vector pairs to align$"):
        qn.align_vectors(np.ones((0, 3)), np.ones((0, 3)))


def test_align_vectors_of_dask_arrays_stays_lazy(rng):
    da = pytest.importorskip("dask.array")
    a, b = rng.normal(size=(2, 20, 7, 3))
    w = rng.uniform(0.1, 2, (20, 7))
    lazy = [da.from_array(x, chunks=(5, 3, 3)) for x in (a, b)]
    q, rssd, sensitivity = qn.align_vectors(*lazy, da.from_array(w, chunks=(5, 3)), True)
    assert isinstance(q, da.Array)
    assert isinstance(sensitivity, da.Array)
    for got, want in zip((q, rssd, sensitivity), qn.align_vectors(a, b, w, True), strict=True):
        assert_array_equal(got.compute(), want)


def test_quaternion_align_vectors_is_the_module_function(rng):
    a, b = rng.normal(size=(2, 3, 5, 3))
    q, rssd = Quaternion.align_vectors(a, b)
    expected = qn.align_vectors(a, b)
    assert isinstance(q, Quaternion)
    assert_array_equal(q.array, expected[0])
    assert_array_equal(rssd, expected[1])
    q, rssd, sensitivity = Quaternion.align_vectors(a, b, None, True)
    assert_array_equal(sensitivity, qn.align_vectors(a, b, return_sensitivity=True)[2])


def test_the_davenport_matrix_gives_the_kabsch_rotation(rng):
    # Independently of either solver: q^T K q = Σ w a · (q b q⁻¹) for every q.
    a, b = rng.normal(size=(2, 6, 3))
    w = rng.uniform(0.1, 2, 6)
    q = qn.random(50, rng=rng)
    moved = qn.rotate(q[:, None], b)
    score = np.sum(w * np.sum(a * moved, -1), -1)
    best, _ = qn.align_vectors(a, b, w)
    best_score = np.sum(w * np.sum(a * qn.rotate(best, b), -1))
    assert (score <= best_score + 1e-12).all()
    # and a small turn of the optimum only lowers it
    turns = qn.mul(qn.from_rotvec(1e-4 * rng.normal(size=(50, 3))), best)
    assert (np.sum(w * np.sum(a * qn.rotate(turns[:, None], b), -1), -1) < best_score).all()
    _ = hamilton  # the reference product, for readers comparing conventions
