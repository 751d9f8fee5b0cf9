#ifndef OBSLAM_CORE_DATASET_IO_H_
#define OBSLAM_CORE_DATASET_IO_H_

// Dataset folders (dataset.h) and their configuration file, dataset.yaml.
//
// A folder holds
//   dataset.yaml       required, below
//   imu.csv            required, imu_csv.h (EuRoC ASL IMU columns)
//   observations.csv   required, observations_csv.h (header of the camera model);
//                      for a pinhole camera tracks.csv instead (tracks_csv.h),
//                      and the calibration files dataset.yaml names
//   groundtruth.tum    optional, tum_io.h (true poses)
//   groundtruth.csv    optional, euroc_groundtruth.h (true poses, velocities and
//                      IMU biases; a EuRoC ground-truth file as it is)
//   landmarks.csv      optional, landmarks_csv.h (true map; when present, every
//                      landmark id in observations.csv must be in it)
//
// dataset.yaml, for a user writing one by hand next to their own logs (the
// vocabulary of scenario files, scenario_loader.h):
//   gravity: 9.81                 # optional [m/s^2], default 9.81
//   initial:                      # estimate of the state at the first IMU sample
//     position: [0, 0, 100]       # p_n [m], ENU
//     velocity: [0, 0.1, 0]       # v_n [m/s]
//     attitude_rpy_deg: [0, 0, 0] # optional, C_nb = Rz(yaw) Ry(pitch) Rx(roll)
//   imu:                          # what the estimators assume
//     rate_hz: 200
//     accel_noise: 0.0186         # [m/s^2] per sample, 1 sigma
//     gyro_noise_deg_s: 0.0097    # [deg/s] per sample, 1 sigma
//     accel_bias_random_walk: 0   # optional [m/s^2/sqrt(s)]
//     gyro_bias_random_walk_deg_s: 0  # optional [deg/s/sqrt(s)]
//   camera:
//     model: range_bearing_elevation  # or relative_position (position_noise [m])
//     rate_hz: 25
//     range_noise: 5              # [m], 1 sigma
//     bearing_noise_deg: 0.1      # [deg], 1 sigma
//     elevation_noise_deg: 0.1    # [deg], 1 sigma
//     fov_half_angle_deg: 15      # optional, unused by the estimators
//     mount_axis: [0, 0, -1]      # optional, body frame
//   # or a pinhole camera (monocular: one entry; stereo: two), pixel tracks in tracks.csv:
//   # camera:
//   #   model: pinhole
//   #   rate_hz: 20
//   #   pixel_noise: 1.0            # [px] per axis, 1 sigma
//   #   cameras:                    # paths relative to dataset.yaml (camera_calibration.h)
//   #     - {sensor_yaml: cam0_sensor.yaml}
//   #     - {kalibr_yaml: camchain-imucam.yaml, cam: cam1}
//   prior:                        # optional (absent: free gauge)
//     position_var: 1             # [m^2]
//     velocity_var: 1             # [(m/s)^2]
//     attitude_var: 0.0873        # [rad^2]
//   landmark_prior_var: 1.0e9     # optional [m^2]
//   biases:                       # optional initial bias estimate, default 0
//     accel: [0, 0, 0]            # [m/s^2]
//     gyro_deg_s: [0, 0, 0]       # [deg/s]
//   bias_prior:                   # optional variances of that estimate, per axis
//     accel_var: 0.25             # [(m/s^2)^2], default 0.25 (0.5 m/s^2)
//     gyro_var: 0.0025            # [(rad/s)^2], default 0.0025 (2.9 deg/s)
// Unknown keys are errors. Errors name the file, line, column and key:
// "run/dataset.yaml:7:14: imu.rate_hz: must be positive, got -3"; errors in
// the other files name the file, line and column (see their headers).

#include <string>
#include <vector>

#include "obslam/core/dataset.h"
#include "obslam/core/output_folder.h"
#include "obslam/core/status.h"

namespace obslam {

inline constexpr char kDatasetConfigFile[] = "dataset.yaml";
inline constexpr char kImuFile[] = "imu.csv";
inline constexpr char kObservationsFile[] = "observations.csv";
inline constexpr char kGroundTruthFile[] = "groundtruth.tum";
inline constexpr char kGroundTruthStatesFile[] = "groundtruth.csv";
inline constexpr char kLandmarksFile[] = "landmarks.csv";
inline constexpr char kPositionFixesFile[] = "position_fixes.csv";
// Pinhole cameras: tracks.csv instead of observations.csv, and the cameras'
// calibrations as the dataset writer writes them (EuRoC sensor.yaml).
inline constexpr char kTracksFile[] = "tracks.csv";
inline std::string DatasetCameraFile(int index) { return "cam" + std::to_string(index) + "_sensor.yaml"; }

// What a dataset is read for. The estimators (refine, ekf, gauge) weight
// measurements by 1 / noise and need observations, so for kEstimation every
// noise value must be positive (at least plausible::kMinEstimationNoise) and
// observations.csv must hold at least one row; anything else (kAny: round
// trips, simulated exact data) accepts noise values of 0 and no observations.
enum class DatasetUse { kAny, kEstimation };

// Every value must lie in its plausible range (plausible_ranges.h).
StatusOr<DatasetConfig> ReadDatasetConfig(const std::string& path, DatasetUse use = DatasetUse::kAny);
// `source` names the text in messages.
StatusOr<DatasetConfig> ParseDatasetConfig(const std::string& yaml_text, const std::string& source,
                                           DatasetUse use = DatasetUse::kAny);

// The text of dataset.yaml for `config`: a comment saying what the file is and
// its units, then the keys above, numbers in the shortest text that reads
// back exactly (values in degrees: see sensor_yaml.h). Parsing it and writing
// again reproduces the text.
std::string DatasetConfigYaml(const DatasetConfig& config);
Status WriteDatasetConfig(const std::string& path, const DatasetConfig& config);

// Reads a dataset folder. Warnings are appended to `warnings` if given: gaps
// in the IMU log, and an imu.rate_hz that disagrees by more than
// kImuRateTolerance with the median sample interval of imu.csv.
StatusOr<Dataset> ReadDataset(const std::string& dir, std::vector<std::string>* warnings = nullptr,
                              DatasetUse use = DatasetUse::kAny);
inline constexpr double kImuRateTolerance = 0.01;

// Writes a dataset folder as the output of `obslam simulate`
// (output_folder.h: no partial output; an existing `dir` is replaced only if
// simulate wrote it, and nothing simulate did not write is deleted).
Status WriteDataset(const std::string& dir, const Dataset& dataset);
Status WriteDataset(OutputFolder* folder, const Dataset& dataset);
// The files of the dataset into the existing folder `dir`.
Status WriteDatasetFiles(const std::string& dir, const Dataset& dataset);

// The command name of the dataset folders WriteDataset writes.
inline constexpr char kDatasetCommand[] = "simulate";

}  // namespace obslam

#endif  // OBSLAM_CORE_DATASET_IO_H_
