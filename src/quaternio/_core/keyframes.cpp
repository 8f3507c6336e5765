// Gufunc table of the keyframes family (kernels/keyframes.hpp): the maps
// between a rotation vector's derivatives and angular rate and acceleration,
// which RotationSpline (_keyframes.py) builds on. Private: called only there.
#include "registry.hpp"
// (after Python.h, which registry.hpp includes first)
#include "kernels/keyframes.hpp"

namespace qio {

static GufuncSpec rows[] = {
    QIO_GUFUNC(rotvec_dot_matrix, "rotvec_dot_matrix(r): A(r) with r' = A(r) w. Private, for RotationSpline."),
    QIO_GUFUNC(angular_rate_matrix, "angular_rate_matrix(r): B(r) = A(r)^-1, w = B(r) r'. Private, for RotationSpline."),
    QIO_GUFUNC(angular_rate_of_rotvec, "angular_rate_of_rotvec(r, dr): w = B(r) dr. Private, for RotationSpline."),
    QIO_GUFUNC(angular_acceleration_of_rotvec,
               "angular_acceleration_of_rotvec(r, dr, ddr): B(r) ddr + N(r, dr). Private, for RotationSpline."),
};

const GufuncTable keyframes_gufuncs = {"", rows, sizeof(rows) / sizeof(rows[0])};

}  // namespace qio
