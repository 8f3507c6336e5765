// Kernels of the algebra family: the Hamilton product, conjugate, norm,
// normalization, inverse, the canonical sign, and the exponential, logarithm
// and real power of a general quaternion (gufunc table: algebra.cpp;
// Python: quaternio._algebra; tests: tests/test_algebra.py).
#pragma once

#include "common.hpp"
#include "trig.hpp"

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
    r = sqrt(sum_of_squares(s)) * scaling.undo;
}

// q / ||q||, as q * (1 / ||q||): one division instead of four (the divider is
// the bottleneck of this loop), for at most one more rounding. The zero
// quaternion gives NaN (invalid).
template <class T> inline void normalize(const Quat<T>& q, Quat<T>& r)
{
    Quat<T> s = q;
    const T k = reciprocal_of_norm(sqrt(direction_norm2(s)));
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

// ---------------------------------------------------------------- exp, log, power
//
// A quaternion q = (w, u) with a = ||u|| > 0 lies in the complex plane spanned
// by 1 and the unit vector n = u / a, where it is w + a n with n^2 = -1, so exp
// and log are the complex ones in that plane (the lecture's polar form
// q = ||q|| (cos theta, sin theta n), theta = atan2(a, w) in [0, pi]):
//   exp(q) = e^w (cos a, sin a n),   log(q) = (ln ||q||, theta n),
//   q^t = exp(t log q) = ||q||^t (cos t theta, sin t theta n).
// On a quaternion with y = z = 0 they are NumPy's complex exp, log and power of
// w + xi, signed zeros included.

// The polar form of q: the angle theta = atan2(||u||, w) in [0, pi] and the unit
// vector n of u, with q rescaled as a whole (so that no square overflows; the
// copy s and its norm^2 are returned with the factor) and u on its own (so
// that a tiny u keeps its direction). Where u = 0 any n would do but one is
// chosen so that theta n is the limit from the side of u's signed zeros: for
// w > 0, theta = 0 and n = u itself (theta n keeps u's zeros); for w < 0, theta = pi and
// n = (+-1, +-0, +-0), the sign of x's zero, which is C's clog(w +- 0i) =
// ln|w| +- pi i. An infinite component of u has no direction: n is NaN, with
// the invalid flag (0/0, below). NaN stays NaN quietly.
template <class T> struct Polar {
    Quat<T> s;              // q * scaling.factor
    Rescaling<T> scaling;   // of q as a whole
    T norm2;                // ||s||^2
    T angle;                // theta = atan2(||u||, w), in [0, pi]
    Vec3<T> direction;      // n
};
template <class T> inline Polar<T> polar(const Quat<T>& q)
{
    Polar<T> p;
    p.s = rescaled(q, p.scaling);
    p.norm2 = sum_of_squares(p.s);
    // u from q itself, not from s: where w is much larger, u's components in s
    // could have become subnormal and lost their digits (and so n its direction).
    Vec3<T> u = vector_part(q);
    Rescaling<T> scaling_u;
    const T n = direction_length(u, scaling_u);
    p.angle = std::atan2(n * relative_scale(scaling_u, p.scaling), p.s.w);
    const bool no_vector = is_zero(n);
    const bool infinite = !is_finite(n) && !is_nan(n);
    // 1 / n where u has a direction; 0/0 = NaN (invalid) where it is infinite.
    const T k = select(infinite, T(0), T(1)) / select(infinite, T(0), select(no_vector, T(1), n));
    const bool negative_real = no_vector && std::signbit(p.s.w) && !is_zero(p.s.w);
    const Vec3<T> zero_limit = {select(negative_real, std::copysign(T(1), p.s.x), p.s.x), p.s.y, p.s.z};
    p.direction = select(no_vector, zero_limit, scale(u, k));
    return p;
}

// exp(q) = e^w (cos a, (sin a / a) u), a = ||u|| taken without overflow, and
// sin a / a = 1 at a = 0. Multiplying u itself by sin a / a (not its rounded
// direction by sin a) keeps tiny vector parts exact. A zero component of u
// stays the same zero, as C's cexp(w + 0i) = e^w + 0i, so exp of a real w is
// (e^w, 0, 0, 0) even where e^w overflows (inf, with the overflow flag, as
// np.exp). ||u|| beyond the largest float or an infinite u has no sine: NaN
// with the invalid flag. NaN stays NaN quietly (u's zeros stay).
template <class T> inline void exp(const Quat<T>& q, Quat<T>& r)
{
    Vec3<T> u = vector_part(q);
    Rescaling<T> scaling;
    // a = hi + lo: the rounding of ||u|| alone would move cos a and sin a by up
    // to half an ULP of a; the first-order correction in lo removes it. It is
    // taken for a in [2^-(p/2), 2^(p/2)) only: below, it is under an ULP of
    // cos a and of sin(a)/a (a lo is about a^2 eps) and would only underflow;
    // above, the neglected lo^2 / 2 would pass an ULP, and far above a's digits
    // say nothing of sin a (the result's norm e^w and direction stay exact).
    const Length<T> length = accurate_length(u, scaling);
    const T a = length.hi * scaling.undo;
    T s0, c0;
    sin_cos(a, s0, c0);
    constexpr T low = power_of_two<T>(-std::numeric_limits<T>::digits / 2);
    constexpr T high = power_of_two<T>(std::numeric_limits<T>::digits / 2);
    const bool corrected = magnitude(a) >= magnitude(low) && magnitude(a) < magnitude(high);
    const T a_lo = select(corrected, length.lo, T(0)) * scaling.undo;
    const T lo_over_a = select(corrected, length.ratio, T(0));
    const T c = c0 - s0 * a_lo;
    // sin(a + lo) / (a + lo) = k0 + (lo / a) (cos a - k0) to first order in lo,
    // with k0 = sin(a) / a: the correction is tiny, so k rounds as k0 does.
    // 1 at a = 0 (no 0/0 there).
    const bool real = is_zero(a);
    const T k0 = s0 / select(real, T(1), a);
    const T k = select(real, T(1), k0 + lo_over_a * (c0 - k0));
    const T m = std::exp(q.w);
    r = {m * c, select(is_zero(q.x), q.x, m * (k * q.x)), select(is_zero(q.y), q.y, m * (k * q.y)),
         select(is_zero(q.z), q.z, m * (k * q.z))};
}

// log(q) = (ln ||q||, theta n), the principal logarithm: theta in [0, pi], so
// exp(log q) = q and log(exp p) = p for ||vector part of p|| < pi. Near ||q|| = 1
// ln ||q|| is ln ||s|| - ln(factor) of the rescaled copy s (so no square
// overflows), and ln ||s|| near 1 (||s||^2 in [1/2, 2]) is
// (1/2) log1p((w - 1)(w + 1) + x^2 + y^2 + z^2), which keeps its accuracy where
// it is tiny ((w - 1) is exact there, Sterbenz), elsewhere (1/2) ln ||s||^2. log(0) = (-inf, 0, 0, 0) with the divide-by-zero flag, as
// np.log(0); for a negative real q = (w < 0, 0, 0, 0), (ln |w|, +-pi, 0, 0) (see
// polar). An infinite w with a finite u gives (inf, theta n), theta = 0 or pi;
// infinite components of u give NaN in the vector part (invalid).
template <class T> inline void log(const Quat<T>& q, Quat<T>& r)
{
    const Polar<T> p = polar(q);
    const bool near_one = magnitude(p.norm2) >= magnitude(T(0.5)) && magnitude(p.norm2) <= magnitude(T(2));
    // Both sides are computed: the near-one side gets the identity elsewhere,
    // so that (w - 1)(w + 1) neither overflows nor raises a flag.
    const Quat<T> t = select(near_one, p.s, Quat<T>{T(1), T(0), T(0), T(0)});
    const T d = (t.w - T(1)) * (t.w + T(1)) + (t.x * t.x + t.y * t.y + t.z * t.z);
    const T ln_norm = select(near_one, T(0.5) * std::log1p(d), T(0.5) * std::log(p.norm2)) + std::log(p.scaling.undo);
    r = {ln_norm, p.angle * p.direction.x, p.angle * p.direction.y, p.angle * p.direction.z};
}

// q^t = exp(t log q) = ||q||^t (cos t theta, sin t theta n) for a real
// exponent t, with ||q||^t from pow, not from exp(t ln ||q||) (whose error
// grows with t ln ||q||): pow(||s||^2, t/2) pow(1/factor, t) of the rescaled
// copy, the second a power of two to the t. The angle t theta is 0 where theta
// is (a positive real q, whose powers stay real even for an infinite t). As
// pow: q^0 = (1, 0, 0, 0) for every q (NaN included), q^1 = q and q^2 = q q
// exactly (the Hamilton product, so that i^2 = -1 and q ** 2 == q * q); 0^t
// is 0 for t > 0 and (inf, 0, 0, 0) with the divide-by-zero flag for t < 0. A
// zero component of n gives a zero component (as exp), and so does every one
// where sin t theta = 0. For a unit q this is the rotation by t times q's
// angle about q's axis, q's sign deciding which way round (q and -q give
// different powers unless t is an integer).
template <class T> inline void power(const Quat<T>& q, const T& t, Quat<T>& r)
{
    const bool zero = is_zero(t), one = order_key(t) == order_key(T(1)), two = order_key(t) == order_key(T(2));
    const Quat<T> identity = {T(1), T(0), T(0), T(0)};
    // Each way is computed; the ones not used get the identity, so raise no flag.
    const Polar<T> p = polar(select(zero || one || two, identity, q));
    const Quat<T> square_of = select(two, q, identity);
    Quat<T> square;
    mul(square_of, square_of, square);
    // ||q||^t = ||s||^t undo^t of the rescaled copy s (||s|| in [1, 4)). Where
    // undo^t is 0 or inf, so is ||q||^t, whatever ||s||^t: that factor is then
    // not computed (its exponent 0), as it could overflow where the other
    // underflows, with a NaN (inf * 0) and a flag the result does not have.
    const T by_undo = std::pow(p.scaling.undo, t);
    const bool beyond = is_zero(by_undo) || is_infinite(by_undo);
    const T m = select(beyond, by_undo, std::pow(p.norm2, select(beyond, T(0), t / T(2))) * by_undo);
    const T angle = select(is_zero(p.angle), p.angle, t * p.angle);
    T s, c;
    sin_cos(angle, s, c);
    // Where sin t theta = 0 the vector part is 0, also where ||q||^t is
    // infinite (0^t for t < 0, an infinite w): not inf * 0.
    const T k = select(is_zero(s), T(1), m) * s;
    const Vec3<T>& n = p.direction;
    const Quat<T> general = {m * c, select(is_zero(n.x), n.x, k * n.x), select(is_zero(n.y), n.y, k * n.y),
                             select(is_zero(n.z), n.z, k * n.z)};
    r = select(zero, identity, select(one, q, select(two, square, general)));
}

}  // namespace qio
