// What every kernel family builds on: the value types, the lane model, and the
// bit-level helpers (classification, order, rescaling, reciprocals).
//
// Rules for the kernels (kernels/*.hpp, see docs/architecture.md):
//  * no Python.h, no NumPy: plain C++17 on plain values, so the math can be read
//    (and tested, tests/cpp/) without the gufunc machinery around it;
//  * a kernel registered as a gufunc has the form
//        void name([const Parameters& p,] const In&... inputs, Out&... outputs)
//    inputs first, outputs last; gufunc.hpp derives the loop and the gufunc
//    signature from that parameter list;
//  * kernels never raise: degenerate input gives NaN and sets the IEEE flags,
//    which NumPy reports according to np.errstate; a condition that is not a
//    floating-point exception (gimbal lock, say) is reported with report().
//  * the lane model: choices between values are select(mask, a, b), and masks
//    come from the bit tests below (is_zero, is_nan, order_key, ...), never from
//    ?: or if on values, so that one source compiles to one item now and to a
//    batch of SIMD lanes later (where T is a lane type and a mask a lane mask).
//
// Conventions: a quaternion is (w, x, y, z) = w + xi + yj + zk, Hamilton's rules
// (i^2 = j^2 = k^2 = ijk = -1). Matrices act on column vectors, rotations are
// active and right-handed.
#pragma once

#include <cfenv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>

