// Gufunc table of the interpolation family (kernels/interpolation.hpp); slerp
// itself is in the rotation family's table.
#include "registry.hpp"
// (after Python.h, which registry.hpp includes first)
#include "kernels/interpolation.hpp"

namespace qio {

static GufuncSpec rows[] = {
    QIO_GUFUNC(nlerp, "nlerp(p, q, t): normalized linear interpolation, shorter arc. See quaternio.nlerp."),
    QIO_GUFUNC(squad, "squad(q0, q1, s0, s1, t): Shoemake's spherical cubic. See quaternio.squad."),
    QIO_GUFUNC(squad_control_points,
               "squad_control_points(q): the control points of keyframes for squad. See quaternio.squad_control_points."),
};

const GufuncTable interpolation_gufuncs = {"", rows, sizeof(rows) / sizeof(rows[0])};

}  // namespace qio
