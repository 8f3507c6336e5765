"""Plain NumPy twins of the public functions: their specification, for fuzzing the gufuncs.

Each twin evaluates the formula its function documents, in the computation's
floating-point type, and follows the rules the documentation fixes: the dtype,
broadcasting, the conventions (scalar first, w ≥ 0 from a matrix, the angle in
[0, π], the shorter arc), which input gives NaN (the zero quaternion where a
rotation is needed, a zero axis with a non-zero angle), the axis of the
identity, which of Shepperd's four formulas applies, and the rescaling by a
power of two that keeps squares from overflowing or underflowing. So the fuzzer
can demand the same NaN and infinity pattern instead of skipping such input.

A twin does not repeat a kernel's order of operations: ``tests/test_fuzz.py``
compares values to within a few units of rounding of the quantities involved,
which any correct evaluation order meets (fused multiply-adds, vector code, an
equally accurate formula), and bit for bit only where the mathematics fixes
every bit (copies and sign changes).

Nothing here calls quaternio. Arguments are arrays already in the computation
dtype; batch axes broadcast as in NumPy. Callers silence floating-point
warnings (``np.errstate(all="ignore")``): NaN and overflow are expected here.
"""

from __future__ import annotations

import functools
from typing import Any

import numpy as np
import numpy.typing as npt

Array = npt.NDArray[Any]

# Components whose largest magnitude lies in [low, high) are squared as they
# are: their squares cannot overflow, and those that underflow are too small to
# change the sum. Anything else finite and non-zero is first divided by a power
# of two, which is exact. The bounds are 2^(emin/2) and 2^(emax/2 - 2), with
# emin and emax the exponent limits of C's <float.h> (FLT_MIN_EXP, FLT_MAX_EXP).
_SAFE_RANGE = {
    np.dtype(np.float32): (2.0**-62, 2.0**62),
    np.dtype(np.float64): (2.0**-510, 2.0**510),
}


def _parts(a: Array) -> list[Array]:
    return [a[..., i] for i in range(a.shape[-1])]


def _stack(parts: list[Any]) -> Array:
    return np.stack(np.broadcast_arrays(*parts), axis=-1)


def _constant(like: Any, value: float) -> Any:
    # np.where(c, 0.0, np.nan) would be float64 whatever the operands are.
    return np.asarray(like).dtype.type(value)


def _sum_of_squares(parts: list[Array]) -> Array:
    return functools.reduce(lambda total, c: total + c * c, parts[1:], parts[0] * parts[0])


def _dot(a: list[Array], b: list[Array]) -> Array:
    return functools.reduce(
        lambda total, ab: total + ab[0] * ab[1], zip(a[1:], b[1:], strict=True), a[0] * b[0]
    )


def _cross(a: list[Array], b: list[Array]) -> list[Array]:
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def _rescaled(parts: list[Array]) -> tuple[list[Array], Array]:
    """``parts`` times 2^-e and e, for squaring without overflow or harmful underflow.

    e is the exponent of the largest magnitude (NaN is ignored, as C's fmax does)
    when that lies outside the safe range; zero, infinite and NaN values keep
    e = 0 so that the IEEE arithmetic after them makes the NaN.
    """
    largest = functools.reduce(np.fmax, [np.abs(c) for c in parts])
    low, high = _SAFE_RANGE[np.asarray(largest).dtype]
    outside = np.isfinite(largest) & (largest != 0) & ((largest < low) | (largest >= high))
    e = np.where(outside, np.frexp(largest)[1] - 1, 0)
    return [np.ldexp(c, -e) for c in parts], e


def _unit_axis(axis: Array, angle: Array) -> list[Array]:
    """axis / ‖axis‖; any axis will do for a zero angle, so a zero axis is allowed there."""
    a, _ = _rescaled(_parts(axis))
    n = np.sqrt(_dot(a, a))
    usable = np.isfinite(n) & (n != 0)
    identity = (n == 0) & (angle == 0)
    fallback = np.where(identity, _constant(n, 0), _constant(n, np.nan))
    divisor = np.where(usable, n, 1)
    return [np.where(usable, c / divisor, fallback) for c in a]


# ---------------------------------------------------------------- algebra


