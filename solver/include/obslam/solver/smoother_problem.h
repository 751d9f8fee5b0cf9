#ifndef OBSLAM_SOLVER_SMOOTHER_PROBLEM_H_
#define OBSLAM_SOLVER_SMOOTHER_PROBLEM_H_

// The batch smoother's least-squares problem over a whole dataset.
//
// Keyframes are the camera epochs (every distinct observation time; times
// within kSimultaneousNs of each other are one epoch, the first of them), plus
// the first IMU sample when it comes earlier: dataset.yaml's initial estimate
// belongs to it. A position fix within one IMU period (the median sample
// interval) of a keyframe is attached to it with the IMU-propagated offset
// (prior_factors.h); a fix farther from every camera epoch gets a keyframe of
// its own, so no IMU factor spans less than an IMU period because of a fix.
// Parameter blocks:
//   x_k  nav state of keyframe k (nav_state_block.h, nav_state_manifold.h)
//   b_k  IMU biases [b_a, b_g]: one per keyframe (random walk), one shared
//        (constant), or one shared and held (none)
//   m_l  landmark position [m]; surveyed landmarks (landmarks.csv known = 1)
//        are held at their surveyed position
// Factors, by kind (factor_kind.h: the blocks each sees, relative or
// absolute; residuals in imu_factor.h, landmark_factor.h, prior_factors.h):
// an IMU factor between consecutive keyframes from the preintegrated samples,
// a landmark factor per observation, the bias random walk between bias blocks
// and a prior on the first one, a position factor per GPS-like fix, and per
// the gauge a prior on x_0 or the first position and yaw held (x_0 gets a
// manifold holding kGaugeHeldDirections). Initial values: the strapdown INS
// from dataset.yaml's estimate, and each landmark at its first observation.
//
// With SmootherOptions::keyframe_interval_s the keyframes are the camera
// epochs the interval apart and those a position fix attaches to or that see
// a surveyed landmark; the other camera epochs are frames (frames()), whose
// observations are seen from the pose the IMU carries forward from the
// keyframe before them (propagated_landmark_factor.h,
// propagated_reprojection_factor.h), of kind kPropagatedObservation.
//
// Pinhole cameras (pixel tracks): a reprojection factor
// (reprojection_factor.h) per pixel of a keyframe, of kind kLandmark, and per
// pixel of a frame a propagated one; each track's landmark triangulated (triangulation.h) from the rays of all
// its pixels at the initial states of their epochs (RayState). A track that cannot be
// triangulated — one ray, parallax below 1 degree, behind a camera, or a
// pixel it would not project to — is left out with its pixels and counted
// (untriangulated_tracks()); a pixel outside its lens model's domain too.

#include <array>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <ceres/problem.h>
#include <Eigen/Core>

#include "obslam/core/camera_model.h"
#include "obslam/core/dataset.h"
#include "obslam/core/status.h"
#include "obslam/solver/block_array.h"
#include "obslam/solver/factor_kind.h"
#include "obslam/solver/imu_preintegration.h"
#include "obslam/solver/nav_state_block.h"
#include "obslam/solver/smoother_options.h"

namespace obslam {

class SmootherProblem {
 public:
  using BiasBlock = std::array<double, 6>;

  // Keyframe times closer than this are one epoch [ns].
  static constexpr TimeNs kSimultaneousNs = 1000;

  // warm_start: a problem built from the same dataset and options whose
  // keyframe states and biases are the initial values (instead of the
  // strapdown INS), e.g. its solution. With warm_landmarks its estimated
  // landmarks are too, for the landmarks (by id) it has; the others are
  // placed as without a warm start (re-solving the same data with other
  // weights starts at the solution instead of re-placed landmarks).
  static StatusOr<std::unique_ptr<SmootherProblem>> Build(const Dataset& dataset, const SmootherOptions& options,
                                                          const SmootherProblem* warm_start = nullptr,
                                                          bool warm_landmarks = false);

