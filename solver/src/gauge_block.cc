#include "obslam/solver/gauge_block.h"

#include <Eigen/Geometry>

#include "obslam/core/so3.h"

namespace obslam {

namespace {

Eigen::Vector3d Tilt(const double* g, int size) {
  return size == kTiltedGaugeBlockSize ? Eigen::Vector3d(g[4], g[5], 0.0) : Eigen::Vector3d::Zero();
}

Eigen::Matrix3d Rz(double theta) { return Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

// (e, a) of WorldMotionTangent per unit of g: 6 x size.
GaugeJacobian<6> Generators(const double* g, int size) {
  GaugeJacobian<6> M = GaugeJacobian<6>::Zero(6, size);
  M.topLeftCorner<3, 3>().setIdentity();
  M(5, 3) = 1.0;
  if (size == kTiltedGaugeBlockSize) {
    // Jl(tau) = Jr(-tau) = Jr(tau)^T.
    M.block<3, 2>(3, 4) = (Rz(g[3]) * RightJacobian(Tilt(g, size)).transpose()).leftCols<2>();
  }
  return M;
}

}  // namespace

WorldMotion GaugeBlockMotion(const double* g, const GaugeBlockSpec& spec) {
  const Eigen::Matrix3d R = Rz(g[3]) * Exp(Tilt(g, spec.size));
  return {R, spec.centre + Eigen::Vector3d(g[0], g[1], g[2]) - R * spec.centre};
}

GaugeJacobian<9> GaugeBlockJacobian(const NavState& moved, const double* g, const GaugeBlockSpec& spec) {
  NavState y = moved;
  y.p_n -= spec.centre + Eigen::Vector3d(g[0], g[1], g[2]);
  return WorldMotionTangent(y) * Generators(g, spec.size);
}

GaugeJacobian<3> GaugeBlockJacobian(const Eigen::Vector3d& moved_m, const double* g, const GaugeBlockSpec& spec) {
  const Eigen::Vector3d y = moved_m - spec.centre - Eigen::Vector3d(g[0], g[1], g[2]);
  return WorldMotionTangent(y) * Generators(g, spec.size);
}

Eigen::Vector3d TiltBiasShift::Gravity(const double* g) const {
  return Exp(Tilt(g, kTiltedGaugeBlockSize)).transpose() * g_n;
}

Eigen::Matrix<double, 3, kTiltedGaugeBlockSize> TiltBiasShift::GravityJacobian(const double* g) const {
  const Eigen::Vector3d tau = Tilt(g, kTiltedGaugeBlockSize);
  Eigen::Matrix<double, 3, kTiltedGaugeBlockSize> J = Eigen::Matrix<double, 3, kTiltedGaugeBlockSize>::Zero();
  J.rightCols<2>() = (Exp(tau).transpose() * Skew(g_n) * RightJacobian(tau).transpose()).leftCols<2>();
  return J;
}

Eigen::Matrix<double, 3, kTiltedGaugeBlockSize> TiltBiasShift::Jacobian(const double* g) const {
  return C_0.transpose() * GravityJacobian(g);
}

}  // namespace obslam
