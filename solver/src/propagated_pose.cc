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

}  // namespace obslam::internal
