// sin x and cos x together, and atan2(y, x), in the project's own code, for one
// number and for lanes of them (lanes.hpp), so that kernels using them (versor:
// from_axis_angle, from_euler, ...; to_axis_angle, to_rotvec) compile to
// either, and a lane gives the one-item result bit for bit. (Kernels that run
// one item at a time call the C library's atan2, faster for one number.) atan2 is described
// at reduced_atan2 below: fdlibm's atan, its quotient's rounding recovered,
// within 1 ULP (0.85 measured); the C library's for zeros, infinities, NaN
// and magnitudes beyond 2^+-500.
//
// Method (the classic one of Cody and Waite as fdlibm and FreeBSD's msun apply
// it; the constants are theirs):
//  * reduction: n = x 2/pi rounded to an integer, y = x - n pi/2 with pi/2 in
//    four pieces. The first three have at most 33 significant bits, so their
//    products with |n| < 2^20 are exact; the subtractions' rounding errors are
//    recovered exactly (two-sum), so y is known as an unevaluated sum hi + lo
//    to about 2^-130 absolute, far below the distance of any double from a
//    multiple of pi/2 (about 2^-61 at the least, Muller's worst case over all
//    doubles): the reduction costs nothing of the result's accuracy, near
//    multiples of pi/2 included. No branch.
//  * on [-pi/4, pi/4]: fdlibm's minimax polynomials of degree 13 (sin) and 14
//    (cos), with the first-order correction in lo; the error of each is below
//    2^-58 relative, and the result is within 1 ULP (measured, see
//    tests/test_trig.py and benchmarks/RESULTS.md);
//  * n mod 4 picks the pair (sin y, cos y), (cos y, -sin y), ... by selects.
// Outside [2^-100, 2^20) (and not 0) the C library takes the argument: huge
// angles need its exact reduction, tiny ones would underflow in the
// polynomial's powers (sin x = x and cos x = 1 there anyway), and infinite and
// NaN ones need its flags (invalid for inf, quiet for NaN). A lane block with
// any such value goes through the one-item function lane by lane.
//
// float is computed in double, with a reduction in two pieces and FreeBSD's
// shorter polynomials, and rounded once: within about half an ULP.
#pragma once

#include <cmath>

#include "common.hpp"
#include "lanes.hpp"

