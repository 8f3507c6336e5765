// Kernels of the interpolation family beyond slerp (which is in rotation.hpp):
// normalized linear interpolation, and Shoemake's spherical cubic (squad) with
// its control points (gufunc table: interpolation.cpp; Python:
// quaternio._interpolation; tests: tests/test_interpolation.py).
#pragma once

#include "algebra.hpp"
#include "common.hpp"
#include "rotation.hpp"

namespace qio {

// nlerp(p, q, t) = normalize((1 - t) a + t b), with a = p / ||p|| and b = +-q / ||q||
// on a's side (the shorter arc, as slerp). The path is slerp's, but its speed
// is not constant (it is fastest at t = 1/2, by up to 1/cos(W/2) for an angle W
// between a and b as 4-vectors); it costs no trigonometry, which is why games
// use it for small steps. a + b is never zero, since b is on a's side, so every
// t gives a unit quaternion; t outside [0, 1] extrapolates along the chord.
// A zero p or q gives NaN with the invalid flag (normalize).
template <class T> inline void nlerp(const Quat<T>& p, const Quat<T>& q, const T& t, Quat<T>& r)
{
    Quat<T> a, b;
    normalize(p, a);
    normalize(q, b);
    const bool flip = std::signbit(a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z);
    b = select(flip, Quat<T>{-b.w, -b.x, -b.y, -b.z}, b);
    const T s = T(1) - t;
    normalize(Quat<T>{s * a.w + t * b.w, s * a.x + t * b.x, s * a.y + t * b.y, s * a.z + t * b.z}, r);
}

// Shoemake's spherical cubic (SIGGRAPH 1985, "Animating rotation with quaternion
// curves"): from keyframe q0 (t = 0) to q1 (t = 1) with the control points s0,
// s1 of squad_control_points,
//   squad(q0, q1, s0, s1, t) = slerp(slerp(q0, q1, t), slerp(s0, s1, t), 2t(1 - t)).
// Each slerp is the shorter-arc one of rotation.hpp, so the result is a unit
// quaternion whatever the signs of the four inputs, on q0's side at t = 0.
template <class T>
inline void squad(const Quat<T>& q0, const Quat<T>& q1, const Quat<T>& s0, const Quat<T>& s1, const T& t, Quat<T>& r)
{
    Quat<T> outer, inner;
    slerp(q0, q1, t, outer);
    slerp(s0, s1, t, inner);
    slerp(outer, inner, T(2) * t * (T(1) - t), r);
}

// The squad control point of keyframe q between its neighbours a (before) and b
// (after): s = q exp(-(log(q^-1 b) + log(q^-1 a)) / 4), with q, a, b normalized.
// Each relative rotation is taken with w >= 0 (canonical), so its logarithm is
// the shorter arc's (a vector of length at most pi/2) whatever the keyframes'
// signs, and s is on q's side.
template <class T> inline Quat<T> squad_control_point(const Quat<T>& a, const Quat<T>& q, const Quat<T>& b)
{
    Quat<T> u, ua, ub, qa, qb, la, lb, e, s;
    normalize(q, u);
    normalize(a, ua);
    normalize(b, ub);
    const Quat<T> c = {u.w, -u.x, -u.y, -u.z};  // u^-1 of a unit u
    mul(c, ua, qa);
    mul(c, ub, qb);
    canonical(qa, qa);
    canonical(qb, qb);
    log(qa, la);
    log(qb, lb);
    // The real parts of both logarithms are ln 1 = 0 up to rounding: the
    // exponent is the pure quaternion of the vector parts.
    const T k = T(-0.25);
    exp(Quat<T>{T(0), k * (la.x + lb.x), k * (la.y + lb.y), k * (la.z + lb.z)}, e);
    mul(u, e, s);
    return s;
}

// The control points of keyframes q[0..n-1] for squad: squad_control_point of
// each interior keyframe between its neighbours; at the two ends, where one
// neighbour is missing, s = q / ||q|| (the curve then leaves the first keyframe
// and enters the last along the slerp of its segment's chord, the usual
// choice). The neighbours are read before s is written, so the output may be
// the input.
template <class T> inline void squad_control_points(const Rows<Quat<T>>& q, Rows<Quat<T>>& s)
{
    const npy_intp n = q.size();
    if (n == 0) return;
    Quat<T> previous = q[0], current = q[0], unit;
    for (npy_intp i = 0; i < n; ++i) {
        const bool interior = i > 0 && i < n - 1;
        const Quat<T> next = q[select(i < n - 1, i + 1, i)];
        normalize(current, unit);
        const Quat<T> point = interior ? squad_control_point(previous, current, next) : unit;
        s.set(i, point);
        previous = current;
        current = next;
    }
}

}  // namespace qio
