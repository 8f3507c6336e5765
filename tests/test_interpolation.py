"""nlerp, squad and squad_control_points: closed forms, SciPy's rotation vectors,
the continuity squad is for, and bad input."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose
from reference import hamilton, same_rotation_distance, scipy_rotation, versor
from strategies import random_unit_quaternions

import quaternio as qn


def relative_rotvecs(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """SciPy's rotation vector of p⁻¹ q, item by item."""
    return (scipy_rotation(p).inv() * scipy_rotation(q)).as_rotvec().reshape((*np.shape(p)[:-1], 3))


# ---------------------------------------------------------------- nlerp


def unit(q: np.ndarray) -> np.ndarray:
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def test_nlerp_is_on_slerps_path_at_the_chords_angle(rng):
    # The point (1 − t) a + t b of the chord between unit a and b (Ω apart as
    # 4-vectors, b on a's side) lies at φ = atan2(t sin Ω, (1 − t) + t cos Ω)
    # from a on the great circle through them: for t in [0, 1] the rotation
    # angle from p is 2φ, and for any t nlerp is slerp at the fraction φ / Ω.
    p, q = random_unit_quaternions(rng, (2, 500))
    omega = np.arccos(np.abs(np.sum(p * q, axis=-1)))
    for low, high in ((0, 1), (-0.5, 1.5)):
        t = rng.uniform(low, high, 500)
        phi = np.arctan2(t * np.sin(omega), (1 - t) + t * np.cos(omega))
        got = qn.nlerp(p, q, t)
        if low == 0:
            assert_allclose(qn.angle_between(p, got), 2 * phi, atol=1e-12)
        assert same_rotation_distance(got, qn.slerp(p, q, phi / omega)).max() < 1e-12


def test_nlerp_ends_middle_and_norm(rng):
    p, q = random_unit_quaternions(rng, (2, 200)) * rng.uniform(0.1, 10, (2, 200, 1))
    assert same_rotation_distance(qn.nlerp(p, q, 0.0), unit(p)).max() < 1e-15
    assert same_rotation_distance(qn.nlerp(p, q, 1.0), unit(q)).max() < 1e-15
    assert same_rotation_distance(qn.nlerp(p, q, 0.5), qn.slerp(p, q, 0.5)).max() < 1e-15
    t = rng.uniform(-2, 3, (7, 1))
    assert_allclose(np.linalg.norm(qn.nlerp(p, q, t), axis=-1), 1, rtol=4e-16)


def test_nlerp_takes_the_shorter_arc_whatever_the_signs(rng):
    p, q = random_unit_quaternions(rng, (2, 300))
    t = rng.uniform(0, 1, 300)
    assert_allclose(qn.nlerp(p, -q, t), qn.nlerp(p, q, t), atol=1e-15)
    # From p towards the rotation q, never more than the angle between them.
    assert np.all(qn.angle_between(p, qn.nlerp(p, q, t)) <= qn.angle_between(p, q) + 1e-12)


def test_nlerp_of_a_zero_quaternion_is_nan_with_a_warning():
    with pytest.warns(RuntimeWarning, match="invalid value"):
        r = qn.nlerp([0, 0, 0, 0], [1, 0, 0, 0], 0.5)
    assert np.isnan(r).all()


# ---------------------------------------------------------------- squad


def keyframes(rng: np.random.Generator, n: int, step: float = 1.2) -> np.ndarray:
    """n unit quaternions, each turned from the one before by up to ``step``
    radians, with random signs (which squad must not mind)."""
    q = [random_unit_quaternions(rng, ())]
    for _ in range(n - 1):
        q.append(hamilton(q[-1], versor(rng.normal(size=3), rng.uniform(0.2, step))))
    return np.array(q) * rng.choice([-1.0, 1.0], (n, 1))


