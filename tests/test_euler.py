"""Euler and Davenport angles: against SciPy for every sequence, closed forms,
ranges, gimbal lock, degenerate and bad input.

SciPy stores quaternions scalar last; ``xyzw`` and ``wxyz`` below convert.
"""

from __future__ import annotations

import itertools
import warnings

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal
from reference import hamilton, same_rotation_distance, versor
from scipy.spatial.transform import Rotation

import quaternio as qn

AXES = "xyz"
# The 12 three-axis sequences of each order: 6 Tait-Bryan, 6 proper Euler.
THREE = ["".join(s) for s in itertools.product(AXES, repeat=3) if s[0] != s[1] and s[1] != s[2]]
SEQUENCES = THREE + [s.upper() for s in THREE]
SHORT = [a for a in AXES] + [a + b for a in AXES for b in AXES if a != b]
SHORT += [s.upper() for s in SHORT]
GIMBAL = "gimbal lock: .*the third angle was set to zero"
N = 4000


def xyzw(q: np.ndarray) -> np.ndarray:
    return np.roll(q, -1, axis=-1)


def wxyz(q: np.ndarray) -> np.ndarray:
    return np.roll(q, 1, axis=-1)


def angle_difference(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """|a − b| reduced modulo 2π to [0, π]."""
    return np.abs((a - b + np.pi) % (2 * np.pi) - np.pi)


def proper(seq: str) -> bool:
    return seq[0].lower() == seq[2].lower()


def random_rotations(rng: np.random.Generator, n: int) -> np.ndarray:
    q = rng.normal(size=(n, 4))
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def random_frames(rng: np.random.Generator, n: int) -> np.ndarray:
    """Rows of random rotation matrices: three mutually perpendicular unit axes."""
    return Rotation.from_quat(rng.normal(size=(n, 4))).as_matrix()


# ---------------------------------------------------------------- against SciPy


@pytest.mark.parametrize("seq", SEQUENCES)
def test_to_euler_equals_scipy(rng, seq):
    q = random_rotations(rng, N) * rng.uniform(0.1, 10, (N, 1))  # any norm will do
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # none is expected on random input
        expected = Rotation.from_quat(xyzw(q)).as_euler(seq)
    got = qn.to_euler(q, seq)
    assert np.all(angle_difference(got, expected) < 1e-9)
    # float32: the same angles to float32's rounding.
    got32 = qn.to_euler(q.astype(np.float32), seq)
    assert got32.dtype == np.float32
    assert np.quantile(angle_difference(got32, expected), 0.99) < 1e-5


@pytest.mark.parametrize("seq", SEQUENCES + SHORT)
def test_from_euler_equals_scipy(rng, seq):
    shape = (N,) if len(seq) == 1 else (N, len(seq))
    angles = rng.uniform(-2 * np.pi, 2 * np.pi, shape)
    scipy_angles = angles[:, None] if len(seq) == 1 else angles  # SciPy 1.17 wants (N, 1)
    expected = wxyz(Rotation.from_euler(seq, scipy_angles).as_quat())
    got = qn.from_euler(seq, angles)
    assert np.all(same_rotation_distance(got, expected) < 1e-14)
    degrees = qn.from_euler(seq, np.rad2deg(angles), degrees=True)
    assert np.all(same_rotation_distance(degrees, expected) < 1e-13)


@pytest.mark.parametrize("seq", SEQUENCES)
def test_euler_angles_lie_in_scipys_ranges(rng, seq):
    angles = qn.to_euler(random_rotations(rng, N), seq)
    first, second, third = angles[:, 0], angles[:, 1], angles[:, 2]
    for outer in (first, third):
        assert np.all((-np.pi <= outer) & (outer < np.pi))
    if proper(seq):
        assert np.all((second >= 0) & (second <= np.pi))
    else:
        assert np.all(np.abs(second) <= np.pi / 2)


@pytest.mark.parametrize("seq", SEQUENCES)
def test_to_euler_inverts_from_euler(rng, seq):
    q = random_rotations(rng, N)
    back = qn.from_euler(seq, qn.to_euler(q, seq))
    assert np.all(same_rotation_distance(back, q) < 1e-14)


@pytest.mark.parametrize("order", ["extrinsic", "intrinsic"])
@pytest.mark.parametrize("kind", ["perpendicular", "proper", "general"])
def test_davenport_equals_scipy(rng, order, kind):
    n = 500
    frames = random_frames(rng, n)
    n1, n2, n3 = frames[:, 0], frames[:, 1], frames[:, 2]
    if kind == "proper":  # n1 = n3, as in zxz
        n3 = n1
    elif kind == "general":  # n3 anywhere in the plane perpendicular to n2
        t = rng.uniform(-np.pi, np.pi, (n, 1))
        n3 = np.cos(t) * n1 + np.sin(t) * frames[:, 2]
    axes = np.stack([n1, n2, n3], axis=1) * rng.uniform(0.5, 2, (n, 3, 1))  # not unit
    angles = rng.uniform(-np.pi, np.pi, (n, 3))
    q = qn.from_davenport(axes, order, angles)
    got = qn.to_davenport(q, axes, order)
    for k in range(n):
        scipy_q = Rotation.from_davenport(axes[k], order, angles[k])
        assert same_rotation_distance(q[k], wxyz(scipy_q.as_quat())) < 1e-14
        expected = scipy_q.as_davenport(axes[k], order)
        if kind == "proper":
            # λ is 0 but for rounding, whose sign picks SciPy's set of angles or
            # the other one, (a1 + π, −a2, a3 + π); ours is λ = 0's, a2 in [0, π].
            assert 0 <= got[k, 1] <= np.pi
            if angle_difference(got[k, 1], expected[1]) > 1e-9:
                expected = expected * [1, -1, 1] + [np.pi, 0, np.pi]
        assert np.all(angle_difference(got[k], expected) < 1e-9), (k, got[k], expected)


def test_davenport_axes_broadcast_against_rotations(rng):
    axes = random_frames(rng, 5)[:, None]  # (5, 1, 3, 3)
    q = random_rotations(rng, 7)  # (7, 4)
    got = qn.to_davenport(q, axes, "e")
    assert got.shape == (5, 7, 3)
    assert_allclose(got[2, 3], qn.to_davenport(q[3], axes[2, 0], "extrinsic"), rtol=0, atol=0)
    back = qn.from_davenport(axes, "e", got)
    assert np.all(same_rotation_distance(back, q) < 1e-14)


# ---------------------------------------------------------------- closed forms


def test_one_axis_is_the_half_angle_versor(rng):
    theta = rng.uniform(-4 * np.pi, 4 * np.pi, 50)
    for k, axis in enumerate(np.eye(3)):
        for seq in (AXES[k], AXES[k].upper()):
            assert_allclose(qn.from_euler(seq, theta), versor(axis, theta), rtol=0, atol=1e-15)


@pytest.mark.parametrize("seq", ["xyz", "zxz", "XYZ", "ZXZ"])
def test_orders_compose_as_documented(rng, seq):
    # Extrinsic: q3 q2 q1 (the first rotation applied first); intrinsic: q1 q2 q3.
    a = rng.uniform(-np.pi, np.pi, (20, 3))
    e = [versor(np.eye(3)[AXES.index(c)], a[:, i]) for i, c in enumerate(seq.lower())]
    expected = (
        hamilton(hamilton(e[2], e[1]), e[0])
        if seq.islower()
        else hamilton(hamilton(e[0], e[1]), e[2])
    )
    assert_allclose(qn.from_euler(seq, a), expected, rtol=0, atol=1e-15)


def test_intrinsic_is_extrinsic_reversed(rng):
    a = rng.uniform(-np.pi, np.pi, (100, 3))
    assert_allclose(qn.from_euler("ZYX", a), qn.from_euler("xyz", a[:, ::-1]), rtol=0, atol=1e-15)
    q = random_rotations(rng, 100)
    assert_allclose(qn.to_euler(q, "ZYX"), qn.to_euler(q, "xyz")[:, ::-1], rtol=0, atol=1e-14)


def test_known_angles():
    # The lecture's example: 90° about z takes x̂ to ŷ; yaw-pitch-roll of a plain yaw.
    q = qn.from_euler("ZYX", [90, 0, 0], degrees=True)
    assert_allclose(qn.rotate(q, [1, 0, 0]), [0, 1, 0], atol=1e-15)
    assert_allclose(qn.to_euler(qn.from_axis_angle([0, 0, 1], 0.5), "ZYX"), [0.5, 0, 0], atol=1e-15)
    assert_allclose(qn.to_euler([0, 1, 0, 0], "xyz", degrees=True), [180 - 360, 0, 0], atol=1e-12)


def test_scale_and_sign_do_not_change_the_angles(rng):
    q = random_rotations(rng, 100)
    angles = qn.to_euler(q, "zyx")
    for k in (-1.0, 1e-300, 1e300, 7.0):
        assert_allclose(qn.to_euler(k * q, "zyx"), angles, rtol=0, atol=1e-14)


# ---------------------------------------------------------------- gimbal lock


@pytest.mark.parametrize("seq", SEQUENCES)
def test_gimbal_lock_warns_zeroes_the_third_angle_and_keeps_the_rotation(rng, seq):
    locks = [0.0, np.pi] if proper(seq) else [-np.pi / 2, np.pi / 2]
    a = rng.uniform(-np.pi, np.pi, (20, 3))
    a[:10, 1], a[10:, 1] = locks
    q = qn.from_euler(seq, a)
    with pytest.warns(UserWarning, match=GIMBAL) as caught:
        got = qn.to_euler(q, seq)
    assert len(caught) == 1  # one warning per call, not per item
    assert_array_equal(got[:, 2], 0.0)
    assert np.all(same_rotation_distance(qn.from_euler(seq, got), q) < 1e-14)
    with pytest.warns(UserWarning, match="Gimbal lock"):
        expected = Rotation.from_quat(xyzw(q)).as_euler(seq)
    assert np.all(angle_difference(got, expected) < 1e-9)


def test_gimbal_lock_is_not_reported_off_the_lock(rng):
    q = qn.from_euler("xyz", [0.3, np.pi / 2 - 1e-5, 0.2])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        angles = qn.to_euler(q, "xyz")
    assert_allclose(angles, [0.3, np.pi / 2 - 1e-5, 0.2], atol=1e-9)


def test_gimbal_lock_warns_at_the_callers_line():
    with pytest.warns(UserWarning, match=GIMBAL) as caught:
        qn.to_euler([1.0, 0.0, 0.0, 0.0], "zxz")
    assert caught[0].filename == __file__


# ---------------------------------------------------------------- degenerate input


def test_the_zero_quaternion_has_no_angles():
    with pytest.warns(RuntimeWarning, match="invalid value"):
        assert np.isnan(qn.to_euler([0.0, 0, 0, 0], "xyz")).all()
    with np.errstate(invalid="raise"), pytest.raises(FloatingPointError):
        qn.to_euler(np.zeros((3, 4)), "xyz")


def test_nan_and_infinite_quaternions():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert np.isnan(qn.to_euler([np.nan, 0, 0, 1], "xyz")).all()  # quietly
    with pytest.warns(RuntimeWarning, match="invalid value"):
        assert np.isnan(qn.to_euler([np.inf, 0, 0, 1], "xyz")).all()


def test_axes_that_are_not_perpendicular_give_nan():
    slanted = [[1, 0, 0], [1, 1, 0], [0, 0, 1]]
    with pytest.warns(RuntimeWarning, match="invalid value"):
        assert np.isnan(qn.from_davenport(slanted, "e", [0.1, 0.2, 0.3])).all()
    with pytest.warns(RuntimeWarning, match="invalid value"):
        assert np.isnan(qn.to_davenport([1.0, 0, 0, 0], slanted, "e")).all()
    with np.errstate(invalid="raise"), pytest.raises(FloatingPointError):
        qn.from_davenport(slanted, "i", [0.1, 0.2, 0.3])
    # Within SciPy's tolerance, 1e-7 of the unit vectors' cosine, they count as perpendicular.
    nearly = [[1, 0, 0], [5e-8, 1, 0], [0, 0, 1]]
    assert np.isfinite(qn.from_davenport(nearly, "e", [0.1, 0.2, 0.3])).all()


def test_zero_axis():
    with pytest.warns(RuntimeWarning, match="invalid value"):
        assert np.isnan(qn.from_davenport([[0, 0, 0], [0, 1, 0]], "e", [0.5, 0.1])).all()
    # A zero angle about it is no rotation, as for from_axis_angle.
    assert_allclose(
        qn.from_davenport([[0, 0, 0], [0, 1, 0]], "e", [0.0, 0.1]), versor([0, 1, 0], 0.1)
    )


def test_single_axis_davenport_takes_plain_angles(rng):
    theta = rng.uniform(-3, 3, 7)
    got = qn.from_davenport([0, 0, 2], "e", theta)
    assert got.shape == (7, 4)
    assert_allclose(got, versor([0, 0, 1], theta), rtol=0, atol=1e-15)


# ---------------------------------------------------------------- dtypes, batches


def test_float32_in_float32_out(rng):
    a32 = rng.uniform(-3, 3, (10, 3)).astype(np.float32)
    assert qn.from_euler("xyz", a32).dtype == np.float32
    assert qn.from_euler("x", a32[:, 0]).dtype == np.float32
    assert qn.from_euler("xyz", a32.astype(np.float64)).dtype == np.float64
    assert qn.to_euler(qn.from_euler("xyz", a32), "xyz").dtype == np.float32
    assert qn.to_euler(qn.from_euler("xyz", a32), "xyz", degrees=True).dtype == np.float32


def test_out_and_degrees(rng):
    q = random_rotations(rng, 6)
    out = np.empty((6, 3))
    result = qn.to_euler(q, "ZYX", degrees=True, out=out)
    assert result is out
    assert_allclose(out, np.rad2deg(qn.to_euler(q, "ZYX")), rtol=1e-15)


def test_quaternion_methods_call_the_module_functions(rng):
    a = rng.uniform(-1, 1, (4, 3))
    q = qn.Quaternion.from_euler("zyx", a)
    assert_array_equal(q.array, qn.from_euler("zyx", a))
    assert_array_equal(q.to_euler("zyx"), qn.to_euler(q.array, "zyx"))
    axes = random_frames(rng, 1)[0]
    d = qn.Quaternion.from_davenport(axes, "intrinsic", a)
    assert_array_equal(d.array, qn.from_davenport(axes, "intrinsic", a))
    assert_array_equal(
        d.to_davenport(axes, "i", degrees=True), qn.to_davenport(d.array, axes, "i", degrees=True)
    )


# ---------------------------------------------------------------- bad arguments


@pytest.mark.parametrize(
    "seq", ["", "xyzx", "xxy", "xYz", "XYz", "abc", "xy z", "x1z", "xyy", "zz"]
)
def test_bad_sequences_are_refused(seq):
    with pytest.raises(ValueError, match=rf"^seq must be 1 to 3 axes .*; got {seq!r}$"):
        qn.from_euler(seq, [0.1, 0.2, 0.3][: max(len(seq), 1)])
    with pytest.raises(ValueError, match=r"^seq must"):
        qn.to_euler([1.0, 0, 0, 0], seq)


@pytest.mark.parametrize("seq", [None, 3, b"xyz", ["x", "y", "z"]])
def test_a_sequence_must_be_a_string(seq):
    with pytest.raises(TypeError, match=r"^seq must be a str such as 'xyz' or 'ZYX'; got "):
        qn.from_euler(seq, [0.1, 0.2, 0.3])
    with pytest.raises(TypeError, match=r"^seq must be a str"):
        qn.to_euler([1.0, 0, 0, 0], seq)


@pytest.mark.parametrize("seq", ["x", "xy", "ZX"])
def test_to_euler_needs_three_axes(seq):
    with pytest.raises(
        ValueError, match=rf"^seq must have 3 axes to decompose a rotation into; got {seq!r}$"
    ):
        qn.to_euler([1.0, 0, 0, 0], seq)


def test_angles_must_match_the_sequence():
    with pytest.raises(
        ValueError, match=r"^angles must have shape \(\.\.\., 3\); got shape \(5, 2\)$"
    ):
        qn.from_euler("xyz", np.zeros((5, 2)))
    with pytest.raises(ValueError, match=r"^angles must have shape \(\.\.\., 2\); got shape \(\)$"):
        qn.from_euler("xy", 0.5)
    with pytest.raises(
        ValueError, match=r"^angles must have shape \(\.\.\., 2\); got shape \(3,\)$"
    ):
        qn.from_davenport(np.eye(3)[:2], "e", [1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match=r"^angles must be array_like of real numbers"):
        qn.from_euler("xy", [[1.0], [2.0, 3.0]])


def test_bad_orders_and_axes():
    for order in ["", "extrinsic ", "E", "x", None, 1]:
        with pytest.raises(ValueError, match=r"^order must be 'extrinsic' or 'intrinsic'"):
            qn.from_davenport(np.eye(3), order, [0.1, 0.2, 0.3])  # type: ignore[arg-type]
        with pytest.raises(ValueError, match=r"^order must be"):
            qn.to_davenport([1.0, 0, 0, 0], np.eye(3), order)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match=r"^axes must hold 1 to 3 axes.*got shape \(4, 3\)$"):
        qn.from_davenport(np.eye(4)[:, :3], "e", [0.1, 0.2, 0.3, 0.4])
    with pytest.raises(
        ValueError, match=r"^axes must have shape \(\.\.\., n, 3\); got shape \(3, 2\)$"
    ):
        qn.from_davenport(np.eye(3)[:, :2], "e", [0.1, 0.2, 0.3])
    with pytest.raises(
        ValueError, match=r"^axes must have shape \(\.\.\., 3, 3\); got shape \(2, 3\)$"
    ):
        qn.to_davenport([1.0, 0, 0, 0], np.eye(3)[:2], "e")
