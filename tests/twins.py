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
    """R(q) v, the lecture's matrix of q (over ‖q‖²) times v: q v q⁻¹ expanded."""
    v_ = _parts(v)
    return _stack([row[0] * v_[0] + row[1] * v_[1] + row[2] * v_[2] for row in _rotation_rows(q)])


def rodrigues(v: Array, axis: Array, angle: Array, degrees: bool = False) -> Array:
    """R v with R = cos θ I + sin θ [û]× + (1 − cos θ) û ûᵀ, Rodrigues' formula as a matrix.

    sin θ, cos θ and 1 − cos θ are 2 s c, (c − s)(c + s) and 2 s² of s, c = sin, cos
    θ/2 (1 − cos θ without cancellation for small angles). As a matrix product, an
    infinite component of v meets every entry of its column: NaN where an entry is
    0 (0 · inf), ±inf elsewhere, as for rotate. float32 input is computed in float64.
    """
    if degrees:
        angle = np.deg2rad(angle)
    dtype = np.result_type(v, axis, angle)
    if dtype == np.float32:  # float32 is computed in float64 and rounded once
        return rodrigues(*(np.asarray(a, np.float64) for a in (v, axis, angle))).astype(np.float32)
    x, y, z = _unit_axis(axis, angle)
    sh, ch = np.sin(angle / 2), np.cos(angle / 2)
    s, c, t = 2 * sh * ch, (ch - sh) * (ch + sh), 2 * sh * sh
    rows = [
        [c + t * x * x, t * x * y - s * z, t * x * z + s * y],
        [t * x * y + s * z, c + t * y * y, t * y * z - s * x],
        [t * x * z - s * y, t * y * z + s * x, c + t * z * z],
    ]
    v_ = _parts(v)
    return _stack([row[0] * v_[0] + row[1] * v_[1] + row[2] * v_[2] for row in rows])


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

    q is rescaled as a whole, and its vector part on its own (from q, so that it
    keeps its direction however much smaller than w it is), so that neither a
    huge q nor a tiny rotation angle is lost. Not a rotation (zero or infinite
    components): NaN. The identity has no axis: (1, 0, 0) by convention.
    """
    s, e = _rescaled(_parts(q))
    w = s[0]
    u, eu = _rescaled(_parts(q)[1:])  # from q: in s it may have underflowed to zero
    n = np.sqrt(_dot(u, u))
    undefined = ~(np.isfinite(n) & np.isfinite(w)) | ((n == 0) & (w == 0))
    identity = ~undefined & (n == 0)
    nan = _constant(n, np.nan)
    divisor = np.where(undefined | identity, 1, np.where(np.signbit(w), -n, n))
    axis = [
        np.where(undefined, nan, np.where(identity, _constant(n, one), c / divisor))
        for c, one in zip(u, (1, 0, 0), strict=True)
    ]
    angle = 2 * np.arctan2(np.ldexp(n, eu - e), np.abs(w))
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


# ---------------------------------------------------------------- euler

# Consecutive Davenport axes must be perpendicular to within this cosine.
_PERPENDICULAR = {np.dtype(np.float64): 1e-7, np.dtype(np.float32): 4e-6}
# Gimbal lock: the middle angle of the proper Euler form within this of 0 or π.
_LOCK = 1e-7


def _basis_axes(seq: str, dtype: Any) -> Array:
    return np.eye(3, dtype=dtype)[["xyz".index(a) for a in seq.lower()]]


def _unit_rows(axes: Array) -> list[list[Array]]:
    return [_unit_axis(axes[..., i, :], _constant(axes, 1)) for i in range(axes.shape[-2])]


def _perpendicular_axes(a: list[Array], b: list[Array]) -> Array:
    cos = _dot(a, b)
    return np.abs(cos) <= _PERPENDICULAR[cos.dtype]


def from_davenport(axes: Array, order: str, angles: Array, degrees: bool = False) -> Array:
    """q_n ⋯ q_2 q_1 (extrinsic) or q_1 q_2 ⋯ q_n (intrinsic), q_i the rotation by
    angles[i] about axes[i]; NaN where an axis is not perpendicular to the next."""
    if degrees:
        angles = np.deg2rad(angles)
    dtype = np.result_type(axes, angles)
    q = np.zeros(4, dtype=dtype)
    q[0] = 1
    valid: Any = np.True_
    previous = None
    for i in range(axes.shape[-2]):
        axis, angle = axes[..., i, :], angles[..., i]
        u = _unit_axis(axis, angle)
        if previous is not None:
            valid = valid & (np.isnan(u[0]) | _perpendicular_axes(previous, u))
        e = from_axis_angle(axis, angle)
        q = mul(e, q) if order[0] == "e" else mul(q, e)
        previous = u
    return np.where(valid[..., None], q, _constant(q, np.nan))


def from_euler(seq: str, angles: Array, degrees: bool = False) -> Array:
    """from_davenport about the coordinate axes of seq, lower case extrinsic."""
    if len(seq) == 1:
        angles = angles[..., None]
    order = "extrinsic" if seq.islower() else "intrinsic"
    return from_davenport(_basis_axes(seq, angles.dtype), order, angles, degrees)


def davenport_parts(q: Array, axes: Array, order: str) -> tuple[list[Array], Array, Array]:
    """(a, b, c, d), λ and whether λ < 0, of Bernardes and Viollet's general method.

    With n1, n2, n3 the unit axes (n1 and n3 swapped for the intrinsic order),
    λ = atan2(n3 · (n1 × n2), n3 · n1), folded to λ ≥ 0 by n2 → −n2, and
    t = (cos λ/2, sin λ/2 n2) q: a = t_w, b = t·n1, c = t·n2, d = t·(n1 × n2).
    """
    n1, n2, n3 = _unit_rows(axes)
    if order[0] != "e":
        n1, n3 = n3, n1
    nc = _cross(n1, n2)
    sine = _dot(n3, nc)
    lam = np.arctan2(sine, _dot(n3, n1))
    # A triple product n3 · (n1 × n2) within rounding of 0 is 0: λ is then 0 or π.
    flip = sine < -8 * np.finfo(sine.dtype).eps

    n2 = [np.where(flip, -c, c) for c in n2]
    nc = [np.where(flip, -c, c) for c in nc]
    lam = np.abs(lam)
    s, _ = _rescaled(_parts(q))
    ql = _stack([np.cos(lam / 2), *(np.sin(lam / 2) * c for c in n2)])
    t = _parts(mul(ql, _stack(s)))
    return [t[0], _dot(t[1:], n1), _dot(t[1:], n2), _dot(t[1:], nc)], lam, flip


def _wrapped(x: Array) -> Array:
    """x in [−2π, 2π] to [−π, π), the range SciPy states, by adding or subtracting 2π."""
    pi = _constant(x, np.pi)
    return np.where(x >= pi, x - 2 * pi, np.where(x < -pi, x + 2 * pi, x))


def to_davenport(q: Array, axes: Array, order: str, degrees: bool = False) -> Array:
    """The angles of from_davenport's three rotations, in SciPy's ranges.

    middle = 2 atan2(‖(c, d)‖, ‖(a, b)‖); the outer angles atan2(b, a) ∓ atan2(d, c)
    (the first with −, the third with + for the extrinsic order; swapped for the
    intrinsic one); the second middle − λ (negated if λ was). Gimbal lock (middle
    within 1e-7 of 0 or π): the third angle 0, the first 2 atan2(b, a) near 0 and
    ∓2 atan2(d, c) near π. Zero or infinite q, NaN axes or axes not perpendicular
    to the next: NaN.
    """
    (a, b, c, d), lam, flip = davenport_parts(q, axes, order)
    extrinsic = order[0] == "e"
    half_sum, half_diff = np.arctan2(b, a), np.arctan2(d, c)
    middle = 2 * np.arctan2(np.hypot(c, d), np.hypot(a, b))
    near_zero = np.abs(middle) <= _LOCK
    near_pi = np.abs(middle - _constant(middle, np.pi)) <= _LOCK
    locked = near_zero | near_pi
    locked_first = np.where(near_zero, 2 * half_sum, 2 * (-half_diff if extrinsic else half_diff))
    first = np.where(
        locked, locked_first, half_sum - half_diff if extrinsic else half_sum + half_diff
    )
    third = np.where(locked, 0, half_sum + half_diff if extrinsic else half_sum - half_diff)
    second = middle - lam  # in [−λ, π − λ]: no reduction
    angles = _stack(
        [_wrapped(first), np.where(flip, -second, second), _wrapped(third.astype(a.dtype))]
    )
    n = _unit_rows(axes)
    parts = _parts(q)
    valid = (
        functools.reduce(np.logical_and, [np.isfinite(c) for c in parts])
        & functools.reduce(np.logical_or, [c != 0 for c in parts])
        & ~np.isnan(n[0][0])
        & ~np.isnan(n[1][0])
        & ~np.isnan(n[2][0])
        & _perpendicular_axes(n[0], n[1])
        & _perpendicular_axes(n[1], n[2])
    )
    angles = np.where(valid[..., None], angles, _constant(angles, np.nan))
    return np.rad2deg(angles) if degrees else angles


def to_euler(q: Array, seq: str, degrees: bool = False) -> Array:
    order = "extrinsic" if seq.islower() else "intrinsic"
    return to_davenport(q, _basis_axes(seq, q.dtype), order, degrees)


# ---------------------------------------------------------------- exp, log, power


def exp(q: Array) -> Array:
    """e^w (cos a, (sin a / a) u), a = ‖u‖ taken without overflow; zero components of u stay."""
    w, *u = _parts(q)
    scaled, e = _rescaled(u)
    a = np.ldexp(np.sqrt(_dot(scaled, scaled)), e)
    k = np.where(a == 0, _constant(a, 1), np.sin(a) / np.where(a == 0, 1, a))
    m = np.exp(w)
    return _stack([m * np.cos(a), *(np.where(c == 0, c, m * (k * c)) for c in u)])


def polar(q: Array) -> tuple[list[Array], Array, Array, list[Array]]:
    """The rescaled copy s of q with its exponent e, θ = atan2(‖u‖, w) and the unit n.

    For u = 0: n = u (its signed zeros), and for w < 0 n = (±1, ±0, ±0) with the
    sign of x's zero; an infinite component of u gives n = NaN.
    """
    s, e = _rescaled(_parts(q))
    w = s[0]
    u, eu = _rescaled(_parts(q)[1:])  # from q: in s it may have underflowed to zero
    n = np.sqrt(_dot(u, u))
    theta = np.arctan2(np.ldexp(n, eu - e), w)
    none = n == 0
    negative_real = none & np.signbit(w) & (w != 0)
    limit = [np.where(negative_real, np.copysign(_constant(w, 1), s[1]), s[1]), s[2], s[3]]
    nan = _constant(n, np.nan)
    direction = [
        np.where(none, zero, np.where(np.isinf(n), nan, c / np.where(none, 1, n)))
        for zero, c in zip(limit, u, strict=True)
    ]
    return s, e, theta, direction


def log(q: Array) -> Array:
    """(ln ‖q‖, θ n), ln ‖q‖ of the rescaled copy: ½ ln ‖s‖² + e ln 2."""
    s, e, theta, direction = polar(q)
    ln2 = _constant(theta, np.log(2))
    ln_norm = (
        _constant(theta, 0.5) * np.log(_sum_of_squares(s)) + np.asarray(e).astype(ln2.dtype) * ln2
    )
    return _stack([ln_norm, *(theta * c for c in direction)])


def power(q: Array, t: Array) -> Array:
    """‖q‖ᵗ (cos tθ, sin tθ n), ‖q‖ᵗ = (‖s‖²)^(t/2) (2^e)ᵗ; q⁰ = 1, q¹ = q, q² = q q exactly.

    tθ = 0 where θ = 0; where sin tθ = 0, and where n has a zero component, the
    result's vector component is zero.
    """
    s, e, theta, direction = polar(q)
    one = _constant(theta, 1)
    m = np.power(_sum_of_squares(s), t / 2) * np.power(np.ldexp(one, e), t)
    # For a large |t| one factor may overflow where the other underflows (inf × 0):
    # ‖q‖ᵗ itself is then 0 or inf, and pow of the norm gives it.
    m = np.where(np.isnan(m), np.power(norm(q), t), m)
    angle = np.where(theta == 0, theta, t * theta)
    sin, cos = np.sin(angle), np.cos(angle)
    k = np.where(sin == 0, sin, m * sin)
    general = [m * cos, *(np.where(c == 0, c, k * c) for c in direction)]
    identity = [one, 0 * one, 0 * one, 0 * one]
    square = _parts(mul(q, q))
    return _stack(
        [
            np.where(t == 0, i, np.where(t == 1, c, np.where(t == 2, sq, g)))
            for i, c, sq, g in zip(identity, _parts(q), square, general, strict=True)
        ]
    )


# ---------------------------------------------------------------- modified Rodrigues parameters


def from_mrp(p: Array) -> Array:
    """(1 − ‖p‖², 2p) / (1 + ‖p‖²), for ‖p‖ > 1 in g = 1/‖p‖: (g² − 1, 2g p̂) / (1 + g²).

    ‖p‖ and 1/‖p‖ are taken without overflow; an infinite p gives the limit (−1, 0, 0, 0).
    """
    parts = _parts(p)
    scaled, e = _rescaled(parts)
    length = np.sqrt(_dot(scaled, scaled))
    n = np.ldexp(length, e)  # may overflow: only compared with 1
    shadow = n > 1
    one = _constant(n, 1)
    g = np.where(shadow, np.ldexp(one / length, -e), n)
    g2 = g * g
    w = (one - g2) / (one + g2)
    vector = [
        np.where(
            shadow,
            np.where(np.isinf(length), 0 * one, 2 * g * c / ((one + g2) * length)),
            2 * pc / (one + g2),
        )
        for c, pc in zip(scaled, parts, strict=True)
    ]
    return _stack([np.where(shadow, -w, w), *vector])


def to_mrp(q: Array) -> Array:
    """u / (‖q‖ + w) of canonical(q), rescaled; zero or infinite q: NaN."""
    s, _ = _rescaled(_parts(canonical(q)))
    den = np.sqrt(_sum_of_squares(s)) + s[0]
    undefined = np.isinf(den) | (den == 0)
    return _stack([np.where(undefined, _constant(den, np.nan), c / den) for c in s[1:]])


# ---------------------------------------------------------------- rotations from vectors, angles


def _split(a: Array) -> tuple[Array, Array]:
    """a = hi + lo exactly, each half of a's significand (Veltkamp's splitting)."""
    splitter = a.dtype.type(2.0 ** ((np.finfo(a.dtype).nmant + 2) // 2) + 1)
    c = splitter * a
    hi = c - (c - a)
    return hi, a - hi


def _difference_of_products(a: Array, b: Array, c: Array, d: Array) -> Array:
    """a b − c d to within a few roundings of the result: each product as an exact sum
    of two floats (Dekker's product), the two leading terms subtracted first (exact
    where they cancel). The kernels' documented accuracy, reached another way."""

    def product(x: Array, y: Array) -> tuple[Array, Array]:
        p = x * y
        (xh, xl), (yh, yl) = _split(x), _split(y)
        return p, ((xh * yh - p) + xh * yl + xl * yh) + xl * yl

    (p1, e1), (p2, e2) = product(a, b), product(c, d)
    return (p1 - p2) + (e1 - e2)


