"""The keyframes family: ``Slerp`` and ``RotationSpline``, and the private kernels
of the spline (``_core/kernels/keyframes.hpp``).

Judged against SciPy's ``Slerp`` and ``RotationSpline`` (scalar-last quaternions,
converted with ``to_xyzw`` / ``from_xyzw``) on many random keyframe sets, against
mpmath for the kernels' coefficients, and by the properties: the keyframes are
passed through, slerp turns at a constant rate on the shorter arc, the spline's
rotation, rate and acceleration are continuous at the interior keyframes, and its
rate and acceleration are the derivatives of its rotations and rates.
"""

from __future__ import annotations

import mpmath
import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal
from scipy.spatial.transform import Rotation
from scipy.spatial.transform import RotationSpline as ScipySpline
from scipy.spatial.transform import Slerp as ScipySlerp
from scipy.spatial.transform import _rotation_spline as scipy_spline

import quaternio as qn
from quaternio import _gufuncs, _keyframes


def keyframe_set(rng, n, spread=(0.05, 3.0), start=None):
    """Uneven increasing times and random unit rotations (some far from unit length)."""
    first = rng.uniform(-5, 5) if start is None else start
    times = first + np.concatenate([[0.0], np.cumsum(rng.uniform(*spread, n - 1))])
    q = qn.random(n, rng=rng) * rng.uniform(0.5, 2.0, (n, 1))
    return times, q


def scipy_rotations(q):
    return Rotation.from_quat(qn.to_xyzw(q))


def scipy_quaternions(rotation):
    return qn.from_xyzw(rotation.as_quat())


def evaluation_times(rng, times, count, outside=0.0):
    """Random times within the keyframes' range, and ``outside`` times the first
    and the last segment's length beyond it; the keyframes' times at the end."""
    before, after = times[1] - times[0], times[-1] - times[-2]
    t = rng.uniform(times[0] - outside * before, times[-1] + outside * after, count)
    return np.concatenate([t, times])


def smooth_keyframes(rng, n, step=1.0, spread=(0.5, 2.0)):
    """Keyframes at most ``step`` radians apart (where SciPy's 10 iterations converge)."""
    times = np.concatenate([[0.0], np.cumsum(rng.uniform(*spread, n - 1))])
    steps = rng.normal(size=(n, 3))
    steps *= rng.uniform(0, step, (n, 1)) / np.linalg.norm(steps, axis=-1, keepdims=True)
    q = [qn.from_rotvec(steps[0])]
    for s in steps[1:]:
        q.append(qn.mul(q[-1], qn.from_rotvec(s)))
    return times, np.array(q)


# ---------------------------------------------------------------- Slerp against SciPy


def test_slerp_equals_scipy_on_many_segments(rng):
    # One long keyframe set: 3999 independent random pairs of keyframes.
    times, q = keyframe_set(rng, 4000)
    t = evaluation_times(rng, times, 20000)
    got = qn.Slerp(times, q)(t)
    expected = scipy_quaternions(ScipySlerp(times, scipy_rotations(q))(t))
    assert np.max(qn.angle_between(got, expected)) < 1e-12
    assert_allclose(qn.norm(got), 1, rtol=0, atol=1e-15)


def test_slerp_equals_scipy_on_many_keyframe_sets(rng):
    for _ in range(200):
        n = int(rng.integers(2, 8))
        times, q = keyframe_set(rng, n, spread=(1e-3, 10.0))
        t = evaluation_times(rng, times, 25)
        got = qn.Slerp(times, q)(t)
        expected = scipy_quaternions(ScipySlerp(times, scipy_rotations(q))(t))
        # Sign-aligned components, and the angle between them.
        aligned = expected * np.sign(np.sum(got * expected, axis=-1))[:, None]
        assert_allclose(got, aligned, rtol=0, atol=1e-12)
        assert np.max(qn.angle_between(got, expected)) < 1e-12


