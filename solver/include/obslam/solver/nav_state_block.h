#ifndef OBSLAM_SOLVER_NAV_STATE_BLOCK_H_
#define OBSLAM_SOLVER_NAV_STATE_BLOCK_H_

// The Ceres parameter block of a keyframe's nav state: 10 doubles
//   [p_n (3), v_n (3), q_nb (4, Eigen storage order x, y, z, w)],
// a unit Hamilton quaternion for C_nb (body to nav). Its manifold
// (nav_state_manifold.h) has the INS error state as tangent.

#include <array>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "obslam/core/nav_state.h"

namespace obslam {

inline constexpr int kNavStateAmbientSize = 10;
inline constexpr int kNavStateTangentSize = 9;
using NavStateBlock = std::array<double, kNavStateAmbientSize>;

inline NavStateBlock ToBlock(const NavState& x) {
  NavStateBlock b;
  Eigen::Map<Eigen::Vector3d>(b.data()) = x.p_n;
  Eigen::Map<Eigen::Vector3d>(b.data() + 3) = x.v_n;
  Eigen::Map<Eigen::Quaterniond>(b.data() + 6) = Eigen::Quaterniond(x.C_nb).normalized();
  return b;
}

inline NavState FromBlock(const double* b) {
  NavState x;
  x.p_n = Eigen::Map<const Eigen::Vector3d>(b);
  x.v_n = Eigen::Map<const Eigen::Vector3d>(b + 3);
  x.C_nb = Eigen::Map<const Eigen::Quaterniond>(b + 6).normalized().toRotationMatrix();
  return x;
}

}  // namespace obslam

#endif  // OBSLAM_SOLVER_NAV_STATE_BLOCK_H_
