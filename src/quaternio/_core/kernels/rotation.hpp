// Kernels of the rotation family: rotating vectors (the quaternion sandwich,
// Rodrigues' formula), interpolating rotations, rotations from vectors (the
// shortest arc, a camera's look-at) and the angle of and between rotations
// (gufunc table: rotation.cpp; Python: quaternio._rotation; tests:
// tests/test_rotation.py).
#pragma once

#include "algebra.hpp"
#include "common.hpp"
#include "conversions.hpp"

namespace qio {


// R v, for the rotation matrix R of rotation_block: the second stage of rotate.
template <class T> inline void apply_rotation(const Mat3<T>& r, const Vec3<T>& v, Vec3<T>& out)
{
    const auto& m = r.m;
    out = {m[0][0] * v.x + m[0][1] * v.y + m[0][2] * v.z, m[1][0] * v.x + m[1][1] * v.y + m[1][2] * v.z,
           m[2][0] * v.x + m[2][1] * v.y + m[2][2] * v.z};
}

// q v q^-1 for any non-zero q, as R(q) v with R(q) the rotation matrix of
// q / ||q|| (the lecture's H, rotation_block in conversions.hpp): the sandwich
// product expanded. Each entry of R is a sum of squares or products of q's
// components over ||q||^2, accurate to a few roundings of 1, and each result
// component one dot product with v; the shorter form v + 2 (w t + u x t)
// (t = u x v) takes 15 multiplications instead of 27 but rounds twice as often
// on the way and is up to 4 times less accurate. q is rescaled (exactly) before
// it is squared, so no q of any magnitude over- or underflows. Where one q
// rotates many vectors, R(q) is computed once (the staged form in rotation.cpp).
template <class T> inline void rotate(const Quat<T>& q, const Vec3<T>& v, Vec3<T>& r)
{
    apply_rotation(rotation_block(q), v, r);
}

// Rodrigues' formula, straight from the axis and angle (no quaternion):
//   v' = cos(a) v + (1 - cos(a)) (v.u) u + sin(a) (u x v) = R v,
//   R = cos(a) I + sin(a) [u]x + (1 - cos(a)) u u^T,
// applied as the matrix R, whose entries are accurate to a few roundings of 1,
// so each result component is one dot product with v: the vector form sums
// three vectors as long as v whose roundings add up to twice as much. The axis
// n is not normalized (each rounded component of u = n / ||n|| would carry its
// rounding into five entries): u_i u_j (1 - cos a) is n_i n_j (1 - cos a) / ||n||^2
// and u_i sin a is n_i sin a / ||n||, of n scaled by a power of two to the unit
// binade (largest component in [1, 2) for any normal axis: ||n||^2 in [1, 12],
// so neither (1 - cos a) / ||n||^2 nor sin a / ||n|| underflows where the angle
// does not).
// sin a, cos a and 1 - cos a come from one sine and cosine of a/2, as 2 s c,
// (c - s)(c + s) and 2 s^2: the last without the cancellation that loses all
// the digits of 1 - cos a for small angles.
template <class T> inline void rodrigues(const Vec3<T>& v, const Vec3<T>& axis, const T& angle, Vec3<T>& r)
{
    Vec3<T> n = to_unit_binade(axis);
    T n2 = dot(n, n), length = sqrt(n2);
    if (!is_finite(length) || is_zero(length)) {  // no direction: unit_axis says what then
        n = unit_axis(axis, angle);
        n2 = length = T(1);
    }
    T sh, ch;
    sin_cos(angle / T(2), sh, ch);
    const T s = T(2) * sh * ch / length, c = (ch - sh) * (ch + sh), t = T(2) * sh * sh / n2;
    const T xy = t * (n.x * n.y), xz = t * (n.x * n.z), yz = t * (n.y * n.z);
    const T sx = s * n.x, sy = s * n.y, sz = s * n.z;
    const Mat3<T> m = {{{c + t * (n.x * n.x), xy - sz, xz + sy},
                        {xy + sz, c + t * (n.y * n.y), yz - sx},
                        {xz - sy, yz + sx, c + t * (n.z * n.z)}}};
    apply_rotation(m, v, r);
}
// float: computed in double and rounded once. In float the entries' own
// roundings (each a few of 1) reach 5.6 ULPs of the result; the one-item loop
// costs about the same in either precision.
template <> inline void rodrigues<float>(const Vec3<float>& v, const Vec3<float>& axis, const float& angle,
                                         Vec3<float>& r)
{
    Vec3<double> wide;
    rodrigues<double>({v.x, v.y, v.z}, {axis.x, axis.y, axis.z}, double(angle), wide);
    r = {float(wide.x), float(wide.y), float(wide.z)};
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
    const T omega = T(2) * std::atan2(sqrt(sum_of_squares(d)), sqrt(sum_of_squares(s)));
    const T sin_omega = std::sin(omega);
    T ka = T(1) - t, kb = t;
    if (!is_zero(sin_omega)) {
        ka = std::sin((T(1) - t) * omega) / sin_omega;
        kb = std::sin(t * omega) / sin_omega;
    }
    r = {ka * a.w + kb * b.w, ka * a.x + kb * b.x, ka * a.y + kb * b.y, ka * a.z + kb * b.z};
}

// ---------------------------------------------------------------- rotations from vectors

// A unit vector perpendicular to u != 0: +-u x e_k / ||u x e_k||, with e_k the
// coordinate axis along which |u| is smallest (the first of equal ones), so
// that u x e_k is at least ||u|| / sqrt(2) long, and the sign that makes its
// first non-zero component positive (the order canonical() uses for a
// half-turn): x and -x give z, y and -y give z, z and -z give y. (0 - c
// rather than -c, so that no component is -0.)
template <class T> inline Vec3<T> perpendicular(const Vec3<T>& u)
{
    const auto mx = magnitude(u.x), my = magnitude(u.y), mz = magnitude(u.z);
    const int k = select(mx <= my && mx <= mz, 0, select(my <= mz, 1, 2));
    const Vec3<T> candidates[3] = {{T(0), u.z, T(0) - u.y}, {T(0) - u.z, T(0), u.x}, {u.y, T(0) - u.x, T(0)}};
    Vec3<T> p = choose(k, candidates);
    Rescaling<T> scaling;
    const T n = direction_length(p, scaling);
    const bool negative = std::signbit(select(!is_zero(p.x), p.x, select(!is_zero(p.y), p.y, p.z)));
    p = select(negative, Vec3<T>{T(0) - p.x, T(0) - p.y, T(0) - p.z}, p);
    return scale(p, T(1) / select(is_zero(n), T(1), n));
}

// The shortest-arc rotation taking the direction of a to that of b:
// q = (cos θ/2, sin θ/2 n) with θ the angle between a and b and n = a x b / |a x b|.
// tan θ/2 = |a x b| / (|a||b| + a.b) = (|a||b| - a.b) / |a x b|, so (cos θ/2,
// sin θ/2) is the direction of the pair (|a||b| + a.b, |a x b|) for a.b >= 0 and
// of (|a x b|, |a||b| - a.b) for a.b < 0: neither pair has a cancelling sum,
// and with a x b accurate to each component's rounding (accurate_cross) every
// component of q keeps its relative accuracy, also for b within 1e-12 of -a
// (where 1 + a.b, the naive w, keeps none of its digits). a and b are scaled
// by powers of two (exact, to_unit_binade) so that no product over- or underflows.
// Parallel a, b (a x b = 0, a.b > 0): the identity. Antiparallel (a x b = 0,
// a.b < 0): the half-turn (0, p) about p = perpendicular(a), in canonical form. A zero or infinite
// vector has no direction: NaN with the invalid flag; NaN gives NaN quietly.
template <class T> inline void from_two_vectors(const Vec3<T>& a, const Vec3<T>& b, Quat<T>& r)
{
    Rescaling<T> scaling_n;
    const Vec3<T> u = to_unit_binade(a), v = to_unit_binade(b);
    const T uu = dot(u, u), vv = dot(v, v);  // in [1, 12) unless a vector is zero or not finite
    const T lengths = sqrt(uu * vv);    // |u||v|
    const T c = dot(u, v);
    Vec3<T> n = accurate_cross(u, v);
    const T s_scaled = direction_length(n, scaling_n);  // n is rescaled too
    const T s = s_scaled * scaling_n.undo;              // |u x v|
    const bool obtuse = std::signbit(c);
    const T x = select(obtuse, s, lengths + c);  // proportional to cos θ/2
    const T y = select(obtuse, lengths - c, s);  // and to sin θ/2
    // Divided, not multiplied by a reciprocal: for collinear vectors one of x, y
    // is 0 and the other its own length, so the identity and the half-turn come
    // out exact. x = y = 0 only for a zero vector: 0/0, NaN with the invalid flag.
    const T length = sqrt(x * x + y * y) * one_or_invalid<T>(is_infinite(uu) || is_infinite(vv));
    const bool collinear = is_zero(s_scaled);
    const Vec3<T> axis = select(collinear, perpendicular(u), scale(n, T(1) / select(collinear, T(1), s_scaled)));
    const T cw = x / length, sw = y / length;
    r = {cw, sw * axis.x, sw * axis.y, sw * axis.z};
}

// The right-handed orthonormal frame (columns: forward, up, side) of a forward
// direction and an up vector: f = forward / |forward|, side = f x up / |f x up|
// and up' = side x f, the part of up perpendicular to f, normalized (as
// gluLookAt builds it). An up parallel to forward (or zero) leaves the side
// undefined: NaN with the invalid flag, as for a zero or infinite vector.
template <class T> inline Mat3<T> look_frame(const Vec3<T>& forward, const Vec3<T>& up)
{
    const Vec3<T> f = direction(forward);
    const Vec3<T> side = direction(accurate_cross(f, direction(up)));
    const Vec3<T> u = accurate_cross(side, f);
    return {{{f.x, u.x, side.x}, {f.y, u.y, side.y}, {f.z, u.z, side.z}}};
}

// The quaternion (w >= 0) of a matrix that is a rotation to rounding: the
// one place this family reads a quaternion off a matrix (Shepperd's method in
// conversions.hpp).
template <class T> inline Quat<T> quaternion_of_rotation(const Mat3<T>& m)
{
    return shepperd(m, T(1));
}

// The rotation taking forward_axis to the direction of forward and up_axis into
// the half-plane of forward and up on up's side: R = W B^T with W the frame of
// (forward, up) and B that of (forward_axis, up_axis) (look_frame, so a
// non-perpendicular up_axis counts by its part perpendicular to forward_axis).
// R B = W: R takes each axis of B to the same axis of W, and is a rotation
// (det +1) since both frames are right-handed. Degenerate frames: NaN with
// the invalid flag (look_frame).
template <class T>
inline void look_at(const Vec3<T>& forward, const Vec3<T>& up, const Vec3<T>& forward_axis, const Vec3<T>& up_axis,
                    Quat<T>& r)
{
    const Mat3<T> w = look_frame(forward, up), b = look_frame(forward_axis, up_axis);
    Mat3<T> m;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) m.m[i][j] = w.m[i][0] * b.m[j][0] + w.m[i][1] * b.m[j][1] + w.m[i][2] * b.m[j][2];
    r = quaternion_of_rotation(m);
}

