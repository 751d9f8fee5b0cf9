#ifndef OBSLAM_APPS_FLAGS_H_
#define OBSLAM_APPS_FLAGS_H_

// Command-line flags of the obslam subcommands (defined once in flags.cc;
// each command lists the ones it accepts in commands.cc).

#include <vector>

#include <gflags/gflags.h>

namespace obslam::apps {

// The range of a numeric flag, checked when the flag is parsed
// (flag_parser.h). An open end excludes its bound.
struct FlagRange {
  const char* name;
  double min;
  double max;
  bool min_open;
  bool max_open;
  const char* unit;     // "s", or ""
  const char* meaning;  // why the range, for the message
};
const std::vector<FlagRange>& FlagRanges();

}  // namespace obslam::apps

DECLARE_string(scenario);
DECLARE_string(format);
DECLARE_string(sign);
DECLARE_string(transition);
DECLARE_string(method);
DECLARE_double(rank_tol);
DECLARE_string(out);
DECLARE_bool(overwrite);
DECLARE_bool(quiet);
DECLARE_int64(seed);
DECLARE_bool(exact_initial);
DECLARE_string(dataset);
DECLARE_string(gauge);
DECLARE_string(biases);
DECLARE_string(linear_solver);
DECLARE_string(pixel_landmarks);
DECLARE_string(robust_loss);
DECLARE_double(keyframe_interval);
DECLARE_bool(landmark_prior);
DECLARE_int32(max_iterations);
DECLARE_int32(threads);
DECLARE_string(noise_model);
DECLARE_bool(covariance);
DECLARE_string(at);
DECLARE_double(pwcs_segment_s);
DECLARE_string(over_time);
DECLARE_string(null_space);
DECLARE_string(variant);
DECLARE_string(landmark_init);
DECLARE_double(nis_gate);
DECLARE_string(update);
DECLARE_string(alignment);
DECLARE_string(noise_from);
DECLARE_double(frozen_geometry_s);
DECLARE_double(landmark_window_s);
DECLARE_double(track_depth_sigma);
DECLARE_int32(runs);
DECLARE_string(parts);
DECLARE_string(real_imu_scenario);
DECLARE_string(map_sizes);

#endif  // OBSLAM_APPS_FLAGS_H_
