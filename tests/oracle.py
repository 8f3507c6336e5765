"""An mpmath oracle: every public function of quaternio from its definition, at 60 digits.

Nothing here calls quaternio, and nothing follows a kernel's order of
operations: each function is the mathematics the documentation states,
evaluated in mpmath at ``DPS`` significant digits, far beyond the 16 of float64,
so that its own error is negligible against a ULP of the result.

* the Hamilton product is the sum of ``a_m b_n (e_m e_n)`` over the sixteen
  products of basis elements in the lecture's table (``reference.BASIS_TABLE``);
* the norm is ``√(q q̄)``, the inverse ``q̄ / (q q̄)``;
* a rotation is the sandwich ``q v q⁻¹`` of two Hamilton products, and the
  rotation matrix is the one whose columns are the rotated basis vectors;
* Rodrigues' formula is the lecture's vector form;
* slerp is the geodesic ``p̂ (p̂⁻¹ q̂)ᵗ``, the power taken through the polar form
  of the unit quaternion (not the sine-weighted sum the kernel evaluates);
* the quaternion of a matrix is the eigenvector of the largest eigenvalue of
  Bar-Itzhack's symmetric 4x4 matrix (J. Guidance 23(6), 2000), which is the
  quaternion of the rotation nearest to the matrix in the Frobenius norm, so a
  float matrix that is orthogonal only to rounding has a well-defined answer.

Every function takes the float values of one item (sequences, NumPy arrays or
scalars; they are converted exactly) and returns ``mpf`` values, nested as the
public function's result is. :func:`rounded` rounds them to a dtype, and
:func:`ulp_error` measures a float result against them in ULPs.
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Sequence
from typing import Any, TypeVar

import mpmath
import numpy as np
from reference import BASIS_TABLE

DPS = 60

F = TypeVar("F", bound=Callable[..., Any])
Mp = Any  # an mpmath.mpf, or nested lists of them


def at_high_precision(function: F) -> F:
    @functools.wraps(function)
    def wrapper(*args: Any) -> Any:
        with mpmath.workdps(DPS):
            return function(*args)

    return wrapper  # type: ignore[return-value]


def exact(x: Any) -> Mp:
    """Float values (any float dtype, nested) as mpf, exactly: every binary float is an mpf.

    mpf values (an oracle result passed on to another oracle function) are kept
    as they are, not rounded.
    """
    if isinstance(x, mpmath.mpf):
        return x
    if isinstance(x, list | tuple):
        return [exact(item) for item in x]
    a = np.asarray(x)
    if a.ndim == 0:
        return mpmath.mpf(float(a))  # float32 -> float is exact
    return [exact(item) for item in a]


# ---------------------------------------------------------------- the algebra


def _product(p: Sequence[Mp], q: Sequence[Mp]) -> list[Mp]:
    """p q = Σ p_m q_n (e_m e_n) over the basis table: e_m e_n = sign e_index."""
    r = [mpmath.mpf(0)] * 4
    for (m, n), (sign, index) in BASIS_TABLE.items():
        r[index] += sign * p[m] * q[n]
    return r


def _conj(q: Sequence[Mp]) -> list[Mp]:
    return [q[0], -q[1], -q[2], -q[3]]


def _norm2(q: Sequence[Mp]) -> Mp:
    """‖q‖² = q q̄, which is real."""
    return _product(q, _conj(q))[0]


def _length(v: Sequence[Mp]) -> Mp:
    return mpmath.sqrt(mpmath.fsum(c * c for c in v))


def _scaled(v: Sequence[Mp], k: Mp) -> list[Mp]:
    return [c * k for c in v]


def dot(a: Sequence[Mp], b: Sequence[Mp]) -> Mp:
    return mpmath.fsum(x * y for x, y in zip(a, b, strict=True))


def cross(a: Sequence[Mp], b: Sequence[Mp]) -> list[Mp]:
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def _inverse(q: Sequence[Mp]) -> list[Mp]:
    return _scaled(_conj(q), 1 / _norm2(q))


def _sandwich(q: Sequence[Mp], v: Sequence[Mp]) -> list[Mp]:
    """q v q⁻¹ with v the pure quaternion (0, v): two Hamilton products."""
    return _product(_product(q, [mpmath.mpf(0), *v]), _inverse(q))[1:]


@at_high_precision
def mul(p: Any, q: Any) -> Mp:
    return _product(exact(p), exact(q))


@at_high_precision
def conj(q: Any) -> Mp:
    return _conj(exact(q))


@at_high_precision
def canonical(q: Any) -> Mp:
    """Of q and −q, the one whose first non-zero component is positive."""
    c = exact(q)
    lead = next((x for x in c if x != 0), mpmath.mpf(0))
    return [-x for x in c] if lead < 0 else c


@at_high_precision
def norm(q: Any) -> Mp:
    return mpmath.sqrt(_norm2(exact(q)))


@at_high_precision
def normalize(q: Any) -> Mp:
    q = exact(q)
    return _scaled(q, 1 / mpmath.sqrt(_norm2(q)))


@at_high_precision
def inv(q: Any) -> Mp:
    return _inverse(exact(q))


# ---------------------------------------------------------------- rotation


@at_high_precision
def rotate(q: Any, v: Any) -> Mp:
    return _sandwich(exact(q), exact(v))


@at_high_precision
def rodrigues(v: Any, axis: Any, angle: Any) -> Mp:
    """v' = cos θ v + (1 − cos θ)(v·û)û + sin θ (û × v); a zero axis with θ = 0 keeps v."""
    v, axis, theta = exact(v), exact(axis), exact(angle)
    if _length(axis) == 0 and theta == 0:
        return v
    u = _scaled(axis, 1 / _length(axis))
    c, s = mpmath.cos(theta), mpmath.sin(theta)
    vu = dot(v, u)
    w = cross(u, v)
    return [c * v[i] + (1 - c) * vu * u[i] + s * w[i] for i in range(3)]


