// Scalar kernels: the mathematics of quaternio, each written once for one
// quaternion and generic over float and double.
//
// Rules for this file (see docs/architecture.md):
//  * no Python.h, no NumPy: plain C++17 on plain values, so the math can be read
//    (and tested) without the gufunc machinery around it;
//  * every kernel that is registered as a gufunc has the form
//        void name(const In&... inputs, Out&... outputs)
//    inputs first, outputs last; gufunc.hpp derives the loop from that signature;
//  * kernels never raise or report errors: degenerate input gives NaN and sets
//    the IEEE flags, which NumPy reports according to np.errstate.
//
// Conventions: a quaternion is (w, x, y, z) = w + xi + yj + zk, Hamilton's rules
// (i^2 = j^2 = k^2 = ijk = -1). Matrices act on column vectors, rotations are
// active and right-handed.
#pragma once

#include <cfenv>
#include <cmath>
#include <limits>

namespace qio {

template <class T> struct Quat { T w, x, y, z; };
template <class T> struct Vec3 { T x, y, z; };
template <class T> struct Mat3 { T m[3][3]; };  // m[row][col]
template <class T> struct Mat4 { T m[4][4]; };  // m[row][col]

// ---------------------------------------------------------------- helpers

template <class T> inline T dot(const Vec3<T>& a, const Vec3<T>& b)
{
    return a.x * b.x + a.y * b.y + a.z * b.z;
}

template <class T> inline Vec3<T> cross(const Vec3<T>& a, const Vec3<T>& b)
{
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

template <class T> inline Vec3<T> scale(const Vec3<T>& a, T s) { return {a.x * s, a.y * s, a.z * s}; }
template <class T> inline Vec3<T> add(const Vec3<T>& a, const Vec3<T>& b)
{
    return {a.x + b.x, a.y + b.y, a.z + b.z};
}
template <class T> inline Vec3<T> vector_part(const Quat<T>& q) { return {q.x, q.y, q.z}; }

template <class T> inline T sum_of_squares(const Quat<T>& q)
{
    return q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z;
}

// The invalid-operation flag, raised on purpose where a result is undefined but
// no arithmetic would raise it by itself (e.g. the axis of the zero quaternion).
template <class T> inline T undefined()
{
    std::feraiseexcept(FE_INVALID);
    return std::numeric_limits<T>::quiet_NaN();
}

template <class T> inline T max_abs(const Quat<T>& q)
{
    return std::fmax(std::fmax(std::fabs(q.w), std::fabs(q.x)), std::fmax(std::fabs(q.y), std::fabs(q.z)));
}
template <class T> inline T max_abs(const Vec3<T>& v)
{
    return std::fmax(std::fmax(std::fabs(v.x), std::fabs(v.y)), std::fabs(v.z));
}

template <class T> constexpr T power_of_two(int e)
{
    T r = 1;
    for (; e > 0; --e) r *= 2;
    for (; e < 0; ++e) r /= 2;
    return r;
}

// Components whose largest magnitude m lies in [2^(emin/2), 2^(emax/2 - 2))
// (about 1e-154 to 3e153 in double, 1e-19 to 5e18 in float) can be squared and
// summed without overflow, and without underflow that would matter to the sum.
// The test is made with quiet comparisons, before any squaring, so that it raises
// no flag of its own.
template <class T> inline bool squares_safely(T m)
{
    constexpr T low = power_of_two<T>(std::numeric_limits<T>::min_exponent / 2);
    constexpr T high = power_of_two<T>(std::numeric_limits<T>::max_exponent / 2 - 2);
    return std::isgreaterequal(m, low) && std::isless(m, high);
}

// v * 2^-e (v a Quat or Vec3), with e the exponent of v's largest component when
// that is outside the safe range above, else v itself and e = 0. Multiplying by
// a power of two is exact, so no rounding is added; the common path costs a max
// and a compare. Zero, infinite and NaN values come back unchanged with e = 0, so
// that the IEEE arithmetic after them produces the NaN and the flags NumPy reports.
template <class T> inline bool needs_rescaling(T m, int& e)
{
    e = 0;
    if (squares_safely(m) || m == T(0) || !std::isfinite(m)) return false;
    e = std::ilogb(m);
    return true;
}
template <class T> inline Quat<T> rescaled(const Quat<T>& q, int& e)
{
    if (!needs_rescaling(max_abs(q), e)) return q;
    return {std::ldexp(q.w, -e), std::ldexp(q.x, -e), std::ldexp(q.y, -e), std::ldexp(q.z, -e)};
}
template <class T> inline Vec3<T> rescaled(const Vec3<T>& v, int& e)
{
    if (!needs_rescaling(max_abs(v), e)) return v;
    return {std::ldexp(v.x, -e), std::ldexp(v.y, -e), std::ldexp(v.z, -e)};
}

// ||q||^2 of q or of a power-of-two rescaled copy, which then replaces q. Every
// kernel that needs only the direction q / ||q|| (normalize, rotate, to_matrix,
// ...) uses this: rescaling does not change the direction.
template <class T> inline T direction_norm2(Quat<T>& q)
{
    int e;
    q = rescaled(q, e);
    return sum_of_squares(q);
}

// The same for a 3-vector: the length of the copy 2^-e v that replaces v.
template <class T> inline T direction_length(Vec3<T>& v, int& e)
{
    v = rescaled(v, e);
    return std::sqrt(dot(v, v));
}

// The unit axis of an axis-angle pair. A zero axis is accepted only with a zero
// angle, where every axis describes the same (identity) rotation. A zero axis
// with a non-zero angle, or an infinite one, has no direction: NaN with the
// invalid flag. A NaN axis or angle gives NaN quietly, as NaN arithmetic does.
template <class T> inline Vec3<T> unit_axis(const Vec3<T>& axis, T angle)
{
    Vec3<T> a = axis;
    int e;
    const T n = direction_length(a, e);
    if (std::isfinite(n) && n != T(0)) return {a.x / n, a.y / n, a.z / n};
    if (n == T(0) && angle == T(0)) return {T(0), T(0), T(0)};
    const T nan = std::isnan(n) ? n : std::isnan(angle) ? angle : undefined<T>();
    return {nan, nan, nan};
}

// ---------------------------------------------------------------- algebra

// Hamilton product p q = [s1 s2 - u1.u2] + [s1 u2 + s2 u1 + u1 x u2].
template <class T> inline void mul(const Quat<T>& p, const Quat<T>& q, Quat<T>& r)
{
    r.w = p.w * q.w - p.x * q.x - p.y * q.y - p.z * q.z;
    r.x = p.w * q.x + q.w * p.x + (p.y * q.z - p.z * q.y);
    r.y = p.w * q.y + q.w * p.y + (p.z * q.x - p.x * q.z);
    r.z = p.w * q.z + q.w * p.z + (p.x * q.y - p.y * q.x);
}

// Conjugate (s, -u).
template <class T> inline void conj(const Quat<T>& q, Quat<T>& r)
{
    r = {q.w, -q.x, -q.y, -q.z};
}

// ||q|| = sqrt(w^2 + x^2 + y^2 + z^2), exact to rounding for any finite q.
template <class T> inline void norm(const Quat<T>& q, T& r)
{
    int e;
    const Quat<T> s = rescaled(q, e);
    const T n = std::sqrt(sum_of_squares(s));
    r = e == 0 ? n : std::ldexp(n, e);
}

// q / ||q||. The zero quaternion gives 0/0 = NaN (invalid).
template <class T> inline void normalize(const Quat<T>& q, Quat<T>& r)
{
    Quat<T> s = q;
    const T n = std::sqrt(direction_norm2(s));
    r = {s.w / n, s.x / n, s.y / n, s.z / n};
}

// q^-1 = conj(q) / ||q||^2. The zero quaternion gives 0/0 = NaN (invalid).
template <class T> inline void inv(const Quat<T>& q, Quat<T>& r)
{
    // With q = 2^e s: conj(q) / ||q||^2 = 2^-e conj(s) / ||s||^2.
    int e;
    const Quat<T> s = rescaled(q, e);
    const T n2 = sum_of_squares(s);
    r = {s.w / n2, -s.x / n2, -s.y / n2, -s.z / n2};
    if (e != 0) r = {std::ldexp(r.w, -e), std::ldexp(r.x, -e), std::ldexp(r.y, -e), std::ldexp(r.z, -e)};
}

// ---------------------------------------------------------------- rotation

// q v q^-1 for any non-zero q. With q normalized to (w, u) and t = u x v, the
// sandwich product expands to v' = v + 2 (w t + u x t), which is 15
// multiplications instead of two Hamilton products, and equals R(q / ||q||) v.
// Normalizing first (rather than dividing by ||q||^2 at the end) keeps every
// intermediate the size of v, so no q of any magnitude over- or underflows.
template <class T> inline void rotate(const Quat<T>& q, const Vec3<T>& v, Vec3<T>& r)
{
    Quat<T> unit;
    normalize(q, unit);
    const Vec3<T> u = vector_part(unit);
    const Vec3<T> t = cross(u, v);
    r = add(v, scale(add(scale(t, unit.w), cross(u, t)), T(2)));
}

// Rodrigues' formula, straight from the vectors (no quaternion):
//   v' = cos(a) v + (1 - cos(a)) (v.u) u + sin(a) (u x v).
// 1 - cos(a) is evaluated as 2 sin^2(a/2): the same number without the
// cancellation that loses all its digits for small angles.
template <class T> inline void rodrigues(const Vec3<T>& v, const Vec3<T>& axis, const T& angle, Vec3<T>& r)
{
    const Vec3<T> u = unit_axis(axis, angle);
    const T c = std::cos(angle);
    const T s = std::sin(angle);
    const T h = std::sin(angle / T(2));
    const T one_minus_c = T(2) * h * h;
    r = add(add(scale(v, c), scale(u, one_minus_c * dot(v, u))), scale(cross(u, v), s));
}

// Spherical linear interpolation between the rotations p and q:
//   slerp(a, b, t) = [sin((1 - t) W) a + sin(t W) b] / sin W
// with a = p / ||p||, b = +-q / ||q|| (the sign that puts b on the same side as a,
// so the path is the shorter of the two arcs between the rotations) and W the
// angle between a and b as 4-vectors. W = 2 atan2(||a - b||, ||a + b||) keeps
// full accuracy for nearly equal rotations, where acos(a.b) does not. For
// a = b (W = 0) the weights tend to 1 - t and t. t outside [0, 1] extrapolates
// along the same great circle.
template <class T> inline void slerp(const Quat<T>& p, const Quat<T>& q, const T& t, Quat<T>& r)
{
    Quat<T> a, b;
    normalize(p, a);
    normalize(q, b);
    if (std::signbit(a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z)) b = {-b.w, -b.x, -b.y, -b.z};
    const Quat<T> d = {a.w - b.w, a.x - b.x, a.y - b.y, a.z - b.z};
    const Quat<T> s = {a.w + b.w, a.x + b.x, a.y + b.y, a.z + b.z};
    const T omega = T(2) * std::atan2(std::sqrt(sum_of_squares(d)), std::sqrt(sum_of_squares(s)));
    const T sin_omega = std::sin(omega);
    T ka = T(1) - t, kb = t;
    if (sin_omega != T(0)) {
        ka = std::sin((T(1) - t) * omega) / sin_omega;
        kb = std::sin(t * omega) / sin_omega;
    }
    r = {ka * a.w + kb * b.w, ka * a.x + kb * b.x, ka * a.y + kb * b.y, ka * a.z + kb * b.z};
}

// ---------------------------------------------------------------- conversions

// q = (cos(a/2), sin(a/2) u) with u = axis / ||axis||; all NaN when u is.
template <class T> inline void from_axis_angle(const Vec3<T>& axis, const T& angle, Quat<T>& r)
{
    const Vec3<T> u = unit_axis(axis, angle);
    const T half = angle / T(2);
    const T s = std::sin(half);
    r = {std::isnan(u.x) ? u.x : std::cos(half), u.x * s, u.y * s, u.z * s};
}

// The inverse of from_axis_angle with the angle in [0, pi]: q and -q are the same
// rotation, so the sign of w is folded into the axis. The angle comes from atan2,
// not acos(w), which keeps full accuracy near 0 and pi and needs no unit q.
// q is rescaled as a whole (so nothing overflows) and its vector part on its own
// (so a rotation by 1e-200 keeps its angle). The identity has no axis; it gets
// (1, 0, 0). The zero quaternion and infinite components are not a rotation: NaN
// with the invalid flag. NaN components give NaN quietly.
template <class T> inline void to_axis_angle(const Quat<T>& q, Vec3<T>& axis, T& angle)
{
    int e;
    const Quat<T> s = rescaled(q, e);
    Vec3<T> u = vector_part(s);
    int eu;
    const T n = direction_length(u, eu);  // of 2^-eu u
    if (!(std::isfinite(n) && std::isfinite(s.w)) || (n == T(0) && s.w == T(0))) {
        const T nan = (std::isnan(n) || std::isnan(s.w)) ? std::numeric_limits<T>::quiet_NaN() : undefined<T>();
        axis = {nan, nan, nan};
        angle = nan;
        return;
    }
    if (n == T(0)) {
        axis = {T(1), T(0), T(0)};
        angle = T(0);
        return;
    }
    angle = T(2) * std::atan2(eu == 0 ? n : std::ldexp(n, eu), std::fabs(s.w));
    const T k = std::signbit(s.w) ? -n : n;
    axis = {u.x / k, u.y / k, u.z / k};
}

// The rotation vector r = angle * unit axis (SciPy's rotvec, the exponential
// coordinates of robotics) to q = (cos(a/2), sin(a/2) r / a) with a = ||r||.
// sin(a/2) / a is evaluated as it reads, which is accurate to rounding for every
// a != 0 (sin is), and is 1/2 at a = 0. ||r|| is taken without overflow.
template <class T> inline void from_rotvec(const Vec3<T>& rotvec, Quat<T>& r)
{
    Vec3<T> u = rotvec;
    int e;
    const T n = direction_length(u, e);
    const T angle = e == 0 ? n : std::ldexp(n, e);
    const T half = angle / T(2);
    const T k = angle == T(0) ? T(0.5) : std::sin(half) / angle;
    r = {std::cos(half), rotvec.x * k, rotvec.y * k, rotvec.z * k};
}

// The inverse of from_rotvec: axis * angle of to_axis_angle, so the angle is in
// [0, pi] and the identity gives the zero vector.
template <class T> inline void to_rotvec(const Quat<T>& q, Vec3<T>& r)
{
    Vec3<T> axis;
    T angle;
    to_axis_angle(q, axis, angle);
    r = scale(axis, angle);
}

// The rotation matrix of q / ||q||, in the form the lecture writes H:
//   [w2+x2-y2-z2   2(xy-wz)      2(xz+wy)   ]
//   [2(xy+wz)      w2-x2+y2-z2   2(yz-wx)   ]  / ||q||^2
//   [2(xz-wy)      2(yz+wx)      w2-x2-y2+z2]
template <class T> inline Mat3<T> rotation_block(const Quat<T>& q)
{
    Quat<T> s = q;
    const T k = T(1) / direction_norm2(s);
    const T ww = s.w * s.w, xx = s.x * s.x, yy = s.y * s.y, zz = s.z * s.z;
    const T xy = s.x * s.y, xz = s.x * s.z, yz = s.y * s.z;
    const T wx = s.w * s.x, wy = s.w * s.y, wz = s.w * s.z;
    const T k2 = T(2) * k;
    return {{{(ww + xx - yy - zz) * k, (xy - wz) * k2, (xz + wy) * k2},
             {(xy + wz) * k2, (ww - xx + yy - zz) * k, (yz - wx) * k2},
             {(xz - wy) * k2, (yz + wx) * k2, (ww - xx - yy + zz) * k}}};
}

template <class T> inline void to_matrix(const Quat<T>& q, Mat3<T>& r) { r = rotation_block(q); }

// H = [R(q) t; 0 0 0 1], the homogeneous transform v' = R v + t.
template <class T> inline void to_homogeneous(const Quat<T>& q, const Vec3<T>& t, Mat4<T>& r)
{
    const Mat3<T> m = rotation_block(q);
    const T tt[3] = {t.x, t.y, t.z};
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) r.m[i][j] = m.m[i][j];
        r.m[i][3] = tt[i];
        r.m[3][i] = T(0);
    }
    r.m[3][3] = T(1);
}

