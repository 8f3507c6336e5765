"""quaternio.dual: rigid motions as unit dual quaternions."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal

import quaternio as qn

# ---------------------------------------------------------------- screws, exponential coordinates, sclerp
# to_exp_coords / from_exp_coords against SciPy's RigidTransform (skipped where
# SciPy has none) and the 4x4 matrix exponential; to_screw / from_screw against
# Chasles' construction; sclerp's endpoints, half steps, pure translations and
# rotations, its fixed screw axis and SciPy's a (a⁻¹ b)ᵗ; degenerate input.


@pytest.fixture
def rigid_transform_class():
    """SciPy's RigidTransform (1.16 and later); the test is skipped without it."""
    transform = pytest.importorskip("scipy.spatial.transform")
    if not hasattr(transform, "RigidTransform"):
        pytest.skip("this SciPy has no RigidTransform")
    return transform.RigidTransform


def random_motions(rng, n, *, near=True):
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


def test_exp_coords_agree_with_scipy(rng, rigid_transform_class):
    dq = random_motions(rng, 5000)
    expected = rigid_transform_class.from_dual_quat(dq, scalar_first=True).as_exp_coords()
    got = qn.dual.to_exp_coords(dq)
    scale = 1 + np.abs(expected).max(axis=-1, keepdims=True)
    # SciPy's matrix route to the rotation vector near θ = π loses digits: 1e-9 there.
    assert np.abs(got - expected).max(axis=-1, initial=0).max() < 1e-8 * scale.max()
    near_pi = np.linalg.norm(expected[:, :3], axis=-1) > np.pi - 1e-6
    assert_allclose(got[~near_pi], expected[~near_pi], rtol=0, atol=1e-12 * scale.max())
    # −dq is the same motion: the same coordinates.
    assert_array_equal(qn.dual.to_exp_coords(-dq), got)


def test_from_exp_coords_agrees_with_scipy(rng, rigid_transform_class):
    xi = rng.normal(size=(5000, 6)) * np.array([1, 1, 1, 10, 10, 10])
    xi[:1000, :3] *= 10.0 ** rng.uniform(-12, -2, (1000, 1))  # small rotations
    expected = rigid_transform_class.from_exp_coords(xi)
    got = qn.dual.from_exp_coords(xi)
    assert_allclose(qn.dual.to_homogeneous(got), expected.as_matrix(), rtol=0, atol=1e-12)
    same_motion(got, expected.as_dual_quat(scalar_first=True), 1e-12)


def test_sclerp_agrees_with_scipys_power(rng, rigid_transform_class):
    a, b = random_motions(rng, 2000), random_motions(rng, 2000)
    t = rng.uniform(-0.5, 1.5, 2000)
    ta, tb = (rigid_transform_class.from_dual_quat(x, scalar_first=True) for x in (a, b))
    relative = (ta.inv() * tb).as_exp_coords()
    keep = np.linalg.norm(relative[:, :3], axis=-1) < np.pi - 1e-6  # the shorter path is determined
    expected = ta * rigid_transform_class.from_exp_coords(relative * t[:, None])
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
    dq = random_motions(rng, 3000)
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
    dq = random_motions(rng, 3000)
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
    dq = random_motions(rng, 3000)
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
    a, b = random_motions(rng, 2000), random_motions(rng, 2000)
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
    a, b = random_motions(rng, 2000), random_motions(rng, 2000)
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
    a, b = random_motions(rng, 300, near=False), random_motions(rng, 300, near=False)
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
    a = random_motions(rng, 1)[0]
    b = random_motions(rng, 5)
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
            values.append(random_motions(rng, 50, near=False) * 0.5)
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
