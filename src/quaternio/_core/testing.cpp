// Gufuncs that exercise the loop template itself (tests/test_gufunc_template.py),
// registered in the submodule quaternio._gufuncs._testing and nowhere public:
// variable-length core dimensions, per-gufunc Parameters, bool and int64
// operands, the condition (warning) channel, and staged kernels. Their kernels are here, not
// in kernels/, because they are not part of the library's mathematics. One row
// exposes a helper of the mathematics that no public gufunc returns as it is:
// sin_cos and atan2 (kernels/trig.hpp), one item at a time and in lanes,
// which tests/test_trig.py measures against mpmath.
#include <cstdint>

#include "kernels/trig.hpp"
#include "registry.hpp"

namespace qio {

// "(n,4),(n)->(4)": sum of w_i q_i over a variable-length core dimension.
template <class T> inline void weighted_sum(const Rows<Quat<T>>& q, const Rows<T>& w, Quat<T>& r)
{
    r = {T(0), T(0), T(0), T(0)};
    for (npy_intp i = 0; i < q.size(); ++i) {
        const Quat<T> a = q[i];
        const T k = w[i];
        r = {r.w + k * a.w, r.x + k * a.x, r.y + k * a.y, r.z + k * a.z};
    }
}

// "(n,4)->(n,4)": running sums, written through an output view.
template <class T> inline void running_sum(const Rows<Quat<T>>& q, Rows<Quat<T>>& r)
{
    Quat<T> total = {T(0), T(0), T(0), T(0)};
    for (npy_intp i = 0; i < q.size(); ++i) {
        const Quat<T> a = q[i];
        total = {total.w + a.w, total.x + a.x, total.y + a.y, total.z + a.z};
        r.set(i, total);
    }
}

// "(m),(n,3)->()": two named dimensions beside a fixed one: sum a_i times the
// sum of all components of the vectors.
template <class T> inline void two_lengths(const Rows<T, 'm'>& a, const Rows<Vec3<T>, 'n'>& v, T& r)
{
    T sa = T(0), sv = T(0);
    for (npy_intp i = 0; i < a.size(); ++i) sa += a[i];
    for (npy_intp i = 0; i < v.size(); ++i) sv += v[i].x + v[i].y + v[i].z;
    r = sa * sv;
}

// "(4)->(4)": q times a factor fixed per gufunc, through the loop data.
struct Factor : Parameters {
    double factor;
};
constexpr Factor twice{{}, 2.0};
constexpr Factor thrice{{}, 3.0};
template <class T> inline void scaled(const Factor& p, const Quat<T>& q, Quat<T>& r)
{
    const T k = T(p.factor);
    r = {q.w * k, q.x * k, q.y * k, q.z * k};
}

// "(4),()->()": component `index` of q (int64 operand); NaN outside 0..3.
template <class T> inline void component(const Quat<T>& q, const std::int64_t& index, T& r)
{
    const T c[4] = {q.w, q.x, q.y, q.z};
    const bool inside = index >= 0 && index < 4;
    r = select(inside, c[select(inside, index, std::int64_t(0))], std::numeric_limits<T>::quiet_NaN());
}

// "(4)->()": whether any component is NaN (bool output).
template <class T> inline void has_nan(const Quat<T>& q, bool& r)
{
    r = is_nan(q.w) || is_nan(q.x) || is_nan(q.y) || is_nan(q.z);
}

// "(4)->(),()": the index of the largest component (the first of equal ones;
// NaN compares as larger than any number) and that component (int64 and
// float results together).
template <class T> inline void largest_of(const Quat<T>& q, std::int64_t& index, T& r)
{
    const T c[4] = {q.w, q.x, q.y, q.z};
    index = 0;
    for (std::int64_t i = 1; i < 4; ++i) index = select(order_key(c[i]) > order_key(c[index]), i, index);
    r = c[index];
}

// "(4),()->(4)": -q where the mask holds (bool input: any non-zero byte is true).
template <class T> inline void negate_where(const Quat<T>& q, const bool& mask, Quat<T>& r)
{
    r = select(mask, Quat<T>{-q.w, -q.x, -q.y, -q.z}, q);
}

// "()->()": x itself, reporting condition_testing where x < 0.
template <class T> inline void report_negative(const T& x, T& r)
{
    report(order_key(x) < 0, condition_testing);
    r = x;
}

// "(3),()->()": a staged kernel whose first stage counts its runs (per thread):
// r is the count at the time of the item's first stage, so a stage run once
// per loop gives every item the same count, and once per item counts up.
template <class T> struct Counted {
    T count;
};
template <class T> inline Counted<T> count_stage(const Vec3<T>&)
{
    thread_local std::int64_t runs = 0;
    return {T(++runs)};
}
template <class T> inline void counted_apply(const Counted<T>& c, const T&, T& r) { r = c.count; }
template <class T> inline void stage_count(const Vec3<T>& a, const T& x, T& r) { counted_apply(count_stage(a), x, r); }
template <> struct Staged<&stage_count<float>> : StagedAs<&count_stage<float>, &counted_apply<float>> {};
template <> struct Staged<&stage_count<double>> : StagedAs<&count_stage<double>, &counted_apply<double>> {};

// "()->(),()": sin x and cos x (kernels/trig.hpp).
template <class T> inline void sine_cosine(const T& x, T& s, T& c) { sin_cos(x, s, c); }
// "(),()->()": atan2(y, x) (kernels/trig.hpp).
template <class T> inline void arc_tangent(const T& y, const T& x, T& r) { r = atan2(y, x); }

static GufuncSpec rows[] = {
    QIO_GUFUNC(weighted_sum, "weighted_sum(q, w): sum of w_i q_i (a test of variable-length dimensions)."),
    QIO_GUFUNC(running_sum, "running_sum(q): running sums (a test of variable-length outputs)."),
    QIO_GUFUNC(two_lengths, "two_lengths(a, v): sum(a) * sum(v) (a test of two named dimensions)."),
    QIO_GUFUNC_WITH("twice", scaled, twice, "twice(q): 2 q (a test of per-gufunc parameters)."),
    QIO_GUFUNC_WITH("thrice", scaled, thrice, "thrice(q): 3 q (a test of per-gufunc parameters)."),
    QIO_GUFUNC(component, "component(q, index): one component (a test of int64 operands)."),
    QIO_GUFUNC(has_nan, "has_nan(q): any component NaN (a test of bool outputs)."),
    QIO_GUFUNC(largest_of, "largest_of(q): index and value of the largest component (a test of int64 outputs)."),
    QIO_GUFUNC(negate_where, "negate_where(q, mask): -q where mask (a test of bool inputs)."),
    QIO_GUFUNC(report_negative, "report_negative(x): x, reporting a condition for x < 0 (a test of conditions)."),
    QIO_GUFUNC(stage_count, "stage_count(a, x): the count of first stages run (a test of staged kernels)."),
    QIO_GUFUNC_LANES(sine_cosine, "sine_cosine(x): sin x and cos x, the kernels' own (a test of kernels/trig.hpp)."),
    QIO_GUFUNC_LANES(arc_tangent, "arc_tangent(y, x): atan2(y, x), the kernels' own (a test of kernels/trig.hpp)."),
};

const GufuncTable testing_gufuncs = {"_testing", rows, sizeof(rows) / sizeof(rows[0])};

}  // namespace qio
