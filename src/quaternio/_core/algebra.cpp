// Gufunc loops for quaternion algebra: product, conjugate, norm, normalization, inverse.
#include "registry.hpp"

namespace qio {

static GufuncSpec rows[] = {
    QIO_GUFUNC(mul, "(4),(4)->(4)", "mul(p, q): Hamilton product p q. See quaternio.mul."),
    QIO_GUFUNC(conj, "(4)->(4)", "conj(q): conjugate (w, -x, -y, -z). See quaternio.conj."),
    QIO_GUFUNC(norm, "(4)->()", "norm(q): Euclidean norm ||q||. See quaternio.norm."),
    QIO_GUFUNC(normalize, "(4)->(4)", "normalize(q): q / ||q||. See quaternio.normalize."),
    QIO_GUFUNC(inv, "(4)->(4)", "inv(q): inverse conj(q) / ||q||^2. See quaternio.inv."),
};

const GufuncTable algebra_gufuncs = {rows, sizeof(rows) / sizeof(rows[0])};

}  // namespace qio