@at_high_precision
def slerp(p: Any, q: Any, t: Any) -> Mp:
    """p̂ (p̂⁻¹ q̂)ᵗ on the shorter arc: q̂ → −q̂ when p̂ · q̂ < 0.

    d = p̂⁻¹ q̂ = (cos φ, sin φ n̂) is the rotation from p̂ to q̂, with φ in
    [0, π/2] on the shorter arc, and dᵗ = (cos tφ, sin tφ n̂).
    """
    a, b, t = normalize(p), normalize(q), exact(t)
    if dot(a, b) < 0:
        b = [-c for c in b]
    d = _product(_conj(a), b)
    n = _length(d[1:])
    if n == 0:
        return a
    phi = mpmath.atan2(n, d[0])
    power = [mpmath.cos(t * phi), *_scaled(d[1:], mpmath.sin(t * phi) / n)]
    return _product(a, power)


# ---------------------------------------------------------------- conversions


@at_high_precision
def from_axis_angle(axis: Any, angle: Any) -> Mp:
    """(cos θ/2, sin θ/2 û); a zero axis with θ = 0 is the identity."""
    axis, theta = exact(axis), exact(angle)
    length = _length(axis)
    if length == 0 and theta == 0:
        return [mpmath.mpf(1), mpmath.mpf(0), mpmath.mpf(0), mpmath.mpf(0)]
    return [mpmath.cos(theta / 2), *_scaled(axis, mpmath.sin(theta / 2) / length)]


@at_high_precision
def to_axis_angle(q: Any) -> tuple[Mp, Mp]:
    """The unit axis û and the angle θ in [0, π] with (cos θ/2, sin θ/2 û) = ±q / ‖q‖.

    cos θ/2 = |w| / ‖q‖ and sin θ/2 = ‖u‖ / ‖q‖ with θ/2 in [0, π/2], so θ/2 is
    the polar angle of the point (|w|, ‖u‖); the axis takes the sign of w. The
    identity has no axis: (1, 0, 0) by the documented convention.
    """
    q = exact(q)
    w, u = q[0], q[1:]
    n = _length(u)
    if n == 0:
        return [mpmath.mpf(1), mpmath.mpf(0), mpmath.mpf(0)], mpmath.mpf(0)
    angle = 2 * mpmath.atan2(n, abs(w))
    return _scaled(u, (-1 if w < 0 else 1) / n), angle


@at_high_precision
def from_rotvec(rotvec: Any) -> Mp:
    """exp(r / 2) = (cos θ/2, sin θ/2 r / θ) with θ = ‖r‖; r = 0 is the identity."""
    r = exact(rotvec)
    theta = _length(r)
    if theta == 0:
        return [mpmath.mpf(1), mpmath.mpf(0), mpmath.mpf(0), mpmath.mpf(0)]
    return [mpmath.cos(theta / 2), *_scaled(r, mpmath.sin(theta / 2) / theta)]


@at_high_precision
def to_rotvec(q: Any) -> Mp:
    axis, angle = to_axis_angle(q)
    return _scaled(axis, angle)


@at_high_precision
def to_matrix(q: Any) -> Mp:
    """The matrix whose column j is q e_j q⁻¹."""
    q = exact(q)
    columns = [_sandwich(q, [mpmath.mpf(int(i == j)) for i in range(3)]) for j in range(3)]
    return [[columns[j][i] for j in range(3)] for i in range(3)]


@at_high_precision
def to_homogeneous(q: Any, translation: Any) -> Mp:
    """[R t; 0 0 0 1]."""
    r, t = to_matrix(q), exact(translation)
    zero, one = mpmath.mpf(0), mpmath.mpf(1)
    return [[*r[i], t[i]] for i in range(3)] + [[zero, zero, zero, one]]


@at_high_precision
def from_matrix(m: Any) -> Mp:
    """The unit quaternion, w ≥ 0, of the rotation nearest to m (upper-left 3x3 block).

    Bar-Itzhack's K is symmetric; for a rotation matrix R(q) it equals
    (4 q qᵀ − I) / 3, whose eigenvalues are 1 (eigenvector q) and −1/3, and for
    any m its top eigenvector maximizes trace(mᵀ R(q)), i.e. minimizes ‖m − R(q)‖.
    """
    a = exact(m)
    (m00, m01, m02), (m10, m11, m12), (m20, m21, m22) = (row[:3] for row in a[:3])
    k = mpmath.matrix(
        [
            [m00 + m11 + m22, m21 - m12, m02 - m20, m10 - m01],
            [m21 - m12, m00 - m11 - m22, m01 + m10, m02 + m20],
            [m02 - m20, m01 + m10, m11 - m00 - m22, m12 + m21],
            [m10 - m01, m02 + m20, m12 + m21, m22 - m00 - m11],
        ]
    )
    values, vectors = mpmath.eigsy(k / 3)
    top = max(range(4), key=lambda i: values[i])
    q = [vectors[i, top] for i in range(4)]
    q = _scaled(q, 1 / _length(q))
    return [-c for c in q] if q[0] < 0 else q


