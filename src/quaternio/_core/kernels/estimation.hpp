// Kernels of the estimation family: the chordal L2 mean of rotations and the
// rotation that best aligns two sets of vectors (Wahba's problem), both the
// eigenvector of the largest eigenvalue of a symmetric 4x4 matrix, found by one
// solver, eigen::jacobi (gufunc table: estimation.cpp; Python:
// quaternio._estimation; tests: tests/test_estimation.py).
#pragma once

#include "algebra.hpp"
#include "common.hpp"
#include "rotation.hpp"

namespace qio {

namespace eigen {

// The eigen decomposition of a symmetric 4x4 matrix a by the cyclic Jacobi
// method (Golub and Van Loan, Matrix Computations, 4th ed., 8.5.2): each step
// zeroes one off-diagonal pair (p, q) by a plane rotation J, a <- J^T a J,
// v <- v J, in the row order (0,1), (0,2), (0,3), (1,2), (1,3), (2,3). With
// d = a_qq - a_pp, t = tan of the rotation angle is 2 a_pq sgn(d) / (|d| +
// sqrt(d^2 + 4 a_pq^2)) (GVL's formula times 2|a_pq| / 2|a_pq|: no division by
// a_pq, and a_pq = 0 gives t = 0), c = 1 / sqrt(1 + t^2), s = t c. Every step
// is backward stable, so the eigenvalues come out to rounding of ||a|| and
// each eigenvector to rounding of ||a|| over its eigenvalue's distance to the
// others, also for close or equal eigenvalues (where the eigenvectors are a
// rounded basis of their common eigenspace): the convergence is quadratic
// (Wilkinson; Schönhage for multiple eigenvalues), four or five sweeps for a
// double 4x4. The sweeps stop when the off-diagonal entries are below eps^2
// ||a|| (the one branch on a value: lanes will sweep until all lanes are done),
// at most max_sweeps of them. a is first scaled by a power of two (exact) to a
// largest entry in [1, 2), so that no square over- or underflows (the
// eigenvalues are scaled back). NaN entries give
// NaN quietly (and infinite ones NaN with the invalid flag): all values and
// vectors NaN.
constexpr int max_sweeps = 12;

template <class T> struct Decomposition {
    T values[4];      // eigenvalues, in no particular order
    T vectors[4][4];  // vectors[i][k]: component i of the eigenvector of values[k]
};

template <class T> inline Decomposition<T> jacobi(Mat4<T> a)
{
    Decomposition<T> r;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) r.vectors[i][j] = T(i == j);
    // Scaled by the power of two that brings the largest entry to [1, 2)
    // (exact): no square below over- or underflows, whatever the caller's scale.
    Bits<T> largest_entry = 0;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) largest_entry = larger(largest_entry, magnitude_or_zero(a.m[i][j]));
    const T factor = unit_binade_factor<T>(largest_entry);
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) a.m[i][j] *= factor;
    constexpr T eps = std::numeric_limits<T>::epsilon();
    T total = T(0);
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) total += a.m[i][j] * a.m[i][j];
    const T small = eps * eps * eps * eps * total;
    for (int sweep = 0; sweep < max_sweeps; ++sweep) {
        T off = T(0);
        for (int p = 0; p < 3; ++p)
            for (int q = p + 1; q < 4; ++q) off += a.m[p][q] * a.m[p][q];
        if (!(order_key(off) > order_key(small))) break;  // converged (or all zero); NaN sweeps on
        for (int p = 0; p < 3; ++p)
            for (int q = p + 1; q < 4; ++q) {
                const T apq = a.m[p][q];
                const T d = a.m[q][q] - a.m[p][p];
                const T root = sqrt(d * d + T(4) * apq * apq);
                const T denominator = std::fabs(d) + root;
                const T numerator = T(2) * select(std::signbit(d), -apq, apq);
                const T t = numerator / select(is_zero(denominator), T(1), denominator);
                const T c = T(1) / sqrt(T(1) + t * t), s = t * c;
                const T app = a.m[p][p], aqq = a.m[q][q];
                for (int k = 0; k < 4; ++k) {
                    const T akp = a.m[k][p], akq = a.m[k][q];
                    a.m[k][p] = c * akp - s * akq;
                    a.m[k][q] = s * akp + c * akq;
                }
                for (int k = 0; k < 4; ++k) {
                    const T apk = a.m[p][k], aqk = a.m[q][k];
                    a.m[p][k] = c * apk - s * aqk;
                    a.m[q][k] = s * apk + c * aqk;
                }
                // The pivot block as GVL's update gives it: the two-sided
                // products above only round what is known in closed form.
                a.m[p][p] = app - t * apq;
                a.m[q][q] = aqq + t * apq;
                a.m[p][q] = a.m[q][p] = T(0);
                for (int k = 0; k < 4; ++k) {
                    const T vkp = r.vectors[k][p], vkq = r.vectors[k][q];
                    r.vectors[k][p] = c * vkp - s * vkq;
                    r.vectors[k][q] = s * vkp + c * vkq;
                }
            }
    }
    // A NaN (or infinite) entry stops the sweeps at once (no order to compare
    // with) and makes everything NaN: total - total is 0 or NaN.
    const T poison = total - total;
    for (int k = 0; k < 4; ++k) {
        r.values[k] = a.m[k][k] / factor + poison;
        for (int i = 0; i < 4; ++i) r.vectors[i][k] += poison;
    }
    return r;
}

