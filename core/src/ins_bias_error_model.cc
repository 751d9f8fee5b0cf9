#include "obslam/core/ins_bias_error_model.h"

#include "obslam/core/so3.h"

namespace obslam {

Matrix15d BiasedErrorDynamics(const Eigen::Vector3d& f_n, const Eigen::Matrix3d& C_nb) {
  Matrix15d F = Matrix15d::Zero();
  F.topLeftCorner<9, 9>() = ErrorDynamics(f_n);
  F.block<3, 3>(kVel, kAccelBias) = -C_nb;
  F.block<3, 3>(kAtt, kGyroBias) = C_nb;
  return F;
}

Matrix15d BiasedErrorTransitionAlong(const NavState& from, const NavState& to, double dt,
                                     const Eigen::Vector3d& g_n) {
  Matrix15d Phi = Matrix15d::Identity();
  Phi.topLeftCorner<9, 9>() = ErrorTransitionAlong(from.p_n, from.v_n, to.p_n, to.v_n, dt, g_n);
  const Eigen::Vector3d omega_dt = Log(from.C_nb.transpose() * to.C_nb);
  const Eigen::Matrix3d C_m = from.C_nb * Exp(0.5 * omega_dt);
  const Eigen::Vector3d f_n = (to.v_n - from.v_n) / dt - g_n;
  Phi.block<3, 3>(kVel, kAccelBias) = -C_m * dt;
  Phi.block<3, 3>(kPos, kAccelBias) = -C_m * (0.5 * dt * dt);
  Phi.block<3, 3>(kAtt, kGyroBias) = to.C_nb * RightJacobian(omega_dt) * dt;
  const Eigen::Matrix3d dv_dbg = Skew(f_n) * C_m * RightJacobian(0.5 * omega_dt) * (0.5 * dt * dt);
  Phi.block<3, 3>(kVel, kGyroBias) = dv_dbg;
  Phi.block<3, 3>(kPos, kGyroBias) = dv_dbg * (0.5 * dt);
  return Phi;
}

}  // namespace obslam
