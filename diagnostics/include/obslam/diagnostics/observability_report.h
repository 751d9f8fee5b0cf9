#ifndef OBSLAM_DIAGNOSTICS_OBSERVABILITY_REPORT_H_
#define OBSLAM_DIAGNOSTICS_OBSERVABILITY_REPORT_H_

// Text and JSON forms of an ObservabilityReport.
//
// JSON keys (the contract of DESIGN.md, plus detail):
//   {"scenario", "source" (recorded flights), "states", "landmarks", "never_seen", "camera",
//    "epochs", "observations",
//    "options": {"sign", "transition", "relative_tolerance", "angle_tolerance_rad"},
//    "pwcs": {"rank", "weak", "nullity", "gap", "method", "rows", "singular_values",
//             "null_space": [names], "unexplained": [...], "observable_modes": [...],
//             "unnamed_observable_dimensions",
//             "segments_source", "segments": [{"index", "start_s", "duration_s", "specific_force", "seen",
//                           "states", "rank", "nullity", "gap", "null_space", ...}]},
//    "time_varying": {same keys as pwcs but segments},
//    "gauges": [{"name", "pwcs", "time_varying", "pwcs_angle_rad", "time_varying_angle_rad"}],
//    "null_space_max_principal_angle_rad", "disagreements": [...],
//    with --biases constant "with_biases": {same keys as time_varying, "directions":
//                   [{"name", "time_varying", "angle_rad"}]},
//    "elapsed_s"}
// with "pwcs"/"time_varying" gauge values "observable" or "unobservable".

#include <string>

#include <nlohmann/json.hpp>

#include "obslam/diagnostics/observability_analysis.h"

namespace obslam {

std::string FormatObservabilityText(const ObservabilityReport& report);
nlohmann::ordered_json ObservabilityJson(const ObservabilityReport& report);

}  // namespace obslam

#endif  // OBSLAM_DIAGNOSTICS_OBSERVABILITY_REPORT_H_
