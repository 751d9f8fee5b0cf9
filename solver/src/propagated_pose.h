#ifndef OBSLAM_SOLVER_SRC_PROPAGATED_POSE_H_
#define OBSLAM_SOLVER_SRC_PROPAGATED_POSE_H_

// The pose of a camera frame between keyframes, carried forward from
// keyframe k by the IMU preintegrated from t_k to the frame's time t
// (imu_preintegration.h), and the chain rule from that pose to x_k and b_k,
// shared by the factors of observations between keyframes
// (propagated_reprojection_factor.h, propagated_inverse_depth_factor.h,
// propagated_landmark_factor.h):
//   C_t = C_k dR Exp(phi),  phi = J_R_bg (b_g - b_lin),
//   p_t = p_k + v_k T + g_n T^2 / 2 + a,  a = C_k dp(b),
// and in the error state of ins_error_model.h (dp, dv, psi; C = Exp(-psi) C_hat)
//   dp_t  = dp_k + T dv_k + [a x] psi_k + C_k (J_p_ba db_a + J_p_bg db_g),
//   psi_t = psi_k - C_t Jr(phi) J_R_bg db_g,
// so that a residual's Jacobians J_p = dr/d(dp_t), J_psi = dr/d(psi_t) give
//   dr/d(dp_k, dv_k, psi_k) = [J_p, T J_p, J_p [a x] + J_psi],
//   dr/d(b_a, b_g)          = [J_p C_k J_p_ba, J_p C_k J_p_bg - J_psi C_t Jr(phi) J_R_bg],
//   dr/dg_n                 = J_p T^2/2.

#include <Eigen/Core>

#include "obslam/core/imu_sample.h"
#include "obslam/core/nav_state.h"
#include "obslam/core/so3.h"
#include "obslam/solver/imu_preintegration.h"

namespace obslam::internal {

struct PropagatedPose {
  Eigen::Matrix3d C_t;  // C_nb at t
  Eigen::Vector3d p_t;  // [m], nav frame
  Eigen::Vector3d a_n;  // C_k dp(b) [m]
  Eigen::Vector3d phi;  // J_R_bg (b_g - b_lin) [rad]
  double T = 0.0;       // t - t_k [s]
};

PropagatedPose Propagate(const NavState& x_k, const ImuBiases& b, const ImuPreintegration& pre,
                         const Eigen::Vector3d& g_n);

// dr/d(dp_k, dv_k, psi_k) from dr/d(dp_t) and dr/d(psi_t), for a residual of
// M rows.
template <int M>
Eigen::Matrix<double, M, 9> ChainToKeyframe(const Eigen::Matrix<double, M, 3>& J_p,
                                            const Eigen::Matrix<double, M, 3>& J_psi, const PropagatedPose& pose) {
  Eigen::Matrix<double, M, 9> J;
  J << J_p, pose.T * J_p, J_p * Skew(pose.a_n) + J_psi;
  return J;
}
// dr/d(b_a, b_g) from dr/d(dp_t) and dr/d(psi_t); C_k the keyframe's attitude.
template <int M>
Eigen::Matrix<double, M, 6> ChainToBias(const Eigen::Matrix<double, M, 3>& J_p, const Eigen::Matrix<double, M, 3>& J_psi,
                                        const PropagatedPose& pose, const ImuPreintegration& pre,
                                        const Eigen::Matrix3d& C_k) {
  Eigen::Matrix<double, M, 6> J;
  J << J_p * C_k * pre.dp_dba(), J_p * C_k * pre.dp_dbg() - J_psi * pose.C_t * RightJacobian(pose.phi) * pre.dR_dbg();
  return J;
}

// dr/dg_n from dr/d(dp_t) (gravity_dependent_factor.h).
template <int M>
Eigen::Matrix<double, M, 3> GravityJacobian(const Eigen::Matrix<double, M, 3>& J_p, const PropagatedPose& pose) {
  return 0.5 * pose.T * pose.T * J_p;
}

}  // namespace obslam::internal

#endif  // OBSLAM_SOLVER_SRC_PROPAGATED_POSE_H_
