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
//         | {model: pinhole, rate_hz, pixel_noise [px], cameras: [...], tracks}
//   prior: {position_var [m^2], velocity_var [(m/s)^2], attitude_var [rad^2]}

#include <string>

#include <yaml-cpp/yaml.h>

#include "obslam/core/nav_state.h"
#include "obslam/core/scenario.h"
#include "obslam/core/units.h"
#include "yaml_fields.h"

namespace obslam::internal {

// Every value must lie in its plausible range (plausible_ranges.h).
NavState ParseInitial(const YamlFields& y, const YAML::Node& node);

// What noise values are read for: a simulation (0 gives exact data) or the
// estimators (a noise must be at least plausible::kMinEstimationNoise).
enum class NoiseUse { kSimulation, kEstimation };

// with_true_biases: accept accel_bias / gyro_bias_deg_s (scenario files).
ImuSpec ParseImu(const YamlFields& y, const YAML::Node& node, bool with_true_biases,
                 NoiseUse use = NoiseUse::kSimulation);

// pinhole cameras: `cameras` entries {sensor_yaml: F}, {kalibr_yaml: F, cam:
// camN} (F relative to `directory`) or inline calibrations
// (camera_calibration.h); with_tracks (scenario files) accepts `tracks`:
//   tracks: {per_frame: 100, length_s: [1, 3], outlier_fraction: 0, range: [0.1, 50]}
CameraSpec ParseCamera(const YamlFields& y, const YAML::Node& node, NoiseUse use = NoiseUse::kSimulation,
                       const std::string& directory = "", bool with_tracks = false);

PriorSpec ParsePrior(const YamlFields& y, const YAML::Node& node);
BiasPriorSpec ParseBiasPrior(const YamlFields& y, const YAML::Node& node);

// Emitters, one per section, that the parsers above read back. Each appends
// "section:\n" and one block-style line per field, "  key: value  # unit".
// Numbers are written in the shortest text that parses back to the same
// double, so a value the file holds in the program's unit reads back exactly.
// A value the file gives in degrees (the _deg and _deg_s keys) is converted
// from radians, and its text is chosen so that parsing it and emitting again
// reproduces it (a fixed point); it agrees with the radian value to a few
// units in the last place. The attitude C_nb, which the file gives as roll,
// pitch, yaw in degrees, cannot be held exactly that way: its angles are
// written to 12 decimals (1e-12 deg = 1.7e-14 rad), roll and yaw with one
// decimal less for each factor of 10 by which cos(pitch) falls below 0.3
// (they are ill-conditioned near gimbal lock), at least 6. That makes the text
// a fixed point too, except within about 4e-6 deg of +-90 pitch; the matrix
// read back agrees to about 1e-13. Fields the parsers fill in by default are
// written out.
void EmitInitial(const NavState& x, std::string* out);
void EmitImu(const ImuSpec& imu, bool with_true_biases, std::string* out);
// The noise fields of the camera's model only; fov_half_angle_deg if set. A
// pinhole camera's calibrations are referenced as DatasetCameraFile(i), which
// the dataset writer writes next to dataset.yaml.
void EmitCamera(const CameraSpec& camera, std::string* out);
void EmitPrior(const PriorSpec& prior, std::string* out);
void EmitBiasPrior(const BiasPriorSpec& prior, std::string* out);

// Values as the emitters write them: a number, "[x, y, z]", and the degree
// text (described above) of an angle or a rate given in radians.
std::string YamlNumber(double value);
std::string YamlVector(const Eigen::Vector3d& v);
std::string YamlDegrees(double radians);
std::string YamlDegreesVector(const Eigen::Vector3d& radians);

}  // namespace obslam::internal

#endif  // OBSLAM_CORE_SRC_SENSOR_YAML_H_
