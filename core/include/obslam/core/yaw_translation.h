#ifndef OBSLAM_CORE_YAW_TRANSLATION_H_
#define OBSLAM_CORE_YAW_TRANSLATION_H_

// The gauge group of inertial SLAM: a rotation of the whole world about the
// up axis by theta [rad], R = Rz(theta), followed by a translation t_n [m]:
//   p' = R p + t,  v' = R v,  C_nb' = R C_nb,  m' = R m + t.
// Gravity g_n = (0, 0, -g) is invariant under R, so every IMU reading and
// every body-frame observation is unchanged: only absolute information
// (priors, position fixes, surveyed landmarks) sees the gauge.
//
// As parameters, g = (t_x, t_y, t_z, theta) (gauge block of the smoother).
//
// Infinitesimal world motions in the error-state tangent (dp, dv, psi) of
// ins_error_model.h, with C = Exp(-psi) C_hat: a translation by e and a
// rotation by the vector a about the origin move a nav state and a landmark by
//   dp = e + a x p,  dv = a x v,  psi = -a,  dm = e + a x m.
// WorldMotionTangent gives these as the columns (e_x, e_y, e_z, a_x, a_y, a_z);
// the gauge group's generators are columns 0, 1, 2 and 5 (GaugeTangent), its
// Jacobian d x' / d g at g = 0, and at any g the Jacobian at the moved state.

#include <Eigen/Core>

#include "obslam/core/nav_state.h"

namespace obslam {

// A rigid motion of the whole world by any rotation R about the origin and a
// translation t_n [m]: p' = R p + t, v' = R v, C_nb' = R C_nb, m' = R m + t.
// The gauge group's elements are those with R = Rz(theta); the smoother's
// solve form also moves by tilts (gauge_block.h).
struct WorldMotion {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t_n = Eigen::Vector3d::Zero();

  NavState Apply(const NavState& x) const;
  Eigen::Vector3d Apply(const Eigen::Vector3d& m_n) const { return R * m_n + t_n; }
};

struct YawTranslation {
  double yaw_rad = 0.0;
  Eigen::Vector3d t_n = Eigen::Vector3d::Zero();

  // From the 4-dim gauge block (t_x, t_y, t_z, theta).
  static YawTranslation FromBlock(const double* g) { return {g[3], Eigen::Vector3d(g[0], g[1], g[2])}; }
  Eigen::Matrix3d R() const;
  WorldMotion Motion() const { return {R(), t_n}; }
  NavState Apply(const NavState& x) const { return Motion().Apply(x); }
  Eigen::Vector3d Apply(const Eigen::Vector3d& m_n) const { return Motion().Apply(m_n); }
};

// Columns: translation e_x, e_y, e_z, rotation a_x, a_y, a_z (see above).
Eigen::Matrix<double, 9, 6> WorldMotionTangent(const NavState& x);
Eigen::Matrix<double, 3, 6> WorldMotionTangent(const Eigen::Vector3d& m_n);

// d x' / d g of the gauge group at the (moved) state or landmark:
// WorldMotionTangent's columns (e_x, e_y, e_z, a_z).
Eigen::Matrix<double, 9, 4> GaugeTangent(const NavState& x);
Eigen::Matrix<double, 3, 4> GaugeTangent(const Eigen::Vector3d& m_n);

}  // namespace obslam

#endif  // OBSLAM_CORE_YAW_TRANSLATION_H_
