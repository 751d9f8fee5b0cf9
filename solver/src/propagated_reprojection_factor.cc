#include "obslam/solver/propagated_reprojection_factor.h"

#include <cmath>
#include <utility>

#include <glog/logging.h>

#include "ceres_block_maps.h"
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
  const NavState x_k = FromBlock(parameters[0]);
  const ImuBiases b = BiasesFromBlock(parameters[1]);
  const Eigen::Map<const Eigen::Vector3d> m_n(parameters[2]);
  const ImuPreintegration& pre = *delta_;
  const double T = pre.duration();
  const Eigen::Vector3d phi = pre.dR_dbg() * (b.gyro - pre.linearization_bias().gyro);
  const Eigen::Matrix3d C_t = x_k.C_nb * pre.delta_R() * Exp(phi);
  const Eigen::Vector3d a_n = x_k.C_nb * pre.CorrectedDeltaP(b);
  const Eigen::Vector3d p_t = x_k.p_n + x_k.v_n * T + 0.5 * T * T * g_n_ + a_n;
  const Eigen::Vector3d r_n = m_n - p_t;
  Eigen::Vector2d uv;
  Eigen::Matrix<double, 2, 3> d_uv_d_p_c;
  if (!camera_.Project(camera_.CameraFromBody(C_t.transpose() * r_n), &uv,
                       jacobians != nullptr ? &d_uv_d_p_c : nullptr)) {
    return false;
  }
  internal::MapResidual<2>(residuals) = inverse_sigma_ * (uv - uv_measured_);
  if (jacobians == nullptr) return true;
  const Eigen::Matrix<double, 2, 3> J_m = inverse_sigma_ * d_uv_d_p_c * camera_.C_bc().transpose() * C_t.transpose();
  if (jacobians[0] != nullptr) {
    Eigen::Matrix<double, 2, 9> d_r_d_x;
    d_r_d_x << -J_m, -T * J_m, -J_m * Skew(a_n + r_n);
    internal::MapJacobian<2, 10>(jacobians[0]) = d_r_d_x * NavStateManifold::FullMinusJacobian(parameters[0]);
  }
  if (jacobians[1] != nullptr) {
    Eigen::Matrix<double, 2, 6> d_r_d_b;
    d_r_d_b << -J_m * x_k.C_nb * pre.dp_dba(),
        -J_m * x_k.C_nb * pre.dp_dbg() + J_m * Skew(r_n) * C_t * RightJacobian(phi) * pre.dR_dbg();
    internal::MapJacobian<2, 6>(jacobians[1]) = d_r_d_b;
  }
  if (jacobians[2] != nullptr) internal::MapJacobian<2, 3>(jacobians[2]) = J_m;
  return true;
}

}  // namespace obslam