def _accurate_cross(a: list[Array], b: list[Array]) -> list[Array]:
    return [
        _difference_of_products(a[1], b[2], a[2], b[1]),
        _difference_of_products(a[2], b[0], a[0], b[2]),
        _difference_of_products(a[0], b[1], a[1], b[0]),
    ]


def _unit_binade(parts: list[Array]) -> list[Array]:
    """``parts`` times the power of two that brings the largest magnitude to [1, 2)
    (zero, infinite and NaN values as they are): then products of two such vectors
    neither overflow nor underflow."""
    largest = functools.reduce(np.fmax, [np.abs(c) for c in parts])
    usable = np.isfinite(largest) & (largest != 0)
    e = np.where(usable, np.frexp(np.where(usable, largest, 1))[1] - 1, 0)
    return [np.ldexp(c, -e) for c in parts]


def _no_direction(length: Array) -> Array:
    """A vector of this (rescaled) length has no direction: zero or infinite."""
    return (length == 0) | np.isinf(length)


def _direction(v: list[Array]) -> list[Array]:
    """v / ‖v‖ without overflow; NaN for a zero or infinite v."""
    u, _ = _rescaled(v)
    n = np.sqrt(_dot(u, u))
    bad = _no_direction(n)
    divisor = np.where(bad, _constant(n, np.nan), n)
    return [c / divisor for c in u]


