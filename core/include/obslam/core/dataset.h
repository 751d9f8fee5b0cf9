#ifndef OBSLAM_CORE_DATASET_H_
#define OBSLAM_CORE_DATASET_H_

// A dataset: what the estimators read, the way EuRoC's mav0/ is a folder
// (dataset_io.h reads and writes it):
//   dataset.yaml       DatasetConfig: gravity, imu noise and rate, camera model
//                      and noise, initial state estimate and its prior,
//                      landmark prior, optional initial bias estimate
//   imu.csv            ImuSample rows (EuRoC ASL columns)
//   observations.csv   Observation rows, in time order; for a pinhole camera
//                      tracks.csv: PixelObservation rows
//   groundtruth.tum    optional: true poses (TUM: t x y z qx qy qz qw)
//   groundtruth.csv    optional: true states with velocity and IMU biases, in
//                      EuRoC's state_groundtruth_estimate0 format (a EuRoC
//                      ground-truth file can be copied in as it is)
//   landmarks.csv      optional: true landmarks (id, x, y, z, known)
//   position_fixes.csv optional: GPS-like position fixes (position_fixes_csv.h)

#include <optional>
#include <string>
#include <vector>

#include "obslam/core/imu_sample.h"
#include "obslam/core/nav_state.h"
#include "obslam/core/observation.h"
#include "obslam/core/pixel_observation.h"
#include "obslam/core/position_fix.h"
#include "obslam/core/scenario.h"
#include "obslam/core/stamped_pose.h"

namespace obslam {

struct DatasetConfig {
  double gravity = 9.81;  // [m/s^2]
  ImuSpec imu;            // rate and noise the estimators assume
  CameraSpec camera;      // model, rate, noise (field of view unused)
  NavState initial;       // estimate of the state at the first IMU sample
  std::optional<PriorSpec> prior;            // absent: free gauge
  std::optional<double> landmark_prior_var;  // [m^2]
  std::optional<ImuBiases> biases;           // initial bias estimate
  std::optional<BiasPriorSpec> bias_prior;   // its variances; absent: the defaults
  // Where imu.rate_hz was read ("PATH:LINE:COLUMN"), for messages; empty for
  // a configuration built in code.
  std::string imu_rate_source;

  Eigen::Vector3d gravity_n() const { return GravityNav(gravity); }
  ImuBiases initial_biases() const { return biases.value_or(ImuBiases{}); }
  BiasPriorSpec bias_prior_or_default() const { return bias_prior.value_or(BiasPriorSpec{}); }
};

struct Dataset {
  DatasetConfig config;
  std::vector<ImuSample> imu;
  std::vector<Observation> observations;             // 3-vector sensors
  std::vector<PixelObservation> pixel_observations;  // pinhole cameras (tracks.csv)
  std::vector<PositionFix> position_fixes;  // empty when the folder has none
  std::optional<std::vector<StampedPose>> groundtruth;
  std::optional<std::vector<GroundTruthState>> groundtruth_states;
  std::optional<std::vector<LandmarkSpec>> landmarks;
};

}  // namespace obslam

#endif  // OBSLAM_CORE_DATASET_H_
