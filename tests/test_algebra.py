"""mul, conj, norm, normalize, inv, canonical, exp, log, power: against the lecture's
formulas, closed forms, NumPy's complex functions, SciPy, the oracle and the
algebra's identities."""

from __future__ import annotations

import importlib.metadata
import itertools

import numpy as np
import oracle
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose, assert_array_equal
from reference import BASIS_TABLE, conjugate, hamilton, inverse, norm, same_rotation_distance
from strategies import nonzero_quaternions, quaternions, random_axes, random_unit_quaternions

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


# ---------------------------------------------------------------- exp, log, power
#
# Closed forms: for a unit q = (cos θ, sin θ n), log q = (0, θ n); for a pure
# (0, v), exp = (cos ‖v‖, sin ‖v‖ v/‖v‖); on (w, x, 0, 0) all three are NumPy's
# complex functions of w + xi. Identities: exp(log q) = q, power(q, 2) = q q,
# power(q, ½)² = q, power(q, −1) = q⁻¹. SciPy: from_rotvec(2 log(q).vec) = q.

UNIT_TOL = 8 * EPS  # a few roundings of quantities of size 1


def as_complex(q):
    q = np.asarray(q, dtype=float)
    return q[..., 0] + 1j * q[..., 1]


def from_complex(z):
    z = np.asarray(z)
    return np.stack([z.real, z.imag, np.zeros_like(z.real), np.zeros_like(z.real)], axis=-1)


def test_log_of_a_unit_quaternion_is_half_its_rotation_vector(rng):
    axis, angle = random_axes(rng, 500), rng.uniform(0, np.pi, 500)  # θ = angle / 2 ≤ π/2
    q = qn.from_axis_angle(axis, angle)
    log_q = qn.log(q)
    assert_allclose(log_q[:, 0], 0, rtol=0, atol=2 * EPS)
    assert_allclose(log_q[:, 1:], axis * (angle / 2)[:, None], rtol=0, atol=UNIT_TOL)
    # and of −q, the same rotation: the angle π − θ about −n
    assert_allclose(qn.log(-q)[:, 1:], -axis * (np.pi - angle / 2)[:, None], rtol=0, atol=UNIT_TOL)


def test_log_of_unit_quaternions_matches_scipys_rotation_vector(rng):
    rotation = pytest.importorskip("scipy.spatial.transform").Rotation
    q = qn.canonical(random_unit_quaternions(rng, 2000))  # w ≥ 0: angle ≤ π, as SciPy's
    back = rotation.from_rotvec(2 * qn.log(q)[:, 1:])
    assert same_rotation_distance(qn.from_xyzw(back.as_quat()), q).max() < 1e-14
    assert_allclose(2 * qn.log(q)[:, 1:], rotation.from_quat(qn.to_xyzw(q)).as_rotvec(), atol=1e-14)


def test_exp_of_a_pure_quaternion_is_the_versor(rng):
    v = rng.normal(size=(500, 3)) * rng.uniform(0, 3, (500, 1))
    length = np.linalg.norm(v, axis=-1)
    expected = np.concatenate(
        [np.cos(length)[:, None], np.sin(length)[:, None] * v / length[:, None]], -1
    )
    pure = np.concatenate([np.zeros((500, 1)), v], axis=-1)
    assert_allclose(qn.exp(pure), expected, rtol=0, atol=UNIT_TOL)
    assert_allclose(qn.exp(pure), qn.from_rotvec(2 * v), rtol=0, atol=UNIT_TOL)


@pytest.mark.parametrize("function", ["exp", "log"])
def test_on_the_complex_plane_they_are_numpys_complex_functions(function, rng):
    z = (rng.normal(size=300) + 1j * rng.normal(size=300)) * 10.0 ** rng.uniform(-3, 2, 300)
    z[:40] = -np.abs(z[:40].real)  # negative reals: x = +0 gives +π ...
    z.imag[20:40] = -0.0  # ... and −0 gives −π
    got = getattr(qn, function)(from_complex(z))
    expected = getattr(np, function)(z)
    assert_array_equal(np.signbit(got[:40, 1]), np.signbit(expected[:40].imag))
    assert_allclose(as_complex(got), expected, rtol=4 * EPS, atol=4 * EPS)
    assert_array_equal(got[:, 2:], 0)


