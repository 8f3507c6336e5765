// Kernels of the rotation family: rotating vectors (the quaternion sandwich,
// Rodrigues' formula) and interpolating rotations (gufunc table: rotation.cpp;
// Python: quaternio._rotation; tests: tests/test_rotation.py).
#pragma once

#include "algebra.hpp"
#include "common.hpp"

namespace qio {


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

}  // namespace qio