# ---------------------------------------------------------------- Slerp's properties


def test_slerp_passes_through_every_keyframe_with_its_sign(rng):
    times, q = keyframe_set(rng, 50)
    q[::3] *= -1  # signs of both kinds, and pairs on opposite hemispheres
    result = qn.Slerp(times, q)(times)
    assert_allclose(result, q / np.linalg.norm(q, axis=-1, keepdims=True), rtol=0, atol=2e-16)


def test_slerp_turns_at_a_constant_rate_on_the_shorter_arc(rng):
    times, q = keyframe_set(rng, 30)
    q[1::2] *= -1  # which sign a keyframe has does not change the path
    slerp = qn.Slerp(times, q)
    steps = 17
    for i in range(len(times) - 1):
        t = np.linspace(times[i], times[i + 1], steps)
        path = slerp(t)
        step_angles = qn.angle_between(path[:-1], path[1:])
        total = qn.angle_between(q[i], q[i + 1])  # in [0, π]: the shorter arc
        assert_allclose(step_angles, total / (steps - 1), rtol=1e-9, atol=1e-13)
        # Every point lies on the geodesic: angles from both ends add up.
        from_start = qn.angle_between(q[i], path)
        to_end = qn.angle_between(path, q[i + 1])
        assert_allclose(from_start + to_end, total, rtol=0, atol=1e-12)


def test_slerp_of_two_keyframes_is_the_slerp_function(rng):
    times, q = keyframe_set(rng, 2)
    t = rng.uniform(times[0], times[1], 100)
    fraction = (t - times[0]) / (times[1] - times[0])
    assert_allclose(qn.Slerp(times, q)(t), qn.slerp(q[0], q[1], fraction), rtol=0, atol=2e-16)


def test_slerp_result_shapes_follow_t(rng):
    times, q = keyframe_set(rng, 4)
    slerp = qn.Slerp(times, q)
    middle = (times[0] + times[-1]) / 2
    assert slerp(middle).shape == (4,)
    assert slerp(np.full((2, 3), middle)).shape == (2, 3, 4)
    assert slerp([]).shape == (0, 4)
    assert slerp([[middle]]).shape == (1, 1, 4)
    assert_array_equal(slerp(np.full((2, 3), middle)), np.broadcast_to(slerp(middle), (2, 3, 4)))


def test_slerp_dtypes(rng):
    times, q = keyframe_set(rng, 6)
    t = rng.uniform(times[0], times[-1], 50)
    wide = qn.Slerp(times, q)(t)
    narrow = qn.Slerp(times, q.astype(np.float32))(t)
    assert wide.dtype == np.float64
    assert narrow.dtype == np.float32
    assert np.max(qn.angle_between(narrow, wide)) < 1e-6
    # The times' dtype does not change the results' (nor do integer keyframes).
    assert qn.Slerp(times, q.astype(np.float32))(t.astype(np.float32)).dtype == np.float32
    assert qn.Slerp([0, 1], [[1, 0, 0, 0], [0, 0, 0, 1]])(0.5).dtype == np.float64
    assert qn.Slerp(np.arange(6), q)(2).dtype == np.float64


def test_slerp_takes_a_quaternion_batch_and_copies_its_input(rng):
    times, q = keyframe_set(rng, 5)
    t = rng.uniform(times[0], times[-1], 20)
    expected = qn.Slerp(times, q)(t)
    assert_array_equal(qn.Slerp(times, qn.Quaternion(q))(t), expected)
    mutable_times, mutable_q = times.copy(), q.copy()
    slerp = qn.Slerp(mutable_times, mutable_q)
    mutable_times[:] = np.arange(5)
    mutable_q[:] = 1
    assert_array_equal(slerp(t), expected)
    assert not slerp.times.flags.writeable
    assert not slerp.rotations.flags.writeable
    assert_array_equal(slerp.times, times)
    assert_array_equal(slerp.rotations, q)


