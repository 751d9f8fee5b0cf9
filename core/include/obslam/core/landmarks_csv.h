#ifndef OBSLAM_CORE_LANDMARKS_CSV_H_
#define OBSLAM_CORE_LANDMARKS_CSV_H_

// Landmark maps (a dataset's landmarks.csv; the map `obslam refine` writes).
//
// The first line is the header (spaces after commas accepted):
//   #id,x [m],y [m],z [m],known
// then one landmark per line:
//   id      int >= 0, unique in the file
//   x y z   position m_n in the navigation frame (ENU) [m]
//   known   1 = surveyed (the estimators hold it fixed and count it as
//           absolute information), 0 = truth for evaluation only
// Example:
//   1,0,10,0,0
//
// A file with a header and no rows is an empty map. Errors read
// "landmarks.csv:4: column 1 (id): duplicate landmark id 2 (first on line 3)".

#include <string>
#include <vector>

#include "obslam/core/scenario.h"
#include "obslam/core/status.h"

namespace obslam {

StatusOr<std::vector<LandmarkSpec>> ReadLandmarksCsv(const std::string& path);

// Writes the landmarks in the format above, positions in the shortest text
// that reads back exactly. The file is replaced atomically.
Status WriteLandmarksCsv(const std::string& path, const std::vector<LandmarkSpec>& landmarks);

}  // namespace obslam

#endif  // OBSLAM_CORE_LANDMARKS_CSV_H_