  SmootherProblem(const SmootherProblem&) = delete;
  SmootherProblem& operator=(const SmootherProblem&) = delete;

  ceres::Problem& problem() { return *problem_; }
  const ceres::Problem& problem() const { return *problem_; }
  // Residual blocks of one kind, in the order they were added.
  const std::vector<ceres::ResidualBlockId>& factors(FactorKind kind) const {
    return factors_[static_cast<std::size_t>(kind)];
  }
  GaugeMode gauge() const { return gauge_; }
  const SmootherOptions& options() const { return options_; }
  double gravity() const { return gravity_; }
  BiasMode bias_mode() const { return bias_mode_; }

  // Whether the keyframe states are still the strapdown INS of Build (no
  // warm start, not solved since): batch_smoother.h initialises those.
  bool ins_estimate() const { return ins_estimate_; }
  void set_ins_estimate(bool ins) { ins_estimate_ = ins; }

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
    return static_cast<int>(factors(FactorKind::kLandmark).size() + factors(FactorKind::kPropagatedObservation).size() +
                            factors(FactorKind::kKnownLandmark).size());
  }
  // Whether any factor sees the gauge (factor_kind.h: the first-state prior,
  // position fixes, surveyed landmarks, landmark priors).
  bool has_absolute_factors() const;
  // The dataset the problem was built from (for initialisation).
  const Dataset& dataset() const { return dataset_; }
  // Observations and position fixes left out (outside the IMU log), for the
  // report, and the time range they span.
  int dropped_observations() const { return dropped_observations_; }
  TimeNs dropped_from() const { return dropped_from_; }
  TimeNs dropped_to() const { return dropped_to_; }
  // Every observation as a body-frame landmark vector (camera_model.h's
  // inverse of the measurement), for initialisation.
  // frame: the index in frames() of the epoch it was made at, or -1 for a
  // keyframe's own.
  struct BodyObservation {
    int keyframe;
    int landmark;
    Eigen::Vector3d y_b;
    Eigen::Matrix3d covariance;  // of y_b, from the camera noise
    int frame = -1;
  };
  const std::vector<BodyObservation>& body_observations() const { return body_observations_; }
  // The keyframe of a landmark's first observation; for a pixel track, the
  // first keyframe with two of its rays up to it (from which a window of the
  // initialisation determines it).
  int first_keyframe(int l) const { return first_keyframe_[static_cast<std::size_t>(l)]; }
  // Re-places an estimated landmark at its first observation as seen from the
  // current estimate of that keyframe, or for a pixel track triangulated
  // from the current estimates of its keyframes (initialisation).
  void ReinitializeLandmark(int l);
  // Pinhole cameras: builds the problem again from the current keyframe
  // states and biases, so that tracks the earlier trajectory could not
  // triangulate join (initialisation); the landmarks are triangulated anew.
  Status Retriangulate();
  // A camera epoch that is no keyframe (SmootherOptions::keyframe_interval_s):
  // its time, the keyframe before it and the IMU preintegrated from there.
  struct PropagatedFrame {
    int keyframe;
    TimeNs t_ns;
    std::shared_ptr<const ImuPreintegration> delta;
  };
  const std::vector<PropagatedFrame>& frames() const { return frames_; }
  // The state at keyframe k (frame -1) or at its frame `frame`, from the
  // current estimate: the frame's as the IMU predicts it from the keyframe
  // with the keyframe's biases.
  NavState EpochState(int keyframe, int frame) const;
  // One pixel of a track: its keyframe, camera and unit ray in the camera
  // frame (PinholeCamera::Unproject); frame: its index in frames(), or -1
  // when it is the keyframe's own.
  struct PixelRay {
    int keyframe;
    int camera;
    Eigen::Vector3d ray_c;
    Eigen::Vector2d uv;
    int frame = -1;
  };
  // The state of the camera epoch a pixel was taken at, from the current
  // estimate: its keyframe's, or its frame's as the IMU predicts it from
  // that keyframe with the keyframe's biases.
  NavState RayState(const PixelRay& ray) const { return EpochState(ray.keyframe, ray.frame); }
  TimeNs RayTime(const PixelRay& ray) const {
    return ray.frame < 0 ? keyframe_time(ray.keyframe) : frames_[static_cast<std::size_t>(ray.frame)].t_ns;
  }
  // Pinhole cameras: per landmark, the pixels its factors hold (empty
  // otherwise).
  const std::vector<std::vector<PixelRay>>& pixel_rays() const { return pixel_rays_; }
  // Pinhole cameras: the tracks left out (see above) and their pixels.
  int untriangulated_tracks() const { return untriangulated_tracks_; }
  int untriangulated_pixels() const { return untriangulated_pixels_; }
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
  // Fails, naming the first factor (kind, keyframe time, landmark), when a
  // residual is not finite at the current values (Build checks the initial
  // estimate, so that Ceres never meets a non-finite value).
  Status CheckFinite() const;

