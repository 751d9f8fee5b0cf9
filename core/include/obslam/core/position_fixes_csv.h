#ifndef OBSLAM_CORE_POSITION_FIXES_CSV_H_
#define OBSLAM_CORE_POSITION_FIXES_CSV_H_

// GPS-like position fixes (a dataset's optional position_fixes.csv).
//
// Header (spaces after commas accepted):
//   #timestamp [ns],x [m],y [m],z [m],sigma [m]
// then one fix per line: timestamp int64 nanoseconds (not negative, strictly
// increasing), the navigation-frame (ENU) position, and its standard
// deviation per axis (finite, > 0). Example:
//   1000000000,12.5,-3.25,101.75,0.5
// Errors read "position_fixes.csv:3: column 5 (sigma [m]): must be > 0".

#include <string>
#include <vector>

#include "obslam/core/position_fix.h"
#include "obslam/core/status.h"

namespace obslam {

StatusOr<std::vector<PositionFix>> ReadPositionFixesCsv(const std::string& path);

// Numbers in the shortest text that reads back exactly; replaced atomically.
Status WritePositionFixesCsv(const std::string& path, const std::vector<PositionFix>& fixes);

}  // namespace obslam

#endif  // OBSLAM_CORE_POSITION_FIXES_CSV_H_