@at_high_precision
def polar_factor(m: Any) -> Mp:
    """U Vᵀ of m = U S Vᵀ (mpmath's SVD; upper-left 3x3 block): the rotation
    nearest to m where det m > 0, independently of Bar-Itzhack's K."""
    a = mpmath.matrix([[mpmath.mpf(x) for x in row[:3]] for row in exact(m)[:3]])
    u, _, v = mpmath.svd_r(a)
    r = u * v  # mpmath's svd_r returns V^T as its third result
    return [[r[i, j] for j in range(3)] for i in range(3)]


@at_high_precision
def from_xyzw(a: Any) -> Mp:
    x, y, z, w = exact(a)
    return [w, x, y, z]


@at_high_precision
def to_xyzw(q: Any) -> Mp:
    w, x, y, z = exact(q)
    return [x, y, z, w]


# ---------------------------------------------------------------- euler


def _unit(v: Sequence[Mp]) -> list[Mp]:
    return _scaled(v, 1 / _length(v))


def _wrapped(x: Mp) -> Mp:
    """x in [−π, π): the angle ranges SciPy states."""
    return x - 2 * mpmath.pi * mpmath.floor((x + mpmath.pi) / (2 * mpmath.pi))


@at_high_precision
def from_davenport(axes: Any, extrinsic: bool, angles: Any) -> Mp:
    """The rotations by angles[i] about axes[i] composed: q_n ⋯ q_1 (extrinsic), q_1 ⋯ q_n."""
    q = [mpmath.mpf(1), mpmath.mpf(0), mpmath.mpf(0), mpmath.mpf(0)]
    for axis, angle in zip(exact(axes), exact(angles), strict=True):
        e = from_axis_angle(axis, angle)
        q = _product(e, q) if extrinsic else _product(q, e)
    return q


@at_high_precision
def to_davenport(q: Any, axes: Any, extrinsic: bool) -> Mp:
    """The angles (a1, a2, a3) of q about three axes, in SciPy's ranges (away from gimbal lock).

    Bernardes and Viollet (2022): with unit n1, n2, n3 (n1 and n3 swapped for the
    intrinsic order) and λ = atan2(n3 · (n1 × n2), n3 · n1), the rotation by λ about
    n2 makes the sequence a proper Euler one, whose angles are polar angles of
    t = (cos λ/2, sin λ/2 n2) q in the basis (1, n1, n2, n1 × n2) = (a, b, c, d).
    λ < 0 is written as −|λ| about −n2, with a2 negated (SciPy's choice).
    """
    n1, n2, n3 = (_unit(a) for a in exact(axes))
    if not extrinsic:
        n1, n3 = n3, n1
    nc = cross(n1, n2)
    lam = mpmath.atan2(dot(n3, nc), dot(n3, n1))
    sign = -1 if lam < 0 else 1
    n2, nc, lam = _scaled(n2, sign), _scaled(nc, sign), abs(lam)
    t = _product([mpmath.cos(lam / 2), *_scaled(n2, mpmath.sin(lam / 2))], exact(q))
    a, b, c, d = t[0], dot(t[1:], n1), dot(t[1:], n2), dot(t[1:], nc)
    half_sum, half_diff = mpmath.atan2(b, a), mpmath.atan2(d, c)
    middle = 2 * mpmath.atan2(mpmath.hypot(c, d), mpmath.hypot(a, b))
    first, third = half_sum - half_diff, half_sum + half_diff
    if not extrinsic:
        first, third = third, first
    return [_wrapped(first), sign * (middle - lam), _wrapped(third)]


# ---------------------------------------------------------------- rounding and ULPs

_BITS = {np.dtype(np.float32): 24, np.dtype(np.float64): 53}


def rounded(values: Mp, dtype: Any) -> np.ndarray[Any, Any]:
    """mpf values rounded once, to nearest, to a float dtype (normal range)."""
    dtype = np.dtype(dtype)

    def one(x: Mp) -> float:
        with mpmath.workprec(_BITS[dtype]):
            return float(+x)  # + rounds to the working precision; exact in a float

    def walk(v: Mp) -> Any:
        return [walk(c) for c in v] if isinstance(v, list | tuple) else one(v)

    return np.array(walk(values), dtype=dtype)


def flat(values: Mp) -> list[Mp]:
    if isinstance(values, list | tuple):
        return [c for v in values for c in flat(v)]
    return [values]


def ulp(x: Mp, dtype: Any) -> Mp:
    """The spacing of the dtype's floats at |x| (the smallest subnormal at 0)."""
    return mpmath.mpf(float(np.spacing(np.abs(rounded(x, dtype)))))


