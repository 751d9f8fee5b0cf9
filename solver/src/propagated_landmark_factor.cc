#include "obslam/solver/propagated_landmark_factor.h"

#include <utility>

#include <glog/logging.h>

#include "ceres_block_maps.h"
#include "propagated_pose.h"
#include "obslam/solver/imu_factor.h"
#include "obslam/solver/nav_state_block.h"
#include "obslam/solver/nav_state_manifold.h"

namespace obslam {

PropagatedLandmarkFactor::PropagatedLandmarkFactor(CameraModel model, const Eigen::Vector3d& z,
                                                   const Eigen::Vector3d& sigma,
                                                   std::shared_ptr<const ImuPreintegration> delta,
                                                   const Eigen::Vector3d& g_n)
    : model_(model), z_(z), inverse_sigma_(sigma.cwiseInverse()), delta_(std::move(delta)), g_n_(g_n) {
  CHECK(z.allFinite()) << "PropagatedLandmarkFactor: the measurement must be finite";
  CHECK(sigma.allFinite() && (sigma.array() > 0.0).all()) << "PropagatedLandmarkFactor: sigma must be positive";
  CHECK(delta_ != nullptr) << "PropagatedLandmarkFactor: no preintegration";
}

bool PropagatedLandmarkFactor::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  return EvaluateAtGravity(g_n_, parameters, residuals, jacobians, nullptr);
}

bool PropagatedLandmarkFactor::EvaluateAtGravity(const Eigen::Vector3d& g_n, double const* const* parameters,
                                                 double* residuals, double** jacobians, double* dr_dg) const {
  const NavState x_k = FromBlock(parameters[0]);
  const Eigen::Map<const Eigen::Vector3d> m_n(parameters[2]);
  const internal::PropagatedPose pose = internal::Propagate(x_k, BiasesFromBlock(parameters[1]), *delta_, g_n);
  const Eigen::Vector3d y_b = pose.C_t.transpose() * (m_n - pose.p_t);
  if (!(y_b.squaredNorm() > 0.0)) return false;
  internal::MapResidual<3>(residuals) =
      -inverse_sigma_.cwiseProduct(MeasurementResidual(model_, z_, PredictMeasurement(model_, y_b)));
  if (jacobians == nullptr) return true;
  MeasurementJacobian H;
  if (!ErrorStateMeasurementJacobian(model_, pose.p_t, pose.C_t, m_n, AttitudeSign::kConsistent, &H)) return false;
  const Eigen::Matrix3d J_p = inverse_sigma_.asDiagonal() * H.vehicle.leftCols<3>();
  const Eigen::Matrix3d J_psi = inverse_sigma_.asDiagonal() * H.vehicle.rightCols<3>();
  if (jacobians[0] != nullptr) {
    internal::MapJacobian<3, 10>(jacobians[0]) =
        internal::ChainToKeyframe<3>(J_p, J_psi, pose) * NavStateManifold::FullMinusJacobian(parameters[0]);
  }
  if (jacobians[1] != nullptr) {
    internal::MapJacobian<3, 6>(jacobians[1]) = internal::ChainToBias<3>(J_p, J_psi, pose, *delta_, x_k.C_nb);
  }
  if (jacobians[2] != nullptr) internal::MapJacobian<3, 3>(jacobians[2]) = inverse_sigma_.asDiagonal() * H.landmark;
  if (dr_dg != nullptr) internal::MapJacobian<3, 3>(dr_dg) = internal::GravityJacobian<3>(J_p, pose);
  return true;
}

}  // namespace obslam
