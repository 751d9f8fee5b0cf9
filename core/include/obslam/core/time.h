#ifndef OBSLAM_CORE_TIME_H_
#define OBSLAM_CORE_TIME_H_

// Time is stored as int64_t nanoseconds everywhere (files, schedules,
// trajectories) and converted to seconds once per interval.

#include <cmath>
#include <cstdint>

namespace obslam {

using TimeNs = std::int64_t;

inline constexpr TimeNs kNanosecondsPerSecond = 1'000'000'000;

inline double ToSeconds(TimeNs t) { return static_cast<double>(t) * 1e-9; }

// Rounds to the nearest nanosecond. The caller guarantees |seconds| < 9.2e9.
inline TimeNs FromSeconds(double seconds) { return std::llround(seconds * 1e9); }

}  // namespace obslam

#endif  // OBSLAM_CORE_TIME_H_
