#include "obslam/core/camera_model.h"

#include <cmath>

#include <glog/logging.h>

namespace obslam {

namespace {
constexpr double kPi = 3.14159265358979323846;

double WrapAngle(double a) {
  a = std::remainder(a, 2.0 * kPi);  // in [-pi, pi]
  return a <= -kPi ? a + 2.0 * kPi : a;
}
}  // namespace

std::string ToString(CameraModel model) {
  switch (model) {
    case CameraModel::kRelativePosition:
      return "relative_position";
    case CameraModel::kRangeBearingElevation:
      return "range_bearing_elevation";
    case CameraModel::kPinhole:
      return "pinhole";
  }
  return "relative_position";
}

bool FromString(std::string_view text, CameraModel* model) {
  if (text == "relative_position") {
    *model = CameraModel::kRelativePosition;
  } else if (text == "range_bearing_elevation") {
    *model = CameraModel::kRangeBearingElevation;
  } else if (text == "pinhole") {
    *model = CameraModel::kPinhole;
  } else {
    return false;
  }
  return true;
}

Eigen::Vector3d PredictMeasurement(CameraModel model, const Eigen::Vector3d& y) {
  if (model == CameraModel::kRelativePosition) return y;
  return {y.norm(), std::atan2(y.y(), y.x()), std::atan2(y.z(), std::hypot(y.x(), y.y()))};
}

Eigen::Vector3d MeasurementResidual(CameraModel model, const Eigen::Vector3d& z_measured,
                                    const Eigen::Vector3d& z_predicted) {
  Eigen::Vector3d e = z_measured - z_predicted;
  if (model == CameraModel::kRangeBearingElevation) e.y() = WrapAngle(e.y());
  return e;
}

bool MeasurementJacobianBody(CameraModel model, const Eigen::Vector3d& y, Eigen::Matrix3d* J) {
  if (model == CameraModel::kRelativePosition) {
    J->setIdentity();
    return true;
  }
  const double rho2 = y.squaredNorm();
  const double h2 = y.x() * y.x() + y.y() * y.y();
  if (!(rho2 > 0.0) || !(h2 > 1e-18 * rho2)) return false;
  const double rho = std::sqrt(rho2);
  const double h = std::sqrt(h2);
  // d rho = y^T / rho; d beta = (-y, x, 0) / h^2;
  // d eps = (-x z, -y z, h^2) / (rho^2 h).
  J->row(0) = y.transpose() / rho;
  J->row(1) << -y.y() / h2, y.x() / h2, 0.0;
  J->row(2) << -y.x() * y.z() / (rho2 * h), -y.y() * y.z() / (rho2 * h), h / rho2;
  return true;
}

Eigen::Vector3d BodyVectorFromMeasurement(CameraModel model, const Eigen::Vector3d& z) {
  if (model == CameraModel::kRelativePosition) return z;
  const double rho = z.x();
  const double beta = z.y();
  const double eps = z.z();
  return rho * Eigen::Vector3d(std::cos(eps) * std::cos(beta), std::cos(eps) * std::sin(beta),
                               std::sin(eps));
}

bool ErrorStateMeasurementJacobian(CameraModel model, const Eigen::Vector3d& p_n,
                                   const Eigen::Matrix3d& C_nb, const Eigen::Vector3d& m_n,
                                   AttitudeSign sign, MeasurementJacobian* H) {
  const Eigen::Vector3d r_n = m_n - p_n;
  Eigen::Matrix3d J_h;
  if (!MeasurementJacobianBody(model, C_nb.transpose() * r_n, &J_h)) return false;
  const Eigen::Matrix3d M = J_h * C_nb.transpose();
  H->vehicle = M * RelativePositionJacobianVehicle(r_n, sign);
  H->landmark = M;
  return true;
}

bool PixelErrorStateJacobian(const PinholeCamera& camera, const Eigen::Vector3d& p_n, const Eigen::Matrix3d& C_nb,
                             const Eigen::Vector3d& m_n, AttitudeSign sign, PixelJacobian* H) {
  const Eigen::Vector3d r_n = m_n - p_n;
  Eigen::Vector2d uv;
  Eigen::Matrix<double, 2, 3> J_pi;
  if (!camera.Project(camera.CameraFromBody(C_nb.transpose() * r_n), &uv, &J_pi)) return false;
  const Eigen::Matrix<double, 2, 3> M = J_pi * camera.C_bc().transpose() * C_nb.transpose();
  H->vehicle = M * RelativePositionJacobianVehicle(r_n, sign);
  H->landmark = M;
  return true;
}

}  // namespace obslam