def ulp_error(
    got: Any, exact_values: Mp, dtype: Any, *, each: bool = False, of: float | None = None
) -> float:
    """max |got − exact| in ULPs: of the largest |exact| component, or with ``each``,
    of every component's own |exact|, or of the value ``of`` (an absolute error).

    ULPs of the largest component measure errors that are small against the
    result as a whole (what a rotation or a product can promise when components
    cancel); ``each`` measures relative accuracy component by component (what a
    product of accurately computed factors can promise). ``of=π`` measures angles,
    whose own size means nothing (a small angle is a difference of larger ones).
    """
    flat_exact = flat(exact_values)
    flat_got = [mpmath.mpf(float(g)) for g in np.asarray(got).ravel()]
    if len(flat_got) != len(flat_exact):
        raise ValueError(f"{len(flat_got)} values against {len(flat_exact)}")
    with mpmath.workdps(DPS):
        if of is not None:
            unit = ulp(mpmath.mpf(of), dtype)
            errors = [abs(g - e) / unit for g, e in zip(flat_got, flat_exact, strict=True)]
        elif each:
            errors = [abs(g - e) / ulp(e, dtype) for g, e in zip(flat_got, flat_exact, strict=True)]
        else:
            unit = ulp(max(abs(e) for e in flat_exact), dtype)
            errors = [abs(g - e) / unit for g, e in zip(flat_got, flat_exact, strict=True)]
    return float(max(errors))


# ---------------------------------------------------------------- exp, log, power
# A quaternion (w, u) with a = ‖u‖ > 0 is w + a i in the complex plane of 1 and
# n = u / a (n² = −1), where exp, log and powers are mpmath's complex ones; the
# result (re, im) is (re, im n). Where u = 0 the plane is any; the documented
# choice for a negative real w is n = (±1, 0, 0) with the sign of x's zero.


def _in_plane(q: Any) -> tuple[Any, Mp, list[Mp]]:
    """The complex number w + ‖u‖ i and the unit n of the plane q lies in."""
    raw = np.asarray(q, dtype=np.float64)
    c = exact(q)
    a = _length(c[1:])
    if a != 0:
        return mpmath.mpc(c[0], a), a, _scaled(c[1:], 1 / a)
    x_sign = -1 if np.signbit(raw[1]) else 1
    return mpmath.mpc(c[0], 0), a, [mpmath.mpf(x_sign), mpmath.mpf(0), mpmath.mpf(0)]


def _from_plane(z: Any, n: Sequence[Mp]) -> list[Mp]:
    return [mpmath.re(z), *_scaled(n, mpmath.im(z))]


@at_high_precision
def exp(q: Any) -> Mp:
    # sin ‖u‖ and cos ‖u‖ need ‖u‖ to DPS digits after the point: as many more
    # digits as ‖u‖ has before it.
    size = float(np.max(np.abs(np.asarray(q, dtype=np.float64)[1:]), initial=1.0))
    with mpmath.workdps(DPS + max(0, int(np.log10(size)) + 1)):
        z, _, n = _in_plane(q)
        return _from_plane(mpmath.exp(z), n)


@at_high_precision
def log(q: Any) -> Mp:
    """The principal complex log: its imaginary part, the angle, is in [0, π]."""
    z, _, n = _in_plane(q)
    if mpmath.im(z) == 0 and mpmath.re(z) > 0:
        return [mpmath.log(mpmath.re(z)), mpmath.mpf(0), mpmath.mpf(0), mpmath.mpf(0)]
    return _from_plane(mpmath.log(z), n)


@at_high_precision
def power(q: Any, t: Any) -> Mp:
    """The principal complex power z^t = exp(t log z)."""
    z, _, n = _in_plane(q)
    t = exact(t)
    if t == 0:
        return [mpmath.mpf(1), mpmath.mpf(0), mpmath.mpf(0), mpmath.mpf(0)]
    return _from_plane(mpmath.power(z, t), n)


# ---------------------------------------------------------------- modified Rodrigues parameters


@at_high_precision
def from_mrp(p: Any) -> Mp:
    """p = n̂ tan(θ/4): the rotation by θ = 4 atan ‖p‖ about n̂, (cos θ/2, sin θ/2 n̂)."""
    p = exact(p)
    length = _length(p)
    if length == 0:
        return [mpmath.mpf(1), mpmath.mpf(0), mpmath.mpf(0), mpmath.mpf(0)]
    # For a large ‖p‖, θ/2 = 2 atan ‖p‖ lies within about 2/‖p‖ of π, whose sine
    # loses the digits of ‖p‖²: work with that many more.
    extra = 2 * max(0, int(mpmath.log10(length)))
    with mpmath.workdps(DPS + extra):
        theta = 4 * mpmath.atan(length)
        return [mpmath.cos(theta / 2), *_scaled(p, mpmath.sin(theta / 2) / length)]


@at_high_precision
def to_mrp(q: Any) -> Mp:
    """n̂ tan(θ/4) with the axis n̂ and angle θ in [0, π] of to_axis_angle."""
    axis, angle = to_axis_angle(q)
    return _scaled(axis, mpmath.tan(angle / 4))


# ---------------------------------------------------------------- rotations from vectors, angles