// The index of the largest eigenvalue (the first of equal ones), by the order
// of the bits (no floating-point comparison).
template <class T> inline int largest(const Decomposition<T>& e)
{
    int best = 0;
    for (int k = 1; k < 4; ++k) best = select(order_key(e.values[k]) > order_key(e.values[best]), k, best);
    return best;
}

// The unit eigenvector of the largest eigenvalue, canonical (w >= 0, see
// canonical() in algebra.hpp): the sign of an eigenvector is not defined.
template <class T> inline Quat<T> top_vector(const Decomposition<T>& e, int k)
{
    const Quat<T> candidates[4] = {
        {e.vectors[0][0], e.vectors[1][0], e.vectors[2][0], e.vectors[3][0]},
        {e.vectors[0][1], e.vectors[1][1], e.vectors[2][1], e.vectors[3][1]},
        {e.vectors[0][2], e.vectors[1][2], e.vectors[2][2], e.vectors[3][2]},
        {e.vectors[0][3], e.vectors[1][3], e.vectors[2][3], e.vectors[3][3]},
    };
    Quat<T> unit, r;
    normalize(choose(k, candidates), unit);
    canonical(unit, r);
    return r;
}

}  // namespace eigen

// The sums and the eigenproblem are computed in double for float input too:
// forming M or B in float would round away what the eigenvector is sensitive
// to (B of two nearly parallel pairs, s2 << s1, keeps its s2 only in double),
// and the cost is the same for one item. Results are rounded once at the end.
using Wide = double;
template <class T> inline Quat<Wide> wide(const Quat<T>& q) { return {Wide(q.w), Wide(q.x), Wide(q.y), Wide(q.z)}; }
template <class T> inline Vec3<Wide> wide(const Vec3<T>& v) { return {Wide(v.x), Wide(v.y), Wide(v.z)}; }
template <class T> inline Quat<T> narrow(const Quat<Wide>& q) { return {T(q.w), T(q.x), T(q.y), T(q.z)}; }

// ---------------------------------------------------------------- the mean

