#ifndef OBSLAM_CORE_CAMERA_SIMULATOR_H_
#define OBSLAM_CORE_CAMERA_SIMULATOR_H_

// Landmark observations along a true trajectory, at the epochs of an
// observation schedule (observation_schedule.h), with the camera's noise:
//   relative_position:       z = y_b + N(0, position_noise^2 I)
//   range_bearing_elevation: z = h(y_b) + N(0, diag(range, bearing, elevation noise)^2),
//     then the range clamped at 0, the bearing wrapped to (-pi, pi] and the
//     elevation clamped to [-pi/2, pi/2] so that every value is a valid reading.
// y_b = C_nb^T (m_n - p_n). Rows in time order, landmark id order within an epoch.
// Seeded and reproducible bit for bit; zero noise gives exact data.

#include <cstdint>
#include <vector>

#include "obslam/core/observation.h"
#include "obslam/core/observation_schedule.h"
#include "obslam/core/scenario.h"
#include "obslam/core/trajectory.h"

namespace obslam {

std::vector<Observation> SimulateObservations(const CameraSpec& camera,
                                              const std::vector<LandmarkSpec>& landmarks,
                                              const Trajectory& trajectory,
                                              const ObservationSchedule& schedule,
                                              std::uint64_t seed);

}  // namespace obslam

#endif  // OBSLAM_CORE_CAMERA_SIMULATOR_H_