def test_power_on_the_complex_plane_is_numpys_power(rng):
    z = rng.normal(size=300) + 1j * rng.normal(size=300)
    z[:20] = -np.abs(z[:20].real) + 0j
    t = rng.uniform(-3, 3, 300)
    got = qn.power(from_complex(z), t)
    assert_allclose(as_complex(got), np.power(z, t), rtol=16 * EPS, atol=16 * EPS)


@identity
@given(nonzero_quaternions())
def test_exp_of_log_is_q(q):
    close(qn.exp(qn.log(q)), q, size(q))


@identity
@given(quaternions())
def test_log_of_exp_is_p_for_a_vector_part_shorter_than_pi(p):
    p = p / 1e3 * np.array([5, 1, 1, 1])  # w in [−5, 5], ‖u‖ < √3
    close(qn.log(qn.exp(p)), p, 8)


@identity
@given(quaternions())
def test_power_two_is_the_square_exactly(q):
    assert_array_equal(qn.power(q, 2), qn.mul(q, q))  # as pow(x, 2) = x x
    assert_array_equal(qn.power([0, 1, 0, 0], 2), [-1, 0, 0, 0])  # i² = −1


@identity
@given(quaternions(), st.integers(3, 6))
def test_integer_powers_are_repeated_products(q, n):
    q = q / max(1.0, float(np.abs(q).max()))  # |q| ≤ 2: q^6 stays moderate
    product = q
    for _ in range(n - 1):
        product = qn.mul(product, q)
    close(qn.power(q, n), product, size(q) ** n, ulps=16 * n)


@identity
@given(nonzero_quaternions())
def test_power_minus_one_is_the_inverse(q):
    close(qn.power(q, -1), qn.inv(q), 1 / float(np.linalg.norm(q)))


@identity
@given(nonzero_quaternions())
def test_the_square_root_squared_is_q(q):
    root = qn.power(q, 0.5)
    assert root[0] >= 0  # the principal root
    close(qn.mul(root, root), q, size(q))


@identity
@given(nonzero_quaternions(), st.floats(-3, 3), st.floats(-3, 3))
def test_powers_of_one_quaternion_add_their_exponents(q, s, t):
    # q^s q^t = q^(s + t): all lie in one complex plane, so they commute.
    q = q / np.linalg.norm(q)  # |q|^t of a unit q is 1: the angles alone are tested
    close(qn.mul(qn.power(q, s), qn.power(q, t)), qn.power(q, s + t), 8, ulps=64)


@identity
@given(quaternions())
def test_power_zero_is_the_identity_and_power_one_is_q_exactly(q):
    assert_array_equal(qn.power(q, 0), [1, 0, 0, 0])
    assert_array_equal(qn.power(q, 1), q)


def test_power_zero_and_one_of_special_quaternions():
    special = [[0, 0, 0, 0], [np.nan, 1, 2, 3], [np.inf, 0, 0, 0], [1, np.inf, 0, 0]]
    with np.errstate(all="raise"):  # as np.power(x, 0) = 1 for every x, quietly
        assert_array_equal(qn.power(special, 0), np.tile([1.0, 0, 0, 0], (4, 1)))
        assert_array_equal(qn.power(special, 1), special)
    assert float(np.power(np.nan, 0)) == 1.0


def test_power_is_the_rotation_by_t_times_the_angle(rng):
    axis, angle = random_axes(rng, 500), rng.uniform(0, 2 * np.pi, 500)
    t = rng.uniform(-3, 3, 500)
    got = qn.power(qn.from_axis_angle(axis, angle), t)
    assert_allclose(got, qn.from_axis_angle(axis, t * angle), rtol=0, atol=32 * EPS)


def test_power_matches_scipys_rotation_power(rng):
    rotation = pytest.importorskip("scipy.spatial.transform").Rotation
    q = qn.canonical(random_unit_quaternions(rng, 2000))  # SciPy takes the shorter way
    r = rotation.from_quat(qn.to_xyzw(q))
    # The oldest supported SciPy (1.13) agrees to about 2e-8 only for fractional
    # negative powers (measured); the current one to rounding.
    scipy = tuple(int(v) for v in importlib.metadata.version("scipy").split(".")[:2])
    tolerance = 1e-13 if scipy >= (1, 17) else 1e-7
    for t in (-2.5, -1, -0.3, 0.5, 2, 3.7):
        expected = qn.from_xyzw((r**t).as_quat())
        assert same_rotation_distance(qn.power(q, t), expected).max() < tolerance, t
    # integer powers are the same rotation from q and −q
    expected = qn.from_xyzw(r.__pow__(3).as_quat())
    assert same_rotation_distance(qn.power(-q, 3), expected).max() < 1e-13


