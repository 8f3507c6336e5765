"""mul, conj, norm, normalize, inv: against the lecture's formulas and the algebra's identities."""

from __future__ import annotations

import itertools

import mpmath
import numpy as np
import pytest
from hypothesis import given
from numpy.testing import assert_allclose, assert_array_equal
from reference import BASIS_TABLE, conjugate, hamilton, inverse, norm
from strategies import nonzero_quaternions, quaternions

import quaternio as qn

EPS = np.finfo(np.float64).eps
BASIS = np.eye(4)


def close(a, b, scale, ulps=16):
    """a == b to a few ULPs of the size of the terms involved (and of the subnormals)."""
    floor = 4 * np.finfo(np.float64).smallest_subnormal
    assert_allclose(a, b, rtol=0, atol=max(ulps * EPS * scale, floor))


def size(q):
    """The sum of |components|: bounds ‖q‖ and, unlike a sum of squares, never underflows."""
    return float(np.abs(q).sum())


@pytest.mark.parametrize(("row", "col"), list(itertools.product(range(4), repeat=2)))
def test_basis_multiplication_table(row, col):
    sign, index = BASIS_TABLE[row, col]
    assert_array_equal(qn.mul(BASIS[row], BASIS[col]), sign * BASIS[index])


def test_ijk_is_minus_one():
    ij = qn.mul(BASIS[1], BASIS[2])
    assert_array_equal(qn.mul(ij, BASIS[3]), [-1, 0, 0, 0])


@given(quaternions(), quaternions())
def test_mul_matches_the_lectures_product(p, q):
    close(qn.mul(p, q), hamilton(p, q), size(p) * size(q))


def test_mul_is_not_commutative():
    assert_array_equal(qn.mul(BASIS[2], BASIS[1]), -BASIS[3])


@given(quaternions(), quaternions(), quaternions())
def test_mul_is_associative(p, q, r):
    scale = size(p) * size(q) * size(r)
    close(qn.mul(qn.mul(p, q), r), qn.mul(p, qn.mul(q, r)), scale, ulps=32)


@given(quaternions())
def test_q_times_conjugate_is_squared_norm(q):
    n2 = float(np.sum(q * q))
    close(qn.mul(q, qn.conj(q)), [n2, 0, 0, 0], size(q) ** 2)


@given(quaternions(), quaternions())
def test_conjugate_of_product_reverses_the_order(p, q):
    close(qn.conj(qn.mul(p, q)), qn.mul(qn.conj(q), qn.conj(p)), size(p) * size(q))


@given(quaternions(), quaternions())
def test_norm_is_multiplicative(p, q):
    close(qn.norm(qn.mul(p, q)), qn.norm(p) * qn.norm(q), size(p) * size(q))


@given(nonzero_quaternions())
def test_q_times_inverse_is_one(q):
    close(qn.mul(q, qn.inv(q)), [1, 0, 0, 0], 1)
    close(qn.mul(qn.inv(q), q), [1, 0, 0, 0], 1)


@given(nonzero_quaternions())
def test_inverse_matches_formula(q):
    assert_allclose(qn.inv(q), inverse(q), rtol=4 * EPS, atol=4 * EPS / norm(q))


@given(quaternions())
def test_conj_flips_the_vector_part(q):
    assert_array_equal(qn.conj(q), conjugate(q))


@given(quaternions())
def test_norm_matches_formula(q):
    assert_allclose(qn.norm(q), norm(q), rtol=2 * EPS)


@given(nonzero_quaternions())
def test_normalize_gives_a_versor_in_the_same_direction(q):
    u = qn.normalize(q)
    assert_allclose(np.linalg.norm(u), 1, rtol=0, atol=4 * EPS)
    assert_allclose(u, q / norm(q), rtol=0, atol=4 * EPS)


def test_inverse_of_a_unit_quaternion_is_its_conjugate(rng):
    q = rng.normal(size=(100, 4))
    q /= norm(q)[:, None]
    assert_allclose(qn.inv(q), qn.conj(q), rtol=0, atol=4 * EPS)


# ---------------------------------------------------------------- extreme magnitudes


@pytest.mark.parametrize("exponent", [-320, -310, -300, -200, -160, 150, 160, 200, 300, 307])
def test_norm_has_no_overflow_or_underflow(exponent):
    # Exact value from mpmath at high precision, components 1, 2, 2, 4 (norm 5).
    scale = 10.0**exponent
    q = np.array([1.0, 2.0, 2.0, 4.0]) * scale
    with mpmath.workdps(50):
        exact = float(mpmath.sqrt(sum(mpmath.mpf(float(c)) ** 2 for c in q)))
    with np.errstate(under="ignore"):  # scale itself may be subnormal
        got = float(qn.norm(q))
    # rounding of the result, plus one subnormal step where the result is subnormal
    assert abs(got - exact) <= 2 * EPS * exact + np.finfo(np.float64).smallest_subnormal


@pytest.mark.parametrize("exponent", [-300, -200, 200, 300])
def test_normalize_and_inverse_of_extreme_quaternions(exponent):
    q = np.array([1.0, 2.0, 2.0, 4.0]) * 10.0**exponent
    assert_allclose(qn.normalize(q), [0.2, 0.4, 0.4, 0.8], rtol=4 * EPS)
    expected = np.array([1.0, -2.0, -2.0, -4.0]) / 25.0 * 10.0**-exponent
    assert_allclose(qn.inv(q), expected, rtol=4 * EPS)


def test_extreme_rescaling_raises_no_spurious_flag():
    with np.errstate(all="raise"):
        qn.norm([1e300, 1e300, 0, 0])
        qn.normalize([1e300, 1e300, 1e300, 1e300])
        qn.inv([1e200, 0, 0, 0])


def test_float32_extremes_are_rescaled_too():
    q = np.array([1, 2, 2, 4], dtype=np.float32) * np.float32(1e30)
    assert qn.norm(q).dtype == np.float32
    assert float(qn.norm(q)) == pytest.approx(5e30, rel=1e-6)
    assert_allclose(qn.normalize(q), [0.2, 0.4, 0.4, 0.8], rtol=1e-6)


# ---------------------------------------------------------------- degenerate input


@pytest.mark.parametrize("function", [qn.normalize, qn.inv])
def test_zero_quaternion_gives_nan_and_a_warning(function):
    with pytest.warns(RuntimeWarning, match="invalid value"):
        result = function([0, 0, 0, 0])
    assert np.isnan(result).all()


@pytest.mark.parametrize("function", [qn.normalize, qn.inv])
def test_zero_quaternion_follows_errstate(function):
    with np.errstate(invalid="raise"), pytest.raises(FloatingPointError):
        function([0, 0, 0, 0])
    with np.errstate(invalid="ignore"):
        assert np.isnan(function([0, 0, 0, 0])).all()


def test_norm_of_zero_is_zero():
    with np.errstate(all="raise"):
        assert qn.norm([0, 0, 0, 0]) == 0


@pytest.mark.parametrize("function", [qn.mul, qn.conj, qn.norm, qn.normalize, qn.inv])
def test_nan_propagates_quietly(function):
    args = [[np.nan, 1, 2, 3]] * (2 if function is qn.mul else 1)
    with np.errstate(all="raise"):
        assert np.isnan(function(*args)).any()
