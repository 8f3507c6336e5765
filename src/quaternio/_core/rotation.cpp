// Gufunc table of the rotation family (kernels/rotation.hpp): rotating vectors
// (the quaternion sandwich, Rodrigues' formula) and interpolating rotations.
#include "registry.hpp"
// (after Python.h, which registry.hpp includes first)
#include "kernels/rotation.hpp"

namespace qio {

static GufuncSpec rows[] = {
    QIO_GUFUNC(rotate, "rotate(q, v): q v q^-1. See quaternio.rotate."),
    QIO_GUFUNC(rodrigues, "rodrigues(v, axis, angle): Rodrigues' rotation formula. See quaternio.rodrigues."),
    QIO_GUFUNC(slerp, "slerp(p, q, t): spherical linear interpolation on the shorter arc. See quaternio.slerp."),
};

const GufuncTable rotation_gufuncs = {"", rows, sizeof(rows) / sizeof(rows[0])};

}  // namespace qio