def test_slerp_repr(rng):
    slerp = qn.Slerp([0, 1, 2.5], qn.random(3, rng=rng, dtype=np.float32))
    assert repr(slerp) == "Slerp(3 keyframes, t in [0, 2.5], float32)"


# ---------------------------------------------------------------- bad input (both classes)

CLASSES = [qn.Slerp, qn.RotationSpline]
GOOD_Q = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]]


@pytest.mark.parametrize("cls", CLASSES)
@pytest.mark.parametrize(
    ("times", "message"),
    [
        ([[0, 1, 2]], "times must be 1-D"),
        (0.0, "times must be 1-D"),
        ([0], "at least 2"),
        ([], "at least 2"),
        ([0, np.nan, 2], "times must be finite"),
        ([0, 1, np.inf], "times must be finite"),
        ([0, 1, 1], "strictly increasing"),
        ([2, 1, 0], "strictly increasing"),
    ],
)
def test_bad_times(cls, times, message):
    n = np.size(times) if np.ndim(times) == 1 else 3
    q = (GOOD_Q * 2)[: max(n, 1)]
    with pytest.raises(ValueError, match=message):
        cls(times, q)


@pytest.mark.parametrize("cls", CLASSES)
@pytest.mark.parametrize(
    ("rotations", "message"),
    [
        (GOOD_Q[:2], r"rotations must have shape \(n, 4\) with n = len\(times\) = 3"),
        ([GOOD_Q], "rotations must have shape"),
        ([[1, 0, 0]] * 3, "rotations must have shape"),
        (GOOD_Q[0], "rotations must have shape"),
        ([[1, 0, 0, 0], [np.nan, 0, 0, 0], [1, 0, 0, 0]], "rotations must be finite"),
        ([[1, 0, 0, 0], [np.inf, 0, 0, 0], [1, 0, 0, 0]], "rotations must be finite"),
        ([[1, 0, 0, 0], [0, 0, 0, 0], [1, 0, 0, 0]], "non-zero"),
    ],
)
def test_bad_rotations(cls, rotations, message):
    with pytest.raises(ValueError, match=message):
        cls([0, 1, 2], rotations)


@pytest.mark.parametrize("cls", CLASSES)
def test_non_real_input_is_a_type_error(cls):
    with pytest.raises(TypeError, match="times must hold real numbers"):
        cls(np.array([0, 1, 2], dtype=complex), GOOD_Q)
    with pytest.raises(TypeError, match="rotations must hold real numbers"):
        cls([0, 1, 2], np.array(GOOD_Q, dtype=complex))
    with pytest.raises(TypeError, match="times must"):
        cls(None, GOOD_Q)
    with pytest.raises(TypeError, match="rotations must"):
        cls([0, 1, 2], None)
    with pytest.raises(TypeError, match="rotations must hold real numbers"):
        cls([0, 1, 2], [["a"] * 4] * 3)
    with pytest.raises(TypeError, match="t must hold real numbers"):
        cls([0, 1, 2], GOOD_Q)(1j)
    with pytest.raises(TypeError, match="t must"):
        cls([0, 1, 2], GOOD_Q)(None)


@pytest.mark.parametrize("t", [-0.1, 2.0000001, np.nan, np.inf, -np.inf, [0.5, 3.0]])
def test_slerp_rejects_times_outside_the_keyframes(t):
    slerp = qn.Slerp([0, 1, 2], GOOD_Q)
    with pytest.raises(ValueError, match=r"t must lie within the keyframes' times \[0, 2\]"):
        slerp(t)
    slerp([0, 2])  # the ends themselves are inside


@pytest.mark.parametrize("order", [3, -1, 1.0, 1.5, "1", None, True, [1]])
def test_spline_rejects_an_order_other_than_0_1_2(order):
    spline = qn.RotationSpline([0, 1, 2], GOOD_Q)
    with pytest.raises(ValueError, match="order must be 0, 1 or 2"):
        spline(0.5, order=order)
    for good in (0, 1, 2, np.int64(2)):
        spline(0.5, order=good)


