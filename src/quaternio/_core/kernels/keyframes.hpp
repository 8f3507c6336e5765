// Kernels of the keyframes family: the maps between a rotation vector's
// derivatives and the angular rate and acceleration of the rotation it
// describes, which RotationSpline (_keyframes.py) needs to build its cubic
// rotation vectors and to differentiate them.
//
// For a rotation R(t) = exp(r(t)) written as a rotation vector r with
// θ = |r| and X = [r]x (X v = r x v, X² = r rᵀ - θ² I), the body-frame angular
// rate ω (R' = R [ω]x) and the derivative r' are related by
//   r' = A(r) ω,   A(r) = I + X/2 + a(θ) X²,      a = (1 - (θ/2) cot(θ/2)) / θ²
//   ω = B(r) r',   B(r) = I - k1(θ) X + k2(θ) X², k1 = (1 - cos θ) / θ², k2 = (θ - sin θ) / θ³
// (B = A⁻¹), and the angular acceleration is
//   ω' = B(r) r'' + N(r, r'),
//   N = (r.r') (n1(θ) r x r' + n2(θ) r x (r x r')) + k2(θ) r' x (r x r'),
//   n1 = (2 (1 - cos θ) - θ sin θ) / θ⁴,   n2 = (3 sin θ - θ cos θ - 2θ) / θ⁵
// (r' = A(r) ω is Bortz's rotation-vector equation, J. E. Bortz, "A new
// mathematical formulation for strapdown inertial navigation", IEEE Trans.
// Aerospace and Electronic Systems 7, 1971, with (θ/2) cot(θ/2) =
// θ sin θ / (2 (1 - cos θ)); B and N are what SciPy's RotationSpline writes).
//
// The five coefficients are even functions of θ, written as functions of
// s = θ². Each has a removable singularity at 0 and cancels there when
// evaluated as it reads (n2 loses about 1/θ⁴ of its relative accuracy), so for
// s < 1 each is its Taylor series in s, truncated where the terms fall below
// the double rounding (a's series, from the Bernoulli numbers, converges for
// θ < 2π), and for s >= 1 the closed form, with sin θ = 2 sin(θ/2) cos(θ/2) and
// 1 - cos θ = 2 sin²(θ/2) from one sin_cos of θ/2, which keeps a accurate up
// to θ = π (cot(θ/2) -> 0) where 1 + cos θ would cancel. A (and a) is singular
// at θ = 2π; rotation vectors from to_rotvec have θ <= π. NaN in gives NaN
// quietly; an infinite vector gives NaN with the invalid flag (sin of inf).
#pragma once

#include <cmath>
#include <cstddef>

#include "common.hpp"
#include "trig.hpp"

