// Gufunc table of the symmetry family (kernels/symmetry.hpp): the reduction of
// rotations by finite rotation groups.
#include "registry.hpp"
// (after Python.h, which registry.hpp includes first)
#include "kernels/symmetry.hpp"

namespace qio {

static GufuncSpec rows[] = {
    QIO_GUFUNC(reduce, "reduce(q, left, right): l q r of smallest angle, w >= 0. See quaternio.reduce."),
    QIO_GUFUNC(reduce_with_indices,
               "reduce_with_indices(q, left, right): l q r of smallest angle, w >= 0, and the indices of l and r. "
               "See quaternio.reduce."),
};

const GufuncTable symmetry_gufuncs = {"", rows, sizeof(rows) / sizeof(rows[0])};

}  // namespace qio