// Rotation matrix -> unit quaternion with w >= 0, after Shepperd (1978) in the
// form of Markley (2008, J. Guidance 31(2), 440): each of the four vectors below
// is 4 q_k (w, x, y, z) for a rotation matrix, where q_k is w, x, y or z in turn.
// Using the one with the largest diagonal term (1 + trace, or 1 + 2 m_kk - trace)
// keeps the divisor at least 1/2 of its largest possible value, so no angle
// (including pi, where the trace formula divides by ~0) loses accuracy.
// For a matrix that is not orthogonal this is still a unit quaternion, close to
// the nearest rotation when the matrix is close to one; it is not a projection.
template <class T> inline void from_matrix(const Mat3<T>& a, Quat<T>& r)
{
    const auto& m = a.m;
    const T tr = m[0][0] + m[1][1] + m[2][2];
    Quat<T> q;
    // std::isless is a quiet comparison: NaN input must not raise a flag here.
    if (!std::isless(tr, m[0][0]) && !std::isless(tr, m[1][1]) && !std::isless(tr, m[2][2])) {
        q = {T(1) + tr, m[2][1] - m[1][2], m[0][2] - m[2][0], m[1][0] - m[0][1]};
    } else if (!std::isless(m[0][0], m[1][1]) && !std::isless(m[0][0], m[2][2])) {
        q = {m[2][1] - m[1][2], T(1) + m[0][0] - m[1][1] - m[2][2], m[0][1] + m[1][0], m[0][2] + m[2][0]};
    } else if (!std::isless(m[1][1], m[2][2])) {
        q = {m[0][2] - m[2][0], m[0][1] + m[1][0], T(1) - m[0][0] + m[1][1] - m[2][2], m[1][2] + m[2][1]};
    } else {
        q = {m[1][0] - m[0][1], m[0][2] + m[2][0], m[1][2] + m[2][1], T(1) - m[0][0] - m[1][1] + m[2][2]};
    }
    const T len = std::sqrt(direction_norm2(q));
    const T n = std::signbit(q.w) ? -len : len;
    r = {q.w / n, q.x / n, q.y / n, q.z / n};
}

// ---------------------------------------------------------------- layout

// Scalar-last (x, y, z, w), as SciPy, ROS, Unity, three.js and Eigen's coeffs()
// store it, to scalar-first (w, x, y, z), and back. The operand of from_xyzw is
// read in memory order, so its fields w, x, y, z hold the stored x, y, z, w.
template <class T> inline void from_xyzw(const Quat<T>& a, Quat<T>& r) { r = {a.z, a.w, a.x, a.y}; }
template <class T> inline void to_xyzw(const Quat<T>& q, Quat<T>& r) { r = {q.x, q.y, q.z, q.w}; }

}  // namespace qio
