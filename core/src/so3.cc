#include "obslam/core/so3.h"

#include <cmath>

#include <Eigen/SVD>

namespace obslam {

namespace {
// Below this angle the series expansions are used: their truncation error is
// below 1e-17 relative.
constexpr double kSmallAngle = 1e-5;
}  // namespace

Eigen::Matrix3d Skew(const Eigen::Vector3d& w) {
  Eigen::Matrix3d S;
  S << 0.0, -w.z(), w.y(),  //
      w.z(), 0.0, -w.x(),   //
      -w.y(), w.x(), 0.0;
  return S;
}

Eigen::Matrix3d Exp(const Eigen::Vector3d& phi) {
  const double theta2 = phi.squaredNorm();
  const double theta = std::sqrt(theta2);
  const Eigen::Matrix3d W = Skew(phi);
  double a;  // sin(theta)/theta
  double b;  // (1 - cos(theta))/theta^2
  if (theta < kSmallAngle) {
    a = 1.0 - theta2 / 6.0;
    b = 0.5 - theta2 / 24.0;
  } else {
    a = std::sin(theta) / theta;
    b = (1.0 - std::cos(theta)) / theta2;
  }
  return Eigen::Matrix3d::Identity() + a * W + b * W * W;
}

Eigen::Vector3d Log(const Eigen::Matrix3d& R) {
  // Through the unit quaternion q = (w, v) = (cos(theta/2), sin(theta/2) n),
  // with w >= 0: theta = 2 atan2(|v|, w) is well conditioned at 0 and at pi.
  Eigen::Quaterniond q(R);
  q.normalize();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const Eigen::Vector3d v = q.vec();
  const double s = v.norm();
  if (s < 1e-12) return 2.0 * v / q.w();  // theta ~ 2 s / w, first order.
  const double theta = 2.0 * std::atan2(s, q.w());
  return theta / s * v;
}

Eigen::Matrix3d RightJacobian(const Eigen::Vector3d& phi) {
  const double theta2 = phi.squaredNorm();
  const double theta = std::sqrt(theta2);
  const Eigen::Matrix3d W = Skew(phi);
  double a;  // (1 - cos(theta))/theta^2
  double b;  // (theta - sin(theta))/theta^3
  if (theta < kSmallAngle) {
    a = 0.5 - theta2 / 24.0;
    b = 1.0 / 6.0 - theta2 / 120.0;
  } else {
    a = (1.0 - std::cos(theta)) / theta2;
    b = (theta - std::sin(theta)) / (theta2 * theta);
  }
  return Eigen::Matrix3d::Identity() - a * W + b * W * W;
}

Eigen::Matrix3d RightJacobianInverse(const Eigen::Vector3d& phi) {
  const double theta2 = phi.squaredNorm();
  const double theta = std::sqrt(theta2);
  const Eigen::Matrix3d W = Skew(phi);
  double c;  // 1/theta^2 - (1 + cos(theta)) / (2 theta sin(theta))
  if (theta < kSmallAngle) {
    c = 1.0 / 12.0 + theta2 / 720.0;
  } else {
    c = 1.0 / theta2 - (1.0 + std::cos(theta)) / (2.0 * theta * std::sin(theta));
  }
  return Eigen::Matrix3d::Identity() + 0.5 * W + c * W * W;
}

Eigen::Matrix3d RotationFromRpy(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Matrix3d RpyJacobianOfNavRotation(const Eigen::Vector3d& rpy) {
  const double cp = std::cos(rpy.y()), sp = std::sin(rpy.y());
  const double cy = std::cos(rpy.z()), sy = std::sin(rpy.z());
  Eigen::Matrix3d E;
  E << cy * cp, -sy, 0.0,  //
      sy * cp, cy, 0.0,    //
      -sp, 0.0, 1.0;
  return E.inverse();
}

Eigen::Vector3d RpyFromRotation(const Eigen::Matrix3d& C) {
  // C = Rz(y) Ry(p) Rx(r): C(2,0) = -sin p, C(2,1) = cos p sin r, C(2,2) = cos p cos r,
  // C(1,0) = sin y cos p, C(0,0) = cos y cos p.
  const double pitch = std::atan2(-C(2, 0), std::hypot(C(2, 1), C(2, 2)));
  double roll;
  double yaw;
  if (std::hypot(C(2, 1), C(2, 2)) < 1e-12) {
    // Gimbal lock: only yaw - roll (pitch = +90) or yaw + roll (-90) is defined.
    roll = 0.0;
    yaw = std::atan2(-C(0, 1), C(1, 1));
  } else {
    roll = std::atan2(C(2, 1), C(2, 2));
    yaw = std::atan2(C(1, 0), C(0, 0));
  }
  return {roll, pitch, yaw};
}

Eigen::Matrix3d Orthonormalize(const Eigen::Matrix3d& R) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d U = svd.matrixU();
  const Eigen::Matrix3d V = svd.matrixV();
  if ((U * V.transpose()).determinant() < 0.0) U.col(2) = -U.col(2);
  return U * V.transpose();
}

}  // namespace obslam
