#ifndef OBSLAM_CORE_OBSERVATIONS_CSV_H_
#define OBSLAM_CORE_OBSERVATIONS_CSV_H_

// Landmark observations (a dataset's observations.csv), one row per
// measurement of one landmark. The header names the camera model, and must be
// the one of the model the dataset declares (spaces after commas accepted):
//
//   relative_position (body-frame vector y_b = C_nb^T (m_n - p_n)):
//     #timestamp [ns],landmark_id,x [m],y [m],z [m]
//   range_bearing_elevation (camera_model.h):
//     #timestamp [ns],landmark_id,range [m],bearing [rad],elevation [rad]
//
// Columns: timestamp int64 nanoseconds (not negative); landmark_id int >= 0;
// then z in the model's units. Example (range_bearing_elevation):
//   25000000,1,100.4987562112089,1.5707963267948966,-1.4711276743037347
//
// Rules: rows in time order (non-decreasing: several landmarks may be seen at
// the same time, but a (timestamp, landmark_id) pair appears once); numbers
// finite; range >= 0, bearing in [-pi, pi], elevation in [-pi/2, pi/2]; when
// the ids of the map are known, every landmark_id must be one of them. A file
// with a header and no rows holds no observations. Errors read
// "observations.csv:9: column 2 (landmark_id): unknown landmark id 7".

#include <set>
#include <string>
#include <vector>

#include "obslam/core/camera_model.h"
#include "obslam/core/observation.h"
#include "obslam/core/status.h"

namespace obslam {

// known_landmark_ids: if given, the only ids the file may use.
StatusOr<std::vector<Observation>> ReadObservationsCsv(
    const std::string& path, CameraModel model, const std::set<int>* known_landmark_ids = nullptr);

// Writes the observations under the header of `model`, every number in the
// shortest text that reads back exactly. The file is replaced atomically.
Status WriteObservationsCsv(const std::string& path, CameraModel model,
                            const std::vector<Observation>& observations);

}  // namespace obslam

#endif  // OBSLAM_CORE_OBSERVATIONS_CSV_H_
