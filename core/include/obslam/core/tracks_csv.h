#ifndef OBSLAM_CORE_TRACKS_CSV_H_
#define OBSLAM_CORE_TRACKS_CSV_H_

// Pixel feature tracks (a dataset's tracks.csv), one row per observation of
// one track by one camera, as any frontend (KLT, ORB, SuperPoint) can export
// them:
//
//   #timestamp [ns],camera,track_id,u [px],v [px]
//   1403715523912143104,0,17,312.25,201.5
//   1403715523912143104,1,17,297.75,201.25
//
// Columns: timestamp int64 nanoseconds (not negative); camera, the index of
// the camera in dataset.yaml's list (0 or 1 for stereo); track_id int >= 0;
// u, v the raw (distorted) pixel, origin at the centre of the top-left pixel
// (pixel_observation.h). Stereo: the same track id seen by both cameras at one
// timestamp.
//
// Rules: rows in time order (non-decreasing); a (timestamp, camera, track_id)
// appears once; camera names one of the cameras; u, v finite and inside that
// camera's image, -0.5 <= u < width - 0.5 and -0.5 <= v < height - 0.5. A
// header with no rows holds no observations. Errors read
// "tracks.csv:9: column 4 (u [px]): 900.5 is outside the image of camera 0 (752 x 480 px)".

#include <set>
#include <string>
#include <vector>

#include "obslam/core/pinhole_camera.h"
#include "obslam/core/pixel_observation.h"
#include "obslam/core/status.h"

namespace obslam {

// known_track_ids: if given, the only track ids the file may use (the ids of
// landmarks.csv).
StatusOr<std::vector<PixelObservation>> ReadTracksCsv(const std::string& path,
                                                      const std::vector<PinholeCamera>& cameras,
                                                      const std::set<int>* known_track_ids = nullptr);

// Writes the observations, every number in the shortest text that reads back
// exactly; the file is replaced atomically.
Status WriteTracksCsv(const std::string& path, const std::vector<PixelObservation>& observations);

}  // namespace obslam

#endif  // OBSLAM_CORE_TRACKS_CSV_H_
