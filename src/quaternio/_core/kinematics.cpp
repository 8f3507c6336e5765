// Gufunc table of the kinematics family (kernels/kinematics.hpp): one gufunc
// per frame for each kernel.
#include "registry.hpp"
// (after Python.h, which registry.hpp includes first)
#include "kernels/kinematics.hpp"

namespace qio {

static GufuncSpec rows[] = {
    QIO_GUFUNC_WITH("integrate_body", integrate, body_frame,
                    "integrate_body(q, omega, dt): q exp(omega dt / 2). See quaternio.integrate."),
    QIO_GUFUNC_WITH("integrate_world", integrate, world_frame,
                    "integrate_world(q, omega, dt): exp(omega dt / 2) q. See quaternio.integrate."),
    QIO_GUFUNC_WITH("angular_velocity_body", angular_velocity, body_frame,
                    "angular_velocity_body(q0, q1, dt): rotvec(q0^-1 q1) / dt. See quaternio.angular_velocity."),
    QIO_GUFUNC_WITH("angular_velocity_world", angular_velocity, world_frame,
                    "angular_velocity_world(q0, q1, dt): rotvec(q1 q0^-1) / dt. See quaternio.angular_velocity."),
};

const GufuncTable kinematics_gufuncs = {"", rows, sizeof(rows) / sizeof(rows[0])};

}  // namespace qio
