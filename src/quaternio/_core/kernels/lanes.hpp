// The lane types: one kernel source run on W items at once.
//
// Lanes<T, W> holds W numbers of type T (float or double) in one SIMD vector
// (a GCC/Clang vector type, which the compiler maps to the target's registers:
// four doubles with AVX2, eight with AVX-512) and has the arithmetic of T lane by lane. A kernel template written
// in the lane model (kernels/common.hpp) compiles for Lanes<T, W> unchanged:
// Quat<Lanes<double, 4>> is four quaternions in structure-of-arrays form, and
// mul<Lanes<double, 4>> multiplies four pairs. gufunc.hpp loads blocks of W
// items into lanes, runs the lane kernel once per block and stores the block.
//
// Same bits as one item at a time. Each lane performs the IEEE operations the
// scalar kernel performs, in the same order and on the same values (+ - * /
// and sqrt are correctly rounded in vector registers too, and the build
// contracts nothing into fused multiply-adds), so a lane's result is the
// scalar kernel's result bit for bit, its flags included. The one difference
// is the rescaling: a lane kernel never rescales (rescaled() below leaves the
// values as they are), and the loop runs it only on blocks where the scalar
// kernel would not rescale either: for every item, each input's largest
// magnitude zero or in the safe range [2^(emin/2), 2^(emax/2 - 2))
// (in_safe_range). The scalar kernel multiplies by the factor 1 there, which
// is exact. Every other block (an item with a huge or tiny largest component,
// or an infinite or NaN one, anywhere in it) goes through the scalar kernel
// item by item.
//
// Only kernels whose helpers all have lane versions here compile for lanes;
// their table rows say so (QIO_GUFUNC_LANES in registry.hpp), and they may
// rescale only their inputs (the range check reads the inputs). Where there are
// no lanes (below, and compilers without vector types, MSVC) every kernel runs
// one item at a time.
#pragma once

#include "common.hpp"

// Lanes are compiled for the AVX2 and AVX-512 targets: the baseline's SSE2 has
// no 64-bit integer compares, which the range check needs, and with two
// doubles a vector the blocks measured slower than one item at a time.
#if (defined(__GNUC__) || defined(__clang__)) && defined(__AVX2__)
#define QIO_HAS_LANES 1
#else
#define QIO_HAS_LANES 0
#endif

// __builtin_shufflevector: Clang, and GCC from 12.
#if defined(__clang__) || (defined(__GNUC__) && __GNUC__ >= 12)
#define QIO_HAS_SHUFFLE 1
#else
#define QIO_HAS_SHUFFLE 0
#endif

