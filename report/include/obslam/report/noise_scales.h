#ifndef OBSLAM_REPORT_NOISE_SCALES_H_
#define OBSLAM_REPORT_NOISE_SCALES_H_

// The noise refine estimated, read back from its summary.json
// (estimator_summary.h: noise.sigma_scale, the factor by which each
// estimated group's stated sigmas were scaled), so that another estimator
// weights the same data by it: `obslam ekf --noise_from DIR`, then
// ScaleNoise (noise_consistency.h) per group.
//
// Fails, naming the file and the field, when the file cannot be read, is not
// JSON, is not refine's (estimator "batch"), has no noise.sigma_scale
// (refine ran with --noise_model stated, or without a converged solve), or a
// scale is not a positive finite number or names no noise group.

#include <string>
#include <utility>
#include <vector>

#include "obslam/core/status.h"
#include "obslam/solver/noise_consistency.h"

namespace obslam {

using NoiseScales = std::vector<std::pair<NoiseGroup, double>>;

StatusOr<NoiseScales> ReadNoiseScales(const std::string& summary_path);

}  // namespace obslam

#endif  // OBSLAM_REPORT_NOISE_SCALES_H_