def test_squad_ends_at_the_keyframes(rng):
    q0, q1, s0, s1 = random_unit_quaternions(rng, (4, 300)) * rng.uniform(0.5, 2, (4, 300, 1))
    assert_allclose(qn.squad(q0, q1, s0, s1, 0.0), unit(q0), atol=1e-16)  # on q0's side
    assert same_rotation_distance(qn.squad(q0, q1, s0, s1, 1.0), unit(q1)).max() < 1e-15


def test_squad_with_the_keyframes_as_control_points_is_slerp(rng):
    q0, q1 = random_unit_quaternions(rng, (2, 300))
    t = rng.uniform(0, 1, 300)
    assert same_rotation_distance(qn.squad(q0, q1, q0, q1, t), qn.slerp(q0, q1, t)).max() < 1e-14


def test_squad_is_shoemakes_formula(rng):
    # slerp(slerp(q0, q1, t), slerp(s0, s1, t), 2t(1 − t)), with SciPy's slerp
    # (rotation vectors) for each of the three.
    from scipy.spatial.transform import Rotation, Slerp

    q0, q1, s0, s1 = random_unit_quaternions(rng, (4, 40))
    for i, t in enumerate(rng.uniform(0, 1, 40)):

        def scipy_slerp(a, b, u):
            return Slerp([0, 1], Rotation.from_quat(qn.to_xyzw(np.stack([a, b]))))(u)

        outer = scipy_slerp(q0[i], q1[i], t).as_quat()
        inner = scipy_slerp(s0[i], s1[i], t).as_quat()
        expected = scipy_slerp(qn.from_xyzw(outer), qn.from_xyzw(inner), 2 * t * (1 - t))
        got = qn.squad(q0[i], q1[i], s0[i], s1[i], t)
        assert same_rotation_distance(got, qn.from_xyzw(expected.as_quat())) < 1e-14


def test_control_points_against_scipys_rotation_vectors(rng):
    # s_i = q_i exp(−(log(q_i⁻¹ q_i+1) + log(q_i⁻¹ q_i−1)) / 4); for unit
    # quaternions log = (0, rotvec / 2), so s_i = q_i from_rotvec(−(r+ + r−) / 4).
    from scipy.spatial.transform import Rotation

    q = keyframes(rng, 50)
    s = qn.squad_control_points(q)
    after = relative_rotvecs(q[1:-1], q[2:])
    before = relative_rotvecs(q[1:-1], q[:-2])
    correction = Rotation.from_rotvec(-(after + before) / 4).as_quat()
    expected = hamilton(q[1:-1], qn.from_xyzw(correction))
    assert same_rotation_distance(s[1:-1], expected).max() < 1e-14
    assert_allclose(s[[0, -1]], q[[0, -1]], atol=1e-16)  # the ends: the keyframes
    # on each keyframe's side (the sign of q_i, as the formula has it)
    assert np.all(np.sum(s * q, axis=-1) > 0)


def test_control_points_do_not_depend_on_the_keyframes_signs_or_norms(rng):
    q = keyframes(rng, 20)
    signs = rng.choice([-1.0, 1.0], (20, 1))
    s = qn.squad_control_points(q)
    assert_allclose(qn.squad_control_points(q * signs * rng.uniform(0.1, 10, (20, 1))), s * signs)


def test_control_points_of_a_constant_rotation_rate_are_the_keyframes(rng):
    axis = rng.normal(size=3)
    q = qn.from_axis_angle(axis, np.linspace(0, 5, 11))
    assert same_rotation_distance(qn.squad_control_points(q), q).max() < 1e-15


def body_rate(curve, t: float, h: float, side: int) -> np.ndarray:
    """The body angular velocity of curve(t) from a one-sided difference."""
    a, b = (curve(t - h), curve(t)) if side < 0 else (curve(t), curve(t + h))
    return relative_rotvecs(a, b) / h


