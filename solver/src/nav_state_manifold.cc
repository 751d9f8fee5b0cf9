#include "obslam/solver/nav_state_manifold.h"

#include <cmath>

#include <Eigen/Geometry>

#include "obslam/core/so3.h"

namespace obslam {

namespace {

// Unit quaternion of the rotation vector phi: (cos(|phi|/2), sin(|phi|/2) phi/|phi|),
// for any |phi| (angles above pi give the quaternion of the other sign).
Eigen::Quaterniond QuaternionExp(const Eigen::Vector3d& phi) {
  const double theta = phi.norm();
  const double half = 0.5 * theta;
  const double k = theta < 1e-8 ? 0.5 - theta * theta / 48.0 : std::sin(half) / theta;
  return Eigen::Quaterniond(std::cos(half), k * phi.x(), k * phi.y(), k * phi.z());
}

// Rotation vector of a unit quaternion, not flipped to w >= 0: angles in
// [0, 2 pi), so that QuaternionExp(QuaternionLog(q)) = q including its sign.
Eigen::Vector3d QuaternionLog(const Eigen::Quaterniond& q) {
  const double s = q.vec().norm();
  if (s < 1e-12) return 2.0 * q.vec() / q.w();
  return 2.0 * std::atan2(s, q.w()) / s * q.vec();
}

}  // namespace

NavStateManifold::NavStateManifold(const std::array<bool, 9>& held) {
  for (int i = 0; i < 9; ++i) {
    if (!held[static_cast<std::size_t>(i)]) free_.push_back(i);
  }
}

bool NavStateManifold::Plus(const double* x, const double* delta, double* x_plus_delta) const {
  double d[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
  for (std::size_t k = 0; k < free_.size(); ++k) d[free_[k]] = delta[k];
  for (int i = 0; i < 6; ++i) x_plus_delta[i] = x[i] + d[i];
  const Eigen::Quaterniond q(Eigen::Map<const Eigen::Quaterniond>(x + 6));
  const Eigen::Quaterniond dq = QuaternionExp(-Eigen::Map<const Eigen::Vector3d>(d + 6));
  Eigen::Map<Eigen::Quaterniond>(x_plus_delta + 6) = (dq * q).normalized();
  return true;
}

bool NavStateManifold::Minus(const double* y, const double* x, double* y_minus_x) const {
  double d[9];
  for (int i = 0; i < 6; ++i) d[i] = y[i] - x[i];
  // y = Exp(-psi) x in quaternions: psi = -Log(q_y q_x^-1), keeping the sign of
  // q_y so that Plus(x, Minus(y, x)) = y in the ambient space.
  const Eigen::Quaterniond qy = Eigen::Map<const Eigen::Quaterniond>(y + 6).normalized();
  const Eigen::Quaterniond qx = Eigen::Map<const Eigen::Quaterniond>(x + 6).normalized();
  Eigen::Map<Eigen::Vector3d>(d + 6) = -QuaternionLog(qy * qx.conjugate());
  for (std::size_t k = 0; k < free_.size(); ++k) y_minus_x[k] = d[free_[k]];
  return true;
}

Eigen::Matrix<double, 10, 9, Eigen::RowMajor> NavStateManifold::FullPlusJacobian(const double* x) {
  const Eigen::Map<const Eigen::Quaterniond> q(x + 6);
  Eigen::Matrix<double, 10, 9, Eigen::RowMajor> J = Eigen::Matrix<double, 10, 9, Eigen::RowMajor>::Zero();
  J.block<6, 6>(0, 0).setIdentity();
  J.block<3, 3>(6, 6) = 0.5 * (-q.w() * Eigen::Matrix3d::Identity() + Skew(q.vec()));
  J.block<1, 3>(9, 6) = 0.5 * q.vec().transpose();
  return J;
}

Eigen::Matrix<double, 9, 10, Eigen::RowMajor> NavStateManifold::FullMinusJacobian(const double* x) {
  Eigen::Matrix<double, 9, 10, Eigen::RowMajor> M = Eigen::Matrix<double, 9, 10, Eigen::RowMajor>::Zero();
  M.block<6, 6>(0, 0).setIdentity();
  M.block<3, 4>(6, 6) = 4.0 * FullPlusJacobian(x).block<4, 3>(6, 6).transpose();
  return M;
}

bool NavStateManifold::PlusJacobian(const double* x, double* jacobian) const {
  const auto full = FullPlusJacobian(x);
  Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> J(
      jacobian, 10, TangentSize());
  for (std::size_t k = 0; k < free_.size(); ++k) J.col(static_cast<Eigen::Index>(k)) = full.col(free_[k]);
  return true;
}

bool NavStateManifold::MinusJacobian(const double* x, double* jacobian) const {
  const auto full = FullMinusJacobian(x);
  Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> J(
      jacobian, TangentSize(), 10);
  for (std::size_t k = 0; k < free_.size(); ++k) J.row(static_cast<Eigen::Index>(k)) = full.row(free_[k]);
  return true;
}

}  // namespace obslam