namespace qio {

namespace trig {

// Where the polynomial path applies: |x| in [2^-100, 2^20), or x = 0.
constexpr double smallest = 0x1p-100, largest = 0x1p20;

// 2/pi, and pi/2 = pio2_1 + pio2_2 + pio2_3 + pio2_3t (fdlibm's e_rem_pio2.c).
constexpr double two_over_pi = 0x1.45f306dc9c883p-1;
constexpr double pio2_1 = 0x1.921fb54400000p+0, pio2_2 = 0x1.0b4611a600000p-34, pio2_3 = 0x1.3198a2e000000p-69,
                 pio2_3t = 0x1.b839a252049c1p-104;
// Adding 1.5 * 2^52 rounds a number below 2^51 in magnitude to an integer,
// which then sits in the low bits of the sum's mantissa (two's complement).
constexpr double round_shift = 0x1.8p52;

// sin on [-pi/4, pi/4]: x + S1 x^3 + ... + S6 x^13 (fdlibm's k_sin.c).
constexpr double S1 = -0x1.5555555555549p-3, S2 = 0x1.111111110f8a6p-7, S3 = -0x1.a01a019c161d5p-13,
                 S4 = 0x1.71de357b1fe7dp-19, S5 = -0x1.ae5e68a2b9cebp-26, S6 = 0x1.5d93a5acfd57cp-33;
// cos on [-pi/4, pi/4]: 1 - x^2/2 + C1 x^4 + ... + C6 x^14 (fdlibm's k_cos.c).
constexpr double C1 = 0x1.555555555554cp-5, C2 = -0x1.6c16c16c15177p-10, C3 = 0x1.a01a019cb1590p-16,
                 C4 = -0x1.27e4f809c52adp-22, C5 = 0x1.1ee9ebdb4b1c4p-29, C6 = -0x1.8fae9be8838d4p-37;
// For float results, computed in double: pi/2 - pio2_1 in one piece, and
// FreeBSD's shorter polynomials (k_sinf.c, k_cosf.c: errors below 2^-37.5 and
// 2^-34.1 on [-pi/4, pi/4], a thousandth of a float ULP).
constexpr double pio2_1t = 0x1.0b4611a626331p-34;
constexpr double FS1 = -0x1.5555554cbac77p-3, FS2 = 0x1.11110896efbb2p-7, FS3 = -0x1.a00f9e2cae774p-13,
                 FS4 = 0x1.6cd878c3b46a7p-19;
constexpr double FC0 = -0x1.ffffffd0c5e81p-2, FC1 = 0x1.55553e1053a42p-5, FC2 = -0x1.6c087e80f1e27p-10,
                 FC3 = 0x1.99342e0ee5069p-16;

// The bits of n mod 4, for n as round_shift + n holds it (see above).
inline bool odd_quadrant(double shifted) { return (magnitude(shifted) & 1) != 0; }
inline bool sin_negative(double shifted) { return (magnitude(shifted) & 2) != 0; }
inline bool cos_negative(double shifted) { return ((magnitude(shifted) + 1) & 2) != 0; }

#if QIO_HAS_LANES
template <int W> inline LaneMask<double, W> lane_bit(const Lanes<double, W>& shifted, int add, int bit)
{
    typename LaneMask<double, W>::Vector b;
    std::memcpy(&b, &shifted.v, sizeof b);
    return {((b + add) & bit) != 0};
}
template <int W> inline LaneMask<double, W> odd_quadrant(const Lanes<double, W>& shifted)
{
    return lane_bit(shifted, 0, 1);
}
template <int W> inline LaneMask<double, W> sin_negative(const Lanes<double, W>& shifted)
{
    return lane_bit(shifted, 0, 2);
}
template <int W> inline LaneMask<double, W> cos_negative(const Lanes<double, W>& shifted)
{
    return lane_bit(shifted, 1, 2);
}
#endif

// sin x and cos x from sin y and cos y, y = x - n pi/2: n mod 4 picks
// (sin y, cos y), (cos y, -sin y), (-sin y, -cos y) or (-cos y, sin y).
template <class D> inline void by_quadrant(D x, D shifted, D sine, D cosine, D& s, D& c)
{
    const auto odd = odd_quadrant(shifted);
    const D s_abs = select(odd, cosine, sine), c_abs = select(odd, sine, cosine);
    // The sums of the polynomials turn -0 into +0: sin(-0) is -0.
    s = select(is_zero(x), x, select(sin_negative(shifted), -s_abs, s_abs));
    c = select(cos_negative(shifted), -c_abs, c_abs);
}

// sin x and cos x for x with |x| < 2^20 (D: double, or lanes of double).
template <class D> inline void reduced_sin_cos(D x, D& s, D& c)
{
    const D shifted = x * D(two_over_pi) + D(round_shift);
    const D n = shifted - D(round_shift);
    // x - n pi/2: each product exact, each subtraction's error kept.
    const D a = x - n * D(pio2_1);
    const D p2 = n * D(pio2_2), b = a - p2;
    const D p3 = n * D(pio2_3), d = b - p3;
    const D tail = (two_sum_error(a, -p2, b) + two_sum_error(b, -p3, d)) - n * D(pio2_3t);
    const D hi = d + tail, lo = (d - hi) + tail;

    const D z = hi * hi, z2 = z * z, v = z * hi;
    // sin(hi + lo) = sin hi + lo cos hi, cos hi ~ 1 - z/2 (k_sin.c's arrangement).
    const D r = D(S2) + z * (D(S3) + z * (D(S4) + z * (D(S5) + z * D(S6))));
    const D sine = hi - ((z * (D(0.5) * lo - v * r) - lo) - v * D(S1));
    // cos(hi + lo) = cos hi - lo sin hi; 1 - z/2 as w plus its rounding error.
    const D q = z * (D(C1) + z * (D(C2) + z * D(C3))) + z2 * z2 * (D(C4) + z * (D(C5) + z * D(C6)));
    const D half_z = D(0.5) * z, w = D(1) - half_z;
    const D cosine = w + (((D(1) - w) - half_z) + (z * q - hi * lo));

    by_quadrant(x, shifted, sine, cosine, s, c);
}

// The same for x a float (as a double): y = x - n pi/2 to about 2^-66
// absolute, below a thousandth of a float ULP of the result even for the floats
// nearest to multiples of pi/2 (which tests/test_trig.py measures).
template <class D> inline void reduced_sin_cos_for_float(D x, D& s, D& c)
{
    const D shifted = x * D(two_over_pi) + D(round_shift);
    const D n = shifted - D(round_shift);
    const D y = (x - n * D(pio2_1)) - n * D(pio2_1t);
    const D z = y * y, z2 = z * z, v = z * y;
    const D sine = (y + v * (D(FS1) + z * D(FS2))) + v * z2 * (D(FS3) + z * D(FS4));
    const D cosine = ((D(1) + z * D(FC0)) + z2 * D(FC1)) + (z2 * z) * (D(FC2) + z * D(FC3));
    by_quadrant(x, shifted, sine, cosine, s, c);
}

// atan2 (fdlibm's s_atan.c): atan(1/2) and atan(1) = pi/4 as hi + lo, pi/2
// likewise, and the polynomial of atan t = t - t^3 (A0 + t^2 A1 + ...) on
// |t| < 7/16.
constexpr double atan_half_hi = 0x1.dac670561bb4fp-2, atan_half_lo = 0x1.a2b7f222f65e2p-56;
constexpr double atan_one_hi = 0x1.921fb54442d18p-1, atan_one_lo = 0x1.1a62633145c07p-55;
constexpr double pio2_hi = 0x1.921fb54442d18p+0, pio2_lo = 0x1.1a62633145c07p-54;
constexpr double A0 = 0x1.555555555550dp-2, A1 = -0x1.999999998ebc4p-3, A2 = 0x1.24924920083ffp-3,
                 A3 = -0x1.c71c6fe231671p-4, A4 = 0x1.745cdc54c206ep-4, A5 = -0x1.3b0f2af749a6dp-4,
                 A6 = 0x1.10d66a0d03d51p-4, A7 = -0x1.dde2d52defd9ap-5, A8 = 0x1.97b4b24760debp-5,
                 A9 = -0x1.2b4442c6a6c2fp-5, A10 = 0x1.0ad3ae322da11p-6;
// Where it applies: the larger of |y| and |x| in [2^-500, 2^500) (so that no
// product below overflows or underflows), the other anything finite.
constexpr double atan2_smallest = 0x1p-500, atan2_largest = 0x1p500;

// What atan2 (and its callers) need of a number or of lanes, from the bits
// (quiet on every value): |x|, |a| < |b|, the sign bit, |m| with the sign of s.
template <class T, class = std::enable_if_t<std::is_floating_point_v<T>>> inline T absolute(T x)
{
    return from_bits<T>(magnitude(x));
}
template <class T, class = std::enable_if_t<std::is_floating_point_v<T>>> inline bool smaller(T a, T b)
{
    return magnitude(a) < magnitude(b);
}
template <class T, class = std::enable_if_t<std::is_floating_point_v<T>>> inline bool negative(T x)
{
    return std::signbit(x);
}
inline double with_sign_of(double m, double s) { return std::copysign(m, s); }
#if QIO_HAS_LANES
template <class T, int W> inline Lanes<T, W> absolute(const Lanes<T, W>& x)
{
    const typename LaneMask<T, W>::Vector b = magnitude_bits(x);
    Lanes<T, W> r;
    std::memcpy(&r.v, &b, sizeof b);
    return r;
}
template <class T, int W> inline LaneMask<T, W> smaller(const Lanes<T, W>& a, const Lanes<T, W>& b)
{
    return {magnitude_bits(a) < magnitude_bits(b)};
}
template <class T, int W> inline LaneMask<T, W> negative(const Lanes<T, W>& x)
{
    typename LaneMask<T, W>::Vector b;
    std::memcpy(&b, &x.v, sizeof b);
    return {b < 0};
}
template <class T, int W> inline Lanes<T, W> with_sign_of(const Lanes<T, W>& m, const Lanes<T, W>& s)
{
    using S = std::make_signed_t<Bits<T>>;
    typename LaneMask<T, W>::Vector a, b;
    std::memcpy(&a, &m.v, sizeof a);
    std::memcpy(&b, &s.v, sizeof b);
    const S sign = std::numeric_limits<S>::min();
    a = (a & ~sign) | (b & sign);
    Lanes<T, W> r;
    std::memcpy(&r.v, &a, sizeof a);
    return r;
}
#endif

// atan2(y, x) where it applies (above). With m and M the smaller and larger of
// |y| and |x|: r = m / M in [0, 1], its rounding error recovered exactly
// (Dekker's product) as r_lo; atan r from fdlibm's reduction (atan(1/2) +
// atan t or pi/4 + atan t with t = (2r - 1)/(2 + r) or (r - 1)/(r + 1) above
// 7/16) and polynomial, plus r_lo / (1 + r^2); then pi/2 - atan r where |y| > |x|,
// pi - that where x < 0 (either zero), the constant's two parts added exactly
// (two-sum) before the rest; and the sign of y. Below 2^-100, atan r = r.
template <class D> inline D reduced_atan2(D y, D x)
{
    const D ax = absolute(x), ay = absolute(y);
    const auto swap = smaller(ax, ay);
    const D m = select(swap, ax, ay), big = select(swap, ay, ax);
    const D r = m / big;
    // Below 2^-100 the correction and the polynomial are beneath an ULP, and
    // would underflow: they are computed on 0 there.
    const auto tiny = smaller(r, D(smallest));
    const D rr = select(tiny, D(0), r), mm = select(tiny, D(0), m);
    const D p = rr * big;
    const D r_lo = ((mm - p) - product_error<double>(rr, big, p)) / big;  // mm - p is exact (Sterbenz)
    const auto first = smaller(rr, D(0.4375)), second = smaller(rr, D(0.6875));
    const D a = select(first, D(1), select(second, D(2), D(1))), b = select(first, D(0), D(1));
    const D head = select(first, D(0), select(second, D(atan_half_hi), D(atan_one_hi)));
    const D head_lo = select(first, D(0), select(second, D(atan_half_lo), D(atan_one_lo)));
    const D t = (a * rr - b) / (a + b * rr);
    const D z = t * t, w = z * z;
    const D odd = z * (D(A0) + w * (D(A2) + w * (D(A4) + w * (D(A6) + w * (D(A8) + w * D(A10))))));
    const D even = w * (D(A1) + w * (D(A3) + w * (D(A5) + w * (D(A7) + w * D(A9)))));
    const D tail = (t - (t * (odd + even) - (head_lo + r_lo / (D(1) + rr * rr)))) + select(tiny, r, D(0));
    // atan r = head + tail; theta = k +- atan r.
    const auto x_negative = negative(x);
    const auto minus = (swap && !x_negative) || (!swap && x_negative);
    const D k = select(swap, D(pio2_hi), select(x_negative, D(2 * pio2_hi), D(0)));
    const D k_lo = select(swap, D(pio2_lo), select(x_negative, D(2 * pio2_lo), D(0)));
    const D h = select(minus, -head, head), rest = select(minus, -tail, tail);
    const D sum = k + h;
    return with_sign_of(sum + ((two_sum_error(k, h, sum) + k_lo) + rest), y);
}

inline bool polynomial_applies(double x)
{
    const Bits<double> m = magnitude(x);
    return m == 0 || (m >= magnitude(smallest) && m < magnitude(largest));
}

inline void library_sin_cos(double x, double& s, double& c)
{
#if defined(__GLIBC__)
    ::sincos(x, &s, &c);  // one reduction for the pair
#else
    s = std::sin(x), c = std::cos(x);
#endif
}

}  // namespace trig

inline void sin_cos(double x, double& s, double& c)
{
    if (trig::polynomial_applies(x))
        trig::reduced_sin_cos(x, s, c);
    else
        trig::library_sin_cos(x, s, c);
}
inline void sin_cos(float x, float& s, float& c)
{
    const double xd = x;
    double sd, cd;
    if (trig::polynomial_applies(xd))
        trig::reduced_sin_cos_for_float(xd, sd, cd);
    else
        trig::library_sin_cos(xd, sd, cd);
    s = float(sd), c = float(cd);
}

// atan2(y, x), the kernels' own where both are finite and the larger magnitude
// lies in [2^-500, 2^500); the C library's elsewhere (zeros, infinities, NaN,
// the extremes). float in double, rounded once.
inline double atan2(double y, double x)
{
    const Bits<double> m = larger(magnitude(y), magnitude(x));  // NaN's bits are the largest
    if (m >= magnitude(trig::atan2_smallest) && m < magnitude(trig::atan2_largest)) return trig::reduced_atan2(y, x);
    return std::atan2(y, x);
}
inline float atan2(float y, float x) { return float(atan2(double(y), double(x))); }

#if QIO_HAS_LANES

template <int W> inline void sin_cos(Lanes<double, W> x, Lanes<double, W>& s, Lanes<double, W>& c)
{
    if (all_in_range<double, W>(magnitude_bits(x), trig::smallest, trig::largest)) {
        trig::reduced_sin_cos(x, s, c);
        return;
    }
    for (int i = 0; i < W; ++i) {
        double si, ci;
        sin_cos(x.v[i], si, ci);
        s.v[i] = si, c.v[i] = ci;
    }
}
// Each half of the float lanes as lanes of double (the double ones' width:
// wider vectors than the target's would be split by the compiler anyway).
template <int W> inline void sin_cos(Lanes<float, W> x, Lanes<float, W>& s, Lanes<float, W>& c)
{
    constexpr int H = W / 2;
    for (int h = 0; h < 2; ++h) {
        Lanes<double, H> xd, sd, cd;
        for (int i = 0; i < H; ++i) xd.v[i] = double(x.v[h * H + i]);
        if (all_in_range<double, H>(magnitude_bits(xd), trig::smallest, trig::largest)) {
            trig::reduced_sin_cos_for_float(xd, sd, cd);
            for (int i = 0; i < H; ++i) s.v[h * H + i] = float(sd.v[i]), c.v[h * H + i] = float(cd.v[i]);
        }
        else {
            for (int i = 0; i < H; ++i) {
                float si, ci;
                sin_cos(x.v[h * H + i], si, ci);
                s.v[h * H + i] = si, c.v[h * H + i] = ci;
            }
        }
    }
}

template <int W> inline Lanes<double, W> atan2(Lanes<double, W> y, Lanes<double, W> x)
{
    const auto m = lane_larger(magnitude_bits(y), magnitude_bits(x));
    if (all_in_range<double, W>(m, trig::atan2_smallest, trig::atan2_largest) && none_zero<double, W>(m))
        return trig::reduced_atan2(y, x);
    Lanes<double, W> r;
    for (int i = 0; i < W; ++i) r.v[i] = atan2(y.v[i], x.v[i]);
    return r;
}
template <int W> inline Lanes<float, W> atan2(Lanes<float, W> y, Lanes<float, W> x)
{
    constexpr int H = W / 2;
    Lanes<float, W> r;
    for (int h = 0; h < 2; ++h) {
        Lanes<double, H> yd, xd;
        for (int i = 0; i < H; ++i) yd.v[i] = double(y.v[h * H + i]), xd.v[i] = double(x.v[h * H + i]);
        const Lanes<double, H> rd = atan2(yd, xd);
        for (int i = 0; i < H; ++i) r.v[h * H + i] = float(rd.v[i]);
    }
    return r;
}

#endif  // QIO_HAS_LANES

// The versor (cos(a/2), sin(a/2) u) of a rotation by a about the unit axis u
// (as unit_axis gives it: NaN components give an all-NaN result, w included).
template <class T> inline Quat<T> versor(const Vec3<T>& u, T angle)
{
    T s, c;
    sin_cos(angle / T(2), s, c);
    return {select(is_nan(u.x), u.x, c), u.x * s, u.y * s, u.z * s};
}

}  // namespace qio
