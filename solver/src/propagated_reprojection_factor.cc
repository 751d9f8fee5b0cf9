#include "obslam/solver/propagated_reprojection_factor.h"

#include <cmath>
#include <utility>

#include <glog/logging.h>

#include "ceres_block_maps.h"
#include "propagated_pose.h"
#include "obslam/core/so3.h"
#include "obslam/solver/imu_factor.h"
#include "obslam/solver/nav_state_block.h"
#include "obslam/solver/nav_state_manifold.h"

namespace obslam {

PropagatedReprojectionFactor::PropagatedReprojectionFactor(const PinholeCamera& camera,
                                                           const Eigen::Vector2d& uv_measured, double pixel_sigma,
                                                           std::shared_ptr<const ImuPreintegration> delta,
                                                           const Eigen::Vector3d& g_n)
    : camera_(camera), uv_measured_(uv_measured), inverse_sigma_(1.0 / pixel_sigma), delta_(std::move(delta)),
      g_n_(g_n) {
  CHECK(uv_measured.allFinite()) << "PropagatedReprojectionFactor: the measured pixel must be finite";
  CHECK(std::isfinite(pixel_sigma) && pixel_sigma > 0.0)
      << "PropagatedReprojectionFactor: pixel_sigma must be positive and finite, got " << pixel_sigma;
  CHECK(delta_ != nullptr) << "PropagatedReprojectionFactor: no preintegration";
}

bool PropagatedReprojectionFactor::Evaluate(double const* const* parameters, double* residuals,
                                            double** jacobians) const {
  return EvaluateAtGravity(g_n_, parameters, residuals, jacobians, nullptr);
}

bool PropagatedReprojectionFactor::EvaluateAtGravity(const Eigen::Vector3d& g_n, double const* const* parameters,
                                                     double* residuals, double** jacobians, double* dr_dg) const {
  const NavState x_k = FromBlock(parameters[0]);
  const Eigen::Map<const Eigen::Vector3d> m_n(parameters[2]);
  const internal::PropagatedPose pose = internal::Propagate(x_k, BiasesFromBlock(parameters[1]), *delta_, g_n);
  const Eigen::Vector3d r_n = m_n - pose.p_t;
  Eigen::Vector2d uv;
  Eigen::Matrix<double, 2, 3> d_uv_d_p_c;
  if (!camera_.Project(camera_.CameraFromBody(pose.C_t.transpose() * r_n), &uv,
                       jacobians != nullptr ? &d_uv_d_p_c : nullptr)) {
    return false;
  }
  internal::MapResidual<2>(residuals) = inverse_sigma_ * (uv - uv_measured_);
  if (jacobians == nullptr) return true;
  // dr/dm = J_m, dr/d(dp_t) = -J_m, dr/d(psi_t) = -J_m [r x].
  const Eigen::Matrix<double, 2, 3> J_m =
      inverse_sigma_ * d_uv_d_p_c * camera_.C_bc().transpose() * pose.C_t.transpose();
  const Eigen::Matrix<double, 2, 3> J_psi = -J_m * Skew(r_n);
  if (jacobians[0] != nullptr) {
    internal::MapJacobian<2, 10>(jacobians[0]) =
        internal::ChainToKeyframe<2>(-J_m, J_psi, pose) * NavStateManifold::FullMinusJacobian(parameters[0]);
  }
  if (jacobians[1] != nullptr) {
    internal::MapJacobian<2, 6>(jacobians[1]) = internal::ChainToBias<2>(-J_m, J_psi, pose, *delta_, x_k.C_nb);
  }
  if (jacobians[2] != nullptr) internal::MapJacobian<2, 3>(jacobians[2]) = J_m;
  if (dr_dg != nullptr) internal::MapJacobian<2, 3>(dr_dg) = internal::GravityJacobian<2>(-J_m, pose);
  return true;
}

}  // namespace obslam
