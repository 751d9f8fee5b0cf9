#ifndef OBSLAM_CORE_POSITION_FIX_H_
#define OBSLAM_CORE_POSITION_FIX_H_

// An absolute position measurement of the vehicle (GPS-like), in the
// navigation frame: z = p_n(t) + n, n ~ N(0, sigma^2 I).

#include <Eigen/Core>

#include "obslam/core/time.h"

namespace obslam {

struct PositionFix {
  TimeNs t_ns = 0;
  Eigen::Vector3d p_n = Eigen::Vector3d::Zero();  // [m]
  double sigma = 1.0;                             // [m], 1 sigma per axis, > 0
};

// Simulated fixes: rate and noise (scenario key `gps`).
struct PositionFixSpec {
  double rate_hz = 1.0;
  double noise = 1.0;  // [m], 1 sigma per axis, > 0
};

}  // namespace obslam

#endif  // OBSLAM_CORE_POSITION_FIX_H_