def _perpendicular(u: list[Array]) -> list[Array]:
    """±u × e_k / ‖u × e_k‖, e_k along u's smallest |component| (the first of equal
    ones), the sign making the first non-zero component positive."""
    x, y, z = u
    zero = np.zeros_like(x)
    k = np.argmin(np.abs(_stack(u)), axis=-1)  # the first of equal ones
    p = [
        np.where(k == 0, zero, np.where(k == 1, -z, y)),
        np.where(k == 0, z, np.where(k == 1, zero, -x)),
        np.where(k == 0, -y, np.where(k == 1, x, zero)),
    ]
    lead = np.where(p[0] != 0, p[0], np.where(p[1] != 0, p[1], p[2]))
    p = [np.where(np.signbit(lead), -c, c) for c in p]
    n = np.sqrt(_dot(p, p))
    n = np.where(n == 0, _constant(n, 1), n)
    return [c / n for c in p]


def from_two_vectors(a: Array, b: Array) -> Array:
    """(cos θ/2, sin θ/2 n̂), n̂ = a × b / ‖a × b‖, (cos θ/2, sin θ/2) the direction of
    (‖a‖‖b‖ + a·b, ‖a × b‖) or, for a·b < 0, of (‖a × b‖, ‖a‖‖b‖ − a·b).

    Parallel: the identity; antiparallel: (0, p̂) about the documented
    perpendicular; a zero or infinite vector: NaN.
    """
    u, v = _unit_binade(_parts(a)), _unit_binade(_parts(b))
    uu, vv = _dot(u, u), _dot(v, v)
    lengths = np.sqrt(uu * vv)
    c = _dot(u, v)
    n = _accurate_cross(u, v)
    scaled_n, e = _rescaled(n)
    s_scaled = np.sqrt(_dot(scaled_n, scaled_n))
    s = np.ldexp(s_scaled, e)
    obtuse = np.signbit(c)
    x = np.where(obtuse, s, lengths + c)
    y = np.where(obtuse, lengths - c, s)
    r = np.sqrt(x * x + y * y)
    undefined = (r == 0) | np.isinf(uu) | np.isinf(vv)
    r = np.where(undefined, _constant(r, np.nan), r)
    collinear = s_scaled == 0
    divisor = np.where(collinear, _constant(s, 1), s_scaled)
    p = _perpendicular(u)
    axis = [np.where(collinear, pi, ni / divisor) for pi, ni in zip(p, scaled_n, strict=True)]
    cw, sw = x / r, y / r
    return _stack([cw, *(sw * c for c in axis)])


