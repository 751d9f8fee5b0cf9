#include "obslam/solver/reprojection_factor.h"

#include <cmath>

#include <glog/logging.h>

#include "ceres_block_maps.h"
#include "obslam/core/ins_error_model.h"
#include "obslam/solver/nav_state_block.h"
#include "obslam/solver/nav_state_manifold.h"

namespace obslam {

ReprojectionFactor::ReprojectionFactor(const PinholeCamera& camera, const Eigen::Vector2d& uv_measured,
                                       double pixel_sigma)
    : camera_(camera), uv_measured_(uv_measured), inverse_sigma_(1.0 / pixel_sigma) {
  CHECK(uv_measured.allFinite()) << "ReprojectionFactor: the measured pixel must be finite, got ("
                                 << uv_measured.transpose() << "); drop the observation when reading it";
  CHECK(std::isfinite(pixel_sigma) && pixel_sigma > 0.0)
      << "ReprojectionFactor: pixel_sigma must be positive and finite, got " << pixel_sigma
      << "; check the camera noise setting when reading it";
}

bool ReprojectionFactor::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const NavState x = FromBlock(parameters[0]);
  const Eigen::Map<const Eigen::Vector3d> m_n(parameters[1]);
  const Eigen::Vector3d r_n = m_n - x.p_n;
  const Eigen::Vector3d p_c = camera_.CameraFromBody(x.C_nb.transpose() * r_n);
  Eigen::Vector2d uv;
  Eigen::Matrix<double, 2, 3> d_uv_d_p_c;
  if (!camera_.Project(p_c, &uv, jacobians != nullptr ? &d_uv_d_p_c : nullptr)) return false;
  internal::MapResidual<2>(residuals) = inverse_sigma_ * (uv - uv_measured_);
  if (jacobians == nullptr) return true;
  // d p_c = C_bc^T C_nb^T (H_vehicle dx + dm), H_vehicle = [-I, 0, -[r x]].
  const Eigen::Matrix<double, 2, 3> d_r_d_m =
      inverse_sigma_ * d_uv_d_p_c * camera_.C_bc().transpose() * x.C_nb.transpose();
  if (jacobians[0] != nullptr) {
    internal::MapJacobian<2, 10>(jacobians[0]) = d_r_d_m *
                                                 RelativePositionJacobianVehicle(r_n, AttitudeSign::kConsistent) *
                                                 NavStateManifold::FullMinusJacobian(parameters[0]);
  }
  if (jacobians[1] != nullptr) internal::MapJacobian<2, 3>(jacobians[1]) = d_r_d_m;
  return true;
}

}  // namespace obslam
