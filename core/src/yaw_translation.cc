#include "obslam/core/yaw_translation.h"

#include <Eigen/Geometry>

#include "obslam/core/ins_error_model.h"
#include "obslam/core/so3.h"

namespace obslam {

namespace {
constexpr int kGaugeColumns[4] = {0, 1, 2, 5};  // e_x, e_y, e_z, a_z
}  // namespace

Eigen::Matrix3d YawTranslation::R() const {
  return Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

NavState WorldMotion::Apply(const NavState& x) const {
  NavState y;
  y.p_n = R * x.p_n + t_n;
  y.v_n = R * x.v_n;
  y.C_nb = R * x.C_nb;
  return y;
}

Eigen::Matrix<double, 9, 6> WorldMotionTangent(const NavState& x) {
  Eigen::Matrix<double, 9, 6> T = Eigen::Matrix<double, 9, 6>::Zero();
  T.block<3, 3>(kPos, 0).setIdentity();
  // a x p = -[p x] a.
  T.block<3, 3>(kPos, 3) = -Skew(x.p_n);
  T.block<3, 3>(kVel, 3) = -Skew(x.v_n);
  T.block<3, 3>(kAtt, 3) = -Eigen::Matrix3d::Identity();
  return T;
}

Eigen::Matrix<double, 3, 6> WorldMotionTangent(const Eigen::Vector3d& m_n) {
  Eigen::Matrix<double, 3, 6> T;
  T << Eigen::Matrix3d::Identity(), -Skew(m_n);
  return T;
}

Eigen::Matrix<double, 9, 4> GaugeTangent(const NavState& x) {
  const Eigen::Matrix<double, 9, 6> T = WorldMotionTangent(x);
  Eigen::Matrix<double, 9, 4> G;
  for (int i = 0; i < 4; ++i) G.col(i) = T.col(kGaugeColumns[i]);
  return G;
}

Eigen::Matrix<double, 3, 4> GaugeTangent(const Eigen::Vector3d& m_n) {
  const Eigen::Matrix<double, 3, 6> T = WorldMotionTangent(m_n);
  Eigen::Matrix<double, 3, 4> G;
  for (int i = 0; i < 4; ++i) G.col(i) = T.col(kGaugeColumns[i]);
  return G;
}

}  // namespace obslam