def _look_frame(forward: Array, up: Array) -> list[list[Array]]:
    """The rows of the matrix whose columns are f̂, û' = ŝ × f̂ and ŝ = f̂ × û / ‖f̂ × û‖."""
    f = _direction(_parts(forward))
    side = _direction(_accurate_cross(f, _direction(_parts(up))))
    u = _accurate_cross(side, f)
    return [[f[i], u[i], side[i]] for i in range(3)]


def look_at(
    forward: Array, up: Array, forward_axis: Array | None = None, up_axis: Array | None = None
) -> Array:
    """from_matrix(W Bᵀ), W the frame of (forward, up), B that of (forward_axis, up_axis)."""
    dtype = np.result_type(forward, up)
    if forward_axis is None:
        forward_axis = np.array([0, 0, -1], dtype=dtype)
    if up_axis is None:
        up_axis = np.array([0, 1, 0], dtype=dtype)
    w, b = _look_frame(forward, up), _look_frame(forward_axis, up_axis)
    rows = [
        [w[i][0] * b[j][0] + w[i][1] * b[j][1] + w[i][2] * b[j][2] for j in range(3)]
        for i in range(3)
    ]
    return from_matrix(_matrix(rows))


def angle(q: Array, degrees: bool = False) -> Array:
    """The angle of to_axis_angle."""
    return to_axis_angle(q, degrees=degrees)[1]


def angle_between(p: Array, q: Array, degrees: bool = False) -> Array:
    """The angle of conj(p̂) q̂ (to the rounding of ‖p‖‖q‖: the fuzz's bound is absolute)."""
    return angle(mul(conj(normalize(p)), normalize(q)), degrees=degrees)


def approx_equal(p: Array, q: Array, atol: Array | None = None, degrees: bool = False) -> Array:
    """angle_between(p, q) < atol (1e-8 radians if not given; then degrees is ignored).

    The angle in float64 whatever the dtype: only the comparison is the result, and
    the registry's bound lets the two sides differ where it is within rounding.
    """
    if atol is None:
        atol, degrees = np.float64(1e-8), False
    atol = np.asarray(atol, dtype=np.float64)
    if degrees:
        atol = np.deg2rad(atol)
    theta = angle_between(p.astype(np.float64), q.astype(np.float64))
    return np.asarray(theta < atol)


# ---------------------------------------------------------------- interpolation


def nlerp(p: Array, q: Array, t: Array) -> Array:
    """normalize((1 − t) p̂ + t q̂), q̂ on p̂'s side."""
    a, b = _parts(normalize(p)), _parts(normalize(q))
    flip = np.signbit(_dot(a, b))
    b = [np.where(flip, -c, c) for c in b]
    return normalize(_stack([(1 - t) * ai + t * bi for ai, bi in zip(a, b, strict=True)]))


def squad(q0: Array, q1: Array, s0: Array, s1: Array, t: Array) -> Array:
    """slerp(slerp(q0, q1, t), slerp(s0, s1, t), 2t(1 − t))."""
    return slerp(slerp(q0, q1, t), slerp(s0, s1, t), 2 * t * (1 - t))


def squad_control_points(q: Array) -> Array:
    """qᵢ exp(−(log(qᵢ⁻¹qᵢ₊₁) + log(qᵢ⁻¹qᵢ₋₁))/4) inside, each relative rotation
    with w ≥ 0; q̂ at the ends."""
    u = normalize(q)
    s = u.copy()
    if q.shape[-2] > 2:
        middle = u[..., 1:-1, :]
        inverse = conj(middle)
        after = log(canonical(mul(inverse, u[..., 2:, :])))
        before = log(canonical(mul(inverse, u[..., :-2, :])))
        exponent = -(after + before) / 4
        exponent[..., 0] = 0  # the real parts are ln 1
        s[..., 1:-1, :] = mul(middle, exp(exponent))
    return s


# ---------------------------------------------------------------- kinematics


def integrate(q: Array, omega: Array, dt: Array, frame: str = "body") -> Array:
    """q exp(ω dt/2) (body) or exp(ω dt/2) q (world)."""
    step = from_rotvec(omega * dt[..., None])
    return mul(q, step) if frame == "body" else mul(step, q)


def angular_velocity(q0: Array, q1: Array, dt: Array, frame: str = "body") -> Array:
    """The rotation vector of q̂0⁻¹ q̂1 (body) or q̂1 q̂0⁻¹ (world), over dt (to the
    rounding of the unit quaternions: the fuzz's bound is absolute)."""
    a, b = normalize(q0), normalize(q1)
    relative = mul(conj(a), b) if frame == "body" else mul(b, conj(a))
    return to_rotvec(relative) / dt[..., None]


# ---------------------------------------------------------------- symmetry


