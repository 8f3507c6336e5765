// Gufunc table of the estimation family (kernels/estimation.hpp): the mean of
// rotations and the alignment of vector sets, over a variable-length core
// dimension n (the rotations, or the vector pairs, of one item).
#include "registry.hpp"
// (after Python.h, which registry.hpp includes first)
#include "kernels/estimation.hpp"

namespace qio {

static GufuncSpec rows[] = {
    QIO_GUFUNC(mean, "mean(q, weights): the chordal L2 mean of n rotations. See quaternio.mean."),
    QIO_GUFUNC(align_vectors,
               "align_vectors(a, b, weights): the rotation taking b onto a, and the rssd. "
               "See quaternio.align_vectors."),
    QIO_GUFUNC(align_vectors_sensitivity,
               "align_vectors_sensitivity(a, b, weights): align_vectors and the sensitivity matrix. "
               "See quaternio.align_vectors."),
};

const GufuncTable estimation_gufuncs = {"", rows, sizeof(rows) / sizeof(rows[0])};

}  // namespace qio
