#ifndef OBSLAM_SOLVER_SMOOTHER_PROBLEM_H_
#define OBSLAM_SOLVER_SMOOTHER_PROBLEM_H_

// The batch smoother's least-squares problem over a whole dataset.
//
// Keyframes are the camera epochs (every distinct observation time) and the
// times of position fixes, plus the first IMU sample when it comes earlier:
// dataset.yaml's initial estimate belongs to it. Parameter blocks:
//   x_k  nav state of keyframe k (nav_state_block.h, nav_state_manifold.h)
//   b_k  IMU biases [b_a, b_g]: one per keyframe (random walk), one shared
//        (constant), or one shared and held (none)
//   m_l  landmark position [m]; surveyed landmarks (landmarks.csv known = 1)
//        are held at their surveyed position
// Factors (their residuals in imu_factor.h, landmark_factor.h,
// prior_factors.h): an IMU factor between consecutive keyframes from the
// preintegrated samples, a landmark factor per observation, the bias random
// walk between bias blocks and a prior on the first one, a position factor per
// GPS-like fix, and per the gauge a
// prior on x_0 or the first position and yaw held (x_0 gets a manifold that
// holds dp and psi_z). Initial values: the strapdown INS from dataset.yaml's
// estimate, and each landmark at its first observation.

#include <array>
#include <memory>
#include <string>
#include <vector>

#include <ceres/problem.h>
#include <Eigen/Core>

#include "obslam/core/camera_model.h"
#include "obslam/core/dataset.h"
#include "obslam/core/status.h"
#include "obslam/solver/imu_preintegration.h"
#include "obslam/solver/nav_state_block.h"
#include "obslam/solver/smoother_options.h"

namespace obslam {

class SmootherProblem {
 public:
  using BiasBlock = std::array<double, 6>;

  // Residual blocks by kind, for reports and diagnostics.
  struct Factors {
    std::vector<ceres::ResidualBlockId> state_prior;
    std::vector<ceres::ResidualBlockId> imu;
    std::vector<ceres::ResidualBlockId> bias_random_walk;
    std::vector<ceres::ResidualBlockId> bias_prior;
    std::vector<ceres::ResidualBlockId> landmark;  // observations of landmarks to estimate
    std::vector<ceres::ResidualBlockId> landmark_prior;
    // Absolute information: observations of surveyed (held) landmarks, and
    // GPS-like position fixes.
    std::vector<ceres::ResidualBlockId> known_landmark;
    std::vector<ceres::ResidualBlockId> position_fix;
  };

  static StatusOr<std::unique_ptr<SmootherProblem>> Build(const Dataset& dataset, const SmootherOptions& options);

  SmootherProblem(const SmootherProblem&) = delete;
  SmootherProblem& operator=(const SmootherProblem&) = delete;

  ceres::Problem& problem() { return *problem_; }
  const ceres::Problem& problem() const { return *problem_; }
  const Factors& factors() const { return factors_; }
  GaugeMode gauge() const { return gauge_; }
  double gravity() const { return gravity_; }
  BiasMode bias_mode() const { return bias_mode_; }

  int num_keyframes() const { return static_cast<int>(times_.size()); }
  TimeNs keyframe_time(int k) const { return times_[static_cast<std::size_t>(k)]; }
  double* state_block(int k) { return states_[static_cast<std::size_t>(k)].data(); }
  NavState State(int k) const { return FromBlock(states_[static_cast<std::size_t>(k)].data()); }
  // The bias block keyframe k's outgoing IMU factor uses.
  double* bias_block(int k) { return biases_[BiasIndex(k)].data(); }
  ImuBiases Biases(int k) const;
  int num_bias_blocks() const { return static_cast<int>(biases_.size()); }

  int num_landmarks() const { return static_cast<int>(landmark_ids_.size()); }
  int landmark_id(int l) const { return landmark_ids_[static_cast<std::size_t>(l)]; }
  bool landmark_known(int l) const { return known_[static_cast<std::size_t>(l)]; }
  double* landmark_block(int l) { return landmarks_[static_cast<std::size_t>(l)].data(); }
  Eigen::Vector3d Landmark(int l) const { return landmarks_[static_cast<std::size_t>(l)]; }
  int num_observations() const {
    return static_cast<int>(factors_.landmark.size() + factors_.known_landmark.size());
  }
  // Factors that see the world's absolute position (surveyed landmarks,
  // position fixes), which fix the gauge, or part of it, by themselves.
  bool has_absolute_factors() const {
    return !factors_.known_landmark.empty() || !factors_.position_fix.empty();
  }
  // The dataset the problem was built from (for initialisation).
  const Dataset& dataset() const { return dataset_; }
  // Observations left out (outside the IMU log), for the report.
  int dropped_observations() const { return dropped_observations_; }
  // Every observation as a body-frame landmark vector (camera_model.h's
  // inverse of the measurement), for initialisation.
  struct BodyObservation {
    int keyframe;
    int landmark;
    Eigen::Vector3d y_b;
    Eigen::Matrix3d covariance;  // of y_b, from the camera noise
  };
  const std::vector<BodyObservation>& body_observations() const { return body_observations_; }
  // The keyframe of a landmark's first observation.
  int first_keyframe(int l) const { return first_keyframe_[static_cast<std::size_t>(l)]; }
  // Re-places an estimated landmark at its first observation as seen from the
  // current estimate of that keyframe (initialisation).
  void ReinitializeLandmark(int l);
  // Initialisation: the IMU factors' prediction of every keyframe after
  // `from` (biases carried forward), and the landmarks first seen from `from`
  // on re-placed at their first observation.
  void PredictFrom(int from);
  // The preintegration of the IMU factor from keyframe k to k + 1.
  const ImuPreintegration& Preintegration(int k) const;
  // Index of the keyframe whose state block is `block`, or -1.
  int KeyframeOf(const double* block) const;
  // Index of the landmark whose block is `block`, or -1.
  int LandmarkOf(const double* block) const;
  // Index of the bias block `block` (random walk: its keyframe), or -1.
  int BiasOf(const double* block) const;

 private:
  SmootherProblem() = default;
  std::size_t BiasIndex(int k) const {
    return bias_mode_ == BiasMode::kRandomWalk ? static_cast<std::size_t>(k) : 0;
  }

  std::unique_ptr<ceres::Problem> problem_;
  Factors factors_;
  GaugeMode gauge_ = GaugeMode::kPrior;
  double gravity_ = 9.81;
  BiasMode bias_mode_ = BiasMode::kNone;
  std::vector<TimeNs> times_;
  std::vector<NavStateBlock> states_;
  std::vector<BiasBlock> biases_;
  std::vector<int> landmark_ids_;
  std::vector<bool> known_;
  std::vector<Eigen::Vector3d> landmarks_;
  std::vector<int> first_keyframe_;
  std::vector<Eigen::Vector3d> first_z_;
  std::vector<BodyObservation> body_observations_;
  CameraModel camera_model_ = CameraModel::kRelativePosition;
  int dropped_observations_ = 0;
  Dataset dataset_;
};

}  // namespace obslam

#endif  // OBSLAM_SOLVER_SMOOTHER_PROBLEM_H_
