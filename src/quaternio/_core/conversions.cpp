// Gufunc table of the conversions family (kernels/conversions.hpp): axis-angle,
// rotation vectors, 3x3 and 4x4 matrices, modified Rodrigues parameters,
// scalar-last storage.
#include "registry.hpp"
// (after Python.h, which registry.hpp includes first)
#include "kernels/conversions.hpp"

namespace qio {

static GufuncSpec rows[] = {
    QIO_GUFUNC_LANES(from_axis_angle, "from_axis_angle(axis, angle): (cos a/2, sin a/2 u). See quaternio.from_axis_angle."),
    QIO_GUFUNC_LANES(to_axis_angle, "to_axis_angle(q): (axis, angle in [0, pi]). See quaternio.to_axis_angle."),
    QIO_GUFUNC_LANES(from_rotvec, "from_rotvec(r): rotation vector to unit quaternion. See quaternio.from_rotvec."),
    QIO_GUFUNC_LANES(to_rotvec, "to_rotvec(q): rotation vector, angle in [0, pi]. See quaternio.to_rotvec."),
    QIO_GUFUNC_LANES(to_matrix, "to_matrix(q): 3x3 rotation matrix of q/||q||. See quaternio.to_matrix."),
    QIO_GUFUNC_LANES(to_homogeneous, "to_homogeneous(q, t): 4x4 homogeneous transform. See quaternio.to_homogeneous."),
    QIO_GUFUNC_WITH("from_matrix", from_matrix, validated_matrices,
                    "from_matrix(m): unit quaternion, w >= 0, of m or of its nearest rotation; NaN where "
                    "det m <= 0. See quaternio.from_matrix."),
    QIO_GUFUNC_WITH("from_matrix_assume_valid", from_matrix, valid_matrices,
                    "from_matrix_assume_valid(m): unit quaternion, w >= 0, of a rotation matrix, unchecked. "
                    "See quaternio.from_matrix."),
    QIO_GUFUNC(from_mrp, "from_mrp(p): modified Rodrigues parameters to unit quaternion. See quaternio.from_mrp."),
    QIO_GUFUNC(to_mrp, "to_mrp(q): modified Rodrigues parameters, |p| <= 1. See quaternio.to_mrp."),
    QIO_GUFUNC(from_xyzw, "from_xyzw(a): (x, y, z, w) -> (w, x, y, z). See quaternio.from_xyzw."),
    QIO_GUFUNC(to_xyzw, "to_xyzw(q): (w, x, y, z) -> (x, y, z, w). See quaternio.to_xyzw."),
};

const GufuncTable conversion_gufuncs = {"", rows, sizeof(rows) / sizeof(rows[0])};

}  // namespace qio
