// Kernels of the kinematics family: a rotation moving at a constant angular
// velocity, one exact step forward and its inverse (gufunc table:
// kinematics.cpp; Python: quaternio._kinematics; tests: tests/test_kinematics.py).
//
// Frames, one gufunc each (a string argument in Python): omega in the body
// frame (the gyroscope's axes, which turn with the body) multiplies on the
// right, q(t + dt) = q(t) exp(omega dt / 2); omega in the world frame on the
// left, q(t + dt) = exp(omega dt / 2) q(t). exp of the pure quaternion
// omega dt / 2 is the rotation by the rotation vector omega dt (from_rotvec).
#pragma once

#include "algebra.hpp"
#include "common.hpp"
#include "conversions.hpp"
#include "rotation.hpp"

namespace qio {

struct Frame : Parameters {
    bool body;
};
constexpr Frame body_frame{{}, true};
constexpr Frame world_frame{{}, false};

// One step of q' = q omega / 2 (body) or omega q / 2 (world) for omega constant
// over dt: exact, since the rotation by omega dt is exp(omega dt / 2). q's norm
// is kept (q is not normalized for you: a unit q stays unit to rounding).
template <class T>
inline void integrate(const Frame& frame, const Quat<T>& q, const Vec3<T>& omega, const T& dt, Quat<T>& r)
{
    Quat<T> step, left, right;
    from_rotvec(scale(omega, dt), step);
    left = select(frame.body, q, step);
    right = select(frame.body, step, q);
    mul(left, right, r);
}

// The constant angular velocity that takes q0 to q1 in dt, the inverse of
// integrate: the rotation vector of the relative rotation conj(q0) q1 (body)
// or q1 conj(q0) (world), divided by dt. Its angle is taken in [0, pi], the
// shorter way round, so integrate's omega comes back whenever ||omega|| dt < pi.
// The relative rotation is relative_rotation's, which keeps its relative
// accuracy for nearly equal q0 and q1 (a slow rotation sampled fast), from
// copies of q0 and q1 scaled by powers of two (the rotation vector does not
// depend on the norms, so neither needs to be a unit quaternion). The zero
// quaternion and infinite components: NaN with the invalid flag. dt = 0
// divides by zero (inf, or NaN where q0 and q1 are the same rotation).
template <class T>
inline void angular_velocity(const Frame& frame, const Quat<T>& q0, const Quat<T>& q1, const T& dt, Vec3<T>& r)
{
    const Quat<T> a = to_unit_binade(q0), b = to_unit_binade(q1);
    Vec3<T> rotvec;
    to_rotvec(relative_rotation(a, b, !frame.body), rotvec);
    const T aa = sum_of_squares(a), bb = sum_of_squares(b);
    const bool not_rotations = is_zero(aa) || is_zero(bb) || is_infinite(aa) || is_infinite(bb);
    const T k = one_or_invalid<T>(not_rotations);
    r = {k * rotvec.x / dt, k * rotvec.y / dt, k * rotvec.z / dt};
}

}  // namespace qio
