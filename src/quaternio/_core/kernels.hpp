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
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>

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

// |x| as an unsigned integer of the same width. For non-negative floats the
// integer order of the bits is the numeric order, so the largest magnitude of a
// vector is an integer max: no floating-point comparison, hence no flag raised
// by NaN, and no call to fmax, which compilers do not inline.
template <class T> using Bits = std::conditional_t<sizeof(T) == 8, std::uint64_t, std::uint32_t>;
template <class T> inline Bits<T> magnitude(T x)
{
    static_assert(sizeof(Bits<T>) == sizeof(T));
    Bits<T> b;
    std::memcpy(&b, &x, sizeof b);
    return b & ~(Bits<T>(1) << (8 * sizeof(T) - 1));
}
// The same with NaN as 0 (NaN's bits lie above +inf's): as fmax does, a NaN
// component is passed over, so the others are still rescaled and the NaN then
// propagates quietly instead of beside an overflow.
template <class T> inline Bits<T> magnitude_or_zero(T x)
{
    const Bits<T> m = magnitude(x);
    return m > magnitude(std::numeric_limits<T>::infinity()) ? Bits<T>(0) : m;
}
// By value (std::max returns a reference, which compilers turn into a branch).
template <class B> inline B larger(B a, B b) { return a > b ? a : b; }
template <class T> inline Bits<T> max_magnitude(const Quat<T>& q)
{
    return larger(larger(magnitude_or_zero(q.w), magnitude_or_zero(q.x)),
                  larger(magnitude_or_zero(q.y), magnitude_or_zero(q.z)));
}
template <class T> inline Bits<T> max_magnitude(const Vec3<T>& v)
{
    return larger(larger(magnitude_or_zero(v.x), magnitude_or_zero(v.y)), magnitude_or_zero(v.z));
}

// Classification and order read from the bits (see magnitude), never from a
// floating-point comparison: these are quiet on NaN whatever instructions the
// compiler picks (a signaling compare, which vector code often uses, would
// raise the invalid flag for NaN input), and the compiler keeps them as integer
// selects instead of branches, so the loops around them have no branches.
template <class T> inline bool is_zero(T x) { return magnitude(x) == 0; }
template <class T> inline bool is_nan(T x) { return magnitude(x) > magnitude(std::numeric_limits<T>::infinity()); }
template <class T> inline bool is_finite(T x) { return magnitude(x) < magnitude(std::numeric_limits<T>::infinity()); }
// A signed integer in the order of the floats: the bits, negated for a negative
// float, -0 equal to +0. a < b iff order_key(a) < order_key(b) for non-NaN a, b
// (a NaN gets some key; callers whose result is NaN anyway need not care).
template <class T> inline std::make_signed_t<Bits<T>> order_key(T x)
{
    using Signed = std::make_signed_t<Bits<T>>;
    const Signed m = Signed(magnitude(x));
    return std::signbit(x) ? -m : m;
}

// 1 / n for a norm n >= 0, except that n = 0 gives 0/0 = NaN with the invalid
// flag, as q / ||q|| would, not 1/0 = inf with the divide-by-zero flag: a
// kernel that multiplies by a reciprocal reports what one that divides would.
template <class T> inline T reciprocal_of_norm(T n) { return (is_zero(n) ? T(0) : T(1)) / n; }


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
// Outside that range a vector is first multiplied by the power of two that
// brings m to [1, 2) (as hypot and frexp would), which is exact: the direction
// is unchanged and only components below 2^-1022 of m can lose digits. Zero,
// infinite and NaN values keep the factor 1, so the IEEE arithmetic after them
// produces the NaN and the flags NumPy reports. The factor is made from m's
// exponent bits with integer arithmetic and selects: no branch, no call, no
// floating-point comparison, so it raises no flag of its own and leaves the
// loops around it free of branches.
template <class T> struct Rescaling {
    T factor;  // what the vector was multiplied by
    T undo;    // 1 / factor, also a power of two
};
template <class T> inline T from_bits(Bits<T> b)
{
    T x;
    std::memcpy(&x, &b, sizeof x);
    return x;
}
template <class T> inline Rescaling<T> rescaling_for(Bits<T> m)
{
    constexpr int mantissa = std::numeric_limits<T>::digits - 1;                    // 52, 23
    constexpr Bits<T> top = Bits<T>(2 * std::numeric_limits<T>::max_exponent - 2);  // 2046, 254: twice the bias
    constexpr T low_value = power_of_two<T>(std::numeric_limits<T>::min_exponent / 2);
    constexpr T high_value = power_of_two<T>(std::numeric_limits<T>::max_exponent / 2 - 2);
    const Bits<T> low = magnitude(low_value), high = magnitude(high_value);
    const Bits<T> inf = magnitude(std::numeric_limits<T>::infinity());
    const bool outside = (m >= high && m < inf) || (m < low && m != 0);
    // m = 2^(E - bias) * 1.f with biased exponent E; 2^(bias - E) has biased
    // exponent top - E, kept within the normal range [1, top - 1] (E = 0 is a
    // subnormal m, E = top the last binade below infinity), and 1 / factor has
    // biased exponent top minus the factor's.
    const Bits<T> exponent = m >> mantissa;
    const Bits<T> e = exponent >= top ? Bits<T>(1) : exponent == 0 ? top - 1 : top - exponent;
    const T factor = from_bits<T>(e << mantissa), undo = from_bits<T>((top - e) << mantissa);
    return {outside ? factor : T(1), outside ? undo : T(1)};
}
template <class T> inline Quat<T> rescaled(const Quat<T>& q, Rescaling<T>& r)
{
    r = rescaling_for<T>(max_magnitude(q));
    return {q.w * r.factor, q.x * r.factor, q.y * r.factor, q.z * r.factor};
}
template <class T> inline Vec3<T> rescaled(const Vec3<T>& v, Rescaling<T>& r)
{
    r = rescaling_for<T>(max_magnitude(v));
    return scale(v, r.factor);
}

