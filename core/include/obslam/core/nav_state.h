#ifndef OBSLAM_CORE_NAV_STATE_H_
#define OBSLAM_CORE_NAV_STATE_H_

// The navigation state of the vehicle.
//
// Frames (one scheme everywhere): n = local-level ENU (x east, y north, z up),
// flat and non-rotating; b = body FLU (x forward, y left, z up). C_nb maps body
// vectors to nav vectors: v_n = C_nb v_b. Gravity g_n = (0, 0, -g) and the
// specific force f = a - g_n, so level unaccelerated flight measures
// f_n = (0, 0, +g).

#include <Eigen/Core>

namespace obslam {

struct NavState {
  Eigen::Vector3d p_n = Eigen::Vector3d::Zero();      // position [m]
  Eigen::Vector3d v_n = Eigen::Vector3d::Zero();      // velocity [m/s]
  Eigen::Matrix3d C_nb = Eigen::Matrix3d::Identity();  // attitude, body to nav
};

// Gravity vector of the ENU frame for a gravity magnitude g [m/s^2].
inline Eigen::Vector3d GravityNav(double g) { return {0.0, 0.0, -g}; }

}  // namespace obslam

#endif  // OBSLAM_CORE_NAV_STATE_H_