 private:
  SmootherProblem() = default;
  SmootherProblem& operator=(SmootherProblem&&) = default;  // Retriangulate: blocks keep their addresses
  bool ins_estimate_ = true;
  // Adds a residual of `kind` over `blocks` (in BlockRoles(kind)'s order).
  ceres::ResidualBlockId AddFactor(FactorKind kind, ceres::CostFunction* cost, ceres::LossFunction* loss,
                                   const std::vector<double*>& blocks);
  void Drop(TimeNs t);
  // The estimated landmarks `from` has (by id) take its positions.
  void CopyLandmarks(const SmootherProblem& from);
  // The triangulated landmark of a track's pixels at the current keyframe
  // states, if every pixel's factor can be evaluated there.
  std::optional<Eigen::Vector3d> Triangulate(const std::vector<PixelRay>& rays) const;
  // frames_ at frame_times, the camera epochs that are no keyframes
  // (ascending), each preintegrated from the keyframe before it.
  void AddFrames(const std::vector<TimeNs>& frame_times);
  // The frame (index in frames_) an observation at t of keyframe k was made
  // at, or -1 when it is the keyframe's.
  int FrameOf(TimeNs t, int k) const;
  // The landmarks and reprojection factors of the pixel tracks.
  void AddPixelTracks(const SmootherOptions& options, const std::map<int, Eigen::Vector3d>& surveyed);
  std::size_t BiasIndex(int k) const {
    return bias_mode_ == BiasMode::kRandomWalk ? static_cast<std::size_t>(k) : 0;
  }

  std::unique_ptr<ceres::Problem> problem_;
  std::array<std::vector<ceres::ResidualBlockId>, kAllFactorKinds.size()> factors_;
  GaugeMode gauge_ = GaugeMode::kPrior;
  double gravity_ = 9.81;
  BiasMode bias_mode_ = BiasMode::kNone;
  std::vector<TimeNs> times_;
  // The blocks Ceres points into (block_array.h: addresses fixed).
  BlockArray<NavStateBlock> states_;
  BlockArray<BiasBlock> biases_;
  BlockArray<Eigen::Vector3d> landmarks_;
  std::vector<int> landmark_ids_;
  std::vector<bool> known_;
  std::vector<int> first_keyframe_;
  std::vector<int> first_frame_;  // relative position and range/bearing: of the first observation, or -1
  std::vector<Eigen::Vector3d> first_z_;
  std::vector<BodyObservation> body_observations_;
  std::vector<std::vector<PixelRay>> pixel_rays_;  // per landmark, pinhole only
  std::vector<PropagatedFrame> frames_;
  int untriangulated_tracks_ = 0;
  int untriangulated_pixels_ = 0;
  CameraModel camera_model_ = CameraModel::kRelativePosition;
  int dropped_observations_ = 0;
  TimeNs dropped_from_ = 0, dropped_to_ = 0;
  Dataset dataset_;
  SmootherOptions options_;
};

}  // namespace obslam

#endif  // OBSLAM_SOLVER_SMOOTHER_PROBLEM_H_