def mul(p: Array, q: Array) -> Array:
    """[s₁s₂ − u₁·u₂] + [s₁u₂ + s₂u₁ + u₁×u₂]."""
    pw, px, py, pz = _parts(p)
    qw, qx, qy, qz = _parts(q)
    return _stack(
        [
            pw * qw - px * qx - py * qy - pz * qz,
            pw * qx + qw * px + (py * qz - pz * qy),
            pw * qy + qw * py + (pz * qx - px * qz),
            pw * qz + qw * pz + (px * qy - py * qx),
        ]
    )


def conj(q: Array) -> Array:
    w, x, y, z = _parts(q)
    return _stack([w, -x, -y, -z])


def canonical(q: Array) -> Array:
    """±q with w > 0; for w = 0 the first non-zero of x, y, z positive (−0 is zero)."""
    w, x, y, z = _parts(q)
    lead = np.where(w != 0, w, np.where(x != 0, x, np.where(y != 0, y, z)))
    flip = np.signbit(lead)
    return _stack([np.where(flip, -c, c) for c in (w, x, y, z)])


def norm(q: Array) -> Array:
    s, e = _rescaled(_parts(q))
    return np.ldexp(np.sqrt(_sum_of_squares(s)), e)


def normalize(q: Array) -> Array:
    # Rescaling does not change the direction, so the scaled copy is normalized.
    s, _ = _rescaled(_parts(q))
    n = np.sqrt(_sum_of_squares(s))
    return _stack([c / n for c in s])


def inv(q: Array) -> Array:
    # q = 2^e s, so q̄ / ‖q‖² = 2^-e s̄ / ‖s‖².
    s, e = _rescaled(_parts(q))
    n2 = _sum_of_squares(s)
    w, x, y, z = s
    return _stack([np.ldexp(c / n2, -e) for c in (w, -x, -y, -z)])


# ---------------------------------------------------------------- rotation


def rotate(q: Array, v: Array) -> Array:
    """v + 2 (w t + u × t), t = u × v, for the unit quaternion (w, u) of q: q v q⁻¹ expanded."""
    w, *u = _parts(normalize(q))
    v_ = _parts(v)
    t = _cross(u, v_)
    ut = _cross(u, t)
    return _stack([vi + (ti * w + uti) * 2 for vi, ti, uti in zip(v_, t, ut, strict=True)])


def rodrigues(v: Array, axis: Array, angle: Array, degrees: bool = False) -> Array:
    """cos θ v + (1 − cos θ)(v·û)û + sin θ (û × v), with 1 − cos θ as 2 sin²(θ/2)."""
    if degrees:
        angle = np.deg2rad(angle)
    u = _unit_axis(axis, angle)
    v_ = _parts(v)
    c, s = np.cos(angle), np.sin(angle)
    h = np.sin(angle / 2)
    one_minus_c = 2 * h * h
    vu = _dot(v_, u)
    uv = _cross(u, v_)
    return _stack(
        [vi * c + ui * (one_minus_c * vu) + uvi * s for vi, ui, uvi in zip(v_, u, uv, strict=True)]
    )


def slerp_weights(p: Array, q: Array, t: Array) -> tuple[list[Array], list[Array], Array, Array]:
    """p̂, the q̂ on p̂'s side, and the weights of each in the slerp at t."""
    a = _parts(normalize(p))
    b = _parts(normalize(q))
    flip = np.signbit(_dot(a, b))  # −q is the same rotation: take the shorter arc
    b = [np.where(flip, -c, c) for c in b]
    d = [ai - bi for ai, bi in zip(a, b, strict=True)]
    s = [ai + bi for ai, bi in zip(a, b, strict=True)]
    omega = 2 * np.arctan2(np.sqrt(_sum_of_squares(d)), np.sqrt(_sum_of_squares(s)))
    sin_omega = np.sin(omega)
    # sin((1 − t)Ω)/sin Ω → 1 − t and sin(tΩ)/sin Ω → t as Ω → 0.
    same = sin_omega == 0
    ka = np.where(same, 1 - t, np.sin((1 - t) * omega) / sin_omega)
    kb = np.where(same, t, np.sin(t * omega) / sin_omega)
    return a, b, ka, kb


def slerp(p: Array, q: Array, t: Array) -> Array:
    a, b, ka, kb = slerp_weights(p, q, t)
    return _stack([ka * ai + kb * bi for ai, bi in zip(a, b, strict=True)])


# ---------------------------------------------------------------- conversions


def from_axis_angle(axis: Array, angle: Array, degrees: bool = False) -> Array:
    if degrees:
        angle = np.deg2rad(angle)
    u = _unit_axis(axis, angle)
    half = angle / 2
    s = np.sin(half)
    w = np.where(np.isnan(u[0]), u[0], np.cos(half))  # no axis, no rotation: all NaN
    return _stack([w, *(c * s for c in u)])


