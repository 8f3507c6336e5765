// Gufunc loops that convert between quaternions and other representations:
// axis-angle, rotation vectors, 3x3 and 4x4 matrices, scalar-last storage.
#include "registry.hpp"

namespace qio {

static GufuncSpec rows[] = {
    QIO_GUFUNC(from_axis_angle, "(3),()->(4)",
               "from_axis_angle(axis, angle): (cos a/2, sin a/2 u). See quaternio.from_axis_angle."),
    QIO_GUFUNC(to_axis_angle, "(4)->(3),()",
               "to_axis_angle(q): (axis, angle in [0, pi]). See quaternio.to_axis_angle."),
    QIO_GUFUNC(from_rotvec, "(3)->(4)", "from_rotvec(r): rotation vector to unit quaternion. See quaternio.from_rotvec."),
    QIO_GUFUNC(to_rotvec, "(4)->(3)", "to_rotvec(q): rotation vector, angle in [0, pi]. See quaternio.to_rotvec."),
    QIO_GUFUNC(to_matrix, "(4)->(3,3)", "to_matrix(q): 3x3 rotation matrix of q/||q||. See quaternio.to_matrix."),
    QIO_GUFUNC(to_homogeneous, "(4),(3)->(4,4)",
               "to_homogeneous(q, t): 4x4 homogeneous transform. See quaternio.to_homogeneous."),
    QIO_GUFUNC(from_matrix, "(3,3)->(4)", "from_matrix(m): unit quaternion, w >= 0. See quaternio.from_matrix."),
    QIO_GUFUNC(from_xyzw, "(4)->(4)", "from_xyzw(a): (x, y, z, w) -> (w, x, y, z). See quaternio.from_xyzw."),
    QIO_GUFUNC(to_xyzw, "(4)->(4)", "to_xyzw(q): (w, x, y, z) -> (x, y, z, w). See quaternio.to_xyzw."),
};

const GufuncTable conversion_gufuncs = {rows, sizeof(rows) / sizeof(rows[0])};

}  // namespace qio
