#ifndef OBSLAM_CORE_IMU_SAMPLE_H_
#define OBSLAM_CORE_IMU_SAMPLE_H_

// One IMU sample, body frame (the IMU's own axes), as in EuRoC's ASL format.
//
// Sample k holds over [t_k, t_{k+1}): it is the mean angular rate and the mean
// specific force over that interval (an integrating IMU's delta-angle and
// delta-velocity divided by the interval). The last sample of a log has no
// interval and is not integrated.

#include <Eigen/Core>

#include "obslam/core/time.h"

namespace obslam {

struct ImuSample {
  TimeNs t_ns = 0;
  Eigen::Vector3d omega_b = Eigen::Vector3d::Zero();  // angular rate [rad/s]
  Eigen::Vector3d f_b = Eigen::Vector3d::Zero();      // specific force [m/s^2]
};

// Accelerometer and gyro biases: measured = true + bias (+ noise).
struct ImuBiases {
  Eigen::Vector3d accel = Eigen::Vector3d::Zero();  // [m/s^2]
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();   // [rad/s]
};

}  // namespace obslam

#endif  // OBSLAM_CORE_IMU_SAMPLE_H_