def to_axis_angle(q: Array, degrees: bool = False) -> tuple[Array, Array]:
    """Angle 2 atan2(‖u‖, |w|) in [0, π], the sign of w folded into the axis.

    q is rescaled as a whole, then its vector part on its own, so that neither a
    huge q nor a tiny rotation angle is lost. Not a rotation (zero or infinite
    components): NaN. The identity has no axis: (1, 0, 0) by convention.
    """
    s, _ = _rescaled(_parts(q))
    w = s[0]
    u, eu = _rescaled(s[1:])
    n = np.sqrt(_dot(u, u))
    undefined = ~(np.isfinite(n) & np.isfinite(w)) | ((n == 0) & (w == 0))
    identity = ~undefined & (n == 0)
    nan = _constant(n, np.nan)
    divisor = np.where(undefined | identity, 1, np.where(np.signbit(w), -n, n))
    axis = [
        np.where(undefined, nan, np.where(identity, _constant(n, one), c / divisor))
        for c, one in zip(u, (1, 0, 0), strict=True)
    ]
    angle = 2 * np.arctan2(np.ldexp(n, eu), np.abs(w))
    angle = np.where(undefined, nan, np.where(identity, _constant(n, 0), angle))
    if degrees:
        angle = np.rad2deg(angle)
    return _stack(axis), angle


def from_rotvec(rotvec: Array, degrees: bool = False) -> Array:
    """(cos θ/2, sin(θ/2) r/θ), θ = ‖r‖; sin(θ/2)/θ → 1/2 at θ = 0."""
    if degrees:
        rotvec = np.deg2rad(rotvec)
    r = _parts(rotvec)
    scaled, e = _rescaled(r)
    angle = np.ldexp(np.sqrt(_dot(scaled, scaled)), e)
    half = angle / 2
    k = np.where(angle == 0, _constant(angle, 0.5), np.sin(half) / angle)
    return _stack([np.cos(half), *(c * k for c in r)])


def to_rotvec(q: Array, degrees: bool = False) -> Array:
    axis, angle = to_axis_angle(q)
    rotvec = axis * angle[..., None]
    return np.rad2deg(rotvec) if degrees else rotvec


def _rotation_rows(q: Array) -> list[list[Array]]:
    """The lecture's matrix of (q0, q1, q2, q3), divided by ‖q‖² so any non-zero q will do."""
    s, _ = _rescaled(_parts(q))
    q0, q1, q2, q3 = s
    n2 = _sum_of_squares(s)
    return [
        [
            (q0 * q0 + q1 * q1 - q2 * q2 - q3 * q3) / n2,
            2 * (q1 * q2 - q0 * q3) / n2,
            2 * (q1 * q3 + q0 * q2) / n2,
        ],
        [
            2 * (q1 * q2 + q0 * q3) / n2,
            (q0 * q0 - q1 * q1 + q2 * q2 - q3 * q3) / n2,
            2 * (q2 * q3 - q0 * q1) / n2,
        ],
        [
            2 * (q1 * q3 - q0 * q2) / n2,
            2 * (q2 * q3 + q0 * q1) / n2,
            (q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3) / n2,
        ],
    ]


def _matrix(rows: list[list[Any]]) -> Array:
    flat = np.broadcast_arrays(*(entry for row in rows for entry in row))
    n = len(rows)
    return np.stack(flat, axis=-1).reshape(*flat[0].shape, n, n)


def to_matrix(q: Array) -> Array:
    return _matrix(_rotation_rows(q))


def to_homogeneous(q: Array, translation: Array | None = None) -> Array:
    if translation is None:
        translation = np.zeros(3, dtype=q.dtype)
    rows = _rotation_rows(q)
    zero, one = _constant(q, 0), _constant(q, 1)
    t = _parts(translation)
    return _matrix(
        [*([*row, ti] for row, ti in zip(rows, t, strict=True)), [zero, zero, zero, one]]
    )


