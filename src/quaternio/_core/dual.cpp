// Gufunc table of the dual family (kernels/dual.hpp): rigid motions as unit
// dual quaternions, registered as dual_<kernel> (quaternio.dual.<kernel>).
#include "registry.hpp"
// (after Python.h, which registry.hpp includes first)
#include "kernels/dual.hpp"

namespace qio {

// One motion moving many points derives its matrix once.
template <> struct Staged<&dual::transform<float>> : StagedAs<&dual::affine_of<float>, &dual::apply_affine<float>> {};
template <> struct Staged<&dual::transform<double>> : StagedAs<&dual::affine_of<double>, &dual::apply_affine<double>> {};

static GufuncSpec rows[] = {
    QIO_GUFUNC_OF(dual, from_rotation_translation,
                  "dual_from_rotation_translation(q, t): q + eps t q / 2, q normalized. "
                  "See quaternio.dual.from_rotation_translation."),
    QIO_GUFUNC_OF(dual, to_rotation_translation,
                  "dual_to_rotation_translation(dq): (rotation, translation). "
                  "See quaternio.dual.to_rotation_translation."),
    QIO_GUFUNC_OF(dual, mul, "dual_mul(a, b): the motion b, then a. See quaternio.dual.mul."),
    QIO_GUFUNC_OF(dual, conj, "dual_conj(dq): conj(r) + eps conj(d). See quaternio.dual.conj."),
    QIO_GUFUNC_OF(dual, inv, "dual_inv(dq): r^-1 - eps r^-1 d r^-1. See quaternio.dual.inv."),
    QIO_GUFUNC_OF(dual, normalize, "dual_normalize(dq): unit real part, dual part perpendicular to it. "
                                   "See quaternio.dual.normalize."),
    QIO_GUFUNC_OF(dual, transform, "dual_transform(dq, p): R p + t. See quaternio.dual.transform."),
    QIO_GUFUNC_OF(dual, to_homogeneous, "dual_to_homogeneous(dq): [R t; 0 1]. See quaternio.dual.to_homogeneous."),
    QIO_GUFUNC_OF(dual, from_homogeneous,
                  "dual_from_homogeneous(H): the motion of [R t; 0 1]. See quaternio.dual.from_homogeneous."),
    QIO_GUFUNC_OF(dual, to_exp_coords,
                  "dual_to_exp_coords(dq): (rotation vector, V^-1 t). See quaternio.dual.to_exp_coords."),
    QIO_GUFUNC_OF(dual, from_exp_coords,
                  "dual_from_exp_coords(xi): the motion exp(xi). See quaternio.dual.from_exp_coords."),
    QIO_GUFUNC_OF(dual, to_screw,
                  "dual_to_screw(dq): (axis, angle, pitch, moment). See quaternio.dual.to_screw."),
    QIO_GUFUNC_OF(dual, from_screw,
                  "dual_from_screw(axis, angle, pitch, moment): the screw motion. See quaternio.dual.from_screw."),
    QIO_GUFUNC_OF(dual, sclerp, "dual_sclerp(a, b, t): a (a^-1 b)^t. See quaternio.dual.sclerp."),
    QIO_GUFUNC_OF(dual, blend,
                  "dual_blend(dqs, weights): dual-quaternion linear blending of k motions. "
                  "See quaternio.dual.blend."),
    QIO_GUFUNC_OF(dual, mean,
                  "dual_mean(dq, weights): the mean of n motions (chordal L2 mean rotation, mean translation). "
                  "See quaternio.dual.mean."),
};

const GufuncTable dual_gufuncs = {"", rows, sizeof(rows) / sizeof(rows[0])};

}  // namespace qio