# ---------------------------------------------------------------- RotationSpline against SciPy


@pytest.mark.parametrize("n", [2, 3, 4, 10, 100])
def test_spline_equals_scipy(rng, n):
    # Independent random keyframes for few of them; for more, keyframes up to 2
    # radians apart. (Independent ones are mostly near half turns apart, where
    # the iteration for the rates, SciPy's and ours, can diverge in 10 steps;
    # the two then differ as their roundings grow, see the class's Notes.)
    sets = {2: 25, 3: 25, 4: 15, 10: 10, 100: 3}[n]
    for _ in range(sets):
        if n <= 4:
            times, q = keyframe_set(rng, n, spread=(0.05, 3.0))
        else:
            times, q = smooth_keyframes(rng, n, step=2.0, spread=(0.05, 3.0))
            times += rng.uniform(-5, 5)
        # Inside, at the keyframes, and extrapolated beyond both ends (as SciPy).
        t = evaluation_times(rng, times, 200, outside=0.5)
        ours = qn.RotationSpline(times, q)
        theirs = ScipySpline(times, scipy_rotations(q))
        assert np.max(qn.angle_between(ours(t), scipy_quaternions(theirs(t)))) < 1e-9
        for order in (1, 2):
            got, expected = ours(t, order), theirs(t, order)
            scale = max(1.0, float(np.max(np.abs(expected))))
            assert_allclose(got, expected, rtol=0, atol=1e-9 * scale)


def test_spline_equals_scipy_on_fast_turns_and_close_keyframes(rng):
    # Keyframes 2 radians apart (large rotation vectors) at closely spaced times
    # (large rates), where the iteration works hardest and stops unconverged.
    for _ in range(20):
        n = 8
        times = np.cumsum(rng.uniform(0.01, 0.2, n))
        axes = rng.normal(size=(n, 3))
        q = qn.from_rotvec(
            np.cumsum(axes / np.linalg.norm(axes, axis=-1, keepdims=True) * 2.0, axis=0)
        )
        t = evaluation_times(rng, times, 100)
        ours = qn.RotationSpline(times, q)
        theirs = ScipySpline(times, scipy_rotations(q))
        assert np.max(qn.angle_between(ours(t), scipy_quaternions(theirs(t)))) < 1e-9
        for order in (1, 2):
            expected = theirs(t, order)
            scale = max(1.0, float(np.max(np.abs(expected))))
            assert_allclose(ours(t, order), expected, rtol=0, atol=1e-9 * scale)


def test_spline_of_nearly_equal_keyframes_equals_scipy(rng):
    # Rotation vectors below SciPy's series threshold (1e-4) and around it.
    for size in (1e-7, 1e-5, 1e-4, 1e-3):
        times = np.arange(6.0)
        q = qn.from_rotvec(np.cumsum(rng.normal(scale=size, size=(6, 3)), axis=0))
        t = evaluation_times(rng, times, 100)
        ours = qn.RotationSpline(times, q)
        theirs = ScipySpline(times, scipy_rotations(q))
        assert np.max(qn.angle_between(ours(t), scipy_quaternions(theirs(t)))) < 1e-12
        for order in (1, 2):
            assert_allclose(ours(t, order), theirs(t, order), rtol=0, atol=1e-12)


# ---------------------------------------------------------------- RotationSpline's properties


def body_rate(p, q, h):
    """The constant body-frame angular velocity taking ``p`` to ``q`` in time ``h``."""
    return qn.to_rotvec(qn.mul(qn.conj(qn.normalize(p)), qn.normalize(q))) / h


