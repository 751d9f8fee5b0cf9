#ifndef OBSLAM_CORE_UNITS_H_
#define OBSLAM_CORE_UNITS_H_

// Angle units: obslam computes in radians; files and reports with keys ending
// in _deg (and _deg_s) are in degrees.

namespace obslam {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDegToRad = kPi / 180.0;
inline constexpr double kRadToDeg = 180.0 / kPi;

}  // namespace obslam

#endif  // OBSLAM_CORE_UNITS_H_