namespace qio {

// Per-gufunc constants a kernel may take as its first parameter derive from
// this (gufunc.hpp passes them through NumPy's loop data).
struct Parameters {};

// A variable-length core dimension named Name of V values, read with rows[i]
// and rows.size() (see gufunc.hpp, which defines it): declared here so that a
// kernel header that takes one (estimation.hpp) compiles wherever it is included.
template <class V, char Name = 'n'> class Rows;

template <class T> struct Quat { T w, x, y, z; };
template <class T> struct Vec3 { T x, y, z; };
template <class T> struct Mat3 { T m[3][3]; };  // m[row][col]
template <class T> struct Mat4 { T m[4][4]; };  // m[row][col]
// A dual quaternion real + eps dual (eps^2 = 0): a rigid motion when real is a
// unit quaternion and dual = t real / 2, t the translation (as a pure quaternion).
template <class T> struct DualQuat { Quat<T> real, dual; };
// Exponential coordinates of a rigid motion, (rotation vector, rho), SciPy's
// RigidTransform.as_exp_coords order: the twist whose exponential it is.
template <class T> struct Twist { Vec3<T> rotvec, rho; };

// ---------------------------------------------------------------- lane model

// select(mask, a, b): a where mask holds, else b. For one item a mask is a
// bool; a lane type will give its own overloads (a blend on a lane mask), so a
// kernel written with select compiles to either without change. By value, and
// component by component for the vector types: each becomes a conditional move
// (a select of whole structs through references made the compiler keep them in
// memory, which doubled from_matrix's time).
template <class V, class = std::enable_if_t<std::is_arithmetic_v<V>>> inline V select(bool mask, V a, V b)
{
    return mask ? a : b;
}
template <class T> inline Quat<T> select(bool mask, const Quat<T>& a, const Quat<T>& b)
{
    return {select(mask, a.w, b.w), select(mask, a.x, b.x), select(mask, a.y, b.y), select(mask, a.z, b.z)};
}
template <class T> inline Vec3<T> select(bool mask, const Vec3<T>& a, const Vec3<T>& b)
{
    return {select(mask, a.x, b.x), select(mask, a.y, b.y), select(mask, a.z, b.z)};
}
template <class T> inline DualQuat<T> select(bool mask, const DualQuat<T>& a, const DualQuat<T>& b)
{
    return {select(mask, a.real, b.real), select(mask, a.dual, b.dual)};
}
// choose(index, candidates): candidates[index], for a choice among more than
// two values. For one item it is one indexed load (nested selects of whole
// vectors cost a conditional move per component and level); a lane type will
// blend by index masks.
template <class V, std::size_t N> inline V choose(int index, const V (&candidates)[N]) { return candidates[index]; }

// ---------------------------------------------------------------- conditions

// What a kernel reports that is not a floating-point exception: each is a bit,
// OR-ed into the calling thread's word by report() without a branch and read
// (and cleared) by the Python layer after the gufunc call, which turns each
// bit into a UserWarning with the message below. NumPy runs a gufunc's loop
// in the thread that called it, so the word is the caller's.
enum Condition : unsigned {
    condition_gimbal_lock = 1u << 0,
    condition_testing = 1u << 31,  // raised only by the _testing gufuncs
};
struct ConditionText {
    Condition condition;
    const char* message;
};
constexpr ConditionText condition_texts[] = {
    {condition_gimbal_lock,
     "gimbal lock: the first and third angles are not independent; the third angle was set to zero"},
    {condition_testing, "a test condition was reported"},
};
inline thread_local unsigned reported_conditions = 0;
inline void report(bool when, Condition condition) { reported_conditions |= when ? unsigned(condition) : 0u; }

// ---------------------------------------------------------------- helpers

// The square root, called unqualified by the kernels so that a lane type
// finds its own (lanes.hpp) where T is one.
inline float sqrt(float x) { return std::sqrt(x); }
inline double sqrt(double x) { return std::sqrt(x); }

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
template <class T> inline T reciprocal_of_norm(T n) { return select(is_zero(n), T(0), T(1)) / n; }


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
    return {select(outside, factor, T(1)), select(outside, undo, T(1))};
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

// The factor that takes a length measured in `inner`'s scale (a part of a
// vector rescaled on its own) to `outer`'s (the whole vector's): undo of the one
// times factor of the other, both powers of two, at most 1 (the part is no
// larger than the whole). Where the part is so much smaller than the whole that
// this is a subnormal power of two (exact) or 0, the part's length in the whole's
// scale is a subnormal or below the smallest float, and rounds as such.
template <class T> inline T relative_scale(const Rescaling<T>& inner, const Rescaling<T>& outer)
{
    return inner.undo * outer.factor;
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
    return sqrt(dot(v, v));
}

// ---------------------------------------------------------------- vectors, accurately

// a b - c d to within about one rounding of the result (Kahan's algorithm:
// Jeannerod, Louvet and Muller, Math. Comp. 82 (2013) 2245), however much the
// two products cancel. c d is rounded, its rounding error recovered exactly by
// a fused multiply-add, and the other product fused with the rounded one.
template <class T> inline T difference_of_products(T a, T b, T c, T d)
{
    const T cd = c * d;
    const T error = std::fma(-c, d, cd);  // cd - c d, exactly
    return std::fma(a, b, -cd) + error;
}

// a x b with every component accurate relative to itself: the cross product of
// two nearly parallel vectors is a difference of nearly equal products, which
// the plain formula (cross() in common.hpp) gets only to rounding of |a||b|.
template <class T> inline Vec3<T> accurate_cross(const Vec3<T>& a, const Vec3<T>& b)
{
    return {difference_of_products(a.y, b.z, a.z, b.y), difference_of_products(a.z, b.x, a.x, b.z),
            difference_of_products(a.x, b.y, a.y, b.x)};
}

// 1, or NaN with the invalid flag where `mask` holds: 0/0 computed, not a
// branch, for results that are undefined although no arithmetic raises.
template <class T> inline T one_or_invalid(bool mask)
{
    const T z = select(mask, T(0), T(1));
    return z / z;
}

template <class T> inline bool is_infinite(T x) { return !is_finite(x) && !is_nan(x); }

// v / ||v||, from a power-of-two rescaled copy (no overflow, no harmful
// underflow). Zero and infinite vectors have no direction: NaN with the invalid
// flag. A NaN component gives NaN quietly.
template <class T> inline Vec3<T> direction(const Vec3<T>& v)
{
    Vec3<T> u = v;
    Rescaling<T> scaling;
    const T n = direction_length(u, scaling);
    return scale(u, one_or_invalid<T>(is_zero(n) || is_infinite(n)) / n);
}

// The power of two 2^-E, for E the exponent of the largest magnitude m of a
// vector, as a factor (exact): afterwards m lies in [1, 2) (a subnormal m in
// [2^-52, 2), an m in the last binade in [2, 4)). rescaled() leaves vectors in
// its safe range as they are, and the products of two such vectors can still
// overflow or underflow (1e150 times 1e150, or a tiny cross product of two
// 1e-150 vectors); products of two vectors scaled so cannot. Zero, infinite and
// NaN m keep the factor 1. Integer arithmetic and selects on the exponent bits,
// as in rescaling_for (common.hpp).
// unit_binade_rescaling gives the factor with its inverse (undo, as in
// Rescaling), for kernels that need the length in the original scale.
template <class T> inline Rescaling<T> unit_binade_rescaling(Bits<T> m)
{
    constexpr int mantissa = std::numeric_limits<T>::digits - 1;                  // 52, 23
    constexpr Bits<T> top = Bits<T>(2 * std::numeric_limits<T>::max_exponent - 2);  // 2046, 254
    const Bits<T> e = m >> mantissa;  // biased exponent: 0 for zero and subnormals, top + 1 for inf, NaN
    // 2^-E has biased exponent top - e, kept within the normal range [1, top - 1],
    // and its inverse top minus that.
    const Bits<T> f = select(e == 0, top - 1, select(e >= top, Bits<T>(1), top - e));
    const bool special = e > top;
    const T factor = from_bits<T>(f << mantissa), undo = from_bits<T>((top - f) << mantissa);
    return {select(special, T(1), factor), select(special, T(1), undo)};
}
template <class T> inline T unit_binade_factor(Bits<T> m) { return unit_binade_rescaling<T>(m).factor; }
template <class T> inline Vec3<T> to_unit_binade(const Vec3<T>& v)
{
    return scale(v, unit_binade_factor<T>(max_magnitude(v)));
}
template <class T> inline Quat<T> to_unit_binade(const Quat<T>& q)
{
    const T k = unit_binade_factor<T>(max_magnitude(q));
    return {q.w * k, q.x * k, q.y * k, q.z * k};
}

// a b - ab exactly, for ab = a * b rounded (Dekker's product, after
// Veltkamp's split of each factor into halves of the digits, a = ah + al,
// whose partial products are exact): fma(a, b, -ab) without fma, which the
// builds call in the C library (see meson.build), several times slower here
// than these operations. T is the scalar type, V it or lanes of it. For
// factors far below the largest float (accurate_length passes components of
// at most 2, atan2 quotients of at most 1 and divisors below 2^500), so the
// split's product cannot overflow; where the product is within 2^(2p) of the
// smallest normal the error's last bits are lost, as they would be by fma.
template <class T> constexpr T veltkamp_split = T(Bits<T>(1) << ((std::numeric_limits<T>::digits + 1) / 2)) + T(1);
template <class T, class V = T> inline V product_error(V a, V b, V ab)
{
    const V split = V(veltkamp_split<T>);  // 2^ceil(p/2) + 1
    const V ca = split * a, cb = split * b;
    const V ah = ca - (ca - a), al = a - ah, bh = cb - (cb - b), bl = b - bh;
    return (((ah * bh - ab) + ah * bl) + al * bh) + al * bl;
}
template <class T> inline T square_error(T x, T xx) { return product_error<T>(x, x, xx); }

// ||v|| as an unevaluated sum hi + lo (hi the rounded length, lo the rest, to
// within about 2^-100 of ||v||) of the copy that replaces v, scaled by a power
// of two to the unit binade (largest component in [1, 2), so that the squares'
// errors that count do not underflow): v's own length is (hi + lo) * r.undo.
// Each square is split exactly into its rounded value and error (square_error),
// the rounded squares summed with their errors recovered (Knuth's two-sum),
// and the square root corrected by Newton's step lo = (S - hi^2) / (2 hi),
// S - hi^2 again exact, taken as lo = hi * ratio with
// ratio = lo / hi = (S - hi^2) / (2 S), which callers that need lo / hi get
// without a second division. For kernels that feed a length to a function of
// slope 1 (cos, sin): hi alone carries its rounding, up to half an ULP, into
// every component of the result.
template <class T> struct Length {
    T hi, lo, ratio;
};
template <class T> inline T two_sum_error(T a, T b, T s)
{
    const T b_part = s - a;
    return (a - (s - b_part)) + (b - b_part);
}
template <class T> inline Length<T> accurate_length(Vec3<T>& v, Rescaling<T>& r)
{
    r = unit_binade_rescaling<T>(max_magnitude(v));
    v = scale(v, r.factor);
    const T xx = v.x * v.x, yy = v.y * v.y, zz = v.z * v.z;
    // A component below 2^-p (the largest is in [1, 2)) has a square whose error
    // is below 2^-3p of the sum, beneath what lo keeps: it is left out, so that
    // its split does not underflow where its square does not.
    constexpr T negligible = power_of_two<T>(-std::numeric_limits<T>::digits);
    const auto error_of_square = [&](T x, T square) {
        const bool kept = magnitude(x) >= magnitude(negligible);
        return square_error(select(kept, x, T(0)), select(kept, square, T(0)));
    };
    const T errors = error_of_square(v.x, xx) + error_of_square(v.y, yy) + error_of_square(v.z, zz);
    const T xy = xx + yy, sum = xy + zz;
    const T rest = errors + two_sum_error(xx, yy, xy) + two_sum_error(xy, zz, sum);
    const T hi = sqrt(sum), hh = hi * hi;
    // S - hi^2: S - hh is exact (the two are within a factor 2), then hh's error.
    const T gap = (sum - hh) - square_error(hi, hh) + rest;
    // At ||v|| = 0 the step would be 0/0: 0/1 instead, so no flag is raised.
    const bool zero = is_zero(hi);
    const T ratio = select(zero, T(0), gap) / select(zero, T(1), T(2) * sum);
    return {hi, hi * ratio, ratio};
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
    // Lanes never see an infinite or NaN axis (the loop's range check).
    if constexpr (std::is_floating_point_v<T>) {
        if (!is_finite(n)) {
            const T nan = is_nan(n) ? n : is_nan(angle) ? angle : undefined<T>();
            return {nan, nan, nan};
        }
    }
    // u = a / n. A zero axis: 0 / 1 with a zero angle (the identity), the NaN
    // angle / 1 with a NaN one (quiet), 0 / 0 (NaN, invalid) with any other.
    const auto zero = is_zero(n), nan_angle = is_nan(angle);
    const T k = select(zero, select(nan_angle, angle, T(0)), T(1)) /
                select(zero, select(is_zero(angle) || nan_angle, T(1), T(0)), n);
    return select(zero && is_zero(angle), Vec3<T>{T(0), T(0), T(0)}, scale(a, k));
}

}  // namespace qio
