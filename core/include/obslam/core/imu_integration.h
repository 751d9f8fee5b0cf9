#ifndef OBSLAM_CORE_IMU_INTEGRATION_H_
#define OBSLAM_CORE_IMU_INTEGRATION_H_

// One strapdown step over a held IMU sample (imu_sample.h: the sample is the
// mean over [t_k, t_k + dt)), in the flat, non-rotating ENU frame:
//   C+ = C Exp(omega dt)                      (exact for constant omega)
//   a  = C Exp(omega dt / 2) f + g_n          (specific force at the mid-rotation)
//   v+ = v + a dt,   p+ = p + v dt + a dt^2 / 2.
// Local error O(dt^3), global O(dt^2): a second-order scheme, exact when the
// body does not rotate and f is constant over the sample. This one function is
// the integrator of the strapdown INS, the EKF propagation and the IMU
// preintegration, so all of them agree on what a sample means.

#include <Eigen/Core>

#include "obslam/core/nav_state.h"
#include "obslam/core/so3.h"

namespace obslam {

// omega_b and f_b already bias-corrected.
inline NavState ImuStep(const NavState& x, const Eigen::Vector3d& omega_b,
                        const Eigen::Vector3d& f_b, double dt, const Eigen::Vector3d& g_n) {
  const Eigen::Vector3d a_n = x.C_nb * (Exp(0.5 * dt * omega_b) * f_b) + g_n;
  NavState next;
  next.p_n = x.p_n + x.v_n * dt + 0.5 * a_n * dt * dt;
  next.v_n = x.v_n + a_n * dt;
  next.C_nb = x.C_nb * Exp(omega_b * dt);
  return next;
}

}  // namespace obslam

#endif  // OBSLAM_CORE_IMU_INTEGRATION_H_