def _perpendicular(a: Sequence[Mp]) -> list[Mp]:
    """The documented axis of a half-turn from a to −a: ±a × e_k / ‖a × e_k‖, e_k along
    a's smallest |component| (the first of equal ones), first non-zero component positive."""
    k = min(range(3), key=lambda i: (abs(a[i]), i))
    e = [mpmath.mpf(int(i == k)) for i in range(3)]
    p = cross(a, e)
    lead = next(c for c in p if c != 0)
    return _scaled(p, (1 if lead > 0 else -1) / _length(p))


@at_high_precision
def from_two_vectors(a: Any, b: Any) -> Mp:
    """(cos θ/2, sin θ/2 n̂): θ = atan2(‖a × b‖, a·b) the angle between a and b, n̂ the unit
    normal a × b / ‖a × b‖ of their plane (the rotation about it by θ takes â to b̂ and
    is the shortest); parallel: the identity, antiparallel: the documented half-turn."""
    a, b = exact(a), exact(b)
    n = cross(a, b)
    s = _length(n)
    if s == 0:  # θ = 0 or π exactly (cos π/2 of a rounded π would not be 0)
        if dot(a, b) < 0:
            return [mpmath.mpf(0), *_perpendicular(a)]
        return [mpmath.mpf(1), mpmath.mpf(0), mpmath.mpf(0), mpmath.mpf(0)]
    theta = mpmath.atan2(s, dot(a, b))
    return [mpmath.cos(theta / 2), *_scaled(n, mpmath.sin(theta / 2) / s)]


def _gram_schmidt(forward: Sequence[Mp], up: Sequence[Mp]) -> list[list[Mp]]:
    """Columns f̂, û' (up's part perpendicular to f̂, normalized) and f̂ × û', as rows."""
    f = _scaled(forward, 1 / _length(forward))
    u = [up[i] - dot(up, f) * f[i] for i in range(3)]
    u = _scaled(u, 1 / _length(u))
    s = cross(f, u)
    return [[f[i], u[i], s[i]] for i in range(3)]


@at_high_precision
def look_at(forward: Any, up: Any, forward_axis: Any, up_axis: Any) -> Mp:
    """The quaternion (w ≥ 0) of R = W Bᵀ, W and B the Gram–Schmidt frames of
    (forward, up) and (forward_axis, up_axis): R takes B's axes to W's."""
    w = _gram_schmidt(exact(forward), exact(up))
    b = _gram_schmidt(exact(forward_axis), exact(up_axis))
    m = [[mpmath.fsum(w[i][k] * b[j][k] for k in range(3)) for j in range(3)] for i in range(3)]
    return from_matrix(m)


@at_high_precision
def angle(q: Any) -> Mp:
    """θ in [0, π] with (cos θ/2, sin θ/2) ∝ (|w|, ‖u‖): the polar angle of that point."""
    q = exact(q)
    return 2 * mpmath.atan2(_length(q[1:]), abs(q[0]))


@at_high_precision
def angle_between(p: Any, q: Any) -> Mp:
    """The angle of the rotation p⁻¹ q, exactly: the Hamilton product at 60 digits."""
    return angle(_product(_inverse(exact(p)), exact(q)))


@at_high_precision
def approx_equal(p: Any, q: Any, atol: Any) -> Mp:
    """angle_between(p, q) < atol, as 1 or 0."""
    return mpmath.mpf(int(angle_between(p, q) < exact(atol)))


# ---------------------------------------------------------------- interpolation, kinematics


@at_high_precision
def nlerp(p: Any, q: Any, t: Any) -> Mp:
    """The unit quaternion along (1 − t) p̂ + t q̂, q̂ → −q̂ when p̂ · q̂ < 0."""
    a, b, t = normalize(p), normalize(q), exact(t)
    if dot(a, b) < 0:
        b = [-c for c in b]
    return normalize([(1 - t) * x + t * y for x, y in zip(a, b, strict=True)])


@at_high_precision
def squad(q0: Any, q1: Any, s0: Any, s1: Any, t: Any) -> Mp:
    """Shoemake's slerp(slerp(q0, q1, t), slerp(s0, s1, t), 2t(1 − t))."""
    t = exact(t)
    return slerp(slerp(q0, q1, t), slerp(s0, s1, t), 2 * t * (1 - t))


@at_high_precision
def squad_control_points(q: Any) -> Mp:
    """q̂ᵢ exp(−(log(q̂ᵢ⁻¹ q̂ᵢ₊₁) + log(q̂ᵢ⁻¹ q̂ᵢ₋₁))/4), each relative rotation with
    w ≥ 0; q̂ at the two ends."""
    u = [normalize(item) for item in exact(q)]
    points = [list(item) for item in u]
    for i in range(1, len(u) - 1):
        exponent = [mpmath.mpf(0)] * 4
        for neighbour in (u[i - 1], u[i + 1]):
            relative = _product(_conj(u[i]), neighbour)
            if relative[0] < 0:
                relative = [-c for c in relative]
            theta = mpmath.atan2(_length(relative[1:]), relative[0])
            vector = _scaled(relative[1:], theta / _length(relative[1:]))
            exponent[1:] = [e - v / 4 for e, v in zip(exponent[1:], vector, strict=True)]
        points[i] = _product(u[i], from_rotvec([2 * e for e in exponent[1:]]))
    return points


