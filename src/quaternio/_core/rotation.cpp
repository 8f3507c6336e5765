// Gufunc loops that rotate vectors (the quaternion sandwich, Rodrigues' formula)
// and interpolate rotations (slerp).
#include "registry.hpp"

namespace qio {

static GufuncSpec rows[] = {
    QIO_GUFUNC(rotate, "(4),(3)->(3)", "rotate(q, v): q v q^-1. See quaternio.rotate."),
    QIO_GUFUNC(rodrigues, "(3),(3),()->(3)",
               "rodrigues(v, axis, angle): Rodrigues' rotation formula. See quaternio.rodrigues."),
    QIO_GUFUNC(slerp, "(4),(4),()->(4)",
               "slerp(p, q, t): spherical linear interpolation on the shorter arc. See quaternio.slerp."),
};

const GufuncTable rotation_gufuncs = {rows, sizeof(rows) / sizeof(rows[0])};

}  // namespace qio
