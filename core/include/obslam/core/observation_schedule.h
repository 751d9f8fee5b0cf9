#ifndef OBSLAM_CORE_OBSERVATION_SCHEDULE_H_
#define OBSLAM_CORE_OBSERVATION_SCHEDULE_H_

// When the camera sees which landmark.
//
// Camera epochs are t_k = start + k T with T = 1/rate_hz rounded to the
// nanosecond, over the half-open interval [start, end). At each epoch a landmark
// is visible if
//   - the scenario has an explicit visibility schedule: it is listed for the
//     segment containing t_k;
//   - otherwise: y_b = C_nb^T (m_n - p_n) is nonzero and makes an angle of at
//     most the field-of-view half-angle with the camera's mount axis;
//   - for a pinhole camera: y_b is in view of at least one of its cameras
//     (InPinholeView).

#include <cstddef>
#include <vector>

#include "obslam/core/scenario.h"
#include "obslam/core/status.h"
#include "obslam/core/time.h"
#include "obslam/core/trajectory.h"

namespace obslam {

struct CameraEpoch {
  TimeNs t_ns = 0;
  std::vector<int> landmarks;  // indices into Scenario::landmarks, ascending.
};

struct ObservationSchedule {
  std::vector<CameraEpoch> epochs;  // every camera epoch, also those seeing nothing.
  std::size_t num_observations = 0;
};

// Fails when the schedule would hold more than max_observations observations.
StatusOr<ObservationSchedule> BuildObservationSchedule(const Scenario& scenario,
                                                       const Trajectory& trajectory,
                                                       std::size_t max_observations = 50'000'000);

// Whether a body-frame landmark vector lies in the camera's field of view.
bool InFieldOfView(const CameraSpec& camera, const Eigen::Vector3d& y_b);

// Whether pinhole camera `c` of `camera` sees the body-frame landmark vector
// y_b: its depth along the optical axis within camera.tracks' range, and its
// projection inside the image (then written to uv if given).
bool InPinholeView(const CameraSpec& camera, std::size_t c, const Eigen::Vector3d& y_b,
                   Eigen::Vector2d* uv = nullptr);

}  // namespace obslam

#endif  // OBSLAM_CORE_OBSERVATION_SCHEDULE_H_
