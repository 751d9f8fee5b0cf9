#ifndef OBSLAM_DIAGNOSTICS_GAUGE_REPORT_H_
#define OBSLAM_DIAGNOSTICS_GAUGE_REPORT_H_

// Text and JSON forms of a GaugeReport (`obslam gauge`).
//
// JSON keys (the contract of DESIGN.md, plus detail):
//   {"gauge_mode", "covariance_gauge", "keyframes", "landmarks", "unobserved_landmarks",
//    "bias_blocks", "held": [...], "min_gap",
//    "jacobian": {"factors": "data", "rows", "columns", "nullity", "method", "sigma_max",
//                 "tolerance", "gap", "max_residual", "smallest_singular_values",
//                 "null_space": [gauge names], "unexplained": [...],
//                 "weak": [{"direction", "singular_value"}], "iterations", "seconds"},
//    "posed": {"factors", "rows", "columns", "nullity", "data_nullity", "held",
//              "singular_values" (of J_F N_h, ascending), "tolerance", "gap", "null_space",
//              "unexplained", "weak": [{"direction", "singular_value", "std"}], "seconds"},
//    "tom_match": {"against", "nullity", "rank", "weak", "columns", "gap", "jacobian_nullity",
//                  "max_principal_angle_rad", "agree", "agree_exact",
//                  "near_tolerance": {"in", "count", "singular_values", "gap"} (when
//                  the nullities differ by directions resolved above the exact ones),
//                  "null_space", "unexplained", "jacobian_null_space",
//                  "jacobian_unexplained", "differences", "segments"},
//    "tom_match_biases": {same keys, with a constant bias block},
//    "pwcs": {same keys as tom_match}, "linear_model": {same keys} (or {"skipped": why}),
//    "gauges": [{"name", "status", "fixed_by": [...], "free_in_data", "free_as_posed",
//                "singular_value", "std", "unit"}],
//    "warnings": [...] (dataset_gauges.h), "elapsed_s"}
// status is free, fixed or weakly_fixed; singular_value and std are null where
// they do not apply (held, observable, free). With bias blocks the gauges also
// list roll_accel_bias and pitch_accel_bias (gauge_analysis.cc's
// TiltBiasEntries: what holds the tilt/accelerometer-bias pairs, the data's
// own standard deviation first when they see them), then the bias axes
// accel_bias_x..gyro_bias_z the data leave free.

#include <string>

#include <nlohmann/json.hpp>

#include "obslam/diagnostics/gauge_analysis.h"

namespace obslam {

std::string FormatGaugeText(const GaugeReport& report);
nlohmann::ordered_json GaugeJson(const GaugeReport& report);

}  // namespace obslam

#endif  // OBSLAM_DIAGNOSTICS_GAUGE_REPORT_H_
