#ifndef OBSLAM_CORE_TRAJECTORY_EVALUATION_H_
#define OBSLAM_CORE_TRAJECTORY_EVALUATION_H_

// Accuracy of an estimated trajectory against ground truth.
//
// GroundTruth interpolates the dataset's truth at any time it covers: linear in
// position, velocity and IMU biases, geodesic in attitude, between the two
// bracketing samples. Velocity comes from groundtruth.csv; with only groundtruth.tum it is
// the central difference of the positions.
//
// Errors: position |p - p_true| [m], velocity |v - v_true| [m/s], attitude the
// angle of C^T C_true [deg]; RMSE over the given times. With `align`, the
// estimate is first moved by the 4-DoF transform (rotation R about the up
// axis by yaw theta, translation t) that best fits its positions to the truth in
// least squares, the gauge freedom of inertial SLAM:
//   theta = atan2(sum a_x b_y - a_y b_x, sum a_x b_x + a_y b_y)  (centred horizontal a, b),
//   t = mean(b) - R mean(a);  p' = R p + t, v' = R v, C' = R C.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "obslam/core/dataset.h"
#include "obslam/core/nav_state.h"
#include "obslam/core/stamped_pose.h"
#include "obslam/core/status.h"
#include "obslam/core/trajectory_estimate.h"
#include "obslam/core/yaw_translation.h"

namespace obslam {

class GroundTruth {
 public:
  // Fails when the dataset has neither groundtruth.csv nor groundtruth.tum
  // (with at least 2 samples).
  static StatusOr<GroundTruth> FromDataset(const Dataset& dataset);
  explicit GroundTruth(std::vector<GroundTruthState> states, bool has_biases = true);

  bool Covers(TimeNs t) const { return t >= states_.front().t_ns && t <= states_.back().t_ns; }
  TimeNs start_ns() const { return states_.front().t_ns; }
  TimeNs end_ns() const { return states_.back().t_ns; }
  NavState At(TimeNs t) const;         // t covered
  ImuBiases BiasesAt(TimeNs t) const;  // t covered
  bool has_biases() const { return has_biases_; }

 private:
  // The samples a, b with a.t_ns <= t <= b.t_ns, and t's weight w in [0, 1]
  // from a to b.
  struct Bracket {
    const GroundTruthState& a;
    const GroundTruthState& b;
    double w;
  };
  Bracket BracketOf(TimeNs t) const;

  std::vector<GroundTruthState> states_;
  bool has_biases_ = true;
};

YawTranslation AlignPositionAndYaw(const std::vector<Eigen::Vector3d>& estimate,
                                   const std::vector<Eigen::Vector3d>& truth);

struct TrajectoryRmse {
  double position_m = 0.0;
  double velocity_mps = 0.0;
  double attitude_deg = 0.0;
  int samples = 0;
  std::optional<YawTranslation> alignment;  // set when aligned
};

// RMSE at the times the truth covers (times outside are skipped); NaN, with
// samples 0, when the truth covers none of them.
TrajectoryRmse ComputeRmse(const std::vector<TimeNs>& times, const std::vector<NavState>& estimate,
                           const GroundTruth& truth, bool align);

// The RMSE when the truth covers some of the estimate's times, else none; the
// note says why not, or over which part when the truth covers only part
// ("RMSE over 120 of 500 keyframes: the ground truth covers 0.0-12.0 s of
// 0.0-50.0 s"), empty when it covers them all.
struct RmseEvaluation {
  std::optional<TrajectoryRmse> rmse;
  std::string note;
};
RmseEvaluation EvaluateRmse(const std::vector<TimeNs>& times, const std::vector<NavState>& estimate,
                            const GroundTruth& truth, bool align);

// RMSE [m] of the estimated landmarks that are not surveyed against the true
// ones with the same id (after `alignment` when given); empty when none match.
// The error state (dp, dv, psi) of `estimate` with respect to `truth`: truth
// minus estimate, C_true = Exp(-psi) C_hat (the convention of
// ins_error_model.h), so its NEES with the estimator's covariance is e^T P^-1 e.
Eigen::Matrix<double, 9, 1> NavErrorState(const NavState& truth, const NavState& estimate);

std::optional<double> LandmarkRmse(const std::vector<LandmarkSpec>& estimate, const std::vector<LandmarkSpec>& truth,
                                   const std::optional<YawTranslation>& alignment);

// An estimate against the dataset's ground truth: the RMSE and its note
// (EvaluateRmse), the landmark RMSE after the same alignment (LandmarkRmse),
// and the true biases at the estimate's last time when the estimate has biases
// and groundtruth.csv has them there. All empty when the dataset has no ground
// truth.
struct TruthEvaluation {
  std::optional<TrajectoryRmse> rmse;
  std::string note;
  std::optional<double> landmark_rmse_m;
  std::optional<ImuBiases> true_final_biases;
};
TruthEvaluation EvaluateAgainstTruth(const Dataset& dataset, const TrajectoryEstimate& estimate, bool align);

}  // namespace obslam

#endif  // OBSLAM_CORE_TRAJECTORY_EVALUATION_H_
