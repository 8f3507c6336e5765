"""mul, conj, norm, normalize, inv: against the lecture's formulas and the algebra's identities."""

from __future__ import annotations

import itertools

import numpy as np
import oracle
import pytest
from hypothesis import given, settings
from numpy.testing import assert_allclose, assert_array_equal
from reference import BASIS_TABLE, conjugate, hamilton, inverse, norm
from strategies import nonzero_quaternions, quaternions

import quaternio as qn

EPS = np.finfo(np.float64).eps
BASIS = np.eye(4)

# Identities on one item per example: a few hundred examples say what they can;
# a larger CI budget belongs to the batched fuzzing of the kernels (test_fuzz.py).
identity = settings(max_examples=min(settings().max_examples, 200))


def close(a, b, scale, ulps=16):
    """a == b to a few ULPs of the size of the terms involved (and of the subnormals)."""
    # Below the normal range each rounding may cost a whole subnormal step, not
    # a relative ulp: a product of three quaternions of 1e-159 rounds a few
    # times there (p = 4, q = r = 4.758e-159 differed by 8 steps).
    floor = ulps * np.finfo(np.float64).smallest_subnormal
    assert_allclose(a, b, rtol=0, atol=max(ulps * EPS * scale, floor))


def size(q):
    """The sum of |components|: bounds ‖q‖ and, unlike a sum of squares, never underflows."""
    return float(np.abs(q).sum())


def basis_product(m, n):
    """e_m e_n from the table, as (sign, index)."""
    return BASIS_TABLE[m, n]


def test_the_basis_table_is_the_lectures():
    # 1 is the unit; i² = j² = k² = −1; ij = k, jk = i, ki = j and the reverse
    # orders give the negatives.
    for n in range(4):
        assert basis_product(0, n) == basis_product(n, 0) == (1, n)
    for n in (1, 2, 3):
        assert basis_product(n, n) == (-1, 0)
    for a, b, c in [(1, 2, 3), (2, 3, 1), (3, 1, 2)]:
        assert basis_product(a, b) == (1, c)
        assert basis_product(b, a) == (-1, c)


def test_the_basis_table_is_associative():
    # (e_a e_b) e_c = e_a (e_b e_c) for all 64 triples: the table defines an
    # associative algebra, so the products built from it can be trusted.
    for a, b, c in itertools.product(range(4), repeat=3):
        s1, ab = basis_product(a, b)
        s2, left = basis_product(ab, c)
        s3, bc = basis_product(b, c)
        s4, right = basis_product(a, bc)
        assert (s1 * s2, left) == (s3 * s4, right)


@pytest.mark.parametrize(("row", "col"), list(itertools.product(range(4), repeat=2)))
def test_basis_multiplication_table(row, col):
    sign, index = BASIS_TABLE[row, col]
    assert_array_equal(qn.mul(BASIS[row], BASIS[col]), sign * BASIS[index])


def test_ijk_is_minus_one():
    ij = qn.mul(BASIS[1], BASIS[2])
    assert_array_equal(qn.mul(ij, BASIS[3]), [-1, 0, 0, 0])


@identity
@given(quaternions(), quaternions())
def test_mul_matches_the_product_from_the_basis_table(p, q):
    close(qn.mul(p, q), hamilton(p, q), size(p) * size(q))


def test_mul_matches_the_basis_table_on_exact_products(rng):
    # Small integers: every product and sum is exact in any order, so the kernel
    # must equal the table's product bit for bit.
    p, q = rng.integers(-256, 257, size=(2, 500, 4)).astype(float)
    assert_array_equal(qn.mul(p, q), hamilton(p, q))
    assert_array_equal(qn.mul(p.astype(np.float32), q.astype(np.float32)), hamilton(p, q))


def test_mul_is_not_commutative():
    assert_array_equal(qn.mul(BASIS[2], BASIS[1]), -BASIS[3])


@identity
@given(quaternions(), quaternions(), quaternions())
def test_mul_is_associative(p, q, r):
    scale = size(p) * size(q) * size(r)
    close(qn.mul(qn.mul(p, q), r), qn.mul(p, qn.mul(q, r)), scale, ulps=32)


@identity
@given(quaternions())
def test_q_times_conjugate_is_squared_norm(q):
    n2 = float(np.sum(q * q))
    close(qn.mul(q, qn.conj(q)), [n2, 0, 0, 0], size(q) ** 2)