// The chordal L2 mean of rotations (Markley, Cheng, Crassidis and Oshman, J.
// Guidance 30(4), 2007): the unit eigenvector of M = sum w_i u_i u_i^T with the
// largest eigenvalue, u_i = q_i / ||q_i|| (each q is the rotation q / ||q||,
// as everywhere), the same for any sign of each q_i. The weights are first
// multiplied by the power of two that brings the largest to [1, 2) (exact,
// and M is only defined up to a positive factor), so M cannot overflow. The
// result is canonical (w >= 0). Undefined, NaN with the invalid flag: a
// negative or infinite weight, all weights zero (and n = 0), a zero or
// infinite q_i (normalize's NaN). NaN input gives NaN. Where the two largest
// eigenvalues are equal the mean is not unique: one unit vector of their
// eigenspace.
//
// chordal_mean is that computation on any sequence of rotations q (size() and
// q[i], a Quat<T>: the rows of mean's operand, or the real parts of dual
// quaternions in dual::mean), its result still in double.
template <class T, class Rotations> inline Quat<Wide> chordal_mean(const Rotations& q, const Rows<T>& w)
{
    const npy_intp n = q.size();
    Bits<Wide> largest_weight = 0;
    bool refused = false;
    for (npy_intp i = 0; i < n; ++i) {
        const Wide wi = w[i];
        largest_weight = larger(largest_weight, magnitude_or_zero(wi));
        refused = refused || (!is_nan(wi) && order_key(wi) < 0) || is_infinite(wi);
    }
    const Wide factor = unit_binade_factor<Wide>(largest_weight);
    Wide m[10] = {};  // the upper triangle of M, row by row
    for (npy_intp i = 0; i < n; ++i) {
        Quat<Wide> u;
        normalize(wide(q[i]), u);
        const Wide k = w[i] * factor;
        const Wide c[4] = {u.w, u.x, u.y, u.z};
        int index = 0;
        for (int a = 0; a < 4; ++a) {
            const Wide ka = k * c[a];
            for (int b = a; b < 4; ++b) m[index++] += ka * c[b];
        }
    }
    Mat4<Wide> full;
    int index = 0;
    for (int a = 0; a < 4; ++a)
        for (int b = a; b < 4; ++b) full.m[a][b] = full.m[b][a] = m[index++];
    const Wide trace = m[0] + m[4] + m[7] + m[9];
    const eigen::Decomposition<Wide> e = eigen::jacobi(full);
    const Quat<Wide> v = eigen::top_vector(e, eigen::largest(e));
    const Wide k = one_or_invalid<Wide>(refused || is_zero(trace));
    return {v.w * k, v.x * k, v.y * k, v.z * k};
}

template <class T> inline void mean(const Rows<Quat<T>>& q, const Rows<T>& w, Quat<T>& r)
{
    r = narrow<T>(chordal_mean(q, w));
}

// ---------------------------------------------------------------- alignment

// Davenport's matrix (Horn, J. Opt. Soc. Am. A 4(4), 1987, with his sums
// S_xy = sum w b_x a_y = B_yx for B = sum w a b^T): for the rotation q,
// q^T K q = sum w a . (q b q^-1), so its largest eigenvector is the rotation
// that maximizes the alignment (minimizes sum w |a - q b q^-1|^2). trace K = 0.
template <class T> inline Mat4<T> davenport(const Mat3<T>& b)
{
    // S[x][y] = B[y][x]
    const T sxx = b.m[0][0], syy = b.m[1][1], szz = b.m[2][2];
    const T sxy = b.m[1][0], syx = b.m[0][1], sxz = b.m[2][0], szx = b.m[0][2], syz = b.m[2][1],
            szy = b.m[1][2];
    Mat4<T> k;
    k.m[0][0] = sxx + syy + szz;
    k.m[1][1] = sxx - syy - szz;
    k.m[2][2] = -sxx + syy - szz;
    k.m[3][3] = -sxx - syy + szz;
    k.m[0][1] = k.m[1][0] = syz - szy;
    k.m[0][2] = k.m[2][0] = szx - sxz;
    k.m[0][3] = k.m[3][0] = sxy - syx;
    k.m[1][2] = k.m[2][1] = sxy + syx;
    k.m[1][3] = k.m[3][1] = szx + sxz;
    k.m[2][3] = k.m[3][2] = syz + szy;
    return k;
}

template <class T> struct Alignment {
    Quat<T> q;
    T rssd;
    Mat3<T> sensitivity;
};

