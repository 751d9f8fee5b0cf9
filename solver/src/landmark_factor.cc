#include "obslam/solver/landmark_factor.h"

#include "obslam/solver/nav_state_block.h"
#include "ceres_block_maps.h"
#include "obslam/solver/nav_state_manifold.h"

namespace obslam {

Eigen::Vector3d MeasurementSigma(const CameraSpec& camera) {
  if (camera.model == CameraModel::kRelativePosition) return Eigen::Vector3d::Constant(camera.position_noise);
  return {camera.range_noise, camera.bearing_noise_rad, camera.elevation_noise_rad};
}

Eigen::Matrix3d BodyVectorCovariance(const CameraSpec& camera, const Eigen::Vector3d& y_b) {
  const Eigen::Vector3d sigma = MeasurementSigma(camera);
  Eigen::Matrix3d J;
  if (MeasurementJacobianBody(camera.model, y_b, &J)) {
    const Eigen::Matrix3d J_inv = J.inverse();
    return J_inv * sigma.cwiseAbs2().asDiagonal() * J_inv.transpose();
  }
  return Eigen::Matrix3d::Identity() * sigma.squaredNorm() * (1.0 + y_b.squaredNorm());
}

LandmarkFactor::LandmarkFactor(CameraModel model, const Eigen::Vector3d& z, const Eigen::Vector3d& sigma)
    : model_(model), z_(z), inverse_sigma_(sigma.cwiseInverse()) {}

bool LandmarkFactor::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const NavState x = FromBlock(parameters[0]);
  const Eigen::Map<const Eigen::Vector3d> m(parameters[1]);
  const Eigen::Vector3d y_b = x.C_nb.transpose() * (m - x.p_n);
  if (!(y_b.squaredNorm() > 0.0)) return false;
  const Eigen::Vector3d predicted = PredictMeasurement(model_, y_b);
  internal::MapResidual<3>(residuals) =
      -inverse_sigma_.cwiseProduct(MeasurementResidual(model_, z_, predicted));
  if (jacobians == nullptr) return true;
  MeasurementJacobian H;
  if (!ErrorStateMeasurementJacobian(model_, x.p_n, x.C_nb, m, AttitudeSign::kConsistent, &H)) return false;
  if (jacobians[0] != nullptr) {
    internal::MapJacobian<3, 10>(jacobians[0]) =
        inverse_sigma_.asDiagonal() * H.vehicle * NavStateManifold::FullMinusJacobian(parameters[0]);
  }
  if (jacobians[1] != nullptr) {
    internal::MapJacobian<3, 3>(jacobians[1]) = inverse_sigma_.asDiagonal() * H.landmark;
  }
  return true;
}

}  // namespace obslam