def shepperd_vector(m: Array) -> Array:
    """4 q_k (w, x, y, z) for the q_k with the largest of 1 + trace and 1 + 2 m_kk − trace.

    Those four numbers are 4w², 4x², 4y², 4z² for a rotation matrix, so the largest
    is a safe divisor. Comparing them is comparing trace, m00, m11, m22; a tie goes
    to the first, and a NaN trace (any NaN on the diagonal) to the trace formula.
    """
    m = m[..., :3, :3]
    (m00, m01, m02), (m10, m11, m12), (m20, m21, m22) = (_parts(m[..., i, :]) for i in range(3))
    tr = m00 + m11 + m22
    candidates = np.stack(
        [
            _stack([1 + tr, m21 - m12, m02 - m20, m10 - m01]),
            _stack([m21 - m12, 1 + m00 - m11 - m22, m01 + m10, m02 + m20]),
            _stack([m02 - m20, m01 + m10, 1 - m00 + m11 - m22, m12 + m21]),
            _stack([m10 - m01, m02 + m20, m12 + m21, 1 - m00 - m11 + m22]),
        ],
        axis=-2,
    )
    choice = np.asarray(np.argmax(_stack([tr, m00, m11, m22]), axis=-1))  # the first NaN or max
    return np.take_along_axis(candidates, choice[..., None, None], axis=-2)[..., 0, :]


def _shepperd_unit(m: Array) -> Array:
    """Shepperd's vector normalized, its sign chosen so that w ≥ 0.

    A vector with an infinite component (from infinite entries, or finite ones
    whose sums overflow) has no direction: all NaN, w included.
    """
    c, _ = _rescaled(_parts(shepperd_vector(m)))
    length = np.sqrt(_sum_of_squares(c))
    n = np.where(np.signbit(c[0]), -length, length)
    n = np.where(np.isinf(length), _constant(length, np.nan), n)
    return _stack([ci / n for ci in c])


# How far from a rotation from_matrix reads a matrix as it is (rotation_deviation):
# SciPy's 1e-12 in float64, 2^-18 (32 ε) in float32.
ROTATION_TOLERANCE = {np.dtype(np.float32): 2.0**-18, np.dtype(np.float64): 1e-12}


def rotation_deviation(m: Array) -> Array:
    """|r₁·r₁ − 1| + |r₂·r₂ − 1| + |r₁·r₂| + Σ|r₀ − r₁ × r₂| for the rows r₀, r₁, r₂:
    0 exactly for a rotation, NaN for a NaN or infinite entry."""
    r0, r1, r2 = (_parts(m[..., i, :]) for i in range(3))
    one = _constant(m, 1)
    deviations = [np.abs(_dot(r1, r1) - one), np.abs(_dot(r2, r2) - one), np.abs(_dot(r1, r2))]
    deviations += [np.abs(a - b) for a, b in zip(r0, _cross(r1, r2), strict=True)]
    return functools.reduce(np.add, deviations)


def nearest_rotation(m: Array) -> tuple[Array, Array, Array]:
    """The orthogonal polar factor U Vᵀ of m = U S Vᵀ (NumPy's SVD), the singular
    values S and det m, both of m divided by the power of two that brings its
    largest entry to [1/2, 1) (exact, and without effect on U Vᵀ). For det m > 0,
    U Vᵀ is the rotation nearest to m. Non-finite matrices give zeros."""
    finite = np.isfinite(m).all(axis=(-2, -1))
    m = np.where(finite[..., None, None], m, _constant(m, 0))
    e = np.frexp(np.abs(m).max(axis=(-2, -1), initial=0))[1]
    scaled = np.ldexp(m, -e[..., None, None]).astype(m.dtype)
    u, singular, vt = np.linalg.svd(scaled)
    return u @ vt, singular, np.linalg.det(scaled)


def from_matrix(m: Array) -> Array:
    """Shepperd's unit vector of m if m is within ROTATION_TOLERANCE of a rotation
    (or has a NaN or infinite entry: all NaN); else of its nearest rotation if
    det m > 0; else (a reflection, a singular matrix) all NaN."""
    m = m[..., :3, :3]
    polar, _, det = nearest_rotation(m)
    rotation = rotation_deviation(m) <= ROTATION_TOLERANCE[m.dtype]
    finite = np.isfinite(m).all(axis=(-2, -1))
    nan = _constant(m, np.nan)
    nearest = np.where((det > 0)[..., None], _shepperd_unit(polar), nan)
    return np.where((rotation | ~finite)[..., None], _shepperd_unit(m), nearest)


# ---------------------------------------------------------------- layout


def from_xyzw(a: Array) -> Array:
    return a[..., [3, 0, 1, 2]]


def to_xyzw(q: Array) -> Array:
    return q[..., [1, 2, 3, 0]]