@identity
@given(quaternions(), quaternions())
def test_conjugate_of_product_reverses_the_order(p, q):
    close(qn.conj(qn.mul(p, q)), qn.mul(qn.conj(q), qn.conj(p)), size(p) * size(q))


@identity
@given(quaternions(), quaternions())
def test_norm_is_multiplicative(p, q):
    close(qn.norm(qn.mul(p, q)), qn.norm(p) * qn.norm(q), size(p) * size(q))


@identity
@given(nonzero_quaternions())
def test_q_times_inverse_is_one(q):
    close(qn.mul(q, qn.inv(q)), [1, 0, 0, 0], 1)
    close(qn.mul(qn.inv(q), q), [1, 0, 0, 0], 1)


@identity
@given(nonzero_quaternions())
def test_inverse_matches_formula(q):
    assert_allclose(qn.inv(q), inverse(q), rtol=4 * EPS, atol=4 * EPS / norm(q))


@identity
@given(quaternions())
def test_conj_flips_the_vector_part(q):
    assert_array_equal(qn.conj(q), conjugate(q))


@identity
@given(quaternions())
def test_norm_matches_formula(q):
    assert_allclose(qn.norm(q), norm(q), rtol=2 * EPS)


@identity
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
    # Components 1, 2, 2, 4 (norm 5) times 10^exponent, against the oracle.
    with np.errstate(under="ignore"):  # the scale itself may be subnormal
        q = np.array([1.0, 2.0, 2.0, 4.0]) * 10.0**exponent
        got = float(qn.norm(q))
    exact = oracle.norm(q)
    # rounding of the result, plus one subnormal step where the result is subnormal
    assert abs(got - exact) <= 2 * EPS * exact + np.finfo(np.float64).smallest_subnormal


@pytest.mark.parametrize("exponent", [-300, -200, 200, 300])
def test_normalize_and_inverse_of_extreme_quaternions(exponent):
    q = np.array([1.0, 2.0, 2.0, 4.0]) * 10.0**exponent
    with np.errstate(all="raise"):
        unit, inverse_q = qn.normalize(q), qn.inv(q)
    assert oracle.ulp_error(unit, oracle.normalize(q), np.float64, each=True) <= 2
    assert oracle.ulp_error(inverse_q, oracle.inv(q), np.float64, each=True) <= 3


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


# ---------------------------------------------------------------- canonical


@identity
@given(quaternions())
def test_canonical_is_plus_or_minus_q_and_the_same_for_minus_q(q):
    c = qn.canonical(q)
    assert np.array_equal(c, q) or np.array_equal(c, -q)  # exact: a choice of sign
    assert_array_equal(qn.canonical(-q), c)
    lead = next((x for x in c if x != 0), 0.0)
    assert lead >= 0


def test_canonical_breaks_ties_on_the_first_non_zero_component():
    # Half-turns (w = 0) and the rest, with -0 counting as zero.
    cases = {
        (-1.0, 2.0, 3.0, 4.0): (1.0, -2.0, -3.0, -4.0),
        (0.0, -1.0, 2.0, 0.0): (-0.0, 1.0, -2.0, -0.0),
        (-0.0, 0.0, -3.0, 1.0): (0.0, -0.0, 3.0, -1.0),
        (0.0, 0.0, 0.0, -2.0): (-0.0, -0.0, -0.0, 2.0),
        (0.5, -1.0, 0.0, 0.0): (0.5, -1.0, 0.0, 0.0),
    }
    for q, expected in cases.items():
        assert_array_equal(qn.canonical(q), expected)


def test_canonical_matches_scipy(rng):
    rotation = pytest.importorskip("scipy.spatial.transform").Rotation
    q = rng.normal(size=(200, 4))
    q[:50, 0] = 0.0  # half-turns, where the tie-break decides
    q[:20, 1] = 0.0
    expected = rotation.from_quat(qn.to_xyzw(q)).as_quat(canonical=True)
    assert_allclose(qn.to_xyzw(qn.canonical(qn.normalize(q))), expected, rtol=0, atol=1e-15)


def test_canonical_keeps_nan_and_the_norm():
    assert np.isnan(qn.canonical([np.nan, 1.0, 0.0, 0.0])[0])
    q = np.array([-3.0, 0.0, 4.0, 0.0], dtype=np.float32)
    c = qn.canonical(q)
    assert c.dtype == np.float32
    assert_array_equal(c, -q)
