#ifndef OBSLAM_CORE_SCENARIO_LOADER_H_
#define OBSLAM_CORE_SCENARIO_LOADER_H_

// Scenario YAML files.
//
//   name: paper-case-2                    # optional, default: the file name
//   gravity: 9.81                         # optional [m/s^2]
//   initial: {position: [0, 0, 100],      # [m], ENU
//             velocity: [0, 0.1, 0],      # [m/s]
//             attitude_rpy_deg: [0, 0, 0]}  # optional, C_nb = Rz(y) Ry(p) Rx(r)
//   trajectory:
//     kind: segments                      # nav-frame specific force, attitude held
//     segments:
//       - {duration: 50, specific_force: [0, 0, 9.81]}   # [s], [m/s^2]
//   # or a recorded trajectory through a C2 spline (then no `initial`):
//   #   {kind: tum, file: poses.tum, start_s: 0, duration_s: 30}
//   #   {kind: euroc, groundtruth: gt.csv, imu: imu0.csv}  # imu optional: the real IMU log
//   # (paths relative to the scenario file; start_s / duration_s optional)
//   landmarks:
//     - {id: 1, position: [0, 10, 0], known: false}     # known optional
//   # or landmarks: {random: {count: 60, min: [-4, -4, 0], max: [4, 4, 3], seed: 1}}
//   visibility: [[1], [1, 2]]             # optional: ids seen per segment
//   imu: {rate_hz: 100, accel_noise: 0.01, gyro_noise_deg_s: 0.1,   # per sample
//         accel_bias: [0, 0, 0], gyro_bias_deg_s: [0, 0, 0],       # optional, true biases
//         accel_bias_random_walk: 0, gyro_bias_random_walk_deg_s: 0}  # optional, per sqrt(s)
//   camera: {model: range_bearing_elevation, rate_hz: 25,
//            fov_half_angle_deg: 15,      # required when visibility is absent
//            mount_axis: [0, 0, -1],      # optional, body frame, default down
//            range_noise: 5, bearing_noise_deg: 0.1, elevation_noise_deg: 0.1}
//   # or camera: {model: relative_position, rate_hz: 25, position_noise: 0.1, ...}
//   prior: {position_var: 1, velocity_var: 1, attitude_var: 0.0873}  # optional
//   landmark_prior_var: 1.0e9             # optional [m^2]
//   bias_prior: {accel_var: 0.25, gyro_var: 0.0025}  # optional, into dataset.yaml
//   gps: {rate_hz: 1, noise: 0.5}         # optional: simulated position fixes, noise [m] > 0
//
// IMU and camera noise values are per-sample standard deviations at the
// sensor's rate. Every field is validated; unknown keys are errors. Errors name
// the source, line, column and key: "case.yaml:7:14: imu.rate_hz: must be
// positive, got -3".

#include <string>

#include "obslam/core/scenario.h"
#include "obslam/core/status.h"

namespace obslam {

StatusOr<Scenario> LoadScenarioFile(const std::string& path);

// `source` names the text in messages (a path or a built-in name); relative
// file paths in it resolve against `directory` (default: the working directory).
StatusOr<Scenario> LoadScenarioFromString(const std::string& yaml_text, const std::string& source,
                                          const std::string& directory = "");

}  // namespace obslam

#endif  // OBSLAM_CORE_SCENARIO_LOADER_H_