// ||q||^2 of q or of a power-of-two rescaled copy, which then replaces q. Every
// kernel that needs only the direction q / ||q|| (normalize, rotate, to_matrix,
// ...) uses this: rescaling does not change the direction.
template <class T> inline T direction_norm2(Quat<T>& q)
{
    Rescaling<T> r;
    q = rescaled(q, r);
    return sum_of_squares(q);
}

// The same for a 3-vector: the length of the copy that replaces v; v's own
// length is that times r.undo.
template <class T> inline T direction_length(Vec3<T>& v, Rescaling<T>& r)
{
    v = rescaled(v, r);
    return std::sqrt(dot(v, v));
}

// The unit axis of an axis-angle pair. A zero axis is accepted only with a zero
// angle, where every axis describes the same (identity) rotation. A zero axis
// with a non-zero angle, or an infinite one, has no direction: NaN with the
// invalid flag. A NaN axis or angle gives NaN quietly, as NaN arithmetic does.
template <class T> inline Vec3<T> unit_axis(const Vec3<T>& axis, T angle)
{
    Vec3<T> a = axis;
    Rescaling<T> scaling;
    const T n = direction_length(a, scaling);
    if (is_finite(n) && !is_zero(n)) return scale(a, T(1) / n);
    if (is_zero(n) && is_zero(angle)) return {T(0), T(0), T(0)};
    const T nan = is_nan(n) ? n : is_nan(angle) ? angle : undefined<T>();
    return {nan, nan, nan};
}

// sin x and cos x in one call where the C library has one: glibc's sincos does
// the argument reduction once, which makes the pair about a third cheaper.
inline void sin_cos(double x, double& s, double& c)
{
#if defined(__GLIBC__)
    ::sincos(x, &s, &c);
#else
    s = std::sin(x), c = std::cos(x);
#endif
}
inline void sin_cos(float x, float& s, float& c)
{
#if defined(__GLIBC__)
    ::sincosf(x, &s, &c);
#else
    s = std::sin(x), c = std::cos(x);
#endif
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
    Rescaling<T> scaling;
    const Quat<T> s = rescaled(q, scaling);
    r = std::sqrt(sum_of_squares(s)) * scaling.undo;
}

// q / ||q||, as q * (1 / ||q||): one division instead of four (the divider is
// the bottleneck of this loop), for at most one more rounding. The zero
// quaternion gives NaN (invalid).
template <class T> inline void normalize(const Quat<T>& q, Quat<T>& r)
{
    Quat<T> s = q;
    const T k = reciprocal_of_norm(std::sqrt(direction_norm2(s)));
    r = {s.w * k, s.x * k, s.y * k, s.z * k};
}