// ---------------------------------------------------------------- angles

// The rotation angle of q / ||q|| in [0, pi]: 2 atan2(||u||, |w|), SciPy's
// magnitude(), as to_axis_angle computes it (the zero quaternion and infinite
// components: NaN with the invalid flag; the identity: 0).
template <class T> inline void angle(const Quat<T>& q, T& r)
{
    Vec3<T> axis;
    to_axis_angle(q, axis, r);
}

// The rotation from a to b, d = conj(a) b (in a's frame: a d = b) or, with
// `world`, e = b conj(a) (in the fixed frame: e a = b), for a and b with no
// product that over- or underflows (to_unit_binade), not normalized. Their
// vector parts, a_w b_v - b_w a_v -+ a_v x b_v, are sums of differences of
// products that nearly cancel for nearly equal rotations; each difference is
// taken with difference_of_products, so a small relative rotation keeps its
// relative accuracy (as the Hamilton product, rounded to |a||b|, would not).
// The real part a . b cancels only near a half-turn, where the angle, near pi,
// needs no relative accuracy from it.
template <class T> inline Quat<T> relative_rotation(const Quat<T>& a, const Quat<T>& b, bool world)
{
    const Vec3<T> c = accurate_cross(vector_part(a), vector_part(b));
    const Vec3<T> k = {difference_of_products(a.w, b.x, a.x, b.w), difference_of_products(a.w, b.y, a.y, b.w),
                       difference_of_products(a.w, b.z, a.z, b.w)};
    const T w = a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z;
    return select(world, Quat<T>{w, k.x + c.x, k.y + c.y, k.z + c.z}, Quat<T>{w, k.x - c.x, k.y - c.y, k.z - c.z});
}