def test_exp_log_power_against_the_oracle_at_extremes():
    # Tiny and huge vector parts, quaternions near overflow and underflow, ln ‖q‖
    # tiny near the unit sphere: no overflow, no lost digits.
    cases = [
        [1.0, 1e-300, -2e-300, 0.0],
        [1.0, 1e-10, 0.0, 0.0],  # ln ‖q‖ = 5e-21, beside 1e-10
        [1e300, 1e300, -1e300, 1e300],
        [1e-300, -3e-300, 2e-300, 1e-300],
        [-1e308, 1e308, 1e308, 1e308],
        [-1.0, 1e-200, 0.0, 0.0],  # near the negative real axis
        # w huge, the vector part far smaller still: measured on its own scale,
        # not rescaled with w to subnormals that lose its direction.
        [-3.80934504210764e271, 2.2905708428237725e-47, -8.708003146453478e-180, -2.29e-50],
    ]
    with np.errstate(all="raise", under="ignore"):  # tiny squares underflow harmlessly
        for q in cases:
            log_q = qn.log(q)
            assert oracle.ulp_error(log_q, oracle.log(q), np.float64) <= 3, q
            assert oracle.ulp_error(log_q[1:], oracle.log(q)[1:], np.float64, each=True) <= 3, q
            for t in (0.5, -0.75):  # ‖q‖ᵗ stays in range
                got = qn.power(q, t)
                assert oracle.ulp_error(got, oracle.power(q, t), np.float64) <= 6, (q, t)
        for q in [[0.5, 1e-300, 0, -2e-300], [2.0, 0, 3e-310, 0], [-1.0, 1e-160, 3e-160, 0]]:
            assert oracle.ulp_error(qn.exp(q), oracle.exp(q), np.float64) <= 4, q
            assert oracle.ulp_error(qn.exp(q)[1:], oracle.exp(q)[1:], np.float64, each=True) <= 4
        # A huge vector part: its length is not known to a period of sin, so only
        # ‖exp q‖ = e^w and the direction of u are promised (no overflow, no NaN).
        huge = qn.exp([-3.0, 1e300, 1e300, 0])
        assert_allclose(np.linalg.norm(huge), np.exp(-3.0), rtol=4 * EPS)
        assert huge[1] == huge[2]
        assert huge[3] == 0


@pytest.mark.parametrize(
    "q", [[0.0, 1e-150, 2e-151, 0.0], [0.5, 3e-160, 0.0, -1e-150], [1.0, 2.0, -1e-150, 3.0]]
)
def test_exp_of_small_vector_parts_raises_no_underflow(q):
    # The compensated length scales u to the unit binade first: its squares'
    # errors do not underflow where ||u||^2 itself does not.
    with np.errstate(all="raise"):
        got = qn.exp(q)
    assert oracle.ulp_error(got, oracle.exp(q), np.float64) <= 4


def test_power_of_a_rescaled_quaternion_to_a_huge_exponent_is_zero_or_inf():
    # ‖q‖ᵗ = ‖s‖ᵗ 2^(e t) of the rescaled copy s: one factor overflows, the other
    # underflows; the result is 0 or inf, not NaN (the fuzz found this).
    q = np.full(4, -1e-200)
    with np.errstate(under="ignore"):
        assert_array_equal(qn.power(q, 3.35e153), 0)
    with pytest.warns(RuntimeWarning, match="overflow"):
        assert np.isinf(qn.power(q, -3.35e153)).all()
    with np.errstate(under="ignore"):
        assert_array_equal(qn.power(np.float32(1e-30) * np.ones(4, np.float32), 1e30), 0)


