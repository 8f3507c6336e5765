// Gufunc loops that rotate vectors: the quaternion sandwich and Rodrigues' formula.
#include "gufunc.hpp"

namespace qio {

static GufuncSpec rows[] = {
    QIO_GUFUNC(rotate, "(4),(3)->(3)", "rotate(q, v): q v q^-1. See quaternio.rotate."),
    QIO_GUFUNC(rodrigues, "(3),(3),()->(3)",
               "rodrigues(v, axis, angle): Rodrigues' rotation formula. See quaternio.rodrigues."),
};

const GufuncTable rotation_gufuncs = {rows, sizeof(rows) / sizeof(rows[0])};

}  // namespace qio
