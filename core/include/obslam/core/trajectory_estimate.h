#ifndef OBSLAM_CORE_TRAJECTORY_ESTIMATE_H_
#define OBSLAM_CORE_TRAJECTORY_ESTIMATE_H_

// What an estimator (the batch smoother, the EKF) delivers, and the output
// folder both write (`obslam refine --out DIR`, `obslam ekf --out DIR`):
//   trajectory.tum     the estimated poses (TUM: t x y z qx qy qz qw, body to nav)
//   landmarks.csv      the estimated landmarks (landmarks_csv.h; known = surveyed)
//   std_over_time.csv  per state: #timestamp [ns], sigma of dp_x..z [m],
//                      dv_x..z [m/s], psi_x..z [rad] (psi: the nav-frame attitude
//                      error, psi_z the yaw error), from the marginal covariances
//   landmarks_std.csv  per landmark: #id, sigma_x, sigma_y, sigma_z [m]
//   biases.csv         when biases were estimated, per state: #timestamp [ns],
//                      b_a x..z [m/s^2], b_g x..z [rad/s] (measured = true +
//                      bias), then their sigmas when computed
//   summary.json       the estimator's report
//   obslam-output.txt  the marker of the output folder (output_folder.h)
// The folder is replaced as a whole (output_folder.h), never left
// half-written.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "obslam/core/imu_sample.h"
#include "obslam/core/nav_state.h"
#include "obslam/core/output_folder.h"
#include "obslam/core/scenario.h"
#include "obslam/core/status.h"
#include "obslam/core/time.h"

namespace obslam {

struct TrajectoryEstimate {
  std::vector<TimeNs> t_ns;
  std::vector<NavState> states;
  // Marginal covariance of (dp, dv, psi) per state; empty when not computed.
  std::vector<Eigen::Matrix<double, 9, 9>> covariances;
  std::vector<LandmarkSpec> landmarks;
  std::vector<Eigen::Matrix3d> landmark_covariances;  // empty when not computed
  // Per state, when biases were estimated (else empty); covariance of
  // (db_a, db_g), empty when not computed.
  std::vector<ImuBiases> biases;
  std::vector<Eigen::Matrix<double, 6, 6>> bias_covariances;
};

inline constexpr char kSummaryFile[] = "summary.json";

// Writes the files above into `folder` (prepared by the estimator's command).
Status WriteEstimateFolder(OutputFolder* folder, const TrajectoryEstimate& estimate,
                           const std::string& summary_json);

}  // namespace obslam

#endif  // OBSLAM_CORE_TRAJECTORY_ESTIMATE_H_
