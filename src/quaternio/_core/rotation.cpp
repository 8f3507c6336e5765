// Gufunc table of the rotation family (kernels/rotation.hpp): rotating vectors
// (the quaternion sandwich, Rodrigues' formula) and interpolating rotations.
#include "registry.hpp"
// (after Python.h, which registry.hpp includes first)
#include "kernels/rotation.hpp"

namespace qio {

// One rotation applied to many vectors: its matrix once, then a matrix product
// per vector.
template <> struct Staged<&rotate<float>> : StagedAs<&rotation_block<float>, &apply_rotation<float>> {};
template <> struct Staged<&rotate<double>> : StagedAs<&rotation_block<double>, &apply_rotation<double>> {};

static GufuncSpec rows[] = {
    QIO_GUFUNC_LANES(rotate, "rotate(q, v): q v q^-1. See quaternio.rotate."),
    QIO_GUFUNC(rodrigues, "rodrigues(v, axis, angle): Rodrigues' rotation formula. See quaternio.rodrigues."),
    QIO_GUFUNC(slerp, "slerp(p, q, t): spherical linear interpolation on the shorter arc. See quaternio.slerp."),
    QIO_GUFUNC(from_two_vectors, "from_two_vectors(a, b): the shortest arc from a to b. See quaternio.from_two_vectors."),
    QIO_GUFUNC(look_at, "look_at(forward, up, forward_axis, up_axis): a camera's rotation. See quaternio.look_at."),
    QIO_GUFUNC(angle, "angle(q): the rotation angle in [0, pi]. See quaternio.angle."),
    QIO_GUFUNC(angle_between, "angle_between(p, q): the angle of conj(p) q in [0, pi]. See quaternio.angle_between."),
    QIO_GUFUNC(approx_equal, "approx_equal(p, q, atol): angle_between(p, q) < atol. See quaternio.approx_equal."),
};

const GufuncTable rotation_gufuncs = {"", rows, sizeof(rows) / sizeof(rows[0])};

}  // namespace qio
