// Kernels of the euler family: rotations as a sequence of rotations about given
// axes, in both directions. Euler (and Tait-Bryan) angles are the case of the
// coordinate axes; Davenport angles allow any three axes, each perpendicular to
// the next (gufunc table: euler.cpp; Python: quaternio._euler; tests:
// tests/test_euler.py).
//
// Orders: extrinsic rotations are about fixed axes, the first angle's rotation
// applied first, so the quaternion is q3 q2 q1; intrinsic rotations are about
// the axes of the moving body, q = q1 q2 q3. An intrinsic sequence is the
// extrinsic one with the axes (and angles) in reverse order.
#pragma once

#include "algebra.hpp"
#include "common.hpp"
#include "trig.hpp"

namespace qio {

// The order of a sequence, one gufunc per order (a string argument in Python).
struct Order : Parameters {
    bool extrinsic;
};
constexpr Order extrinsic_order{{}, true};
constexpr Order intrinsic_order{{}, false};

// Consecutive axes must be perpendicular to within this |cos| of their unit
// vectors for the angles to be unique: SciPy's 1e-7 in double; in float, whose
// rounding of unit axes alone is a few 1e-7, about 32 eps.
template <class T> constexpr T perpendicular_tolerance = T(1e-7);
template <> constexpr float perpendicular_tolerance<float> = 4e-6f;

template <class T> inline bool perpendicular_axes(const Vec3<T>& a, const Vec3<T>& b)
{
    return magnitude(dot(a, b)) <= magnitude(perpendicular_tolerance<T>);
}

// Gimbal lock: the middle angle of the proper Euler form within this of 0 or pi
// (SciPy's threshold, in both precisions).
template <class T> constexpr T lock_tolerance = T(1e-7);

template <class T> inline Quat<T> product(const Quat<T>& p, const Quat<T>& q)
{
    Quat<T> r;
    mul(p, q, r);
    return r;
}

template <class T> inline Quat<T> all_nan(T nan) { return {nan, nan, nan, nan}; }

// q of the rotations by angles[i] about axes[i] in turn (n = 0 gives the
// identity). Each axis is normalized; a zero axis with a zero angle is no
// rotation, with any other angle NaN with the invalid flag (as
// from_axis_angle). Axes that are not perpendicular to the next one do not make
// a Davenport sequence: NaN with the invalid flag.
template <class T>
inline void from_davenport(const Order& order, const Rows<Vec3<T>, 'n'>& axes, const Rows<T, 'n'>& angles, Quat<T>& r)
{
    Quat<T> q = {T(1), T(0), T(0), T(0)};
    Vec3<T> previous = {T(0), T(0), T(0)};
    bool valid = true;
    for (npy_intp i = 0; i < axes.size(); ++i) {
        const T angle = angles[i];
        const Vec3<T> u = unit_axis(axes[i], angle);
        valid = valid && (i == 0 || is_nan(u.x) || perpendicular_axes(previous, u));
        const Quat<T> e = versor(u, angle);
        q = order.extrinsic ? product(e, q) : product(q, e);
        previous = u;
    }
    // A rare case, so a branch: undefined() raises the flag only when taken.
    r = valid ? q : all_nan(undefined<T>());
}

// x in [-2 pi, 2 pi] reduced to [-pi, pi), the range SciPy states for the
// angles, by adding or subtracting 2 pi once: exact for x in [-pi, pi).
template <class T> inline T wrapped(T x)
{
    const T pi = T(3.14159265358979323846), two_pi = T(2 * 3.14159265358979323846);
    return select(order_key(x) >= order_key(pi), x - two_pi, select(order_key(x) < order_key(-pi), x + two_pi, x));
}

// What to_davenport derives from the axes and the order alone (where the axes
// are broadcast, the same for every item: see frame_of). For the extrinsic order n1,
// n2, n3 are the unit axes (intrinsic: n1 and n3 swapped), nc = n1 x n2, and
// lambda in [-pi, pi] is the angle of n3 from n1 about n2: (cos, sin) lambda =
// (n3 . n1, n3 . nc), both in the plane perpendicular to n2. A negative lambda is
// folded (flip: n2 and nc negated); (cl, sl) = (cos, sin) of lambda / 2 from the
// half-angle formulas, on whichever side does not cancel. No transcendental
// function: lambda itself is never needed (to_davenport subtracts it by a
// rotation of a pair). A zero or infinite axis gives NaN with the invalid
// flag (direction), which to_davenport raises again for every such item.
template <class T> struct DavenportFrame {
    Vec3<T> n1, n2, nc;
    T cl, sl;
    bool flip, valid;
};

template <class T> inline DavenportFrame<T> davenport_frame(const Mat3<T>& axes, bool extrinsic)
{
    Vec3<T> n[3];
    for (int i = 0; i < 3; ++i) n[i] = direction(Vec3<T>{axes.m[i][0], axes.m[i][1], axes.m[i][2]});
    const bool valid = !is_nan(n[0].x) && !is_nan(n[1].x) && !is_nan(n[2].x) && perpendicular_axes(n[0], n[1]) &&
                       perpendicular_axes(n[1], n[2]);
    const Vec3<T> n1 = extrinsic ? n[0] : n[2], n3 = extrinsic ? n[2] : n[0];
    const Vec3<T> nc = cross(n1, n[1]);
    T cos_l = dot(n3, n1), sin_l = dot(n3, nc);
    // For proper Euler axes (n3 = n1) lambda is 0 but for rounding, whose sign
    // must not choose the other set of angles: below a few rounding errors of
    // the triple product it counts as 0.
    const bool flip = order_key(sin_l) < 0 && magnitude(sin_l) > magnitude(T(8) * std::numeric_limits<T>::epsilon());
    sin_l = std::fabs(sin_l);
    const T r = sqrt(cos_l * cos_l + sin_l * sin_l);  // 1 but for the axes' rounding
    cos_l = cos_l / r, sin_l = sin_l / r;
    // cos(l/2) = sqrt((1 + cos l)/2), sin(l/2) = sin l / (2 cos(l/2)) for cos l >= 0;
    // the mirror image for cos l < 0, where 1 + cos l would cancel.
    const bool obtuse = order_key(cos_l) < 0;
    const T big = sqrt((T(1) + std::fabs(cos_l)) / T(2));
    const T small = sin_l / (T(2) * big);
    return {n1, select(flip, scale(n[1], T(-1)), n[1]), select(flip, scale(nc, T(-1)), nc),
            select(obtuse, small, big), select(obtuse, big, small), flip, valid};
}

// The frame of the last axes this thread met, reused while they stay the same
// (broadcast axes, the constant axes of Euler angles): about a third of
// to_euler's time otherwise, and GCC does not move it out of the loop itself.
// The frame is a function of the axes' bits alone and raises no flag, so
// reusing it changes no result. (A branch on values; a lane type will check
// the memo once per block.)
template <class T> inline DavenportFrame<T> frame_of(const Mat3<T>& axes, bool extrinsic)
{
    struct Memo {
        Mat3<T> axes;
        bool extrinsic, set;
        DavenportFrame<T> frame;
    };
    thread_local Memo memo{};
    if (!memo.set || memo.extrinsic != extrinsic || std::memcmp(&memo.axes, &axes, sizeof axes) != 0)
        memo = {axes, extrinsic, true, davenport_frame(axes, extrinsic)};
    return memo.frame;
}

// The three angles (a1, a2, a3) with q = the rotation of from_davenport(axes,
// (a1, a2, a3)), after Bernardes and Viollet (2022, "Quaternion to Euler angles
// conversion: a direct, general and computationally efficient method", PLoS ONE
// 17(11)) in the general form SciPy uses for Davenport axes. With the frame
// above, the rotation by lambda about n2 turns the sequence into a proper Euler
// one: with (a, b, c, d) the components of (cos lambda/2, sin lambda/2 n2) q
// along 1, n1, n2, nc, h1 = ||(a, b)|| and h2 = ||(c, d)||,
//   middle = 2 atan2(h2, h1),
//   a1, a3 = atan2(b, a) -+ atan2(d, c)  (a3, a1 for the intrinsic order),
// and a2 = middle - lambda = 2 atan2 of (h1, h2) turned by -lambda/2, negated
// where the frame was flipped (SciPy's choice between the two sets of angles).
// Ranges, as SciPy's: a1 and a3 in [-pi, pi), a2 in [0, pi] for proper Euler
// axes (n1 = n3) and [-pi/2, pi/2] for Tait-Bryan ones (n1 x n2 = +-n3).
// Gimbal lock (middle within 1e-7 of 0 or pi, that is h2 / h1 or h1 / h2 at
// most tan(5e-8)): a1 and a3 are not independent; the third angle is set to
// zero, its share given to the first, and the condition reported (a
// UserWarning). q need not be unit (every angle is a ratio of its components)
// and is rescaled first, so none overflows; an angle is accurate to rounding of
// pi (a small one is a difference of larger ones), so the squares in h1 and h2
// may underflow harmlessly. The zero quaternion and infinite components: NaN
// with the invalid flag; NaN quietly; axes not perpendicular to the next: NaN
// with the invalid flag.
template <class T> inline void to_davenport(const Order& order, const Quat<T>& q, const Mat3<T>& axes, Vec3<T>& r)
{
    const DavenportFrame<T> f = frame_of(axes, order.extrinsic);

    Rescaling<T> scaling;
    const Quat<T> s = rescaled(q, scaling);
    const Quat<T> t = product(Quat<T>{f.cl, f.sl * f.n2.x, f.sl * f.n2.y, f.sl * f.n2.z}, s);
    const Vec3<T> tv = vector_part(t);
    const T a = t.w, b = dot(tv, f.n1), c = dot(tv, f.n2), d = dot(tv, f.nc);

    const T half_sum = std::atan2(b, a), half_diff = std::atan2(d, c);
    const T h1 = sqrt(a * a + b * b), h2 = sqrt(c * c + d * d);
    // tan(lock / 2): middle = 2 atan2(h2, h1) is within the lock of 0 or pi.
    const T k = lock_tolerance<T> / T(2);
    const bool near_zero = order_key(h2) <= order_key(k * h1);
    const bool near_pi = order_key(h1) <= order_key(k * h2);
    const bool locked = near_zero || near_pi;
    // At the lock only a1 + a3 (near 0) or a1 - a3 (near pi) is defined.
    const T locked_first = select(near_zero, T(2) * half_sum, T(2) * (order.extrinsic ? -half_diff : half_diff));
    const T outer_first = order.extrinsic ? half_sum - half_diff : half_sum + half_diff;
    const T outer_third = order.extrinsic ? half_sum + half_diff : half_sum - half_diff;
    // middle - lambda = 2 (atan2(h2, h1) - lambda/2), both halves in [0, pi/2].
    const T second = T(2) * std::atan2(h2 * f.cl - h1 * f.sl, h1 * f.cl + h2 * f.sl);
    r = {wrapped(select(locked, locked_first, outer_first)), select(f.flip, -second, second),
         wrapped(select(locked, T(0), outer_third))};

    const bool finite = is_finite(s.w) && is_finite(s.x) && is_finite(s.y) && is_finite(s.z);
    const bool zero = is_zero(s.w) && is_zero(s.x) && is_zero(s.y) && is_zero(s.z);
    const bool valid = finite && !zero && f.valid;
    report(locked && valid, condition_gimbal_lock);
    // Rare cases, so a branch: undefined() raises the flag only when taken.
    if (!valid) {
        const bool quiet = f.valid && (is_nan(s.w) || is_nan(s.x) || is_nan(s.y) || is_nan(s.z));
        const T nan = quiet ? std::numeric_limits<T>::quiet_NaN() : undefined<T>();
        r = {nan, nan, nan};
    }
}

}  // namespace qio
