#ifndef OBSLAM_CORE_STAMPED_POSE_H_
#define OBSLAM_CORE_STAMPED_POSE_H_

// A timed pose (body to nav), the unit of TUM trajectory files, and the
// richer EuRoC ground-truth record.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "obslam/core/imu_sample.h"
#include "obslam/core/time.h"

namespace obslam {

struct StampedPose {
  TimeNs t_ns = 0;
  Eigen::Vector3d p_n = Eigen::Vector3d::Zero();                // [m]
  Eigen::Quaterniond q_nb = Eigen::Quaterniond::Identity();     // body to nav, Hamilton, unit
};

// EuRoC state_groundtruth_estimate0: pose, velocity and the IMU biases.
struct GroundTruthState {
  TimeNs t_ns = 0;
  Eigen::Vector3d p_n = Eigen::Vector3d::Zero();             // [m]
  Eigen::Quaterniond q_nb = Eigen::Quaterniond::Identity();  // body to nav
  Eigen::Vector3d v_n = Eigen::Vector3d::Zero();             // [m/s]
  ImuBiases biases;
};

}  // namespace obslam

#endif  // OBSLAM_CORE_STAMPED_POSE_H_
