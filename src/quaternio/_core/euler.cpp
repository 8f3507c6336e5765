// Gufunc table of the euler family (kernels/euler.hpp): one gufunc per order
// for each direction, the axes an operand, so one kernel serves Euler angles
// (the coordinate axes) and Davenport angles (any axes).
#include "registry.hpp"
// (after Python.h, which registry.hpp includes first)
#include "kernels/euler.hpp"

namespace qio {

static GufuncSpec rows[] = {
    QIO_GUFUNC_WITH("from_davenport_extrinsic", from_davenport, extrinsic_order,
                    "from_davenport_extrinsic(axes, angles): q3 q2 q1. See quaternio.from_davenport."),
    QIO_GUFUNC_WITH("from_davenport_intrinsic", from_davenport, intrinsic_order,
                    "from_davenport_intrinsic(axes, angles): q1 q2 q3. See quaternio.from_davenport."),
    QIO_GUFUNC_WITH("to_davenport_extrinsic", to_davenport, extrinsic_order,
                    "to_davenport_extrinsic(q, axes): angles about fixed axes. See quaternio.to_davenport."),
    QIO_GUFUNC_WITH("to_davenport_intrinsic", to_davenport, intrinsic_order,
                    "to_davenport_intrinsic(q, axes): angles about moving axes. See quaternio.to_davenport."),
};

const GufuncTable euler_gufuncs = {"", rows, sizeof(rows) / sizeof(rows[0])};

}  // namespace qio