// The angle in [0, pi] of the rotation conj(p) q (from p to q), the geodesic
// distance of the rotations p / ||p|| and q / ||q||: 2 atan2(||d_v||, |d_w|) of
// d = relative_rotation(p, q), which is the same for q and -q and keeps its
// relative accuracy for nearly equal rotations. p and q are scaled by powers
// of two (to_unit_binade) first. The zero quaternion and infinite components:
// NaN with the invalid flag; NaN gives NaN quietly.
template <class T> inline void angle_between(const Quat<T>& p, const Quat<T>& q, T& r)
{
    Rescaling<T> scaling_v;
    const Quat<T> a = to_unit_binade(p), b = to_unit_binade(q);
    const Quat<T> d = relative_rotation(a, b, false);
    Vec3<T> v = vector_part(d);
    const T n = direction_length(v, scaling_v) * scaling_v.undo;
    const T aa = sum_of_squares(a), bb = sum_of_squares(b);
    const bool not_rotations = is_zero(aa) || is_zero(bb) || is_infinite(aa) || is_infinite(bb);
    r = T(2) * std::atan2(n, std::fabs(d.w)) * one_or_invalid<T>(not_rotations);
}

// angle_between(p, q) < atol, as SciPy's Rotation.approx_equal (a strict
// comparison). NaN anywhere gives false, as a comparison with NaN does, read
// from the bits so that it raises no flag; an undefined angle (a zero
// quaternion) is NaN, so false, with the invalid flag angle_between raised.
template <class T> inline void approx_equal(const Quat<T>& p, const Quat<T>& q, const T& atol, bool& r)
{
    T a;
    angle_between(p, q, a);
    r = !is_nan(a) && !is_nan(atol) && order_key(a) < order_key(atol);
}

}  // namespace qio
