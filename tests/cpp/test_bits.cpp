// Unit tests of the bit-level helpers of src/quaternio/_core/kernels/common.hpp:
// classification and order read from the bits, the power-of-two rescaling, the
// reciprocal of a norm, select, the exact error of a square. Built and run by tests/test_cpp_helpers.py;
// prints each failed check and exits non-zero if any failed.
#include <cfenv>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <limits>

#include "kernels/common.hpp"

namespace {

int failures = 0;

void check(bool ok, const char* what, int line)
{
    if (!ok) {
        std::printf("FAILED line %d: %s\n", line, what);
        ++failures;
    }
}
#define CHECK(x) check((x), #x, __LINE__)

template <class T> void classification()
{
    using L = std::numeric_limits<T>;
    const T values[] = {T(0), -T(0), L::denorm_min(), -L::denorm_min(), L::min(), T(1), -T(2.5), L::max(),
                        -L::max(), L::infinity(), -L::infinity(), L::quiet_NaN(), -L::quiet_NaN()};
    for (T x : values) {
        CHECK(qio::is_zero(x) == (x == T(0)));
        CHECK(qio::is_nan(x) == std::isnan(x));
        CHECK(qio::is_finite(x) == std::isfinite(x));
        for (T y : values) {
            if (std::isnan(x) || std::isnan(y)) continue;
            // order_key orders as the floats do, with -0 equal to +0.
            CHECK((qio::order_key(x) < qio::order_key(y)) == (x < y));
            CHECK((qio::order_key(x) == qio::order_key(y)) == (x == y));
            CHECK((qio::magnitude(x) < qio::magnitude(y)) == (std::fabs(x) < std::fabs(y)));
        }
    }
    CHECK(qio::magnitude_or_zero(L::quiet_NaN()) == 0);
    CHECK(qio::magnitude_or_zero(-T(3)) == qio::magnitude(T(3)));
}

// For every binade, the factor brings the largest magnitude to [1, 2) when it
// lies outside the safe range (to [2^-(digits-1), 1) for subnormals and to
// [2, 4) in the last binade, where the exact factor is not a normal number), is
// exactly a power of two with undo its inverse, and is 1 inside the range and
// for 0, inf and NaN.
template <class T> void rescaling()
{
    using L = std::numeric_limits<T>;
    const T low = qio::power_of_two<T>(L::min_exponent / 2), high = qio::power_of_two<T>(L::max_exponent / 2 - 2);
    for (int e = L::min_exponent - L::digits; e < L::max_exponent; ++e) {
        for (T mantissa : {T(1), T(1.5), T(2) - L::epsilon()}) {
            const T m = std::ldexp(mantissa, e);
            if (m == T(0) || std::isinf(m)) continue;
            const qio::Rescaling<T> r = qio::rescaling_for<T>(qio::magnitude(m));
            const bool outside = m < low || m >= high;
            int ef = 0, eu = 0;
            CHECK(std::frexp(r.factor, &ef) == T(0.5));  // a power of two
            CHECK(std::frexp(r.undo, &eu) == T(0.5));
            CHECK(ef + eu == 2);  // undo = 1 / factor
            if (outside) {
                const T scaled = m * r.factor;
                CHECK(scaled * r.undo == m);  // exact both ways
                if (m < L::min()) {
                    // A subnormal: the factor stays a normal number, 2^(emax - 2),
                    // so the scaled value lies in [2^-(digits - 1), 1).
                    CHECK(scaled >= L::epsilon() && scaled < T(1));
                } else if (m >= std::ldexp(T(1), L::max_exponent - 1)) {
                    // The last binade: 1 / 2^emax would be subnormal; it gives [2, 4).
                    CHECK(scaled >= T(2) && scaled < T(4));
                } else {
                    CHECK(scaled >= T(1) && scaled < T(2));
                }
            } else {
                CHECK(r.factor == T(1) && r.undo == T(1));
            }
        }
    }
    for (T special : {T(0), L::infinity(), L::quiet_NaN()}) {
        const qio::Rescaling<T> r = qio::rescaling_for<T>(qio::magnitude(special));
        CHECK(r.factor == T(1) && r.undo == T(1));
    }
}

template <class T> void reciprocal()
{
    using L = std::numeric_limits<T>;
    std::feclearexcept(FE_ALL_EXCEPT);
    CHECK(qio::reciprocal_of_norm(T(4)) == T(0.25));
    CHECK(qio::reciprocal_of_norm(L::infinity()) == T(0));
    CHECK(!std::fetestexcept(FE_DIVBYZERO | FE_INVALID));
    volatile T zero = T(0);
    const T r = qio::reciprocal_of_norm(T(zero));  // 0/0: NaN with invalid, not inf with divide-by-zero
    CHECK(std::isnan(r));
    CHECK(std::fetestexcept(FE_INVALID) != 0);
    CHECK(std::fetestexcept(FE_DIVBYZERO) == 0);
    std::feclearexcept(FE_ALL_EXCEPT);
}

// square_error(x, x * x) is x^2 - fl(x^2) exactly: the C library's fma, which
// rounds once, gives the same exact number, wherever it is representable: for
// x^2 at least 2^(2p) above the smallest normal (below, the error's last bits
// fall under the subnormal range, as they do for fma; in the kernels those
// components sit beside one near 1, where their squares' errors do not count).
// Every binade from there to a quarter of the exponent range (accurate_length
// passes values of at most 4, scaled to the unit binade), with digits that
// fill the mantissa.
template <class T> void square_errors()
{
    using L = std::numeric_limits<T>;
    int mismatches = 0;
    T x = T(1.2345678901234567);
    for (int e = L::min_exponent / 2 + L::digits; e <= L::max_exponent / 4; ++e) {
        for (int k = 0; k < 64; ++k) {
            x = x * T(1.6180339887498949);  // keep every bit of the mantissa busy
            while (x >= T(2)) x = x / T(2);
            const T v = std::ldexp(k % 2 ? -x : x, e);
            const T vv = v * v;
            if (qio::square_error(v, vv) != std::fma(v, v, -vv)) ++mismatches;
        }
    }
    CHECK(mismatches == 0);
    CHECK(qio::square_error(T(0), T(0)) == T(0));
}

void selection()
{
    CHECK(qio::select(true, 1.0, 2.0) == 1.0);
    CHECK(qio::select(false, 1.0, 2.0) == 2.0);
    const qio::Quat<float> a{1, 2, 3, 4}, b{5, 6, 7, 8};
    CHECK(qio::select(false, a, b).w == 5.0f);
}

void conditions()
{
    qio::reported_conditions = 0;
    qio::report(false, qio::condition_gimbal_lock);
    CHECK(qio::reported_conditions == 0);
    qio::report(true, qio::condition_gimbal_lock);
    qio::report(true, qio::condition_gimbal_lock);
    CHECK(qio::reported_conditions == qio::condition_gimbal_lock);
    qio::reported_conditions = 0;
}

}  // namespace

int main()
{
    classification<float>();
    classification<double>();
    rescaling<float>();
    rescaling<double>();
    reciprocal<float>();
    reciprocal<double>();
    square_errors<float>();
    square_errors<double>();
    selection();
    conditions();
    std::printf("%s: %d failed\n", failures ? "FAILED" : "ok", failures);
    return failures ? 1 : 0;
}
