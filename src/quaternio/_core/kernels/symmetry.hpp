// Kernels of the symmetry family: the reduction of a rotation by finite groups
// of rotations (the symmetries of a crystal lattice or of a molecule).
//
// The groups themselves (quaternio.rotation_group) are made of closed forms and
// of the conversions and algebra kernels; the one operation with its own
// mathematics is the reduction.
#pragma once

#include <cstdint>

#include "algebra.hpp"
#include "common.hpp"

namespace qio {

// A variable-length core dimension (defined in gufunc.hpp, where the loops
// make it): `rows.size()` items, read as `rows[i]`.
template <class V, char Name> class Rows;

// |w| of the unit product of l q r, for the unit q and the unit l q computed
// once per l (lu): only the w of the product is used, the rest is dead code.
template <class T> inline T reduced_scalar(const Quat<T>& lu, const Quat<T>& r)
{
    Quat<T> unit, product;
    normalize(r, unit);
    mul(lu, unit, product);
    return std::fabs(product.w);
}

// The tolerance within which two pairs of reduce count as equally good: about
// the rounding of |w| of a product of three normalized quaternions (each of
// |w| <= 1), several ulps of 1.
template <class T> constexpr T reduce_tolerance = T(32) * std::numeric_limits<T>::epsilon();

// p = l q r for the l in `left` and the r in `right` that give the rotation of
// smallest angle, 2 acos |w|, i.e. the largest |w| of the unit product: each of
// q, l, r is read as a rotation, q / ||q|| (SciPy's Rotation.reduce reads unit
// quaternions). The result is made canonical (w >= 0); `li` and `ri` are the
// indices of l and r.
//
// Ties: pairs whose |w| lies within reduce_tolerance of the largest count as
// equal, and the first of them, left major (i, then j), is kept. Exact ties are
// common: with both groups given, |w| of l q r depends on r l alone (the scalar
// part of a product is unchanged by cyclic permutation), so each value occurs
// once per element of the group of products; rounding alone would choose among
// them, and does in SciPy (NumPy's argmax of its rounded table). So two passes:
// the largest |w|, then the first pair within the tolerance of it.
//
// Degenerate input: a zero or infinite q or group element has no direction:
// its pairs are NaN (with the invalid flag, from normalize), a NaN component
// makes them NaN quietly; the first NaN pair is then the result (NaN). An empty
// group gives NaN with the invalid flag and indices -1; the Python layer refuses
// empty groups before that.
template <class T>
inline void reduce_with_indices(const Quat<T>& q, const Rows<Quat<T>, 'm'>& left, const Rows<Quat<T>, 'k'>& right,
                                Quat<T>& p, std::int64_t& li, std::int64_t& ri)
{
    Quat<T> u;
    normalize(q, u);
    const std::int64_t m = left.size(), k = right.size();
    // Pass 1: the largest |w| and the first NaN pair (|w| as bits: their integer
    // order is the numeric order of non-negative floats, and NaN's lie above).
    Bits<T> largest = 0;
    std::int64_t bi = -1, bj = -1;
    for (std::int64_t i = 0; i < m; ++i) {
        Quat<T> l, lu;
        normalize(left[i], l);
        mul(l, u, lu);
        for (std::int64_t j = 0; j < k; ++j) {
            const T a = reduced_scalar(lu, right[j]);
            const bool first_nan = is_nan(a) && bi < 0;
            bi = select(first_nan, i, bi);
            bj = select(first_nan, j, bj);
            largest = select(!is_nan(a) && magnitude(a) > largest, magnitude(a), largest);
        }
    }
    // Pass 2 (where no pair is NaN): the first pair within the tolerance of it.
    const T threshold = from_bits<T>(largest) - reduce_tolerance<T>;
    const Bits<T> lowest = magnitude(threshold) * Bits<T>(!std::signbit(threshold));
    for (std::int64_t i = 0; bi < 0 && i < m; ++i) {
        Quat<T> l, lu;
        normalize(left[i], l);
        mul(l, u, lu);
        for (std::int64_t j = 0; bi < 0 && j < k; ++j) {
            const bool chosen = magnitude(reduced_scalar(lu, right[j])) >= lowest;
            bi = select(chosen, i, bi);
            bj = select(chosen, j, bj);
        }
    }
    // The chosen product, from the chosen elements (none: NaN, invalid).
    const bool found = bi >= 0;
    const T none = one_or_invalid<T>(!found);
    const Quat<T> nothing = {none, none, none, none};
    Quat<T> l, r, lu, product;
    normalize(found ? left[bi] : nothing, l);
    normalize(found ? right[bj] : nothing, r);
    mul(l, u, lu);
    mul(lu, r, product);
    canonical(product, p);
    li = bi;
    ri = bj;
}

// The same without the indices.
template <class T>
inline void reduce(const Quat<T>& q, const Rows<Quat<T>, 'm'>& left, const Rows<Quat<T>, 'k'>& right, Quat<T>& p)
{
    std::int64_t li, ri;
    reduce_with_indices(q, left, right, p, li, ri);
}

}  // namespace qio