def test_spline_passes_through_the_keyframes(rng):
    times, q = keyframe_set(rng, 40)
    q[::2] *= -1
    result = qn.RotationSpline(times, q)(times)
    unit = q / np.linalg.norm(q, axis=-1, keepdims=True)
    assert_allclose(result[:-1], unit[:-1], rtol=0, atol=4e-16)  # exactly, with the sign
    assert qn.angle_between(result[-1], unit[-1]) < 1e-13  # the end of the last cubic


def test_spline_rate_is_the_derivative_of_its_rotations(rng):
    times, q = keyframe_set(rng, 12, spread=(0.5, 2.0))
    spline = qn.RotationSpline(times, q)
    h = 1e-5
    segments = np.searchsorted(times, rng.uniform(times[0], times[-1], 300)) - 1
    # Times at least h inside a segment, so that the differences stay in one cubic.
    t = times[segments] + rng.uniform(0.01, 0.99, segments.size) * np.diff(times)[segments]
    central = body_rate(spline(t - h), spline(t + h), 2 * h)
    rate = spline(t, 1)
    assert_allclose(central, rate, rtol=0, atol=1e-7 * max(1.0, np.max(np.abs(rate))))
    acceleration = spline(t, 2)
    difference = (spline(t + h, 1) - spline(t - h, 1)) / (2 * h)
    assert_allclose(
        difference, acceleration, rtol=0, atol=1e-5 * max(1.0, np.max(np.abs(acceleration)))
    )


def test_spline_is_continuous_at_interior_keyframes(rng):
    # One-sided differences from the left and from the right agree at each
    # interior keyframe, for the rotation, the rate and the acceleration.
    # (Keyframes close enough for the iteration to converge: SciPy's 10 steps
    # leave jumps in the acceleration of up to 1e-3 relative where keyframes are
    # near half turns apart, and so do ours, being the same construction.)
    for n in (3, 5, 20):
        times, q = smooth_keyframes(rng, n)
        spline = qn.RotationSpline(times, q)
        inner = times[1:-1]
        h = 1e-6
        left = body_rate(spline(inner - h), spline(inner), h)
        right = body_rate(spline(inner), spline(inner + h), h)
        rate = spline(inner, 1)
        scale = max(1.0, np.max(np.abs(rate)))
        assert_allclose(left, rate, rtol=0, atol=1e-4 * scale)
        assert_allclose(right, rate, rtol=0, atol=1e-4 * scale)
        assert_allclose(spline(inner - 1e-9, 1), rate, rtol=0, atol=1e-6 * scale)
        acceleration = spline(inner, 2)
        scale2 = max(1.0, np.max(np.abs(acceleration)))
        left2 = (spline(inner, 1) - spline(inner - h, 1)) / h
        right2 = (spline(inner + h, 1) - spline(inner, 1)) / h
        assert_allclose(left2, acceleration, rtol=0, atol=1e-3 * scale2)
        assert_allclose(right2, acceleration, rtol=0, atol=1e-3 * scale2)
        assert_allclose(spline(inner - 1e-9, 2), acceleration, rtol=0, atol=1e-6 * scale2)
        # and the rotation itself does not jump
        assert np.max(qn.angle_between(spline(inner - 1e-12), spline(inner))) < 1e-10


def test_spline_of_a_steady_turn_is_that_turn(rng):
    # Keyframes of one constant rotation rate: the spline is that motion exactly.
    axis = rng.normal(size=3)
    axis /= np.linalg.norm(axis)
    rate = 0.7
    times = np.sort(rng.uniform(0, 10, 9))
    q = qn.from_axis_angle(axis, rate * times)
    spline = qn.RotationSpline(times, q)
    t = rng.uniform(times[0] - 1, times[-1] + 1, 200)
    assert np.max(qn.angle_between(spline(t), qn.from_axis_angle(axis, rate * t))) < 1e-12
    assert_allclose(spline(t, 1), np.broadcast_to(rate * axis, (200, 3)), rtol=0, atol=1e-12)
    assert_allclose(spline(t, 2), 0, rtol=0, atol=1e-11)