namespace qio {

namespace keyframes_detail {

// c[0] + c[1] s + c[2] s² + ..., by Horner's rule.
template <class T, std::size_t N> inline T series(T s, const double (&c)[N])
{
    T r = T(c[N - 1]);
    for (std::size_t i = N - 1; i-- > 0;) r = r * s + T(c[i]);
    return r;
}

// The Taylor coefficients in s = θ², exact rationals rounded to double:
// a: -(-1)^n B_2n / (2n)! for n >= 1, k1: (-1)^m / (2m + 2)!, k2: (-1)^m / (2m + 3)!,
// n1: (-1)^m 2 (m + 1) / (2m + 4)!, n2: (-1)^(m+1) 2 (m + 1) / (2m + 5)!.
constexpr double a_series[] = {0.08333333333333333,    0.001388888888888889,   3.306878306878307e-05,
                               8.267195767195768e-07,  2.08767569878681e-08,   5.284190138687493e-10,
                               1.3382536530684679e-11, 3.3896802963225827e-13, 8.586062056277845e-15,
                               2.174868698558062e-16,  5.5090028283602295e-18, 1.3954464685812522e-19};
constexpr double k1_series[] = {0.5,
                                -0.041666666666666664,
                                0.001388888888888889,
                                -2.48015873015873e-05,
                                2.755731922398589e-07,
                                -2.08767569878681e-09,
                                1.1470745597729725e-11,
                                -4.779477332387385e-14,
                                1.5619206968586225e-16,
                                -4.110317623312165e-19};
constexpr double k2_series[] = {0.16666666666666666,
                                -0.008333333333333333,
                                0.0001984126984126984,
                                -2.7557319223985893e-06,
                                2.505210838544172e-08,
                                -1.6059043836821613e-10,
                                7.647163731819816e-13,
                                -2.8114572543455206e-15,
                                8.22063524662433e-18,
                                -1.9572941063391263e-20};
constexpr double n1_series[] = {0.08333333333333333,
                                -0.005555555555555556,
                                0.00014880952380952382,
                                -2.204585537918871e-06,
                                2.08767569878681e-08,
                                -1.376489471727567e-10,
                                6.691268265342339e-13,
                                -2.499073114973796e-15,
                                7.398571721961897e-18,
                                -1.7793582784901146e-20};
constexpr double n2_series[] = {-0.016666666666666666,
                                0.0007936507936507937,
                                -1.6534391534391536e-05,
                                2.0041686708353376e-07,
                                -1.6059043836821615e-09,
                                9.17659647818378e-12,
                                -3.936040156083729e-14,
                                1.3153016394598927e-16,
                                -3.523129391410427e-19,
                                7.736340341261368e-22};

// The coefficients of one rotation vector (see the top of this file).
template <class T> struct Coefficients {
    T s;              // θ²
    T a, k1, k2;      // of A and B
    T n1, n2;         // of N (whose third coefficient is k2)
};

template <class T> inline Coefficients<T> coefficients(const Vec3<T>& r)
{
    Coefficients<T> c;
    const T s = dot(r, r);
    c.s = s;
    const bool small = magnitude(s) < magnitude(T(1));
    // Both sides are computed: the closed forms get θ = 1 where the series is used.
    const T ss = select(small, T(1), s);
    const T theta = sqrt(ss);
    T sh, ch;
    sin_cos(theta / T(2), sh, ch);
    const T sin_theta = T(2) * sh * ch;
    const T one_minus_cos = T(2) * sh * sh;
    const T ss2 = ss * ss;
    c.a = select(small, series(s, a_series), (T(1) - theta / T(2) * ch / sh) / ss);
    c.k1 = select(small, series(s, k1_series), one_minus_cos / ss);
    c.k2 = select(small, series(s, k2_series), (theta - sin_theta) / (theta * ss));
    c.n1 = select(small, series(s, n1_series), (T(2) * one_minus_cos - theta * sin_theta) / ss2);
    c.n2 = select(small, series(s, n2_series),
                  (T(3) * sin_theta - theta * (T(3) - one_minus_cos)) / (ss2 * theta));
    return c;
}

// I d + X/2 * h + c X² = (d - c s) I + c r rᵀ + h X, the form of A and B.
template <class T> inline Mat3<T> identity_skew_square(const Vec3<T>& r, T h, T c, T s)
{
    const T d = T(1) - c * s;
    const T cx = c * r.x, cy = c * r.y, cz = c * r.z;
    const T hx = h * r.x, hy = h * r.y, hz = h * r.z;
    return {{{d + cx * r.x, cy * r.x - hz, cz * r.x + hy},
             {cx * r.y + hz, d + cy * r.y, cz * r.y - hx},
             {cx * r.z - hy, cy * r.z + hx, d + cz * r.z}}};
}

// B(r) v = v - k1 r x v + k2 r x (r x v).
template <class T> inline Vec3<T> apply_b(const Vec3<T>& r, const Coefficients<T>& c, const Vec3<T>& v)
{
    const Vec3<T> rv = cross(r, v), rrv = cross(r, rv);
    return {v.x - c.k1 * rv.x + c.k2 * rrv.x, v.y - c.k1 * rv.y + c.k2 * rrv.y, v.z - c.k1 * rv.z + c.k2 * rrv.z};
}

}  // namespace keyframes_detail

// A(r), the matrix taking the angular rate ω to the derivative of the rotation
// vector r: r' = A(r) ω.
template <class T> inline void rotvec_dot_matrix(const Vec3<T>& r, Mat3<T>& m)
{
    const auto c = keyframes_detail::coefficients(r);
    m = keyframes_detail::identity_skew_square(r, T(0.5), c.a, c.s);
}

// B(r) = A(r)⁻¹, the matrix taking r' to the angular rate: ω = B(r) r'.
template <class T> inline void angular_rate_matrix(const Vec3<T>& r, Mat3<T>& m)
{
    const auto c = keyframes_detail::coefficients(r);
    m = keyframes_detail::identity_skew_square(r, T(0) - c.k1, c.k2, c.s);
}

// The angular rate ω = B(r) r' of a rotation vector r changing at the rate r'.
template <class T> inline void angular_rate_of_rotvec(const Vec3<T>& r, const Vec3<T>& dr, Vec3<T>& w)
{
    const auto c = keyframes_detail::coefficients(r);
    w = keyframes_detail::apply_b(r, c, dr);
}

// The angular acceleration ω' = B(r) r'' + N(r, r') of a rotation vector r with
// the derivatives r', r''. With r'' = 0 it is the nonlinear term N alone.
template <class T>
inline void angular_acceleration_of_rotvec(const Vec3<T>& r, const Vec3<T>& dr, const Vec3<T>& ddr, Vec3<T>& e)
{
    const auto c = keyframes_detail::coefficients(r);
    const Vec3<T> linear = keyframes_detail::apply_b(r, c, ddr);
    const T dp = dot(r, dr);
    const Vec3<T> cp = cross(r, dr), ccp = cross(r, cp), dccp = cross(dr, cp);
    const T p1 = dp * c.n1, p2 = dp * c.n2;
    e = {linear.x + (p1 * cp.x + p2 * ccp.x + c.k2 * dccp.x), linear.y + (p1 * cp.y + p2 * ccp.y + c.k2 * dccp.y),
         linear.z + (p1 * cp.z + p2 * ccp.z + c.k2 * dccp.z)};
}

}  // namespace qio
