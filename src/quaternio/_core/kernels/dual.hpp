// Kernels of the dual family: rigid motions as unit dual quaternions
// r + eps d (eps^2 = 0), r the rotation's unit quaternion and d = t r / 2 for
// the translation t (as the pure quaternion (0, t)), stored as the 8 numbers
// (r.w, r.x, r.y, r.z, d.w, d.x, d.y, d.z): SciPy's
// RigidTransform.as_dual_quat(scalar_first=True). The motion maps a point p to
// R p + t: rotation first, then translation (gufunc table: dual.cpp; Python:
// quaternio.dual; tests: tests/test_dual.py).
//
// Every kernel that reads a motion reads it as normalize(dq) does: the rotation
// of r / ||r|| and the translation t = 2 vec(d conj(r)) / ||r||^2, which drops
// the part of d along r. A zero real part is no motion: NaN with the invalid flag.
#pragma once

#include "algebra.hpp"
#include "common.hpp"
#include "conversions.hpp"

namespace qio {
namespace dual {

template <class T> inline Quat<T> add(const Quat<T>& a, const Quat<T>& b)
{
    return {a.w + b.w, a.x + b.x, a.y + b.y, a.z + b.z};
}
template <class T> inline Quat<T> scaled(const Quat<T>& q, T k) { return {q.w * k, q.x * k, q.y * k, q.z * k}; }
template <class T> inline T dot4(const Quat<T>& a, const Quat<T>& b)
{
    return a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z;
}

// The translation t = 2 vec(d conj(r)) / ||r||^2 of a motion:
//   vec(d conj(r)) = r.w d_v - d.w r_v + r_v x d_v.
// r and d are both multiplied first by the power of two c that brings r's
// largest component to [1, 2) (unit_binade_factor; exact, and the ratio is
// unchanged): then ||c r||^2 lies in [1, 16) and the products c d c r cannot
// overflow or underflow unless t itself does (a plain rescaling of r alone
// overflowed for r = 1e150, d = 1e300, whose t is 2e150). A zero r keeps
// c = 1 (unit_binade_factor gives it a subnormal's factor, which would make
// d overflow beside the NaN): 0/0 then raises the invalid flag alone.
template <class T> inline Vec3<T> translation_of(const DualQuat<T>& dq)
{
    const Bits<T> m = max_magnitude(dq.real);
    const T c = select(m == 0, T(1), unit_binade_factor<T>(m));
    const Quat<T> s = scaled(dq.real, c), d = scaled(dq.dual, c);
    const Vec3<T> sv = vector_part(s), dv = vector_part(d);
    const Vec3<T> x = cross(sv, dv);
    const T k = T(2) * reciprocal_of_norm(sum_of_squares(s));
    return {(s.w * dv.x - d.w * sv.x + x.x) * k, (s.w * dv.y - d.w * sv.y + x.y) * k,
            (s.w * dv.z - d.w * sv.z + x.z) * k};
}

// The dual part t r / 2 of a unit rotation r and a translation t:
//   (0, t) (w, v) = (-t.v, w t + t x v). t is halved first (exact but for a
// subnormal t's last bit), so that no sum of products overflows for any
// finite t: each component is at most |t| sqrt(3) / 2.
template <class T> inline Quat<T> dual_part(const Quat<T>& r, const Vec3<T>& t)
{
    const Vec3<T> h = scale(t, T(0.5));
    const Vec3<T> v = vector_part(r), c = cross(h, v);
    return {-dot(h, v), r.w * h.x + c.x, r.w * h.y + c.y, r.w * h.z + c.z};
}

// (q / ||q||) + eps t (q / ||q||) / 2: the motion "rotate by q, then translate by t".
// A zero q gives NaN with the invalid flag.
template <class T> inline void from_rotation_translation(const Quat<T>& q, const Vec3<T>& t, DualQuat<T>& r)
{
    Quat<T> unit;
    normalize(q, unit);
    r = {unit, dual_part(unit, t)};
}

// The rotation r / ||r|| and the translation of a motion (see translation_of).
template <class T> inline void to_rotation_translation(const DualQuat<T>& dq, Quat<T>& q, Vec3<T>& t)
{
    normalize(dq.real, q);
    t = translation_of(dq);
}

// The product a b = a.r b.r + eps (a.r b.d + a.d b.r): the motion b, then a,
// as the homogeneous matrices H(a) H(b) compose.
template <class T> inline void mul(const DualQuat<T>& a, const DualQuat<T>& b, DualQuat<T>& r)
{
    Quat<T> real, rd, dr;
    qio::mul(a.real, b.real, real);
    qio::mul(a.real, b.dual, rd);
    qio::mul(a.dual, b.real, dr);
    r = {real, add(rd, dr)};
}

// The quaternion conjugate of both parts, conj(r) + eps conj(d): the inverse
// motion for a unit dual quaternion. Exact.
template <class T> inline void conj(const DualQuat<T>& dq, DualQuat<T>& r)
{
    qio::conj(dq.real, r.real);
    qio::conj(dq.dual, r.dual);
}

// The inverse (r + eps d)^-1 = r^-1 - eps r^-1 d r^-1, for any r != 0 (zero:
// NaN with the invalid flag). For a unit dual quaternion it equals conj.
template <class T> inline void inv(const DualQuat<T>& dq, DualQuat<T>& r)
{
    Quat<T> ri, dri, ridri;
    qio::inv(dq.real, ri);
    qio::mul(dq.dual, ri, dri);
    qio::mul(ri, dri, ridri);
    r = {ri, {-ridri.w, -ridri.x, -ridri.y, -ridri.z}};
}

// The unit dual quaternion of the motion dq reads as: r' = r / ||r||, and
// d' = d / ||r|| less its part along r', (d' . r') r', so that r' . d' = 0. The
// translation is unchanged; a zero r gives NaN with the invalid flag. With
// s = c r rescaled (c a power of two), d / ||r|| = (d / ||s||) c, in that order:
// the product of 1 / ||s|| and c overflows for a subnormal r, where d / ||r||
// need not (0 for a zero d).
template <class T> inline void normalize(const DualQuat<T>& dq, DualQuat<T>& r)
{
    Rescaling<T> scaling;
    const Quat<T> s = rescaled(dq.real, scaling);
    const T k = reciprocal_of_norm(std::sqrt(sum_of_squares(s)));
    const Quat<T> unit = scaled(s, k);
    const Quat<T> d = scaled(scaled(dq.dual, k), scaling.factor);
    r = {unit, add(d, scaled(unit, -dot4(unit, d)))};
}

// transform in two stages: the matrix and translation a motion derives alone
// (once per motion where one moves many points: see Staged in gufunc.hpp), then
// R p + t for each point.
template <class T> struct Affine {
    Mat3<T> m;
    Vec3<T> t;
};
template <class T> inline Affine<T> affine_of(const DualQuat<T>& dq) { return {rotation_block(dq.real), translation_of(dq)}; }
template <class T> inline void apply_affine(const Affine<T>& f, const Vec3<T>& p, Vec3<T>& r)
{
    const auto& a = f.m.m;
    r = {a[0][0] * p.x + a[0][1] * p.y + a[0][2] * p.z + f.t.x, a[1][0] * p.x + a[1][1] * p.y + a[1][2] * p.z + f.t.y,
         a[2][0] * p.x + a[2][1] * p.y + a[2][2] * p.z + f.t.z};
}

// R p + t, R the rotation matrix of r / ||r|| (as to_matrix) and t the translation.
template <class T> inline void transform(const DualQuat<T>& dq, const Vec3<T>& p, Vec3<T>& r)
{
    apply_affine(affine_of(dq), p, r);
}

// H = [R t; 0 0 0 1], as qio::to_homogeneous(q, t) of the rotation and translation.
template <class T> inline void to_homogeneous(const DualQuat<T>& dq, Mat4<T>& r)
{
    qio::to_homogeneous(dq.real, translation_of(dq), r);
}

// The motion of H = [R t; 0 0 0 1]: the rotation as from_matrix reads R (the
// nearest rotation where R is not one, NaN where det R <= 0), and t. A last row
// other than (0, 0, 0, 1) is no rigid motion: NaN with the invalid flag (quietly
// where it holds a NaN).
template <class T> inline void from_homogeneous(const Mat4<T>& h, DualQuat<T>& r)
{
    const auto& m = h.m;
    Mat3<T> a;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) a.m[i][j] = m[i][j];
    Quat<T> q;
    from_matrix(validated_matrices, a, q);
    const Vec3<T> t = {m[0][3], m[1][3], m[2][3]};
    const bool affine = is_zero(m[3][0]) && is_zero(m[3][1]) && is_zero(m[3][2]) && order_key(m[3][3]) == order_key(T(1));
    const bool nan = is_nan(m[3][0]) || is_nan(m[3][1]) || is_nan(m[3][2]) || is_nan(m[3][3]);
    const T k = select(nan, std::numeric_limits<T>::quiet_NaN(), one_or_invalid<T>(!affine && !nan));
    const Quat<T> unit = scaled(q, k);
    r = {unit, dual_part(unit, t)};
}

}  // namespace dual
}  // namespace qio
