#ifndef OBSLAM_CORE_INS_BIAS_ERROR_MODEL_H_
#define OBSLAM_CORE_INS_BIAS_ERROR_MODEL_H_

// The INS error-state model with IMU bias errors: ins_error_model.h's
// (dp, dv, psi) extended by
//   db_a = b_a - b_a_hat [m/s^2],   db_g = b_g - b_g_hat [rad/s],
// with measured = true + bias (imu_sample.h), so the INS, which removes
// b_hat, sees f_hat = f - db_a and omega_hat = omega - db_g.
//
// Continuous dynamics (C = C_nb_hat, f_n = C f_hat):
//   dp' = dv,  dv' = [f_n x] psi - C db_a,  psi' = C db_g,  db' = w_b,
// so F = [0 I 0 0 0; 0 0 [f_n x] -C 0; 0 0 0 0 C; 0 0 0 0 0; 0 0 0 0 0],
// w_b the bias random walks (imu.*_bias_random_walk, per sqrt(s)).
//
// Over one held IMU sample (imu_integration.h's ImuStep from x to x+), the
// transition is the exact Jacobian of that step. With omega dt = Log(C^T C+),
// the mid-rotation C_m = C Exp(omega dt / 2), f_n = (v+ - v) / dt - g_n:
//   d(v+)/d(db_a) = -C_m dt,         d(p+)/d(db_a) = -C_m dt^2 / 2,
//   d(psi+)/d(db_g) = C+ Jr(omega dt) dt,
//   d(v+)/d(db_g) = [f_n x] C_m Jr(omega dt / 2) dt^2 / 2,
//   d(p+)/d(db_g) = the same times dt / 2,
// and the (dp, dv, psi) block is ins_error_model.h's ErrorTransitionAlong.
// The gauge directions of the bias-free model, with zero bias entries, stay
// gauge directions: their transition does not see the bias columns.

#include <Eigen/Core>

#include "obslam/core/ins_error_model.h"
#include "obslam/core/nav_state.h"

namespace obslam {

inline constexpr int kAccelBias = 9;
inline constexpr int kGyroBias = 12;
inline constexpr int kBiasedVehicleErrorDim = 15;

using Matrix15d = Eigen::Matrix<double, 15, 15>;

// Vehicle block of F with bias errors, for nav-frame specific force f_n and
// attitude C_nb.
Matrix15d BiasedErrorDynamics(const Eigen::Vector3d& f_n, const Eigen::Matrix3d& C_nb);

// Exact transition of one ImuStep from `from` to `to` over dt (header comment).
Matrix15d BiasedErrorTransitionAlong(const NavState& from, const NavState& to, double dt,
                                     const Eigen::Vector3d& g_n);

}  // namespace obslam

#endif  // OBSLAM_CORE_INS_BIAS_ERROR_MODEL_H_