def test_exp_of_a_real_is_np_exp_also_where_it_overflows():
    assert_array_equal(
        qn.exp([[1.0, 0, 0, 0], [-2.0, 0, -0.0, 0]]), [[np.e, 0, 0, 0], [np.exp(-2), 0, 0, 0]]
    )
    with pytest.warns(RuntimeWarning, match="overflow"):
        big = qn.exp([1000.0, 0, 0, 0])
    assert_array_equal(big, [np.inf, 0, 0, 0])
    with pytest.warns(RuntimeWarning, match="overflow"):
        assert np.isinf(qn.exp([1000.0, 1, 0, 0])[:2]).all()
    with np.errstate(all="raise", under="ignore"):  # e^-1000 underflows, as in np.exp
        assert_array_equal(qn.exp([-1000.0, 1, 2, 3]), 0)


def test_exp_keeps_zero_components_of_the_vector_part():
    got = qn.exp([0.5, 0.0, -0.0, 2.0])
    assert_array_equal(np.signbit(got[1:3]), [False, True])
    assert_array_equal(got[1:3], 0)


def test_log_of_zero_is_minus_infinity_with_divide_by_zero():
    with pytest.warns(RuntimeWarning, match="divide by zero"):
        got = qn.log([0.0, 0, 0, 0])
    assert_array_equal(got, [-np.inf, 0, 0, 0])
    with np.errstate(divide="raise"), pytest.raises(FloatingPointError):
        qn.log([0.0, 0, 0, 0])
    with np.errstate(divide="raise"), pytest.raises(FloatingPointError):
        np.log(0.0)  # the same condition NumPy reports


def test_log_of_a_negative_real_takes_the_i_axis_with_the_sign_of_x():
    with np.errstate(all="raise", under="ignore"):  # (1e-300)² underflows harmlessly
        assert_allclose(qn.log([-2.0, 0, 0, 0]), [np.log(2), np.pi, 0, 0], rtol=EPS)
        assert_allclose(qn.log([-2.0, -0.0, 0, 0]), [np.log(2), -np.pi, 0, 0], rtol=EPS)
        # the limit from nearby quaternions with a small x
        assert_allclose(qn.log([-2.0, 1e-300, 0, 0]), qn.log([-2.0, 0, 0, 0]), rtol=EPS)
        assert_allclose(qn.exp(qn.log([-2.0, 0, 0, 0])), [-2, 0, 0, 0], rtol=0, atol=4 * EPS)
        # and its square root is 2^½ i, as np.sqrt(-2 + 0j)
        assert_allclose(qn.power([-2.0, 0, 0, 0], 0.5), [0, np.sqrt(2), 0, 0], atol=4 * EPS)


def test_power_of_zero():
    with np.errstate(all="raise"):
        assert_array_equal(qn.power([0.0, 0, 0, 0], 2.5), 0)
    with pytest.warns(RuntimeWarning, match="divide by zero"):
        assert_array_equal(qn.power([0.0, 0, 0, 0], -1), [np.inf, 0, 0, 0])


def test_infinite_and_nan_input():
    with np.errstate(all="raise"):
        assert_array_equal(qn.log([np.inf, 1, 0, 0]), [np.inf, 0, 0, 0])
        assert_allclose(qn.log([-np.inf, 1, 0, 0]), [np.inf, np.pi, 0, 0])
        for function in (qn.exp, qn.log):
            assert np.isnan(function([np.nan, 1, 2, 3])).all()
            assert np.isnan(function([1, np.nan, 2, 3])).all()
        assert np.isnan(qn.power([1, 2, 3, 4], np.nan)).all()
    with pytest.warns(RuntimeWarning, match="invalid"):
        assert np.isnan(qn.log([1, np.inf, 1, 0])[1:]).all()
    with pytest.warns(RuntimeWarning, match="invalid"):
        assert np.isnan(qn.exp([0, np.inf, 0, 0])[:2]).all()


def test_float32_stays_float32():
    q = np.array([0.5, -1, 2, 0.25], dtype=np.float32)
    for got in (qn.exp(q), qn.log(q), qn.power(q, np.float32(0.5)), qn.power(q, 0.5)):
        assert got.dtype == np.float32
    assert qn.power(q, np.float64(0.5)).dtype == np.float64  # as any float64 operand
    assert_allclose(qn.exp(qn.log(q)), q, rtol=4e-7, atol=4e-7)
