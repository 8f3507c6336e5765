// Gufunc table of the algebra family (kernels/algebra.hpp): product,
// conjugate, norm, normalization, inverse, canonical sign, exp, log, power.
#include "registry.hpp"
// (after Python.h, which registry.hpp includes first)
#include "kernels/algebra.hpp"

namespace qio {

static GufuncSpec rows[] = {
    QIO_GUFUNC(mul, "mul(p, q): Hamilton product p q. See quaternio.mul."),
    QIO_GUFUNC(conj, "conj(q): conjugate (w, -x, -y, -z). See quaternio.conj."),
    QIO_GUFUNC_LANES(norm, "norm(q): Euclidean norm ||q||. See quaternio.norm."),
    QIO_GUFUNC_LANES(normalize, "normalize(q): q / ||q||. See quaternio.normalize."),
    QIO_GUFUNC_LANES(inv, "inv(q): inverse conj(q) / ||q||^2. See quaternio.inv."),
    QIO_GUFUNC(canonical, "canonical(q): the sign of q with w >= 0. See quaternio.canonical."),
    QIO_GUFUNC(exp, "exp(q): e^w (cos |u|, sin |u| u/|u|). See quaternio.exp."),
    QIO_GUFUNC(log, "log(q): (ln |q|, atan2(|u|, w) u/|u|). See quaternio.log."),
    QIO_GUFUNC(power, "power(q, t): exp(t log q). See quaternio.power."),
};

const GufuncTable algebra_gufuncs = {"", rows, sizeof(rows) / sizeof(rows[0])};

}  // namespace qio