def test_spline_result_shapes_dtypes_and_nan(rng):
    times, q = keyframe_set(rng, 5)
    spline = qn.RotationSpline(times, q)
    narrow = qn.RotationSpline(times, q.astype(np.float32))
    middle = (times[0] + times[-1]) / 2
    for order, size in ((0, 4), (1, 3), (2, 3)):
        assert spline(middle, order).shape == (size,)
        assert spline(np.full((2, 3), middle), order).shape == (2, 3, size)
        assert spline([], order).shape == (0, size)
        assert spline(middle, order).dtype == np.float64
        result = narrow(middle, order)
        assert result.dtype == np.float32
        assert_allclose(result, spline(middle, order), rtol=1e-5, atol=1e-5)
        assert np.all(np.isnan(spline([np.nan], order)))
    assert_array_equal(qn.RotationSpline(times, qn.Quaternion(q))(times), spline(times))


def test_spline_repr_and_attributes(rng):
    times, q = keyframe_set(rng, 4, start=0.0)
    spline = qn.RotationSpline(times, q)
    assert repr(spline) == f"RotationSpline(4 keyframes, t in [0, {times[-1]:g}], float64)"
    assert_array_equal(spline.times, times)
    assert_array_equal(spline.rotations, q)
    assert not spline.times.flags.writeable
    assert not spline.rotations.flags.writeable


# ---------------------------------------------------------------- the block-tridiagonal solver


@pytest.mark.parametrize("size", [1, 2, 3, 4, 5, 7, 8, 16, 17, 33])
def test_block_cyclic_reduction_solves_the_dense_system(rng, size):
    lower = rng.normal(size=(size, 3, 3))
    upper = rng.normal(size=(size, 3, 3))
    lower[0] = upper[-1] = 0
    diagonal = rng.normal(size=(size, 3, 3)) + 8 * np.eye(3)  # block diagonally dominant
    dense = np.zeros((3 * size, 3 * size))
    for k in range(size):
        dense[3 * k : 3 * k + 3, 3 * k : 3 * k + 3] = diagonal[k]
        if k > 0:
            dense[3 * k : 3 * k + 3, 3 * k - 3 : 3 * k] = lower[k]
        if k < size - 1:
            dense[3 * k : 3 * k + 3, 3 * k + 3 : 3 * k + 6] = upper[k]
    levels = _keyframes._factor_block_tridiagonal(lower, diagonal, upper)
    for _ in range(2):  # one factorization, several right-hand sides
        b = rng.normal(size=(size, 3))
        x = _keyframes._solve_block_tridiagonal(levels, b)
        assert_allclose(x.ravel(), np.linalg.solve(dense, b.ravel()), rtol=0, atol=1e-13)


# ---------------------------------------------------------------- the kernels


