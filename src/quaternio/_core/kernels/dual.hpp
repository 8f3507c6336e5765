// Kernels of the dual family: rigid motions as unit dual quaternions
// r + eps d (eps^2 = 0), r the rotation's unit quaternion and d = t r / 2 for
// the translation t (as the pure quaternion (0, t)), stored as the 8 numbers
// (r.w, r.x, r.y, r.z, d.w, d.x, d.y, d.z): SciPy's
// RigidTransform.as_dual_quat(scalar_first=True). The motion maps a point p to
// R p + t: rotation first, then translation (gufunc table: dual.cpp; Python:
// quaternio.dual; tests: tests/test_dual.py).
//
// Every kernel that reads a motion reads it as normalize(dq) does: the rotation
// of r / ||r|| and the translation t = 2 vec(d conj(r)) / ||r||^2, which drops
// the part of d along r. A zero real part is no motion: NaN with the invalid flag.
#pragma once

#include "algebra.hpp"
#include "common.hpp"
#include "conversions.hpp"
#include "estimation.hpp"

namespace qio {
namespace dual {

template <class T> inline Quat<T> add(const Quat<T>& a, const Quat<T>& b)
{
    return {a.w + b.w, a.x + b.x, a.y + b.y, a.z + b.z};
}
template <class T> inline Quat<T> scaled(const Quat<T>& q, T k) { return {q.w * k, q.x * k, q.y * k, q.z * k}; }
template <class T> inline T dot4(const Quat<T>& a, const Quat<T>& b)
{
    return a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z;
}

// The translation t = 2 vec(d conj(r)) / ||r||^2 of a motion:
//   vec(d conj(r)) = r.w d_v - d.w r_v + r_v x d_v.
// r and d are both multiplied first by the power of two c that brings r's
// largest component to [1, 2) (unit_binade_factor; exact, and the ratio is
// unchanged): then ||c r||^2 lies in [1, 16) and the products c d c r cannot
// overflow or underflow unless t itself does (a plain rescaling of r alone
// overflowed for r = 1e150, d = 1e300, whose t is 2e150). A zero r keeps
// c = 1 (unit_binade_factor gives it a subnormal's factor, which would make
// d overflow beside the NaN): 0/0 then raises the invalid flag alone.
template <class T> inline Vec3<T> translation_of(const DualQuat<T>& dq)
{
    const Bits<T> m = max_magnitude(dq.real);
    const T c = select(m == 0, T(1), unit_binade_factor<T>(m));
    const Quat<T> s = scaled(dq.real, c), d = scaled(dq.dual, c);
    const Vec3<T> sv = vector_part(s), dv = vector_part(d);
    const Vec3<T> x = cross(sv, dv);
    const T k = T(2) * reciprocal_of_norm(sum_of_squares(s));
    return {(s.w * dv.x - d.w * sv.x + x.x) * k, (s.w * dv.y - d.w * sv.y + x.y) * k,
            (s.w * dv.z - d.w * sv.z + x.z) * k};
}

// The dual part t r / 2 of a unit rotation r and a translation t:
//   (0, t) (w, v) = (-t.v, w t + t x v). t is halved first (exact but for a
// subnormal t's last bit), so that no sum of products overflows for any
// finite t: each component is at most |t| sqrt(3) / 2.
template <class T> inline Quat<T> dual_part(const Quat<T>& r, const Vec3<T>& t)
{
    const Vec3<T> h = scale(t, T(0.5));
    const Vec3<T> v = vector_part(r), c = cross(h, v);
    return {-dot(h, v), r.w * h.x + c.x, r.w * h.y + c.y, r.w * h.z + c.z};
}

// (q / ||q||) + eps t (q / ||q||) / 2: the motion "rotate by q, then translate by t".
// A zero q gives NaN with the invalid flag.
template <class T> inline void from_rotation_translation(const Quat<T>& q, const Vec3<T>& t, DualQuat<T>& r)
{
    Quat<T> unit;
    normalize(q, unit);
    r = {unit, dual_part(unit, t)};
}

// The rotation r / ||r|| and the translation of a motion (see translation_of).
template <class T> inline void to_rotation_translation(const DualQuat<T>& dq, Quat<T>& q, Vec3<T>& t)
{
    normalize(dq.real, q);
    t = translation_of(dq);
}

// The product a b = a.r b.r + eps (a.r b.d + a.d b.r): the motion b, then a,
// as the homogeneous matrices H(a) H(b) compose.
template <class T> inline void mul(const DualQuat<T>& a, const DualQuat<T>& b, DualQuat<T>& r)
{
    Quat<T> real, rd, dr;
    qio::mul(a.real, b.real, real);
    qio::mul(a.real, b.dual, rd);
    qio::mul(a.dual, b.real, dr);
    r = {real, add(rd, dr)};
}

// The quaternion conjugate of both parts, conj(r) + eps conj(d): the inverse
// motion for a unit dual quaternion. Exact.
template <class T> inline void conj(const DualQuat<T>& dq, DualQuat<T>& r)
{
    qio::conj(dq.real, r.real);
    qio::conj(dq.dual, r.dual);
}

// The inverse (r + eps d)^-1 = r^-1 - eps r^-1 d r^-1, for any r != 0 (zero:
// NaN with the invalid flag). For a unit dual quaternion it equals conj.
template <class T> inline void inv(const DualQuat<T>& dq, DualQuat<T>& r)
{
    Quat<T> ri, dri, ridri;
    qio::inv(dq.real, ri);
    qio::mul(dq.dual, ri, dri);
    qio::mul(ri, dri, ridri);
    r = {ri, {-ridri.w, -ridri.x, -ridri.y, -ridri.z}};
}

// The unit dual quaternion of the motion dq reads as: r' = r / ||r||, and
// d' = d / ||r|| less its part along r', (d' . r') r', so that r' . d' = 0. The
// translation is unchanged; a zero r gives NaN with the invalid flag. With
// s = c r rescaled (c a power of two), d / ||r|| = (d / ||s||) c, in that order:
// the product of 1 / ||s|| and c overflows for a subnormal r, where d / ||r||
// need not (0 for a zero d).
template <class T> inline void normalize(const DualQuat<T>& dq, DualQuat<T>& r)
{
    Rescaling<T> scaling;
    const Quat<T> s = rescaled(dq.real, scaling);
    const T k = reciprocal_of_norm(sqrt(sum_of_squares(s)));
    const Quat<T> unit = scaled(s, k);
    const Quat<T> d = scaled(scaled(dq.dual, k), scaling.factor);
    r = {unit, add(d, scaled(unit, -dot4(unit, d)))};
}

// transform in two stages: the matrix and translation a motion derives alone
// (once per motion where one moves many points: see Staged in gufunc.hpp), then
// R p + t for each point.
template <class T> struct Affine {
    Mat3<T> m;
    Vec3<T> t;
};
template <class T> inline Affine<T> affine_of(const DualQuat<T>& dq) { return {rotation_block(dq.real), translation_of(dq)}; }
template <class T> inline void apply_affine(const Affine<T>& f, const Vec3<T>& p, Vec3<T>& r)
{
    const auto& a = f.m.m;
    r = {a[0][0] * p.x + a[0][1] * p.y + a[0][2] * p.z + f.t.x, a[1][0] * p.x + a[1][1] * p.y + a[1][2] * p.z + f.t.y,
         a[2][0] * p.x + a[2][1] * p.y + a[2][2] * p.z + f.t.z};
}

// R p + t, R the rotation matrix of r / ||r|| (as to_matrix) and t the translation.
template <class T> inline void transform(const DualQuat<T>& dq, const Vec3<T>& p, Vec3<T>& r)
{
    apply_affine(affine_of(dq), p, r);
}

// H = [R t; 0 0 0 1], as qio::to_homogeneous(q, t) of the rotation and translation.
template <class T> inline void to_homogeneous(const DualQuat<T>& dq, Mat4<T>& r)
{
    qio::to_homogeneous(dq.real, translation_of(dq), r);
}

// The motion of H = [R t; 0 0 0 1]: the rotation as from_matrix reads R (the
// nearest rotation where R is not one, NaN where det R <= 0), and t. A last row
// other than (0, 0, 0, 1) is no rigid motion: NaN with the invalid flag (quietly
// where it holds a NaN).
template <class T> inline void from_homogeneous(const Mat4<T>& h, DualQuat<T>& r)
{
    const auto& m = h.m;
    Mat3<T> a;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) a.m[i][j] = m[i][j];
    Quat<T> q;
    from_matrix(validated_matrices, a, q);
    const Vec3<T> t = {m[0][3], m[1][3], m[2][3]};
    const bool affine = is_zero(m[3][0]) && is_zero(m[3][1]) && is_zero(m[3][2]) && order_key(m[3][3]) == order_key(T(1));
    const bool nan = is_nan(m[3][0]) || is_nan(m[3][1]) || is_nan(m[3][2]) || is_nan(m[3][3]);
    const T k = select(nan, std::numeric_limits<T>::quiet_NaN(), one_or_invalid<T>(!affine && !nan));
    const Quat<T> unit = scaled(q, k);
    r = {unit, dual_part(unit, t)};
}

// ---------------------------------------------------------------- screws, exponential coordinates

// The exponential coordinates xi = (phi, rho) of a motion (SciPy's
// RigidTransform.as_exp_coords and from_exp_coords): phi the rotation vector
// (from_rotvec's), t = V(phi) rho with, for theta = ||phi|| and S = [phi]x,
//   V = I + k1 S + k2 S^2,          k1 = (1 - cos theta) / theta^2, k2 = (theta - sin theta) / theta^3,
//   V^-1 = I - S / 2 + k S^2,       k = (1 - a) / theta^2, a = (theta / 2) cot(theta / 2).
// With S^2 x = phi (phi . x) - theta^2 x these read
//   t   = (sin theta / theta) rho + k1 phi x rho + k2 (phi . rho) phi,
//   rho = a t - phi x t / 2 + k (phi . t) phi.
// k2 and k lose their digits to cancellation near theta = 0, so below theta =
// 1/4 they are their Taylor series in theta^2 (five terms: the first left out,
// times the theta^2 it enters t and rho with, is below 2^-54 of them there),
// where a is 1 - k theta^2; k1 is (sinc(theta/2))^2 / 2,
// sin theta / theta and sin(theta/2) / (theta/2) are evaluated as they read
// (accurate to rounding for theta != 0) and 1 at 0. Nothing is divided by
// zero: the unused side of each select divides by 1. Near theta = pi, cot(theta/2)
// is near 0 and nothing is singular.
template <class T> inline bool twist_small_angle(T theta) { return magnitude(theta) < magnitude(T(0.25)); }

template <class T> inline T twist_length(const Vec3<T>& v)
{
    Vec3<T> u = v;
    Rescaling<T> scaling;
    return direction_length(u, scaling) * scaling.undo;
}

// sin(x) / x for the sine s of x, 1 at x = 0.
template <class T> inline T twist_sinc(T s, T x)
{
    const bool zero = is_zero(x);
    return select(zero, T(1), s / select(zero, T(1), x));
}

// xi = (phi, rho) to the unit dual quaternion r + eps t r / 2, r = from_rotvec(phi), t = V(phi) rho.
template <class T> inline void from_exp_coords(const Twist<T>& xi, DualQuat<T>& r)
{
    Quat<T> q;
    from_rotvec(xi.rotvec, q);
    const Vec3<T>& phi = xi.rotvec;
    const Vec3<T>& rho = xi.rho;
    const T theta = twist_length(phi);
    T s, c, sh, ch;
    sin_cos(theta, s, c);
    sin_cos(theta / T(2), sh, ch);
    const bool small = twist_small_angle(theta);
    const T x2 = theta * theta;
    const T k2_series =
        T(1) / T(6) -
        x2 * (T(1) / T(120) - x2 * (T(1) / T(5040) - x2 * (T(1) / T(362880) - x2 * (T(1) / T(39916800)))));
    const T safe = select(small, T(1), theta);
    const T k2 = select(small, k2_series, (safe - s) / (safe * safe * safe));
    const T half_sinc = twist_sinc(sh, theta / T(2));
    const T k1 = T(0.5) * half_sinc * half_sinc;
    const T sinc = twist_sinc(s, theta);
    const Vec3<T> pr = cross(phi, rho);
    const T k2d = k2 * dot(phi, rho);
    const Vec3<T> t = {sinc * rho.x + k1 * pr.x + k2d * phi.x, sinc * rho.y + k1 * pr.y + k2d * phi.y,
                       sinc * rho.z + k1 * pr.z + k2d * phi.z};
    r = {q, dual_part(q, t)};
}

// The exponential coordinates of a motion: phi = to_rotvec(r) (angle in
// [0, pi], so of r or -r, whichever has w >= 0: the same motion) and
// rho = V(phi)^-1 t. The identity gives 0; a zero r NaN with the invalid flag.
template <class T> inline void to_exp_coords(const DualQuat<T>& dq, Twist<T>& r)
{
    Vec3<T> phi;
    to_rotvec(dq.real, phi);
    const Vec3<T> t = translation_of(dq);
    const T theta = twist_length(phi);
    const T half = theta / T(2);
    T s, c;
    sin_cos(half, s, c);
    const bool small = twist_small_angle(theta);
    const T x2 = theta * theta;
    const T k_series =
        T(1) / T(12) +
        x2 * (T(1) / T(720) + x2 * (T(1) / T(30240) + x2 * (T(1) / T(1209600) + x2 * (T(1) / T(47900160)))));
    const T safe = select(small, T(1), theta);
    const T a_closed = half * c / select(small, T(1), s);
    const T k = select(small, k_series, (T(1) - a_closed) / (safe * safe));
    const T a = select(small, T(1) - k * x2, a_closed);
    const Vec3<T> pt = cross(phi, t);
    const T kd = k * dot(phi, t);
    const T h = T(0.5);
    r.rotvec = phi;
    r.rho = {a * t.x - h * pt.x + kd * phi.x, a * t.y - h * pt.y + kd * phi.y, a * t.z - h * pt.z + kd * phi.z};
}

// The screw of a motion (Chasles): a rotation by `angle` in [0, pi] about the
// line with unit direction `axis` and moment `moment` = p x axis (p any point
// of the line; Pluecker coordinates, axis . moment = 0), and a translation by
// `pitch` along it (a length: pitch / angle is the advance per radian). With
// the rotation and axis of to_axis_angle(r) and the translation t:
//   pitch = t . axis,  moment = (t x axis + cot(angle / 2) (t - pitch axis)) / 2,
// the second from t = (I - R) p + pitch axis for the point p perpendicular to
// the axis. Degenerate motions: angle 0 has no axis of rotation, so the axis
// is t / ||t|| (the pure translation, pitch ||t||) or, for the identity,
// (1, 0, 0) as to_axis_angle gives it, pitch 0; the moment is 0 for both. At
// angle = pi the axis is that of to_axis_angle (either sign would do, with the
// pitch's and moment's signs). A zero r gives NaN with the invalid flag.
template <class T>
inline void to_screw(const DualQuat<T>& dq, Vec3<T>& axis, T& angle, T& pitch, Vec3<T>& moment)
{
    Vec3<T> u;
    T theta;
    to_axis_angle(dq.real, u, theta);
    const Vec3<T> t = translation_of(dq);
    const bool translation = is_zero(theta);
    const bool still = is_zero(t.x) && is_zero(t.y) && is_zero(t.z);
    const Vec3<T> along = direction(select(still, Vec3<T>{T(1), T(0), T(0)}, t));
    const Vec3<T> l = select(translation, along, u);
    const T d = dot(t, l);
    T s, c;
    sin_cos(theta / T(2), s, c);
    const T cot = select(translation, T(0), c / select(translation, T(1), s));
    const Vec3<T> tl = cross(t, l);
    const T h = T(0.5);
    const Vec3<T> m = {h * (tl.x + cot * (t.x - d * l.x)), h * (tl.y + cot * (t.y - d * l.y)),
                       h * (tl.z + cot * (t.z - d * l.z))};
    const T zero = select(is_nan(m.x), m.x, T(0));  // a NaN motion stays NaN
    axis = l;
    angle = theta;
    pitch = d;
    moment = select(translation, Vec3<T>{zero, zero, zero}, m);
}

// The motion of a screw (Kavan et al. 2008, dual-quaternion form): for the unit
// axis u = axis / ||axis||, the moment's part m perpendicular to it (the part
// along u is dropped: no line has it), s, c = sin, cos(angle / 2) and h = pitch / 2,
//   r = (c, s u),  d = (-h s, s m + h c u),
// which is r + eps t r / 2 with t = (I - R) (u x m) + pitch u. Any angle and
// pitch; a zero or infinite axis has no direction: NaN with the invalid flag.
template <class T>
inline void from_screw(const Vec3<T>& axis, const T& angle, const T& pitch, const Vec3<T>& moment, DualQuat<T>& r)
{
    const Vec3<T> u = direction(axis);
    const T mu = dot(moment, u);
    const Vec3<T> m = {moment.x - mu * u.x, moment.y - mu * u.y, moment.z - mu * u.z};
    T s, c;
    sin_cos(angle / T(2), s, c);
    const T h = pitch / T(2);
    const T hc = h * c;
    r.real = {select(is_nan(u.x), u.x, c), s * u.x, s * u.y, s * u.z};
    r.dual = {select(is_nan(u.x), u.x, -h * s), s * m.x + hc * u.x, s * m.y + hc * u.y, s * m.z + hc * u.z};
}

// Screw linear interpolation a (a^-1 b)^t: the constant screw motion from a (t
// = 0) to b (t = 1), continued for any real t. Both are read as normalize()
// makes them unit; the relative motion a^-1 b is taken in its exponential
// coordinates (angle in [0, pi]: the shorter of the two paths, as of the
// relative motion with w >= 0), scaled by t and mapped back. A pure translation
// moves linearly in t, a pure rotation is slerp about its fixed axis.
template <class T> inline void sclerp(const DualQuat<T>& a, const DualQuat<T>& b, const T& t, DualQuat<T>& r)
{
    DualQuat<T> ua, ub, ca, relative, step;
    normalize(a, ua);
    normalize(b, ub);
    conj(ua, ca);
    mul(ca, ub, relative);
    Twist<T> xi;
    to_exp_coords(relative, xi);
    from_exp_coords(Twist<T>{scale(xi.rotvec, t), scale(xi.rho, t)}, step);
    mul(ua, step, r);
}

// ---------------------------------------------------------------- blending and the mean

// Dual-quaternion linear blending (Kavan, Collins, Zara and O'Sullivan,
// "Geometric skinning with approximate dual quaternion blending", ACM Trans.
// Graphics 27(4), 2008; I3D 2007): normalize(sum_i w_i s_i dq_i) over the k
// motions, s_i = -1 where dq_0.r . dq_i.r < 0 and +1 elsewhere (a dot of 0 too):
// dq and -dq are one motion, and each counts on the side of the first. The
// inputs are taken as they are, unit dual quaternions as skinning holds its
// bones (normalized once per bone, not once per vertex), so an input that is
// not unit counts in proportion to the norm of its real part. The result is
// normalized by normalize() above. The weights are first multiplied by the
// power of two that brings the largest to [1, 2) ([2, 4) in the last binade;
// exact, and a positive common factor does not change the blend), so the sum
// cannot overflow where the inputs are unit. Any real weights, negative ones too: the blend is linear in
// them. Undefined, NaN with the invalid flag: a sum whose real part is zero
// (k = 0, all weights zero, weights that cancel), an infinite weight. NaN
// input gives NaN.
template <class T> inline void blend(const Rows<DualQuat<T>, 'k'>& dq, const Rows<T, 'k'>& w, DualQuat<T>& r)
{
    const npy_intp k = dq.size();
    Bits<T> largest_weight = 0;
    for (npy_intp i = 0; i < k; ++i) largest_weight = larger(largest_weight, magnitude_or_zero(w[i]));
    const T factor = unit_binade_factor<T>(largest_weight);
    const Quat<T> zero = {T(0), T(0), T(0), T(0)};
    DualQuat<T> sum = {zero, zero};
    Quat<T> first = zero;
    for (npy_intp i = 0; i < k; ++i) {
        const DualQuat<T> u = dq[i];
        first = select(i == 0, u.real, first);
        const T c = select(order_key(dot4(first, u.real)) < 0, -factor, factor) * w[i];
        sum = {add(sum.real, scaled(u.real, c)), add(sum.dual, scaled(u.dual, c))};
    }
    normalize(sum, r);
}

// The real parts of a row of dual quaternions, as the rotations of chordal_mean.
template <class T> struct MeanRealParts {
    const Rows<DualQuat<T>>& rows;
    npy_intp size() const { return rows.size(); }
    Quat<T> operator[](npy_intp i) const { return rows[i].real; }
};

template <class T> inline Vec3<Wide> mean_translation_of(const DualQuat<T>& dq)
{
    return translation_of(DualQuat<Wide>{wide(dq.real), wide(dq.dual)});
}

// The mean of rigid motions, SciPy's RigidTransform.mean: the rotation is the
// chordal L2 mean of the rotations (qio::chordal_mean, the kernel of qio::mean:
// canonical, w >= 0), the translation the weighted mean sum w_i t_i / sum w_i
// of the translations (translation_of). In double for float input too, as
// qio::mean, rounded once at the end. The weights are scaled to a largest of
// [1, 2) and the translations by the power of two that brings their largest
// component to [1, 2) (a second pass), so the sums cannot overflow. Undefined,
// NaN with the invalid flag: as qio::mean (n = 0, a negative or infinite
// weight, all weights zero, a zero real part). NaN input gives NaN.
template <class T> inline void mean(const Rows<DualQuat<T>>& dq, const Rows<T>& w, DualQuat<T>& r)
{
    const npy_intp n = dq.size();
    const Quat<Wide> q = chordal_mean(MeanRealParts<T>{dq}, w);
    Bits<Wide> largest_weight = 0, largest_component = 0;
    for (npy_intp i = 0; i < n; ++i) {
        largest_weight = larger(largest_weight, magnitude_or_zero(Wide(w[i])));
        largest_component = larger(largest_component, max_magnitude(mean_translation_of(dq[i])));
    }
    const Wide fw = unit_binade_factor<Wide>(largest_weight), ft = unit_binade_factor<Wide>(largest_component);
    Vec3<Wide> sum = {Wide(0), Wide(0), Wide(0)};
    Wide total = Wide(0);
    for (npy_intp i = 0; i < n; ++i) {
        const Wide k = Wide(w[i]) * fw;
        const Vec3<Wide> t = scale(mean_translation_of(dq[i]), ft);
        sum = {sum.x + k * t.x, sum.y + k * t.y, sum.z + k * t.z};
        total += k;
    }
    // A zero total leaves q NaN already (no weight, or a negative one): no 1/0.
    const Wide divisor = select(is_zero(total), Wide(1), total) * ft;
    const Vec3<Wide> t = {sum.x / divisor, sum.y / divisor, sum.z / divisor};
    r = {narrow<T>(q), narrow<T>(dual_part(q, t))};
}

}  // namespace dual
}  // namespace qio