@at_high_precision
def integrate(q: Any, omega: Any, dt: Any, frame: str = "body") -> Mp:
    """q exp(ω dt / 2) (body) or exp(ω dt / 2) q (world), exp(ω dt / 2) the versor
    of the rotation vector ω dt."""
    step = from_rotvec(_scaled(exact(omega), exact(dt)))
    return _product(exact(q), step) if frame == "body" else _product(step, exact(q))


@at_high_precision
def angular_velocity(q0: Any, q1: Any, dt: Any, frame: str = "body") -> Mp:
    """The rotation vector of q0⁻¹ q1 (body) or q1 q0⁻¹ (world), over dt."""
    a, b = exact(q0), exact(q1)
    relative = _product(_inverse(a), b) if frame == "body" else _product(b, _inverse(a))
    return _scaled(to_rotvec(relative), 1 / exact(dt))


# ---------------------------------------------------------------- symmetry


@at_high_precision
def reduce(q: Any, left: Any, right: Any) -> Mp:
    """canonical(l̂ q̂ r̂) of the largest |w| over the pairs, exactly.

    Only the pairs whose |w| in float64 (within 1e-12 of the exact one) lies
    within 1e-9 of the largest can be the largest; those are compared exactly.
    """
    left, right = np.asarray(left, dtype=np.float64), np.asarray(right, dtype=np.float64)
    unit = np.asarray(q, dtype=np.float64) / np.linalg.norm(q)
    ls = left / np.linalg.norm(left, axis=-1, keepdims=True)
    rs = right / np.linalg.norm(right, axis=-1, keepdims=True)
    w = np.array(
        [[abs(float(_float_product(_float_product(a, unit), b)[0])) for b in rs] for a in ls]
    )
    u = normalize(q)
    best: list[Mp] = []
    for i, j in zip(*np.nonzero(w >= w.max() - 1e-9), strict=True):
        p = _product(_product(normalize(left[i]), u), normalize(right[j]))
        if not best or abs(p[0]) > abs(best[0]):
            best = p
    return canonical(best)


def _float_product(p: Any, q: Any) -> Any:
    """The Hamilton product in float64, to rank candidates only."""
    pw, px, py, pz = p
    qw, qx, qy, qz = q
    return np.array(
        [
            pw * qw - px * qx - py * qy - pz * qz,
            pw * qx + px * qw + py * qz - pz * qy,
            pw * qy - px * qz + py * qw + pz * qx,
            pw * qz + px * qy - py * qx + pz * qw,
        ]
    )


# ---------------------------------------------------------------- estimation


def _canonical(q: Sequence[Mp]) -> list[Mp]:
    lead = next((c for c in q if c != 0), mpmath.mpf(1))
    return [-c for c in q] if lead < 0 else list(q)


@at_high_precision
def mean(q: Any, weights: Any) -> Mp:
    """The unit eigenvector (w ≥ 0) of the largest eigenvalue of Σ wᵢ q̂ᵢ q̂ᵢᵀ, from
    mpmath's symmetric eigensolver at 60 digits."""
    units = [normalize(item) for item in q]
    w = exact(weights)
    m = mpmath.matrix(4, 4)
    for wi, u in zip(w, units, strict=True):
        for i in range(4):
            for j in range(4):
                m[i, j] += wi * u[i] * u[j]
    values, vectors = mpmath.eigsy(m)
    k = max(range(4), key=lambda i: values[i])
    return _canonical([vectors[i, k] for i in range(4)])


@at_high_precision
def _kabsch(a: Any, b: Any, weights: Any) -> list[list[Mp]]:
    """R = U diag(1, 1, det U V) V of the SVD B = U S V of B = Σ w a bᵀ (Kabsch)."""
    a, b, w = exact(a), exact(b), exact(weights)
    big = mpmath.matrix(3, 3)
    for wi, ai, bi in zip(w, a, b, strict=True):
        for i in range(3):
            for j in range(3):
                big[i, j] += wi * ai[i] * bi[j]
    u, _, v = mpmath.svd_r(big)
    d = mpmath.det(u * v)
    r = u * mpmath.diag([1, 1, d]) * v
    return [[r[i, j] for j in range(3)] for i in range(3)]


@at_high_precision
def align_vectors(a: Any, b: Any, weights: Any) -> Mp:
    """The quaternion (w ≥ 0) of Kabsch's rotation: SVD, not Davenport's matrix."""
    return _canonical(from_matrix(_kabsch(a, b, weights)))


@at_high_precision
def align_vectors_rssd(a: Any, b: Any, weights: Any) -> Mp:
    """√(Σ w ‖a − R b‖²) for Kabsch's R."""
    r = _kabsch(a, b, weights)
    total = mpmath.mpf(0)
    for wi, ai, bi in zip(exact(weights), exact(a), exact(b), strict=True):
        rb = [mpmath.fsum(r[i][j] * bi[j] for j in range(3)) for i in range(3)]
        total += wi * mpmath.fsum((ai[i] - rb[i]) ** 2 for i in range(3))
    return mpmath.sqrt(total)


# ---------------------------------------------------------------- dual: screws, exponential coordinates
# A motion is its rotation (a unit quaternion) and its translation t, read from
# r + ε d as 2 vec(d r̄) / ‖r‖²; the exponential map is the 4x4 matrix
# exponential of [S ρ; 0 0] (mpmath.expm); the screw is Chasles' construction
# (the point p ⟂ l of the axis solves (I − R) p = t − (t·l) l); sclerp is the
# literature's a (a⁻¹ b)ᵗ, the power of the relative motion taken on its screw
# (angle and pitch times t), through dual-quaternion products.