def reduce(
    q: Array, left: Array | None = None, right: Array | None = None, return_indices: bool = False
) -> Array:
    """canonical(l̂ q̂ r̂) of the largest |w| over the pairs of ``left`` × ``right``
    (the identity alone for None); NaN if any pair is NaN (a zero, infinite or NaN
    quaternion among them). Ties go to the first pair, left major; the registry's
    bound lets near-ties go either way."""
    identity = np.array([[1, 0, 0, 0]], dtype=q.dtype)
    left = identity if left is None else left
    right = identity if right is None else right
    products = mul(
        mul(normalize(left)[..., :, None, :], normalize(q)[..., None, None, :]),
        normalize(right)[..., None, :, :],
    )
    flat = products.reshape((*products.shape[:-3], products.shape[-3] * products.shape[-2], 4))
    key = np.abs(flat[..., 0])
    undefined = np.isnan(key).any(axis=-1)
    best = np.argmax(np.where(np.isnan(key), -1, key), axis=-1)
    chosen = np.take_along_axis(flat, best[..., None, None], axis=-2)[..., 0, :]
    return canonical(np.where(undefined[..., None], _constant(chosen, np.nan), chosen))


# ---------------------------------------------------------------- estimation


def _unit_exponent(x: Array, axis: tuple[int, ...]) -> Array:
    """e, the exponent of the largest |x| over ``axis`` (kept), so that x 2^-e has
    its largest in [1, 2); 0 where that is zero, infinite or NaN (NaN entries are
    passed over, an infinite one is not)."""
    with np.errstate(invalid="ignore"):
        largest = np.max(np.where(np.isnan(x), 0, np.abs(x)), axis=axis, keepdims=True, initial=0)
    usable = np.isfinite(largest) & (largest != 0)
    return np.where(usable, np.frexp(np.where(usable, largest, 1))[1] - 1, 0)


def _weighted_outer(w: Array, a: Array, b: Array) -> Array:
    """Σ_n w_n a_n b_nᵀ over the second to last axis, in the arrays' dtype."""
    return np.einsum("...n,...ni,...nj->...ij", w, a, b)


def mean(q: Array, weights: Array | None = None, axis: int = -1) -> Array:
    """The canonical eigenvector of the largest eigenvalue of M = Σ w q̂ q̂ᵀ (NumPy's
    eigh), over the last batch axis (the registry's ``axis=-1``).

    The weights are scaled by a power of two to a largest of [1, 2). NaN: a
    negative or infinite weight, all weights zero, a zero or infinite q (which
    normalize makes NaN), NaN anywhere.
    """
    assert axis == -1
    if weights is None:
        weights = np.ones(q.shape[:-1], dtype=q.dtype)
    shape = np.broadcast_shapes(q.shape[:-1], weights.shape)
    q, w = np.broadcast_to(q, (*shape, 4)), np.broadcast_to(weights, shape)
    u = normalize(q)
    refused = np.any((w < 0) | np.isinf(w), axis=-1)
    k = np.ldexp(w, -_unit_exponent(w, (-1,)))
    m = _weighted_outer(k, u, u)
    trace = np.trace(m, axis1=-2, axis2=-1)
    bad = refused | (trace == 0) | ~np.isfinite(m).all(axis=(-2, -1))
    m = np.where(bad[..., None, None], np.eye(4, dtype=q.dtype), m)
    _, vectors = np.linalg.eigh(m)
    v = canonical(vectors[..., :, -1])
    return np.where(bad[..., None], _constant(v, np.nan), v)


def _versor(axis: list[Array], angle: Array) -> Array:
    """(cos θ/2, sin θ/2 û) for a unit û; all NaN where û is NaN."""
    c, s = np.cos(angle / 2), np.sin(angle / 2)
    return _stack([np.where(np.isnan(axis[0]), axis[0], c), *[u * s for u in axis]])