// q^-1 = conj(q) / ||q||^2. The zero quaternion gives NaN (invalid).
template <class T> inline void inv(const Quat<T>& q, Quat<T>& r)
{
    // With s = c q: conj(q) / ||q||^2 = c conj(s) / ||s||^2.
    Rescaling<T> scaling;
    const Quat<T> s = rescaled(q, scaling);
    const T k = reciprocal_of_norm(sum_of_squares(s));  // one division, as in normalize
    r = {(s.w * k) * scaling.factor, (-s.x * k) * scaling.factor, (-s.y * k) * scaling.factor,
         (-s.z * k) * scaling.factor};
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
    T s, c;
    sin_cos(angle, s, c);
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
    if (!is_zero(sin_omega)) {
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
    T s, c;
    sin_cos(half, s, c);
    r = {is_nan(u.x) ? u.x : c, u.x * s, u.y * s, u.z * s};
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
    Rescaling<T> scaling, scaling_u;
    const Quat<T> s = rescaled(q, scaling);
    Vec3<T> u = vector_part(s);
    const T n = direction_length(u, scaling_u);  // of u rescaled again
    if (!(is_finite(n) && is_finite(s.w)) || (is_zero(n) && is_zero(s.w))) {
        const T nan = (is_nan(n) || is_nan(s.w)) ? std::numeric_limits<T>::quiet_NaN() : undefined<T>();
        axis = {nan, nan, nan};
        angle = nan;
        return;
    }
    if (is_zero(n)) {
        axis = {T(1), T(0), T(0)};
        angle = T(0);
        return;
    }
    angle = T(2) * std::atan2(n * scaling_u.undo, std::fabs(s.w));
    const T k = std::signbit(s.w) ? -n : n;
    axis = scale(u, T(1) / k);
}

// The rotation vector r = angle * unit axis (SciPy's rotvec, the exponential
// coordinates of robotics) to q = (cos(a/2), sin(a/2) r / a) with a = ||r||.
// sin(a/2) / a is evaluated as it reads, which is accurate to rounding for every
// a != 0 (sin is), and is 1/2 at a = 0. ||r|| is taken without overflow.
template <class T> inline void from_rotvec(const Vec3<T>& rotvec, Quat<T>& r)
{
    Vec3<T> u = rotvec;
    Rescaling<T> scaling;
    const T angle = direction_length(u, scaling) * scaling.undo;
    const T half = angle / T(2);
    T s, c;
    sin_cos(half, s, c);
    const T k = is_zero(angle) ? T(0.5) : s / angle;
    r = {c, rotvec.x * k, rotvec.y * k, rotvec.z * k};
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
    // The six off-diagonal combinations and four diagonal terms, all computed,
    // then one candidate selected, by comparing order keys: no branch and no
    // floating-point comparison, so NaN input raises no flag here (and every
    // candidate uses all six off-diagonal entries, so NaN anywhere gives NaN).
    const T a0 = m[2][1] - m[1][2], a1 = m[0][2] - m[2][0], a2 = m[1][0] - m[0][1];
    const T s0 = m[0][1] + m[1][0], s1 = m[0][2] + m[2][0], s2 = m[1][2] + m[2][1];
    const T t0 = T(1) + tr, t1 = T(1) + m[0][0] - m[1][1] - m[2][2];
    const T t2 = T(1) - m[0][0] + m[1][1] - m[2][2], t3 = T(1) - m[0][0] - m[1][1] + m[2][2];
    const auto kt = order_key(tr), k0 = order_key(m[0][0]), k1 = order_key(m[1][1]), k2 = order_key(m[2][2]);
    const bool use_trace = kt >= k0 && kt >= k1 && kt >= k2;
    const bool use_x = k0 >= k1 && k0 >= k2;
    const bool use_y = k1 >= k2;
    const Quat<T> q = use_trace ? Quat<T>{t0, a0, a1, a2}
                      : use_x   ? Quat<T>{a0, t1, s0, s1}
                      : use_y   ? Quat<T>{a1, s0, t2, s2}
                                : Quat<T>{a2, s1, s2, t3};
    Quat<T> unit = q;
    const T len = std::sqrt(direction_norm2(unit));
    const T k = std::copysign(reciprocal_of_norm(len), unit.w);
    r = {unit.w * k, unit.x * k, unit.y * k, unit.z * k};
}

// ---------------------------------------------------------------- layout

// Scalar-last (x, y, z, w), as SciPy, ROS, Unity, three.js and Eigen's coeffs()
// store it, to scalar-first (w, x, y, z), and back. The operand of from_xyzw is
// read in memory order, so its fields w, x, y, z hold the stored x, y, z, w.
template <class T> inline void from_xyzw(const Quat<T>& a, Quat<T>& r) { r = {a.z, a.w, a.x, a.y}; }
template <class T> inline void to_xyzw(const Quat<T>& q, Quat<T>& r) { r = {q.x, q.y, q.z, q.w}; }

}  // namespace qio
