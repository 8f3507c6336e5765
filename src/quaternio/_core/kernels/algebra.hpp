// Kernels of the algebra family: the Hamilton product, conjugate, norm,
// normalization, inverse and the canonical sign (gufunc table: algebra.cpp;
// Python: quaternio._algebra; tests: tests/test_algebra.py).
#pragma once

#include "common.hpp"

namespace qio {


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

// ||q|| = sqrt(w^2 + x^2 + y^2 + z^2) within 2 ulps for any finite q (the sum of
// squares rounds four times, the square root once), without overflow.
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

// The same rotation with w >= 0: q or -q, as SciPy's canonical form. For w = 0
// (a rotation by pi) the first non-zero of x, y, z is made positive, so that
// q and -q always give the same result; -0 counts as zero. NaN stays NaN.
template <class T> inline void canonical(const Quat<T>& q, Quat<T>& r)
{
    const bool w0 = is_zero(q.w), x0 = is_zero(q.x), y0 = is_zero(q.y);
    const bool negative = std::signbit(select(!w0, q.w, select(!x0, q.x, select(!y0, q.y, q.z))));
    // Negation, not a product with -1: exact, and it flips a NaN's sign too, as
    // it does every other component's.
    r = select(negative, Quat<T>{-q.w, -q.x, -q.y, -q.z}, q);
}

}  // namespace qio
