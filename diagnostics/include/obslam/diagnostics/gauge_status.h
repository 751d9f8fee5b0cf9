#ifndef OBSLAM_DIAGNOSTICS_GAUGE_STATUS_H_
#define OBSLAM_DIAGNOSTICS_GAUGE_STATUS_H_

// What a problem does with one gauge direction: leaves it free (it lies in the
// null space of the Jacobian), fixes it, or fixes it weakly (under the rank
// tolerance without a clear gap, or with a standard deviation along it above
// the analysis' limit).

#include <string>

namespace obslam {

enum class GaugeStatus { kFree, kFixed, kWeaklyFixed };

inline std::string ToString(GaugeStatus status) {
  switch (status) {
    case GaugeStatus::kFree:
      return "free";
    case GaugeStatus::kFixed:
      return "fixed";
    case GaugeStatus::kWeaklyFixed:
      return "weakly_fixed";
  }
  return "?";
}

}  // namespace obslam

#endif  // OBSLAM_DIAGNOSTICS_GAUGE_STATUS_H_