def test_squad_curves_have_a_continuous_angular_velocity_at_the_keyframes(rng):
    q = keyframes(rng, 8)
    s = qn.squad_control_points(q)

    def segment(i):
        return lambda t: qn.squad(q[i], q[i + 1], s[i], s[i + 1], t)

    def chord(i):  # the chain of slerps that squad smooths
        return lambda t: qn.slerp(q[i], q[i + 1], t)

    h = 1e-6
    for i in range(len(q) - 2):
        left = body_rate(segment(i), 1.0, h, -1)
        right = body_rate(segment(i + 1), 0.0, h, +1)
        # one-sided differences agree to O(h) times the curvature
        assert np.linalg.norm(left - right) < 1e-4 * (1 + np.linalg.norm(left))
        # and the test can tell: a chain of slerps turns abruptly there
        jump = body_rate(chord(i), 1.0, h, -1) - body_rate(chord(i + 1), 0.0, h, +1)
        assert np.linalg.norm(jump) > 1e-2


def test_squad_along_keyframes_is_continuous_and_passes_through_them(rng):
    q = keyframes(rng, 6)
    s = qn.squad_control_points(q)
    t = np.linspace(0, 1, 2001)[:, None]
    curve = qn.squad(q[:-1], q[1:], s[:-1], s[1:], t)  # (2001, 5, 4)
    steps = qn.angle_between(curve[1:], curve[:-1])
    assert steps.max() < 0.01  # no jump anywhere within a segment
    assert same_rotation_distance(curve[-1], q[1:]).max() < 1e-15
    assert same_rotation_distance(curve[0], q[:-1]).max() < 1e-15


def test_control_points_of_short_sequences_and_batches(rng):
    assert qn.squad_control_points(np.empty((0, 4))).shape == (0, 4)
    one = random_unit_quaternions(rng, (1,)) * 3
    assert_allclose(qn.squad_control_points(one), one / 3)
    two = random_unit_quaternions(rng, (2,)) * 2
    assert_allclose(qn.squad_control_points(two), two / 2)
    batch = np.stack([keyframes(rng, 5) for _ in range(6)]).reshape(2, 3, 5, 4)
    got = qn.squad_control_points(batch)
    for index in np.ndindex(2, 3):
        assert_allclose(got[index], qn.squad_control_points(batch[index]), rtol=0, atol=0)


def test_control_points_may_be_written_over_the_keyframes(rng):
    q = keyframes(rng, 9)
    expected = qn.squad_control_points(q)
    result = qn.squad_control_points(q, out=q)
    assert result is q
    assert_allclose(q, expected, rtol=0, atol=0)


def test_control_points_want_keyframes_along_an_axis():
    with pytest.raises(ValueError, match=r"q must have shape \(\.\.\., n, 4\)"):
        qn.squad_control_points([1.0, 0, 0, 0])
    with pytest.raises(ValueError, match="q must have shape"):
        qn.squad_control_points(np.ones((3, 3)))
    with pytest.raises(TypeError, match="q"):
        qn.squad_control_points(np.ones((3, 4), dtype=complex))


def test_squad_checks_every_operand_by_name():
    q = [1.0, 0, 0, 0]
    with pytest.raises(ValueError, match="s1"):
        qn.squad(q, q, q, [1.0, 0, 0], 0.5)
    with pytest.raises(TypeError, match="t"):
        qn.squad(q, q, q, q, "half")


# ---------------------------------------------------------------- the object


def test_quaternion_slerp_and_nlerp_call_the_functions(rng):
    p, q = random_unit_quaternions(rng, (2, 5))
    t = rng.uniform(0, 1, 5)
    assert_allclose(qn.Quaternion(p).slerp(qn.Quaternion(q), t).array, qn.slerp(p, q, t))
    assert_allclose(qn.Quaternion(p).nlerp(q, t).array, qn.nlerp(p, q, t))
    single = qn.Quaternion(p[0]).slerp(q[0], 0.25)
    assert isinstance(single, qn.Quaternion)
    assert single.shape == ()