def sample_rotvecs(rng, count=400):
    """Rotation vectors of every size that occurs: tiny, about the series' switch at 1, up to π."""
    directions = rng.normal(size=(count, 3))
    directions /= np.linalg.norm(directions, axis=-1, keepdims=True)
    sizes = np.concatenate(
        [
            [0.0, 1e-300, 1e-20],
            10.0 ** rng.uniform(-10, 0, count // 4),
            rng.uniform(0.95, 1.05, count // 4),
            rng.uniform(0, np.pi, count - 3 - 2 * (count // 4)),
        ]
    )
    return directions * sizes[:, None]


def exact_coefficients(theta):
    """a, k1, k2, n1, n2 of the kernels (keyframes.hpp) at θ, in mpmath at 50 digits."""
    with mpmath.workdps(50):
        x = mpmath.mpf(theta)
        if x == 0:
            return [
                mpmath.mpf(1) / 12,
                mpmath.mpf(1) / 2,
                mpmath.mpf(1) / 6,
                mpmath.mpf(1) / 12,
                -mpmath.mpf(1) / 60,
            ]
        # Formulas as they read; at 50 digits their cancellation costs nothing
        # above θ = 1e-10 (and below it, the series' first term is exact to 1e-20).
        if x < mpmath.mpf("1e-10"):
            with mpmath.workdps(250):
                return exact_coefficients_at(mpmath.mpf(theta))
        return exact_coefficients_at(x)


def exact_coefficients_at(x):
    s, c = mpmath.sin(x), mpmath.cos(x)
    return [
        (1 - x / 2 * mpmath.cot(x / 2)) / x**2,
        (1 - c) / x**2,
        (x - s) / x**3,
        (-x * s - 2 * (c - 1)) / x**4,
        (-2 * x + 3 * s - x * c) / x**5,
    ]


def skew(r):
    x, y, z = r
    return np.array([[0, -z, y], [z, 0, -x], [-y, x, 0]])


def test_kernels_against_mpmath(rng):
    rotvecs = sample_rotvecs(rng, 160)
    dr, ddr = rng.normal(size=(2, len(rotvecs), 3))
    a_matrix = _gufuncs.rotvec_dot_matrix(rotvecs)
    b_matrix = _gufuncs.angular_rate_matrix(rotvecs)
    rate = _gufuncs.angular_rate_of_rotvec(rotvecs, dr)
    acceleration = _gufuncs.angular_acceleration_of_rotvec(rotvecs, dr, ddr)
    for k, r in enumerate(rotvecs):
        a, k1, k2, n1, n2 = exact_coefficients(float(np.linalg.norm(r)))
        with mpmath.workdps(50):
            skew_r = mpmath.matrix(skew(r).tolist())
            eye = mpmath.eye(3)
            a_exact = eye + skew_r / 2 + a * skew_r * skew_r
            b_exact = eye - k1 * skew_r + k2 * skew_r * skew_r
            v, w = mpmath.matrix(dr[k].tolist()), mpmath.matrix(ddr[k].tolist())
            rv = mpmath.matrix(r.tolist())
            cp = skew_r * v
            ccp = skew_r * cp
            dccp = mpmath.matrix(skew(dr[k]).tolist()) * cp
            dp = (rv.T * v)[0]
            n_exact = dp * (n1 * cp + n2 * ccp) + k2 * dccp
            exact = [
                np.array(a_exact.tolist(), dtype=float),
                np.array(b_exact.tolist(), dtype=float),
                np.array((b_exact * v).T.tolist()[0], dtype=float),
                np.array((b_exact * w + n_exact).T.tolist()[0], dtype=float),
            ]
        scale = max(1.0, float(np.linalg.norm(r)) ** 2)
        assert_allclose(a_matrix[k], exact[0], rtol=0, atol=4e-16 * scale)
        assert_allclose(b_matrix[k], exact[1], rtol=0, atol=4e-16 * scale)
        size = scale * np.linalg.norm(dr[k]) + np.linalg.norm(ddr[k])
        assert_allclose(rate[k], exact[2], rtol=0, atol=1e-15 * size)
        assert_allclose(
            acceleration[k], exact[3], rtol=0, atol=2e-15 * size * max(1, np.linalg.norm(dr[k]))
        )


def test_kernel_matrices_are_inverses_and_match_scipys_helpers(rng):
    rotvecs = sample_rotvecs(rng)
    a = _gufuncs.rotvec_dot_matrix(rotvecs)
    b = _gufuncs.angular_rate_matrix(rotvecs)
    assert_allclose(a @ b, np.broadcast_to(np.eye(3), a.shape), rtol=0, atol=2e-15)
    assert_allclose(a, scipy_spline._angular_rate_to_rotvec_dot_matrix(rotvecs), rtol=0, atol=1e-13)
    # (SciPy's closed forms cancel just above its switch to series at 1e-4.)
    assert_allclose(b, scipy_spline._rotvec_dot_to_angular_rate_matrix(rotvecs), rtol=0, atol=1e-12)
    dr, ddr = rng.normal(size=(2, len(rotvecs), 3))
    # SciPy's nonlinear term evaluates (2 (1 - cos θ) - θ sin θ) / θ⁴ as it reads
    # above θ = 1e-4, where 1 - cos θ keeps few digits: an error of up to about
    # 2 eps |r'|² / θ², 5e-8 |r'|² at the switch (the mpmath test above is the
    # reference for ours). Elsewhere they agree to 1e-11 (its cancellation fading).
    near_switch = np.abs(np.linalg.norm(rotvecs, axis=-1) - 3e-3) < 2.9e-3
    expected = scipy_spline._compute_angular_acceleration(rotvecs, dr, ddr)
    got = _gufuncs.angular_acceleration_of_rotvec(rotvecs, dr, ddr)
    scale = np.sum(dr * dr, axis=-1, keepdims=True)
    assert_allclose(got[~near_switch], expected[~near_switch], rtol=0, atol=1e-11)
    assert np.all(np.abs(got - expected) <= 1e-7 * scale)
    nonlinear = scipy_spline._angular_acceleration_nonlinear_term(rotvecs, dr)
    got = _gufuncs.angular_acceleration_of_rotvec(rotvecs, dr, np.zeros(3))
    assert_allclose(got[~near_switch], nonlinear[~near_switch], rtol=0, atol=1e-11)
    assert np.all(np.abs(got - nonlinear) <= 1e-7 * scale)


def test_kernel_rate_is_the_derivative_of_the_rotation(rng):
    # Independently of the formulas: for r(t) = r0 + t r1 + t² r2 / 2, the body
    # rate from exp(r(t))⁻¹ exp(r(t + h)) and the acceleration from the rates.
    r0 = sample_rotvecs(rng, 100)[3:] * 0.999
    r1, r2 = rng.normal(size=(2, len(r0), 3))
    h = 1e-5

    def rotation(t):
        return qn.from_rotvec(r0 + t * r1 + t * t / 2 * r2)

    central = body_rate(rotation(-h), rotation(h), 2 * h)
    assert_allclose(_gufuncs.angular_rate_of_rotvec(r0, r1), central, rtol=0, atol=1e-8)

    def rate(t):
        return _gufuncs.angular_rate_of_rotvec(r0 + t * r1 + t * t / 2 * r2, r1 + t * r2)

    difference = (rate(h) - rate(-h)) / (2 * h)
    assert_allclose(
        _gufuncs.angular_acceleration_of_rotvec(r0, r1, r2), difference, rtol=0, atol=1e-8
    )


def test_kernels_in_float32_and_on_bad_values(rng):
    rotvecs = sample_rotvecs(rng)
    dr = rng.normal(size=rotvecs.shape)
    for gufunc, args in [
        (_gufuncs.rotvec_dot_matrix, (rotvecs,)),
        (_gufuncs.angular_rate_matrix, (rotvecs,)),
        (_gufuncs.angular_rate_of_rotvec, (rotvecs, dr)),
        (_gufuncs.angular_acceleration_of_rotvec, (rotvecs, dr, dr)),
    ]:
        wide = gufunc(*args)
        narrow = gufunc(*[a.astype(np.float32) for a in args])
        assert narrow.dtype == np.float32
        assert_allclose(narrow, wide, rtol=0, atol=1e-5 * max(1, np.max(np.abs(wide))))
        with np.errstate(all="raise"):
            assert np.all(np.isnan(gufunc(*[np.full(3, np.nan) for _ in args])))  # NaN, quietly
            gufunc(*[np.zeros(3) for _ in args])  # the identity raises nothing
        with np.errstate(invalid="ignore"):
            assert np.all(np.isnan(gufunc(*[np.full(3, np.inf) for _ in args])))
