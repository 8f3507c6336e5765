// Kernels of the conversions family: axis-angle, rotation vectors, 3x3 and 4x4
// matrices, modified Rodrigues parameters, scalar-last storage (gufunc table: conversions.cpp; Python:
// quaternio._conversions; tests: tests/test_conversions.py).
#pragma once

#include "algebra.hpp"  // canonical, for to_mrp
#include "common.hpp"

namespace qio {


// q = (cos(a/2), sin(a/2) u) with u = axis / ||axis||; all NaN when u is.
template <class T> inline void from_axis_angle(const Vec3<T>& axis, const T& angle, Quat<T>& r)
{
    r = versor(unit_axis(axis, angle), angle);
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
    Vec3<T> u = vector_part(q);  // from q, not s: see polar (algebra.hpp)
    const T n = direction_length(u, scaling_u);
    if constexpr (std::is_floating_point_v<T>) {
        if (!(is_finite(n) && is_finite(s.w)) || (is_zero(n) && is_zero(s.w))) {
            const T nan = (is_nan(n) || is_nan(s.w)) ? std::numeric_limits<T>::quiet_NaN() : undefined<T>();
            axis = {nan, nan, nan};
            angle = nan;
            return;
        }
    }
#if QIO_HAS_LANES
    else {
        // Lanes do not rescale u, which q's range check does not cover: a block
        // with a vector part that would be rescaled, or with the zero quaternion,
        // runs one lane at a time.
        using S = typename LaneInfo<T>::Scalar;
        constexpr int W = LaneInfo<T>::width;
        if (!in_safe_range<S, W>(vector_part(q)) || !none_zero<S, W>(max_magnitude_bits(q))) {
            for (int i = 0; i < W; ++i) {
                Vec3<S> a;
                S t;
                to_axis_angle<S>(lane(q, i), a, t);
                set_lane(axis, i, a);
                set_lane(angle, i, t);
            }
            return;
        }
    }
#endif
    // The identity has no axis: (1, 0, 0), and atan2(0, |w|) = 0.
    const auto identity = is_zero(n);
    angle = T(2) * atan2(n * relative_scale(scaling_u, scaling), trig::absolute(s.w));
    const T k = select(identity, T(1), select(trig::negative(s.w), -n, n));
    axis = select(identity, Vec3<T>{T(1), T(0), T(0)}, scale(u, T(1) / k));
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
    // Both sides of a select are evaluated: divide by 1, not 0, where the
    // result is not used, so the identity raises no flag.
    const auto identity = is_zero(angle);
    const T k = select(identity, T(0.5), s / select(identity, T(1), angle));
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
    // 0/0 for the zero quaternion: NaN with the invalid flag alone, as normalize.
    const T k = reciprocal_of_norm(direction_norm2(s));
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
// `one` is the matrix's scale: 1 for a rotation, c for c times a rotation (the
// four vectors are then c times 4 q_k q). The vectors are the rows of
// Bar-Itzhack's K plus c I (see nearest_rotation).
template <class T> inline Quat<T> shepperd(const Mat3<T>& a, T one)
{
    const auto& m = a.m;
    const T tr = m[0][0] + m[1][1] + m[2][2];
    // The six off-diagonal combinations and four diagonal terms, all computed,
    // then one candidate selected, by comparing order keys: no branch and no
    // floating-point comparison, so NaN input raises no flag here (and every
    // candidate uses all six off-diagonal entries, so NaN anywhere gives NaN).
    const T a0 = m[2][1] - m[1][2], a1 = m[0][2] - m[2][0], a2 = m[1][0] - m[0][1];
    const T s0 = m[0][1] + m[1][0], s1 = m[0][2] + m[2][0], s2 = m[1][2] + m[2][1];
    const T t0 = one + tr, t1 = one + m[0][0] - m[1][1] - m[2][2];
    const T t2 = one - m[0][0] + m[1][1] - m[2][2], t3 = one - m[0][0] - m[1][1] + m[2][2];
    const auto kt = order_key(tr), k0 = order_key(m[0][0]), k1 = order_key(m[1][1]), k2 = order_key(m[2][2]);
    const bool use_trace = kt >= k0 && kt >= k1 && kt >= k2;
    const bool use_x = k0 >= k1 && k0 >= k2;
    const bool use_y = k1 >= k2;
    const Quat<T> candidates[4] = {{t0, a0, a1, a2}, {a0, t1, s0, s1}, {a1, s0, t2, s2}, {a2, s1, s2, t3}};
    const Quat<T> q = choose(select(use_trace, 0, select(use_x, 1, select(use_y, 2, 3))), candidates);
    Quat<T> unit = q;
    const T len = sqrt(direction_norm2(unit));
    // An infinite candidate (from infinite input) has no direction: NaN in
    // every component, w included (1 / inf = 0 would make w zero).
    const T k = select(is_finite(len), std::copysign(reciprocal_of_norm(len), unit.w),
                       std::numeric_limits<T>::quiet_NaN());
    return {unit.w * k, unit.x * k, unit.y * k, unit.z * k};
}

// How far a matrix may be from a rotation for from_matrix to read it as it
// is: the sum of |r1.r1 - 1|, |r2.r2 - 1|, |r1.r2| and |r0 - r1 x r2| (rows r0,
// r1, r2; the last summed over its components). float64: SciPy's 1e-12 (about
// 4500 eps), which Shepperd's formula turns into an error of that order against
// the nearest rotation. float32: 2^-18, 32 eps: the float32 roundings of
// rotation matrices measured lie within 12 eps, while SciPy's ratio to eps
// would admit errors of 5e-4.
template <class T> constexpr T rotation_tolerance()
{
    return std::is_same_v<T, float> ? power_of_two<T>(-18) : T(1e-12);
}

#if defined(__GNUC__) || defined(__clang__)
#define QIO_RARE_PATH __attribute__((noinline, cold))
#else
#define QIO_RARE_PATH
#endif

// The unit quaternion, w >= 0, of the rotation nearest to a matrix a that is
// not one; all NaN with the invalid flag if det a <= 0 (a reflection, or a
// singular matrix, or one whose determinant underflows even after the
// rescaling below), which is not a rotation; Shepperd's formula on a itself
// (NaN, quietly for NaN) if an entry is not finite.
//
// The nearest rotation in the Frobenius norm, for det a > 0, is the orthogonal
// polar factor U V^T of a = U S V^T (which SciPy computes by SVD), also the
// rotation of Bar-Itzhack's optimal quaternion. Here it comes from Newton's
// iteration with Frobenius-norm scaling (Higham 1986, SIAM J. Sci. Stat.
// Comput. 7(4), 1160), X <- (z X + X^-T / z) / 2, z = sqrt(|X^-1| / |X|),
// written as X <- X / |X| + C / |C| with C the matrix of cofactors
// (C = det X * X^-T, so for det X > 0 the two agree up to a positive factor,
// which does not change the limit): every iterate has norm at most 2, so
// nothing overflows, and no determinant is divided by. a is first scaled by a
// power of two (exact) to a largest entry in [1/2, 1); its determinant, and so
// the test det a > 0, is then free of overflow, and of underflow unless
// s2 s3 < ~1e-308 s1^2 (float64; singular values s1 >= s2 >= s3).
//
// Each step maps the singular values s to s / |s| + (1/s) / |1/s|; once the two
// terms differ by delta <= sqrt(eps), the singular values agree to about
// delta^2 / 2 < eps, and the step's result is the polar factor times
// c = |X| / sqrt(3) to rounding, which Shepperd's formula reads with one = c.
// The number of steps grows with log log of the condition number: 1 for a
// scaled rotation, 2 or 3 for noise of 1e-8 to 1e-4, at most 8 measured for
// singular values from 1 down to 1e-300 in float64; the loop stops after 16
// in any case. The cofactors (not the inverse) also keep a nearly singular
// matrix on course: with signed singular values, the smallest, s3 (det's
// sign), becomes s3 / |s| + s1 s2 / |C|, positive whatever rounding did to s3,
// so the limit is a rotation. The error is about eps times the polar factor's
// condition number s1 / (s2 + s3), as for the SVD; where det a is within
// rounding of 0 its sign, and so the result (a rotation or NaN), is rounding's.
//
// This is the rare path of from_matrix, reached only for matrices that are not
// within rotation_tolerance of a rotation, and kept out of line so that the
// common path's loop stays small; in the lane model it is an `if` on a mask,
// taken for the lanes that need it.
template <class T> QIO_RARE_PATH Quat<T> nearest_rotation(const Mat3<T>& a)
{
    bool finite = true;
    Bits<T> largest = 0;
    for (const auto& row : a.m)
        for (T x : row) {
            finite = finite && is_finite(x);
            largest = larger(largest, magnitude(x));
        }
    if (!finite) return shepperd(a, T(1));
    int e;
    std::frexp(from_bits<T>(largest), &e);
    Vec3<T> x[3];
    for (int i = 0; i < 3; ++i)
        x[i] = {std::ldexp(a.m[i][0], -e), std::ldexp(a.m[i][1], -e), std::ldexp(a.m[i][2], -e)};
    Vec3<T> c[3] = {cross(x[1], x[2]), cross(x[2], x[0]), cross(x[0], x[1])};
    const T det = dot(x[0], c[0]);
    if (!(order_key(det) > 0)) {
        const T nan = undefined<T>();
        return {nan, nan, nan, nan};
    }
    constexpr T converged = power_of_two<T>(-(std::numeric_limits<T>::digits / 2));  // ~sqrt(eps)
    for (int step = 0; step < 16; ++step) {
        const T kx = T(1) / sqrt(dot(x[0], x[0]) + dot(x[1], x[1]) + dot(x[2], x[2]));
        const T kc = T(1) / sqrt(dot(c[0], c[0]) + dot(c[1], c[1]) + dot(c[2], c[2]));
        T delta2 = T(0);
        for (int i = 0; i < 3; ++i) {
            const Vec3<T> p = scale(x[i], kx), q = scale(c[i], kc);
            const Vec3<T> d = {p.x - q.x, p.y - q.y, p.z - q.z};
            delta2 += dot(d, d);
            x[i] = add(p, q);
        }
        if (delta2 <= converged * converged) break;
        c[0] = cross(x[1], x[2]), c[1] = cross(x[2], x[0]), c[2] = cross(x[0], x[1]);
    }
    const Mat3<T> u = {{{x[0].x, x[0].y, x[0].z}, {x[1].x, x[1].y, x[1].z}, {x[2].x, x[2].y, x[2].z}}};
    const T one = sqrt((dot(x[0], x[0]) + dot(x[1], x[1]) + dot(x[2], x[2])) / T(3));
    return shepperd(u, one);
}

// from_matrix's two gufuncs: from_matrix (validate: true) checks each matrix
// and replaces one that is not a rotation by its nearest rotation, as SciPy's
// Rotation.from_matrix does; from_matrix_assume_valid (false) reads every
// matrix with Shepperd's formula as it is, as SciPy's assume_valid=True.
struct MatrixInput : Parameters {
    bool validate;
};
constexpr MatrixInput validated_matrices{{}, true};
constexpr MatrixInput valid_matrices{{}, false};

// The unit quaternion, w >= 0, of a rotation matrix, or of the rotation
// nearest to a matrix that is not one:
//  * within rotation_tolerance of a rotation (rows r1, r2 orthonormal and
//    r0 = r1 x r2, which also says det = +1): Shepperd's formula on the matrix
//    itself, the common case, whose only extra cost is that test (an OR of
//    the entries' bits and about 30 flops);
//  * anything else: nearest_rotation, so a scaled, noisy or sheared rotation
//    gives the rotation nearest to it, det <= 0 (a reflection, a singular
//    matrix) NaN with the invalid flag (SciPy raises ValueError), and a NaN or
//    infinite entry NaN (quietly for NaN).
// Without validation, Shepperd's formula alone (a unit quaternion for any
// finite input, meaningful for a rotation).
template <class T> inline void from_matrix(const MatrixInput& p, const Mat3<T>& a, Quat<T>& r)
{
    if (!p.validate) {  // per gufunc, not per value
        r = shepperd(a, T(1));
        return;
    }
    const auto& m = a.m;
    // Every |entry| < 2, as in a rotation, iff no entry has the top bit of its
    // exponent set (which NaN and infinities have too): one OR of the bits.
    // Only then is the test evaluated, so that its products cannot overflow
    // and a huge matrix raises no overflow flag: a branch on a mask.
    Bits<T> any = 0;
    for (const auto& row : m)
        for (T x : row) any |= magnitude(x);
    bool rotation = false;
    if ((any & magnitude(T(2))) == 0) {
        const Vec3<T> r0 = {m[0][0], m[0][1], m[0][2]}, r1 = {m[1][0], m[1][1], m[1][2]};
        const Vec3<T> r2 = {m[2][0], m[2][1], m[2][2]};
        const Vec3<T> c = cross(r1, r2);
        const T deviation = std::fabs(dot(r1, r1) - T(1)) + std::fabs(dot(r2, r2) - T(1)) +
                            std::fabs(dot(r1, r2)) + std::fabs(r0.x - c.x) + std::fabs(r0.y - c.y) +
                            std::fabs(r0.z - c.z);
        rotation = magnitude(deviation) <= magnitude(rotation_tolerance<T>());
    }
    if (rotation)
        r = shepperd(a, T(1));
    else  // the rare path: an `if` on a mask (see nearest_rotation)
        r = nearest_rotation(a);
}


// Modified Rodrigues parameters p = n tan(t/4) of the rotation by t about the
// unit axis n (Schaub and Junkins, Analytical Mechanics of Space Systems, 3.6):
//   q = (1 - |p|^2, 2p) / (1 + |p|^2),
// as SciPy's from_mrp. |p| <= 1 is a rotation by at most pi and gives w >= 0;
// |p| > 1 is the "shadow" set of the same rotation by the other way round,
// -p / |p|^2, and gives w < 0. With g = min(|p|, 1/|p|) <= 1 the same formula
// is, for |p| > 1, (g^2 - 1, 2 g n) / (1 + g^2), so no square of a large |p|
// is formed, nor |p| beyond the largest float, and for |p| <= 1 p itself (not
// its rounded direction) is scaled. As |p| -> inf, q -> (-1, 0, 0, 0), the
// rotation by 2 pi, which is also what an infinite p gives. NaN stays NaN.
template <class T> inline void from_mrp(const Vec3<T>& p, Quat<T>& r)
{
    Vec3<T> d = p;
    Rescaling<T> scaling;
    const T n_scaled = direction_length(d, scaling);  // |p| = n_scaled / factor
    const bool shadow = order_key(n_scaled) > order_key(scaling.factor);  // |p| > 1
    const bool infinite = !is_finite(n_scaled) && !is_nan(n_scaled);
    // Both sides of each select are computed: where a side is not used it gets
    // operands that raise no flag (no 1/0 for p = 0, no inf * 0 for an infinite
    // p). 1/|p| is factor / n_scaled, which does not overflow even where |p|
    // would (an infinite p gives 0, the limit); NaN stays NaN.
    const T g = select(shadow, scaling.factor / select(shadow, n_scaled, T(1)), n_scaled * scaling.undo);
    // g^2 is negligible against 1 below 2^(emin/2): 0 there, without the underflow flag.
    const bool negligible = magnitude(g) < magnitude(power_of_two<T>(std::numeric_limits<T>::min_exponent / 2));
    const T g2 = g * select(negligible, T(0), g), den = T(1) + g2;
    const T w = (T(1) - g2) / den;
    // 2p / (1 + |p|^2), and for |p| > 1 the same as 2 g (d / |d|) / (1 + g^2);
    // an infinite p (d = p, n_scaled = inf) has g = 0 and the limit 0 there.
    const T k_shadow = T(2) * g / (den * select(shadow && !infinite, n_scaled, T(1)));
    const Vec3<T> zero = {T(0), T(0), T(0)};
    // (p itself only where it is used: 2p of a huge p would overflow, and a
    // compiler that evaluates both sides would raise the flag.)
    const Vec3<T> v =
        select(shadow, scale(select(infinite, zero, d), k_shadow), scale(select(shadow, zero, p), T(2) / den));
    r = {select(shadow, -w, w), v.x, v.y, v.z};
}

// The inverse of from_mrp, the shorter of the two sets (|p| <= 1, as SciPy's
// as_mrp): p = u / (||q|| + w) for the canonical c = (w >= 0, u) of q (see
// canonical: at w = 0, a half-turn with |p| = 1, the first non-zero of x, y, z
// is made positive, so q and -q give the same p). For a unit q this is
// u / (1 + w); the form divided by ||q|| serves any non-zero q, so
// to_mrp(k q) = to_mrp(q), with no cancellation (both terms >= 0) and, after
// rescaling q, no overflow. The zero quaternion and infinite components are
// not a rotation: NaN with the invalid flag (0/0). NaN gives NaN quietly.
template <class T> inline void to_mrp(const Quat<T>& q, Vec3<T>& r)
{
    Quat<T> s;
    canonical(q, s);
    const T den = sqrt(direction_norm2(s)) + s.w;
    const bool infinite = !is_finite(den) && !is_nan(den);
    const T k = reciprocal_of_norm(select(infinite, T(0), den));  // 0/0 for zero or infinite q
    r = {s.x * k, s.y * k, s.z * k};
}

// Scalar-last (x, y, z, w), as SciPy, ROS, Unity, three.js and Eigen's coeffs()
// store it, to scalar-first (w, x, y, z), and back. The operand of from_xyzw is
// read in memory order, so its fields w, x, y, z hold the stored x, y, z, w.
template <class T> inline void from_xyzw(const Quat<T>& a, Quat<T>& r) { r = {a.z, a.w, a.x, a.y}; }
template <class T> inline void to_xyzw(const Quat<T>& q, Quat<T>& r) { r = {q.x, q.y, q.z, q.w}; }

}  // namespace qio