def _motion(dq: Sequence[Mp]) -> tuple[list[Mp], list[Mp]]:
    """The rotation r̂ and the translation of a motion (see the rigid motions below)."""
    return _dual_unit(dq)[0], _dual_translation(dq)


def _dual_product(a: Sequence[Mp], b: Sequence[Mp]) -> list[Mp]:
    real = _product(a[:4], b[:4])
    dual = [x + y for x, y in zip(_product(a[:4], b[4:]), _product(a[4:], b[:4]), strict=True)]
    return [*real, *dual]


def _skew(v: Sequence[Mp]) -> list[list[Mp]]:
    zero = mpmath.mpf(0)
    return [[zero, -v[2], v[1]], [v[2], zero, -v[0]], [-v[1], v[0], zero]]


@at_high_precision
def dual_from_exp_coords(xi: Any) -> Mp:
    """The rotation exp(φ/2) (from_rotvec) and the translation column of expm([S ρ; 0 0])."""
    xi = exact(xi)
    phi, rho = xi[:3], xi[3:]
    s = _skew(phi)
    tau = mpmath.matrix([[*s[i], rho[i]] for i in range(3)] + [[0, 0, 0, 0]])
    h = mpmath.expm(tau)
    return _dual_from_parts(from_rotvec(phi), [h[i, 3] for i in range(3)])


def _v_matrix(phi: Sequence[Mp]) -> Any:
    """V = I + (1 − cos θ)/θ² S + (θ − sin θ)/θ³ S² (the series where θ is tiny)."""
    theta = _length(phi)
    if theta < mpmath.mpf(10) ** -15:
        k1 = mpmath.mpf(1) / 2 - theta**2 / 24 + theta**4 / 720
        k2 = mpmath.mpf(1) / 6 - theta**2 / 120 + theta**4 / 5040
    else:
        k1 = (1 - mpmath.cos(theta)) / theta**2
        k2 = (theta - mpmath.sin(theta)) / theta**3
    s = mpmath.matrix(_skew(phi))
    return mpmath.eye(3) + k1 * s + k2 * s * s


@at_high_precision
def dual_to_exp_coords(dq: Any) -> Mp:
    """(to_rotvec(r), ρ) with V(φ) ρ = t solved (LU)."""
    r, t = _motion(exact(dq))
    phi = to_rotvec(r)
    rho = mpmath.lu_solve(_v_matrix(phi), mpmath.matrix(t))
    return [*phi, *(rho[i] for i in range(3))]


def _screw(r: Sequence[Mp], t: Sequence[Mp]) -> tuple[list[Mp], Mp, Mp, list[Mp]]:
    axis, angle = to_axis_angle(r)
    zero = [mpmath.mpf(0)] * 3
    if angle == 0:
        length = _length(t)
        if length == 0:
            return axis, angle, mpmath.mpf(0), zero
        return _scaled(t, 1 / length), angle, length, zero
    pitch = dot(t, axis)
    rotation = to_matrix(r)
    a = mpmath.matrix(3, 3)
    for i in range(3):
        for j in range(3):
            a[i, j] = (1 if i == j else 0) - rotation[i][j] + axis[i] * axis[j]
    p = mpmath.lu_solve(a, mpmath.matrix([t[i] - pitch * axis[i] for i in range(3)]))
    return axis, angle, pitch, cross([p[i] for i in range(3)], axis)


@at_high_precision
def dual_to_screw(dq: Any) -> tuple[Mp, Mp, Mp, Mp]:
    return _screw(*_motion(exact(dq)))


def _from_screw(axis: Sequence[Mp], angle: Mp, pitch: Mp, moment: Sequence[Mp]) -> list[Mp]:
    u = _unit(axis)
    m = [c - dot(moment, u) * ui for c, ui in zip(moment, u, strict=True)]
    p = cross(u, m)
    r = [mpmath.cos(angle / 2), *_scaled(u, mpmath.sin(angle / 2))]
    turned = _sandwich(r, p)
    return _dual_from_parts(r, [p[i] - turned[i] + pitch * u[i] for i in range(3)])


@at_high_precision
def dual_from_screw(axis: Any, angle: Any, pitch: Any, moment: Any) -> Mp:
    """The turn about the line through p = l × m⊥, then the shift by pitch along l."""
    return _from_screw(exact(axis), exact(angle), exact(pitch), exact(moment))


@at_high_precision
def dual_sclerp(a: Any, b: Any, t: Any) -> Mp:
    """a (a⁻¹ b)ᵗ: the relative motion a⁻¹ b (its sign with w ≥ 0) on its screw
    (l, θ, d, m), and a times the screw motion (l, t θ, t d, m)."""
    ua, ub = _dual_from_parts(*_motion(exact(a))), _dual_from_parts(*_motion(exact(b)))
    inverse = [*_conj(ua[:4]), *_conj(ua[4:])]
    relative = _dual_product(inverse, ub)
    if relative[0] < 0:
        relative = [-c for c in relative]
    axis, angle, pitch, moment = _screw(*_motion(relative))
    t = exact(t)
    return _dual_product(ua, _from_screw(axis, t * angle, t * pitch, moment))


