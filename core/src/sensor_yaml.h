#ifndef OBSLAM_CORE_SRC_SENSOR_YAML_H_
#define OBSLAM_CORE_SRC_SENSOR_YAML_H_

// The YAML vocabulary that scenario files and dataset.yaml share: the initial
// state, the IMU and camera models, the prior. One parser (and for
// dataset.yaml one emitter) per section, so both files agree.
//
//   initial: {position: [m], velocity: [m/s], attitude_rpy_deg: [deg]}
//   imu: {rate_hz, accel_noise [m/s^2 per sample], gyro_noise_deg_s [deg/s per sample],
//         accel_bias_random_walk [m/s^2/sqrt(s)], gyro_bias_random_walk_deg_s [deg/s/sqrt(s)],
//         accel_bias [m/s^2] and gyro_bias_deg_s [deg/s] (scenario files only: true biases)}
//   camera: {model, rate_hz, fov_half_angle_deg, mount_axis, and per model
//            range_noise [m], bearing_noise_deg, elevation_noise_deg | position_noise [m]}
//   prior: {position_var [m^2], velocity_var [(m/s)^2], attitude_var [rad^2]}

#include <string>

#include <yaml-cpp/yaml.h>

#include "obslam/core/nav_state.h"
#include "obslam/core/scenario.h"
#include "yaml_fields.h"

namespace obslam::internal {

inline constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
inline constexpr double kMaxRateHz = 1e4;

NavState ParseInitial(const YamlFields& y, const YAML::Node& node);

// with_true_biases: accept accel_bias / gyro_bias_deg_s (scenario files).
ImuSpec ParseImu(const YamlFields& y, const YAML::Node& node, bool with_true_biases);

CameraSpec ParseCamera(const YamlFields& y, const YAML::Node& node);

PriorSpec ParsePrior(const YamlFields& y, const YAML::Node& node);

}  // namespace obslam::internal

#endif  // OBSLAM_CORE_SRC_SENSOR_YAML_H_