// The rotation q that best maps the vectors b_i onto a_i: the minimizer of
// sum w_i |a_i - q b_i q^-1|^2 (Wahba's problem), as SciPy's
// Rotation.align_vectors(a, b, weights) defines it:
//  * in general the largest eigenvector of Davenport's K (eigen::jacobi),
//    canonical (w >= 0); with B = sum w a b^T scaled by powers of two (the
//    weights to a largest of [1, 2), the a and the b each to a largest
//    component of [1, 2)) so that nothing over- or underflows. Where the two
//    largest eigenvalues are equal (all vectors parallel) the rotation is not
//    unique: one of the optimal ones;
//  * with one pair (n = 1), or one infinite weight (its pair is the primary
//    one, aligned exactly): the shortest arc from b_p to a_p
//    (from_two_vectors), then the turn phi about a_p that best aligns the
//    others, tan phi = sum w (c x a).a_p / sum w (c.a - (c.a_p)(a.a_p)) with
//    c the once rotated b (SciPy's construction); this is an `if` on a mask;
//  * rssd = sqrt(sum w |a - q b q^-1|^2) summed directly (not from the
//    eigenvalue, whose difference with sum w(|a|^2 + |b|^2) would cancel),
//    infinite weights counting 0;
//  * the sensitivity matrix, SciPy's mean(w) / zeta (kappa I + B B^T), with
//    the singular values s_k of B (det-corrected) read off K's eigenvalues
//    l_1 >= ...: s = (l_1 + l_k) / 2, so zeta = (s1+s2)(s2+s3)(s3+s1) is the
//    product of the three gaps l_1 - l_k over 8 (no cancellation), kappa =
//    s1 s2 + s2 s3 + s3 s1. Not defined (NaN with the invalid flag) with one
//    pair or an infinite weight, as SciPy refuses it.
// Undefined, NaN with the invalid flag: n = 0, a negative weight, more than
// one infinite weight, B = 0 (no weight, or nothing to align: every rotation
// is optimal), a zero or infinite primary vector. NaN input gives NaN.
template <class T>
inline Alignment<Wide> align(const Rows<Vec3<T>>& a, const Rows<Vec3<T>>& b, const Rows<T>& w, bool with_sensitivity)
{
    const npy_intp n = a.size();
    Bits<Wide> wmax = 0, amax = 0, bmax = 0;
    bool negative = false;
    int infinite = 0;
    npy_intp primary = 0;
    Wide wsum_scaled = Wide(0);
    for (npy_intp i = 0; i < n; ++i) {
        const Wide wi = Wide(w[i]);
        const bool inf_i = is_infinite(wi);
        negative = negative || (!is_nan(wi) && order_key(wi) < 0);
        infinite += int(inf_i);
        primary = select(inf_i, i, primary);
        wmax = larger(wmax, select(inf_i, Bits<Wide>(0), magnitude_or_zero(wi)));
        amax = larger(amax, max_magnitude(wide(a[i])));
        bmax = larger(bmax, max_magnitude(wide(b[i])));
    }
    const Wide fw = unit_binade_factor<Wide>(wmax), fa = unit_binade_factor<Wide>(amax), fb = unit_binade_factor<Wide>(bmax);
    const Wide fv = unit_binade_factor<Wide>(larger(amax, bmax));  // one scale for a and b: the residuals
    const bool fixed = n == 1 || infinite == 1;
    Alignment<Wide> r;
    Mat3<Wide> bm = {};
    if (!fixed) {
        for (npy_intp i = 0; i < n; ++i) {
            const Wide wi = Wide(w[i]) * fw;
            wsum_scaled += wi;
            const Vec3<Wide> ai = scale(wide(a[i]), fa), bi = scale(wide(b[i]), fb);
            const Wide ac[3] = {ai.x * wi, ai.y * wi, ai.z * wi}, bc[3] = {bi.x, bi.y, bi.z};
            for (int x = 0; x < 3; ++x)
                for (int y = 0; y < 3; ++y) bm.m[x][y] += ac[x] * bc[y];
        }
        const eigen::Decomposition<Wide> e = eigen::jacobi(davenport(bm));
        const int top = eigen::largest(e);
        r.q = eigen::top_vector(e, top);
        if (with_sensitivity) {
            const Wide values[4] = {e.values[0], e.values[1], e.values[2], e.values[3]};
            const Wide l1 = choose(top, values);
            Wide s[3], zeta = Wide(1) / Wide(8);
            for (int k = 0, j = 0; k < 4; ++k) {
                if (k == top) continue;
                s[j++] = (l1 + values[k]) / Wide(2);
                zeta *= l1 - values[k];
            }
            const Wide kappa = s[0] * s[1] + s[1] * s[2] + s[2] * s[0];
            // mean(w) / zeta in the original units: B was multiplied by fw fa fb,
            // zeta by its cube, kappa and B B^T by its square, sum w by fw.
            const Wide k = wsum_scaled / Wide(n) / zeta * fa * fb;
            for (int x = 0; x < 3; ++x)
                for (int y = 0; y < 3; ++y) {
                    const Wide bbt = bm.m[x][0] * bm.m[y][0] + bm.m[x][1] * bm.m[y][1] + bm.m[x][2] * bm.m[y][2];
                    r.sensitivity.m[x][y] = k * (select(x == y, kappa, Wide(0)) + bbt);
                }
        }
    } else {
        const npy_intp p = select(infinite == 1, primary, npy_intp(0));
        Quat<Wide> first;
        from_two_vectors(wide(b[p]), wide(a[p]), first);  // which scales them itself
        const Vec3<Wide> axis = direction(wide(a[p]));
        Wide sin_sum = Wide(0), cos_sum = Wide(0);
        for (npy_intp i = 0; i < n; ++i) {
            const Wide wi = select(i == p, Wide(0), Wide(w[i]) * fw);
            Vec3<Wide> c;
            const Vec3<Wide> ai = scale(wide(a[i]), fa);
            rotate(first, scale(wide(b[i]), fb), c);
            sin_sum += wi * dot(cross(c, ai), axis);
            cos_sum += wi * (dot(c, ai) - dot(c, axis) * dot(ai, axis));
        }
        // No other pair (or none that counts): no turn (atan2(0, -0) would be pi).
        const bool none = is_zero(sin_sum) && is_zero(cos_sum);
        const Quat<Wide> turn = versor(axis, select(none, Wide(0), std::atan2(sin_sum, cos_sum)));
        Quat<Wide> q;
        mul(turn, first, q);
        canonical(q, r.q);
        const Wide nan = with_sensitivity ? undefined<Wide>() : Wide(0);
        for (int x = 0; x < 3; ++x)
            for (int y = 0; y < 3; ++y) r.sensitivity.m[x][y] = nan;
    }
    // The residuals, with a and b both scaled by fv and the weights by fw.
    Wide ssd = Wide(0);
    for (npy_intp i = 0; i < n; ++i) {
        const Wide wi = select(is_infinite(Wide(w[i])), Wide(0), Wide(w[i]) * fw);
        Vec3<Wide> c;
        rotate(r.q, scale(wide(b[i]), fv), c);
        const Vec3<Wide> ai = scale(wide(a[i]), fv);
        const Vec3<Wide> d = {ai.x - c.x, ai.y - c.y, ai.z - c.z};
        ssd += wi * dot(d, d);
    }
    const Wide undo_w = Wide(1) / fw, undo_v = Wide(1) / fv;  // powers of two
    r.rssd = sqrt(ssd) * sqrt(undo_w) * undo_v;
    const bool nothing = !fixed && is_zero(bm.m[0][0]) && is_zero(bm.m[0][1]) && is_zero(bm.m[0][2]) &&
                         is_zero(bm.m[1][0]) && is_zero(bm.m[1][1]) && is_zero(bm.m[1][2]) &&
                         is_zero(bm.m[2][0]) && is_zero(bm.m[2][1]) && is_zero(bm.m[2][2]);
    const Wide k = one_or_invalid<Wide>(n == 0 || negative || infinite > 1 || nothing);
    r.q = {r.q.w * k, r.q.x * k, r.q.y * k, r.q.z * k};
    r.rssd *= k;
    for (int x = 0; x < 3; ++x)
        for (int y = 0; y < 3; ++y) r.sensitivity.m[x][y] *= k;
    return r;
}

// (n,3),(n,3),(n)->(4),(): the rotation and the root sum of squared distances.
template <class T>
inline void align_vectors(const Rows<Vec3<T>>& a, const Rows<Vec3<T>>& b, const Rows<T>& w, Quat<T>& q, T& rssd)
{
    const Alignment<Wide> r = align(a, b, w, false);
    q = narrow<T>(r.q);
    rssd = T(r.rssd);
}

// (n,3),(n,3),(n)->(4),(),(3,3): the same and SciPy's sensitivity matrix.
template <class T>
inline void align_vectors_sensitivity(const Rows<Vec3<T>>& a, const Rows<Vec3<T>>& b, const Rows<T>& w, Quat<T>& q,
                                      T& rssd, Mat3<T>& sensitivity)
{
    const Alignment<Wide> r = align(a, b, w, true);
    q = narrow<T>(r.q);
    rssd = T(r.rssd);
    for (int x = 0; x < 3; ++x)
        for (int y = 0; y < 3; ++y) sensitivity.m[x][y] = T(r.sensitivity.m[x][y]);
}

}  // namespace qio
