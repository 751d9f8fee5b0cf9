#include "propagated_pose.h"

#include "obslam/core/so3.h"

namespace obslam::internal {

PropagatedPose Propagate(const NavState& x_k, const ImuBiases& b, const ImuPreintegration& pre,
                         const Eigen::Vector3d& g_n) {
  PropagatedPose pose;
  pose.T = pre.duration();
  pose.phi = pre.dR_dbg() * (b.gyro - pre.linearization_bias().gyro);
  pose.C_t = x_k.C_nb * pre.delta_R() * Exp(pose.phi);
  pose.a_n = x_k.C_nb * pre.CorrectedDeltaP(b);
  pose.p_t = x_k.p_n + x_k.v_n * pose.T + 0.5 * pose.T * pose.T * g_n + pose.a_n;
  return pose;
}

Eigen::Matrix<double, 2, 9> ChainToKeyframe(const Eigen::Matrix<double, 2, 3>& J_p,
                                            const Eigen::Matrix<double, 2, 3>& J_psi, const PropagatedPose& pose) {
  Eigen::Matrix<double, 2, 9> J;
  J << J_p, pose.T * J_p, J_p * Skew(pose.a_n) + J_psi;
  return J;
}

Eigen::Matrix<double, 2, 6> ChainToBias(const Eigen::Matrix<double, 2, 3>& J_p, const Eigen::Matrix<double, 2, 3>& J_psi,
                                        const PropagatedPose& pose, const ImuPreintegration& pre,
                                        const Eigen::Matrix3d& C_k) {
  Eigen::Matrix<double, 2, 6> J;
  J << J_p * C_k * pre.dp_dba(), J_p * C_k * pre.dp_dbg() - J_psi * pose.C_t * RightJacobian(pose.phi) * pre.dR_dbg();
  return J;
}

}  // namespace obslam::internal