namespace qio {

#if QIO_HAS_LANES

// The vector width of the target this file is compiled for, in bytes.
#if defined(__AVX512F__)
constexpr int lane_bytes = 64;
#else
constexpr int lane_bytes = 32;
#endif
template <class T> constexpr int lane_width = lane_bytes / int(sizeof(T));

// A lane mask: all bits set in a lane where the condition holds.
template <class T, int W> struct LaneMask {
    typedef std::make_signed_t<Bits<T>> Vector __attribute__((vector_size(W * sizeof(T))));
    Vector m;
    friend LaneMask operator||(LaneMask a, LaneMask b) { return {a.m | b.m}; }
    friend LaneMask operator&&(LaneMask a, LaneMask b) { return {a.m & b.m}; }
    friend LaneMask operator!(LaneMask a) { return {~a.m}; }
};

template <class T, int W> struct Lanes {
    static_assert(std::is_floating_point_v<T>);
    typedef T Vector __attribute__((vector_size(W * sizeof(T))));
    Vector v;

    Lanes() = default;
    // A number in every lane: T(2) in a kernel is 2 in each.
    Lanes(T x) : v(Vector{} + x) {}
    static Lanes of(Vector x)
    {
        Lanes r;
        r.v = x;
        return r;
    }

    friend Lanes operator+(Lanes a, Lanes b) { return of(a.v + b.v); }
    friend Lanes operator-(Lanes a, Lanes b) { return of(a.v - b.v); }
    friend Lanes operator*(Lanes a, Lanes b) { return of(a.v * b.v); }
    friend Lanes operator/(Lanes a, Lanes b) { return of(a.v / b.v); }
    friend Lanes operator-(Lanes a) { return of(-a.v); }
};

template <class T, int W> inline Lanes<T, W> sqrt(Lanes<T, W> x)
{
    // Element by element: the compiler makes it one vector square root.
    Lanes<T, W> r;
    for (int i = 0; i < W; ++i) r.v[i] = std::sqrt(x.v[i]);
    return r;
}

template <class T, int W> inline Lanes<T, W> select(LaneMask<T, W> mask, Lanes<T, W> a, Lanes<T, W> b)
{
    using Integers = typename LaneMask<T, W>::Vector;
    Integers ai, bi;
    std::memcpy(&ai, &a.v, sizeof ai);
    std::memcpy(&bi, &b.v, sizeof bi);
    const Integers r = (mask.m & ai) | (~mask.m & bi);
    Lanes<T, W> out;
    std::memcpy(&out.v, &r, sizeof r);
    return out;
}
template <class T, int W> inline Quat<Lanes<T, W>> select(LaneMask<T, W> mask, const Quat<Lanes<T, W>>& a,
                                                         const Quat<Lanes<T, W>>& b)
{
    return {select(mask, a.w, b.w), select(mask, a.x, b.x), select(mask, a.y, b.y), select(mask, a.z, b.z)};
}
template <class T, int W> inline Vec3<Lanes<T, W>> select(LaneMask<T, W> mask, const Vec3<Lanes<T, W>>& a,
                                                         const Vec3<Lanes<T, W>>& b)
{
    return {select(mask, a.x, b.x), select(mask, a.y, b.y), select(mask, a.z, b.z)};
}

// The scalar type and width of a lane type, and one lane of a lane value (or
// the value with one lane set): for running the one-item kernel on the lanes
// of a block that a lane kernel cannot take itself.
template <class L> struct LaneInfo;
template <class T, int W> struct LaneInfo<Lanes<T, W>> {
    using Scalar = T;
    static constexpr int width = W;
};
template <class T, int W> inline T lane(const Lanes<T, W>& x, int i) { return x.v[i]; }
template <class T, int W> inline Quat<T> lane(const Quat<Lanes<T, W>>& q, int i)
{
    return {q.w.v[i], q.x.v[i], q.y.v[i], q.z.v[i]};
}
template <class T, int W> inline Vec3<T> lane(const Vec3<Lanes<T, W>>& v, int i)
{
    return {v.x.v[i], v.y.v[i], v.z.v[i]};
}
template <class T, int W> inline void set_lane(Lanes<T, W>& x, int i, T value) { x.v[i] = value; }
template <class T, int W> inline void set_lane(Vec3<Lanes<T, W>>& v, int i, const Vec3<T>& value)
{
    v.x.v[i] = value.x, v.y.v[i] = value.y, v.z.v[i] = value.z;
}

// x == 0 (either sign): a quiet comparison, and a lane kernel never sees NaN.
template <class T, int W> inline LaneMask<T, W> is_zero(Lanes<T, W> x) { return {x.v == T(0)}; }

// No rescaling in lanes: the loop runs a lane kernel only on blocks whose
// items' largest magnitudes lie where the scalar kernel's factor is 1.
template <class T, int W> inline Quat<Lanes<T, W>> rescaled(const Quat<Lanes<T, W>>& q, Rescaling<Lanes<T, W>>& r)
{
    r = {Lanes<T, W>(T(1)), Lanes<T, W>(T(1))};
    return q;
}
template <class T, int W> inline Vec3<Lanes<T, W>> rescaled(const Vec3<Lanes<T, W>>& v, Rescaling<Lanes<T, W>>& r)
{
    r = {Lanes<T, W>(T(1)), Lanes<T, W>(T(1))};
    return v;
}

// The largest magnitude of each lane's vector, as bits (magnitude() of
// common.hpp, lane by lane): integer compares and blends, no branch.
template <class T, int W> inline typename LaneMask<T, W>::Vector magnitude_bits(const Lanes<T, W>& x)
{
    typename LaneMask<T, W>::Vector b;
    std::memcpy(&b, &x.v, sizeof b);
    return b & std::make_signed_t<Bits<T>>(~(Bits<T>(1) << (8 * sizeof(T) - 1)));
}
// x is NaN, from the bits (quiet), as is_nan in common.hpp.
template <class T, int W> inline LaneMask<T, W> is_nan(Lanes<T, W> x)
{
    using S = std::make_signed_t<Bits<T>>;
    return {magnitude_bits(x) > S(magnitude(std::numeric_limits<T>::infinity()))};
}
template <class V> inline V lane_larger(V a, V b)
{
    const V a_larger = a > b;
    return (a_larger & a) | (~a_larger & b);
}
template <class T, int W> inline typename LaneMask<T, W>::Vector max_magnitude_bits(const Lanes<T, W>& x)
{
    return magnitude_bits(x);
}
template <class T, int W> inline typename LaneMask<T, W>::Vector max_magnitude_bits(const Quat<Lanes<T, W>>& q)
{
    return lane_larger(lane_larger(magnitude_bits(q.w), magnitude_bits(q.x)),
                       lane_larger(magnitude_bits(q.y), magnitude_bits(q.z)));
}
template <class T, int W> inline typename LaneMask<T, W>::Vector max_magnitude_bits(const Vec3<Lanes<T, W>>& v)
{
    return lane_larger(lane_larger(magnitude_bits(v.x), magnitude_bits(v.y)), magnitude_bits(v.z));
}

// Whether every lane's magnitude bits m (magnitude_bits, max_magnitude_bits)
// are zero or lie in [bits of low, bits of high): integer compares, no branch
// but the one on the block's answer.
template <class T, int W>
inline bool all_in_range(const typename LaneMask<T, W>::Vector& m, T low_value, T high_value)
{
    using S = std::make_signed_t<Bits<T>>;
    const Bits<T> sign = Bits<T>(1) << (8 * sizeof(T) - 1);
    const Bits<T> low = magnitude(low_value), span = magnitude(high_value) - low;
    // m in [low, high) is m - low < span unsigned; xor with the sign bit turns
    // the unsigned order into the signed one, which every target compares.
    const typename LaneMask<T, W>::Vector outside = ~((((m - S(low)) ^ S(sign)) < S(span ^ sign)) | (m == 0));
    S any = 0;
    for (int i = 0; i < W; ++i) any |= outside[i];
    return any == 0;
}

// Whether no lane's magnitude bits are zero.
template <class T, int W> inline bool none_zero(const typename LaneMask<T, W>::Vector& m)
{
    using S = std::make_signed_t<Bits<T>>;
    const typename LaneMask<T, W>::Vector zero = m == 0;
    S any = 0;
    for (int i = 0; i < W; ++i) any |= zero[i];
    return any == 0;
}

// Whether in every lane the largest magnitude m of the value (a quaternion,
// a vector, a number) is zero or lies in [2^(emin/2), 2^(emax/2 - 2)): exactly
// where rescaling_for (common.hpp) gives the factor 1, so that a lane kernel
// that rescales only its inputs computes what the scalar kernel does. NaN and
// infinite components are outside (the scalar kernel passes over NaN in its
// maximum; here the whole block takes the scalar path).
template <class T, int W, class L> inline bool in_safe_range(const L& value)
{
    constexpr T low_value = power_of_two<T>(std::numeric_limits<T>::min_exponent / 2);
    constexpr T high_value = power_of_two<T>(std::numeric_limits<T>::max_exponent / 2 - 2);
    return all_in_range<T, W>(max_magnitude_bits(value), low_value, high_value);
}

#endif  // QIO_HAS_LANES

}  // namespace qio