def align_vectors(
    a: Array, b: Array, weights: Array | None = None, return_sensitivity: bool = False
) -> tuple[Array, Array]:
    """Kabsch's rotation from NumPy's SVD of B = Σ w a bᵀ (U diag(1, 1, det) Vᵀ, its
    quaternion by from_matrix), canonical; with one pair or one infinite weight the
    shortest arc from the primary b to its a, then the turn about a by
    atan2(Σ w (c × a)·â, Σ w (c·a − (c·â)(a·â))) over the others (c = the rotated b);
    rssd = √(Σ w ‖a − q b q⁻¹‖²), infinite weights counting 0.

    The weights, the a and the b are scaled by powers of two (largest finite
    weight, largest |component| of a, of b: to [1, 2)) for B; a and b by one
    common power for the residuals. NaN: a negative weight, more than one
    infinite weight, B = 0 (no pair counts), non-finite B, NaN anywhere.
    """
    assert not return_sensitivity
    dtype = a.dtype
    if weights is None:
        weights = np.ones(a.shape[-2:-1], dtype=dtype)
    shape = np.broadcast_shapes(a.shape[:-1], b.shape[:-1], weights.shape)
    a, b = np.broadcast_to(a, (*shape, 3)), np.broadcast_to(b, (*shape, 3))
    w = np.broadcast_to(weights, shape)
    n = shape[-1]
    infinite = np.isinf(w)
    count = infinite.sum(axis=-1)
    negative = np.any(w < 0, axis=-1)
    fixed = (count == 1) | (n == 1)
    ew = _unit_exponent(np.where(infinite, 0, w), (-1,))
    ea, eb = _unit_exponent(a, (-2, -1)), _unit_exponent(b, (-2, -1))
    ev = _unit_exponent(np.concatenate([a, b], axis=-1), (-2, -1))
    ws, sa, sb = np.ldexp(w, -ew), np.ldexp(a, -ea), np.ldexp(b, -eb)
    # The general case.
    big_b = _weighted_outer(ws, sa, sb)
    nothing = (big_b == 0).all(axis=(-2, -1)) & ~fixed
    usable = np.isfinite(big_b).all(axis=(-2, -1)) & ~nothing
    u, _, vt = np.linalg.svd(np.where(usable[..., None, None], big_b, np.eye(3, dtype=dtype)))
    d = np.sign(np.linalg.det(u @ vt))
    u[..., :, 2] *= d[..., None]
    general = canonical(from_matrix(u @ vt))
    general = np.where(usable[..., None], general, _constant(general, np.nan))
    # One pair, or one infinite weight.
    p = np.where(count == 1, np.argmax(infinite, axis=-1), 0)[..., None, None]
    ap = np.take_along_axis(a, p, axis=-2)[..., 0, :]
    bp = np.take_along_axis(b, p, axis=-2)[..., 0, :]
    first = from_two_vectors(bp, ap)
    axis = _direction(_parts(ap))
    secondary = np.where(np.arange(n) == p[..., 0], _constant(ws, 0), ws)
    c = _parts(rotate(first[..., None, :], sb))
    sa_ = _parts(sa)
    axis_ = [x[..., None] for x in axis]
    sines = _dot(_cross(c, sa_), axis_)
    cosines = _dot(c, sa_) - _dot(c, axis_) * _dot(sa_, axis_)
    sine, cosine = np.sum(secondary * sines, axis=-1), np.sum(secondary * cosines, axis=-1)
    phi = np.where((sine == 0) & (cosine == 0), _constant(sine, 0), np.arctan2(sine, cosine))
    special = canonical(mul(_versor(axis, phi), first))
    q = np.where(fixed[..., None], special, general)
    undefined = negative | (count > 1) | (n == 0)
    q = np.where(undefined[..., None], _constant(q, np.nan), q)
    # The residuals.
    wr = np.where(infinite, _constant(ws, 0), ws)
    residual = np.ldexp(a, -ev) - rotate(q[..., None, :], np.ldexp(b, -ev))
    ssd = np.sum(wr * np.sum(residual * residual, axis=-1), axis=-1)
    ew, ev = ew[..., 0], ev[..., 0, 0]  # rssd = √(ssd 2^ew) 2^ev
    rssd = np.ldexp(np.sqrt(np.ldexp(ssd, ew % 2)), ew // 2 + ev)
    return q, np.where(undefined | nothing, _constant(rssd, np.nan), rssd)


# ---------------------------------------------------------------- dual: screws, exponential coordinates
# Rigid motions through their rotation matrices and translations (the 4x4 H),
# not through dual-quaternion products as the kernels work.


def _twist_motion(dq: Array) -> tuple[Array, Array]:
    """The unit quaternion r / ‖r‖ and the translation 2 vec(d r̄) / ‖r‖² of a motion:
    r rescaled by 2^-e first, t = 2^-e 2 vec(d s̄) / ‖s‖² for s = 2^-e r."""
    s, e = _rescaled(_parts(dq[..., :4]))
    n2 = _sum_of_squares(s)
    w, *v = s
    dw, *dv = _parts(dq[..., 4:])
    c = _cross(dv, v)  # vec((dw, dv)(w, −v)) = w dv − dw v − dv × v
    t = [
        np.ldexp(2 * (w * dvi - dw * vi - ci) / n2, -e)
        for dvi, vi, ci in zip(dv, v, c, strict=True)
    ]
    return _stack([ci / np.sqrt(n2) for ci in s]), _stack(t)


def _twist_dual(r: Array, t: Array) -> Array:
    """(r, ½ (0, t) r)."""
    pure = np.concatenate([np.zeros_like(t[..., :1]), t], axis=-1)
    return np.concatenate(np.broadcast_arrays(r, mul(pure, r) / 2), axis=-1)


def _twist_skew(v: Array) -> Array:
    x, y, z = _parts(v)
    zero = np.zeros_like(x)
    return _matrix([[zero, -z, y], [z, zero, -x], [-y, x, zero]])


def _twist_angle(phi: Array) -> Array:
    s, e = _rescaled(_parts(phi))
    return np.ldexp(np.sqrt(_dot(s, s)), e)


def _twist_rho(phi: Array, t: Array) -> Array:
    """V⁻¹ t = (I − S/2 + k S²) t, S = [φ]×, k = (1 − (θ/2) / tan(θ/2)) / θ², its
    series 1/12 + θ²/720 + θ⁴/30240 below θ = 10⁻³ (SciPy's evaluation)."""
    theta = _twist_angle(phi)[..., None, None]
    small = theta < 1e-3
    safe = np.where(small, _constant(theta, 1), theta)
    k = np.where(
        small,
        1 / 12 + theta**2 / 720 + theta**4 / 30240,
        (1 - safe / 2 / np.tan(safe / 2)) / safe**2,
    ).astype(theta.dtype)
    s = _twist_skew(phi)
    v_inv = np.eye(3, dtype=theta.dtype) - s / 2 + k * (s @ s)
    return (v_inv @ t[..., None])[..., 0]


def dual_to_exp_coords(dq: Array) -> Array:
    """(φ, V⁻¹ t), φ = to_rotvec(r)."""
    r, t = _twist_motion(dq)
    phi = to_rotvec(r)
    return np.concatenate(np.broadcast_arrays(phi, _twist_rho(phi, t)), axis=-1)


def dual_from_exp_coords(xi: Array) -> Array:
    """(from_rotvec(φ), V ρ), V = I + (1 − cos θ)/θ² S + (θ − sin θ)/θ³ S², the
    coefficients' series below θ = 10⁻³ (SciPy's evaluation)."""
    phi, rho = xi[..., :3], xi[..., 3:]
    theta = _twist_angle(phi)[..., None, None]
    small = theta < 1e-3
    safe = np.where(small, _constant(theta, 1), theta)
    k1 = np.where(small, 0.5 - theta**2 / 24 + theta**4 / 720, (1 - np.cos(safe)) / safe**2)
    k2 = np.where(small, 1 / 6 - theta**2 / 120 + theta**4 / 5040, (safe - np.sin(safe)) / safe**3)
    s = _twist_skew(phi)
    v = np.eye(3, dtype=theta.dtype) + k1.astype(theta.dtype) * s + k2.astype(theta.dtype) * (s @ s)
    t = (v @ rho[..., None])[..., 0]
    return _twist_dual(from_rotvec(phi), t)


def dual_to_screw(dq: Array) -> tuple[Array, Array, Array, Array]:
    """The axis and angle of to_axis_angle(r); pitch t·l; the moment p × l for the
    point p ⟂ l of the axis, p = ½ (t⊥ + l × t / tan(θ/2)). Angle 0: the
    axis of t (or (1, 0, 0) for t = 0), pitch ‖t‖, moment 0."""
    r, t = _twist_motion(dq)
    axis, angle = to_axis_angle(r)
    translation = angle == 0
    still = np.all(t == 0, axis=-1)
    along = _stack(_direction(_parts(np.where(still[..., None], np.eye(3, dtype=t.dtype)[0], t))))
    axis = np.where(translation[..., None], along, axis)
    pitch = np.sum(t * axis, axis=-1)
    perpendicular = t - pitch[..., None] * axis
    safe = np.where(translation, _constant(angle, 1), angle)
    cot = np.where(translation, _constant(angle, 0), 1 / np.tan(safe / 2))
    p = (perpendicular + cot[..., None] * np.cross(axis, t)) / 2
    moment = np.cross(p, axis)
    zero = np.where(np.isnan(moment), moment, _constant(moment, 0))
    moment = np.where(translation[..., None], zero, moment)
    return axis, angle, pitch, moment


def dual_from_screw(axis: Array, angle: Array, pitch: Array, moment: Array) -> Array:
    """R (x − p) + p + pitch l about the line through p = l × m⊥ with direction
    l = axis / ‖axis‖, m⊥ the moment less its part along l; as (r, ½ t r), r the
    versor of (l, angle)."""
    u = _direction(_parts(axis))
    lu = _stack(u)
    m = moment - np.sum(moment * lu, axis=-1, keepdims=True) * lu
    p = np.cross(lu, m)
    half = angle / 2
    w = np.where(np.isnan(u[0]), u[0], np.cos(half))
    r = _stack([w, *(c * np.sin(half) for c in u)])
    turned = rotate(r, p)
    t = p - turned + pitch[..., None] * lu
    return _twist_dual(r, t)


def dual_sclerp(a: Array, b: Array, t: Array) -> Array:
    """a exp(t log(a⁻¹ b)) through matrices: R = R_aᵀ R_b and u = R_aᵀ (t_b − t_a) of
    the relative motion, its exponential coordinates (the rotation vector of
    from_matrix(R), angle in [0, π]), scaled by t and mapped back; the result's
    rotation is r_a from_rotvec(t φ), its translation R_a t_s + t_a."""
    ra, ta = _twist_motion(a)
    rb, tb = _twist_motion(b)
    ma = to_matrix(ra)
    mat = np.swapaxes(ma, -1, -2)
    relative_rotation = mat @ to_matrix(rb)
    relative_translation = (mat @ (tb - ta)[..., None])[..., 0]
    phi = to_rotvec(from_matrix(relative_rotation))
    rho = _twist_rho(phi, relative_translation)
    xi = np.concatenate(np.broadcast_arrays(phi, rho), axis=-1) * t[..., None]
    step = dual_from_exp_coords(xi)
    _, ts = _twist_motion(step)
    rotation = mul(ra, step[..., :4])
    translation = (ma @ ts[..., None])[..., 0] + ta
    return _twist_dual(rotation, translation)


# ---------------------------------------------------------------- dual: blend and mean
# quaternio.dual.blend and quaternio.dual.mean, as dual_blend and dual_mean. A
# dual quaternion (..., 8) is r + ε d, r = dq[..., :4], d = dq[..., 4:].


def _blend_unit(dq: Array) -> tuple[list[Array], list[Array]]:
    """The unit form every dual function reads: r̂ = r / ‖r‖ and d / ‖r‖ less its
    part along r̂, from the copy s = 2^-e r (so d / ‖r‖ = 2^-e d / ‖s‖)."""
    s, e = _rescaled(_parts(dq[..., :4]))
    n = np.sqrt(_sum_of_squares(s))
    u = [c / n for c in s]
    d = [np.ldexp(c / n, -e) for c in _parts(dq[..., 4:])]
    along = _dot(u, d)
    return u, [c - along * x for c, x in zip(d, u, strict=True)]


def _blend_translation(dq: Array) -> list[Array]:
    """t = 2 vec(d r̄) / ‖r‖² = 2 vec(d' s̄) / ‖s‖² with s = 2^-e r and d' = 2^-e d,
    e the exponent of r's largest component (the ratio is unchanged, and the
    products neither overflow nor underflow unless t does):
    vec(d' s̄) = s_w d'_v − d'_w s_v − d'_v × s_v."""
    parts = _parts(dq)
    largest = functools.reduce(np.fmax, [np.abs(c) for c in parts[:4]])
    usable = np.isfinite(largest) & (largest != 0)
    e = np.where(usable, np.frexp(np.where(usable, largest, 1))[1] - 1, 0)
    s, d = [np.ldexp(c, -e) for c in parts[:4]], [np.ldexp(c, -e) for c in parts[4:]]
    n2 = _sum_of_squares(s)
    c = _cross(d[1:], s[1:])
    return [2 * (s[0] * d[i + 1] - d[0] * s[i + 1] - c[i]) / n2 for i in range(3)]


def dual_blend(dqs: Array, weights: Array) -> Array:
    """normalize(Σᵢ wᵢ sᵢ dqᵢ) over the k motions as given (Kavan et al.'s linear
    blending), sᵢ = −1 where r₀ · rᵢ < 0 and +1 elsewhere, the weights first
    scaled by a power of two to a largest of [1, 2) (NaN passed over). NaN: a
    zero real part of the sum (k = 0, no weight, cancelling weights), an
    infinite weight, a non-finite r."""
    shape = np.broadcast_shapes(dqs.shape[:-1], weights.shape)
    dqs, w = np.broadcast_to(dqs, (*shape, 8)), np.broadcast_to(weights, shape)
    parts = _parts(dqs)
    first = [c[..., :1] for c in parts[:4]]
    w = np.ldexp(w, -_unit_exponent(w, (-1,)))
    c = w * np.where(_dot(first, parts[:4]) < 0, _constant(w, -1), _constant(w, 1))
    total = _stack([np.sum(c * x, axis=-1) for x in parts])
    r, dual = _blend_unit(total)
    return _stack([*r, *dual])


def dual_mean(dq: Array, weights: Array | None = None, axis: int = -1) -> Array:
    """The rotation of mean() (the chordal L2 mean of the real parts, canonical) and
    the translation Σ w t / Σ w of the translations, over the last batch axis (the
    registry's ``axis=-1``), as r + ε ½ (0, t) r. The weights are scaled to a
    largest of [1, 2) and the translations by the power of two that brings their
    largest component to [1, 2). All in float64, rounded once (float32 input too,
    as the kernel documents). NaN: as mean()."""
    assert axis == -1
    dtype = dq.dtype
    if weights is None:
        weights = np.ones(dq.shape[:-1], dtype=dtype)
    dq, weights = dq.astype(np.float64), weights.astype(np.float64)
    shape = np.broadcast_shapes(dq.shape[:-1], weights.shape)
    dq, w = np.broadcast_to(dq, (*shape, 8)), np.broadcast_to(weights, shape)
    r = mean(dq[..., :4], w)
    t = _stack(_blend_translation(dq))
    e = _unit_exponent(t, (-2, -1))
    k = np.ldexp(w, -_unit_exponent(w, (-1,)))
    total = np.sum(k, axis=-1)[..., None]
    total = np.where(total == 0, _constant(total, 1), total)  # r is NaN there
    mean_t = np.ldexp(np.sum(k[..., None] * np.ldexp(t, -e), axis=-2) / total, e[..., 0, :])
    pure = _stack([np.zeros_like(mean_t[..., 0]), *_parts(mean_t * _constant(mean_t, 0.5))])
    return np.concatenate(np.broadcast_arrays(r, mul(pure, r)), axis=-1).astype(dtype)


# ---------------------------------------------------------------- dual: rigid motions
# A dual quaternion (..., 8) is r + ε d, r = dq[..., :4], d = dq[..., 4:]: the motion
# p ↦ R p + t for R the rotation of r / ‖r‖ and t = 2 vec(d r̄) / ‖r‖². The twins of
# quaternio.dual's functions are named dual_<name>.


def _dual(real: Array, dual: Array) -> Array:
    return np.concatenate(np.broadcast_arrays(real, dual), axis=-1)


def _dual_part(r: Array, t: Array) -> Array:
    """½ (0, t) r = ½ (−t·v, w t + t × v) for r = (w, v), as documented (the zero
    of (0, t) is no operand: a NaN in r reaches only the terms it is in); t is
    halved first, so that no finite t overflows."""
    w, *v = _parts(r)
    h = _parts(t * _constant(t, 0.5))
    c = _cross(h, v)
    return _stack([-_dot(h, v), *(w * hi + ci for hi, ci in zip(h, c, strict=True))])


def _unit_binade_exponent(q: Array) -> Array:
    """The exponent e with q's largest magnitude in [2^e, 2^(e+1)); 0 where it is
    zero, infinite or NaN (the IEEE arithmetic then makes the NaN)."""
    largest = functools.reduce(np.fmax, [np.abs(c) for c in _parts(q)])
    usable = np.isfinite(largest) & (largest != 0)
    return np.where(usable, np.frexp(np.where(usable, largest, 1))[1] - 1, 0)


def _dual_translation(dq: Array) -> Array:
    """t = 2 vec(d r̄) / ‖r‖², with r and d both divided first by the power of two
    that brings r's largest component to [1, 2): exact, the ratio unchanged, and
    then neither the products nor ‖r‖² overflow or underflow where t is a number."""
    e = _unit_binade_exponent(dq[..., :4])[..., None]
    r, d = np.ldexp(dq[..., :4], -e), np.ldexp(dq[..., 4:], -e)
    n2 = _sum_of_squares(_parts(r))
    return _stack([2 * c / n2 for c in _parts(mul(d, conj(r)))[1:]])


def dual_from_rotation_translation(q: Array, t: Array) -> Array:
    """r + ε ½ (0, t) r for r = q / ‖q‖."""
    r = normalize(q)
    return _dual(r, _dual_part(r, t))


def dual_to_rotation_translation(dq: Array) -> tuple[Array, Array]:
    return normalize(dq[..., :4]), _dual_translation(dq)


def dual_mul(a: Array, b: Array) -> Array:
    """(a_r + ε a_d)(b_r + ε b_d) = a_r b_r + ε (a_r b_d + a_d b_r), as ε² = 0."""
    ar, ad, br, bd = a[..., :4], a[..., 4:], b[..., :4], b[..., 4:]
    return _dual(mul(ar, br), mul(ar, bd) + mul(ad, br))


def dual_conj(dq: Array) -> Array:
    return _dual(conj(dq[..., :4]), conj(dq[..., 4:]))


def dual_inv(dq: Array) -> Array:
    """r⁻¹ − ε r⁻¹ d r⁻¹: (r + ε d)(r⁻¹ − ε r⁻¹ d r⁻¹) = 1 + ε (d r⁻¹ − d r⁻¹) = 1."""
    ri = inv(dq[..., :4])
    return _dual(ri, -mul(ri, mul(dq[..., 4:], ri)))


def dual_normalize(dq: Array) -> Array:
    """r / ‖r‖ and d / ‖r‖ less its part along r / ‖r‖ (‖r‖ = 2^e n, r rescaled)."""
    s, e = _rescaled(_parts(dq[..., :4]))
    n = np.sqrt(_sum_of_squares(s))
    unit = [c / n for c in s]
    d = [np.ldexp(c / n, -e) for c in _parts(dq[..., 4:])]
    along = _dot(unit, d)
    return _dual(_stack(unit), _stack([c - along * u for c, u in zip(d, unit, strict=True)]))


def dual_transform(dq: Array, points: Array) -> Array:
    """R p + t, R the lecture's rotation matrix of r (divided by ‖r‖²)."""
    rows = _rotation_rows(dq[..., :4])
    p = _parts(points)
    t = _parts(_dual_translation(dq))
    return _stack([_dot(row, p) + ti for row, ti in zip(rows, t, strict=True)])


def dual_to_homogeneous(dq: Array) -> Array:
    return to_homogeneous(dq[..., :4], _dual_translation(dq))


def dual_from_homogeneous(h: Array) -> Array:
    """The rotation as from_matrix reads the 3x3 block and the last column's t; a last
    row other than (0, 0, 0, 1) gives NaN (any NaN in it too)."""
    last = h[..., 3, :]
    rigid = (last[..., :3] == 0).all(axis=-1) & (last[..., 3] == 1)
    r = np.where(rigid[..., None], from_matrix(h), _constant(h, np.nan))
    return _dual(r, _dual_part(r, h[..., :3, 3]))
