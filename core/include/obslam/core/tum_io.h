#ifndef OBSLAM_CORE_TUM_IO_H_
#define OBSLAM_CORE_TUM_IO_H_

// Trajectories in the TUM RGB-D format (a dataset's groundtruth.tum, the
// trajectory.tum of `obslam refine`; read by evo and rpg_trajectory_evaluation).
//
// One pose per line, 8 numbers separated by spaces or tabs:
//   t x y z qx qy qz qw
//   t            time [s], not negative
//   x y z        position of the body in the navigation frame, p_n [m]
//   qx qy qz qw  unit Hamilton quaternion q_nb, body to nav, in TUM order
//                (vector part first, scalar last; Eigen stores the same order
//                but its constructor takes w first)
// Lines whose first non-blank character is '#' are comments; blank lines are
// ignored. Example:
//   1403715524.922140000 0.515292 1.996597 0.971028 0.790012 -0.205215 0.554587 0.161869
//
// Time: a plain decimal ("12.5", "1403715524.922140000") is converted to
// integer nanoseconds exactly from its text (digits past the 9th decimal
// round to the nearest nanosecond); exponent notation (numpy's default,
// "1.403636580013555527e+09") is parsed as a double and rounded to the
// nearest nanosecond, which keeps about 0.2 microseconds for Unix times.
//
// Rules: at least one pose; timestamps strictly increasing; the quaternion's
// norm within 1e-3 of 1 (it is then normalised). Errors read
// "groundtruth.tum:3: column 5 (qx): the quaternion in columns 5-8 has norm 2; ...".

#include <string>
#include <vector>

#include "obslam/core/stamped_pose.h"
#include "obslam/core/status.h"

namespace obslam {

StatusOr<std::vector<StampedPose>> ReadTum(const std::string& path);

// Writes the poses in the format above after a '#' comment line naming the
// columns: time as integer seconds, '.', 9 digits of nanoseconds (exact);
// the other numbers in the shortest text that reads back exactly. The file is
// replaced atomically.
Status WriteTum(const std::string& path, const std::vector<StampedPose>& poses);

}  // namespace obslam

#endif  // OBSLAM_CORE_TUM_IO_H_
