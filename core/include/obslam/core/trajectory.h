#ifndef OBSLAM_CORE_TRAJECTORY_H_
#define OBSLAM_CORE_TRAJECTORY_H_

// A true vehicle trajectory over [start_ns(), end_ns()]: pose, velocity and the
// inertial quantities an ideal IMU would measure.
//
// Conventions of nav_state.h. The specific force is f_n = a_n - g_n with the
// trajectory's gravity vector g_n; the IMU measures f_b = C_nb^T f_n and the
// body angular rate omega_b, with dC_nb/dt = C_nb [omega_b x].

#include <Eigen/Core>

#include "obslam/core/nav_state.h"
#include "obslam/core/time.h"

namespace obslam {

struct TrajectorySample {
  NavState state;
  Eigen::Vector3d a_n = Eigen::Vector3d::Zero();      // acceleration [m/s^2]
  Eigen::Vector3d f_n = Eigen::Vector3d::Zero();      // specific force [m/s^2]
  Eigen::Vector3d omega_b = Eigen::Vector3d::Zero();  // angular rate [rad/s]
};

class Trajectory {
 public:
  virtual ~Trajectory() = default;
  virtual TimeNs start_ns() const = 0;
  virtual TimeNs end_ns() const = 0;
  virtual Eigen::Vector3d gravity_n() const = 0;
  // The sample at t in [start_ns(), end_ns()]; t outside is a programming error.
  virtual TrajectorySample Sample(TimeNs t) const = 0;
};

}  // namespace obslam

#endif  // OBSLAM_CORE_TRAJECTORY_H_