# ---------------------------------------------------------------- dual: blend and mean
# quaternio.dual.blend and quaternio.dual.mean, as dual_blend and dual_mean,
# with the unit form and translation of the rigid motions below.


@at_high_precision
def dual_blend(dqs: Any, weights: Any) -> Mp:
    """Kavan et al.'s linear blending: the unit form of Σ wᵢ sᵢ dqᵢ, the motions as
    given and sᵢ the sign of r₀ · rᵢ (+1 for 0)."""
    units = [list(item) for item in exact(dqs)]
    w = exact(weights)
    total = [mpmath.mpf(0)] * 8
    for wi, u in zip(w, units, strict=True):
        s = -1 if dot(units[0][:4], u[:4]) < 0 else 1
        total = [t + s * wi * c for t, c in zip(total, u, strict=True)]
    r_hat, d_hat = _dual_unit(total)
    return [*r_hat, *d_hat]


@at_high_precision
def dual_mean(dq: Any, weights: Any) -> Mp:
    """The chordal L2 mean rotation m (mean()) and the weighted mean translation
    t = Σ wᵢ tᵢ / Σ wᵢ, as the unit dual quaternion m + ε ½ (0, t) m."""
    items = exact(dq)
    w = exact(weights)
    m = mean([item[:4] for item in items], weights)
    t = [mpmath.mpf(0)] * 3
    for wi, item in zip(w, items, strict=True):
        t = [a + wi * b for a, b in zip(t, _dual_translation(item), strict=True)]
    return _dual_from_parts(m, _scaled(t, 1 / mpmath.fsum(w)))


# ---------------------------------------------------------------- dual: rigid motions
# A dual quaternion (8 numbers) is r + ε d with ε² = 0: products of dual numbers
# whose coefficients are quaternions (Hamilton products from the basis table).
# The motion it stands for is that of its unit form r̂ + ε d̂, r̂ = r / ‖r‖ and
# d̂ = d / ‖r‖ less its part along r̂: the rotation r̂ and t = 2 d̂ r̂⁻¹ (a pure
# quaternion for a unit dual quaternion, whose r̂ · d̂ = 0).


def _dual_unit(dq: Sequence[Mp]) -> tuple[list[Mp], list[Mp]]:
    r, d = list(dq[:4]), list(dq[4:])
    n = mpmath.sqrt(_norm2(r))
    r_hat, d_n = _scaled(r, 1 / n), _scaled(d, 1 / n)
    along = dot(r_hat, d_n)
    return r_hat, [c - along * u for c, u in zip(d_n, r_hat, strict=True)]


def _dual_translation(dq: Sequence[Mp]) -> list[Mp]:
    r_hat, d_hat = _dual_unit(dq)
    t = _scaled(_product(d_hat, _inverse(r_hat)), 2)
    return t[1:]  # t[0] is 0: r̂ · d̂ = 0


def _dual_from_parts(r: Sequence[Mp], t: Sequence[Mp]) -> list[Mp]:
    """r + ε ½ (0, t) r."""
    return [*r, *_scaled(_product([mpmath.mpf(0), *t], r), mpmath.mpf(1) / 2)]


@at_high_precision
def dual_from_rotation_translation(q: Any, t: Any) -> Mp:
    return _dual_from_parts(normalize(q), exact(t))


@at_high_precision
def dual_to_rotation_translation(dq: Any) -> tuple[Mp, Mp]:
    dq = exact(dq)
    return normalize(dq[:4]), _dual_translation(dq)


@at_high_precision
def dual_mul(a: Any, b: Any) -> Mp:
    """(a_r + ε a_d)(b_r + ε b_d), ε² = 0."""
    return _dual_product(exact(a), exact(b))


@at_high_precision
def dual_conj(dq: Any) -> Mp:
    dq = exact(dq)
    return [*_conj(dq[:4]), *_conj(dq[4:])]


@at_high_precision
def dual_inv(dq: Any) -> Mp:
    """The x with dq x = 1: x_r = r⁻¹ and r x_d + d x_r = 0, so x_d = −r⁻¹ d r⁻¹."""
    dq = exact(dq)
    ri = _inverse(dq[:4])
    return [*ri, *(-c for c in _product(_product(ri, dq[4:]), ri))]


@at_high_precision
def dual_normalize(dq: Any) -> Mp:
    r_hat, d_hat = _dual_unit(exact(dq))
    return [*r_hat, *d_hat]


@at_high_precision
def dual_transform(dq: Any, points: Any) -> Mp:
    """r̂ p r̂⁻¹ + t."""
    dq = exact(dq)
    rotated = _sandwich(_dual_unit(dq)[0], exact(points))
    return [x + y for x, y in zip(rotated, _dual_translation(dq), strict=True)]


@at_high_precision
def dual_to_homogeneous(dq: Any) -> Mp:
    dq = exact(dq)
    return to_homogeneous(_dual_unit(dq)[0], _dual_translation(dq))


@at_high_precision
def dual_from_homogeneous(h: Any) -> Mp:
    """The rotation nearest to the 3x3 block (w ≥ 0) and the last column's translation."""
    h = exact(h)
    return _dual_from_parts(from_matrix(h), [row[3] for row in h[:3]])
