#ifndef OBSLAM_CORE_OBSERVATION_H_
#define OBSLAM_CORE_OBSERVATION_H_

// One landmark measurement by the camera (camera_model.h says what z is):
//   relative_position:        z = y_b = C_nb^T (m_n - p_n)  [m], body frame
//   range_bearing_elevation:  z = (range [m], bearing [rad], elevation [rad])

#include <Eigen/Core>

#include "obslam/core/time.h"

namespace obslam {

struct Observation {
  TimeNs t_ns = 0;
  int landmark_id = 0;
  Eigen::Vector3d z = Eigen::Vector3d::Zero();
};

}  // namespace obslam

#endif  // OBSLAM_CORE_OBSERVATION_H_
