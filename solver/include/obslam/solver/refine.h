#ifndef OBSLAM_SOLVER_REFINE_H_
#define OBSLAM_SOLVER_REFINE_H_

// Offline trajectory refinement of a dataset, end to end: build the
// smoother's problem, solve it, and compute the marginal covariances. Its
// evaluation against the ground truth is core/trajectory_evaluation.h's
// EvaluateAgainstTruth, its report as summary.json report/estimator_summary.h's.

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "obslam/core/dataset.h"
#include "obslam/core/status.h"
#include "obslam/core/trajectory_estimate.h"
#include "obslam/solver/batch_smoother.h"
#include "obslam/solver/frame_pose_noise.h"
#include "obslam/solver/marginal_covariance.h"
#include "obslam/solver/noise_consistency.h"
#include "obslam/solver/smoother_problem.h"

namespace obslam {

// Which noise the smoother weights each sensor's factors by
// (noise_consistency.h).
enum class NoiseModel {
  kStated,     // dataset.yaml's, as it is
  kEstimated,  // the IMU's and the camera's scaled by their variance factors at
               // the solution, solving again until the factors settle
};
std::string ToString(NoiseModel model);
bool FromString(std::string_view text, NoiseModel* model);

// kEstimated: a group is reweighted when its factor f is significantly off 1,
// |f - 1| above kNoiseSignificantSigmas standard deviations of the estimate,
// sqrt(2 / r_g) (Omega_g ~ chi-square(r_g)), and above kNoiseSettled, so that
// data whose stated noise fits keep it; once reweighted, until |f - 1| is at
// most kNoiseSettled (the fixed point: stopping at the edge of the estimate's
// own uncertainty instead would bias it by that much, since the iterates
// approach from one side), in at most kNoiseRounds solves.
inline constexpr double kNoiseSettled = 0.05;
inline constexpr double kNoiseSignificantSigmas = 3.0;
inline constexpr int kNoiseRounds = 6;
// A factor below this (sigma under 1% of the stated one) is noise-free data
// (a simulation without noise), not a noise to estimate: the stated noise
// stays the weights.
inline constexpr double kNoiseFreeFactor = 1e-4;
// A group's variance factor outside [1 / kNoiseMismatch, kNoiseMismatch]
// (its sigma off by more than 41%) is warned of, when its redundancy is at
// least kNoiseMinRedundancy (fewer residuals do not judge the noise).
inline constexpr double kNoiseMismatch = 2.0;
inline constexpr double kNoiseMinRedundancy = 30.0;

struct RefineOptions {
  SmootherOptions smoother;
  bool covariance = true;
  NoiseModel noise_model = NoiseModel::kEstimated;
  // Compute RefineResult::noise at the final solution (with kEstimated it
  // always is).
  bool noise_check = true;
  // Pixel tracks: after convergence, reject the tracks whose residuals the
  // pixel noise does not explain (chi-square above its 99.9% point) and solve
  // again without them (refine.cc).
  bool reject_outlier_tracks = true;
  // Record RefineResult::peak_memory_mb. It resets the process's peak
  // resident memory after each phase (resident_memory.h), which a caller
  // measuring its own peak must know.
  bool memory_per_phase = false;
};

// The share of the prior's standard deviation above which a bias component
// counts as held by its prior only: the data add less than a quarter of the
// prior's information (1 / 0.9^2 - 1 = 0.23). Between kObservedShare and it
// the data and the prior share the component, which the warning says too.
inline constexpr double kHeldByPriorShare = 0.9;
inline constexpr double kObservedShare = 0.5;

// The components of a bias block, in its order [b_a (3), b_g (3)].
inline constexpr std::array<const char*, 6> kBiasComponentNames = {"b_a_x", "b_a_y", "b_a_z",
                                                                   "b_g_x", "b_g_y", "b_g_z"};

// Refine's phases, for RefineResult::peak_memory_mb: "build" (since the
// process started, or since an earlier Refine's last phase: with the dataset
// read before it), "first solve" (the filter
// initialisation and the solve from it), "rounds" (re-triangulation, noise
// estimate, outlier tracks), "last solve" (with the factorization at the
// solution), "covariances" (and the noise check).
inline constexpr std::array<const char*, 5> kRefinePhases = {"build", "first solve", "rounds", "last solve",
                                                             "covariances"};

struct RefineResult {
  std::unique_ptr<SmootherProblem> problem;  // at the solution
  SolveReport solve;
  std::optional<MarginalCovariances> covariances;
  std::string covariance_error;  // why covariances are missing, if they are
  // With biases estimated and covariances: per component of the first bias
  // block (b_a x, y, z, b_g x, y, z), its marginal standard deviation over
  // the bias prior's. Near 1 the data leave the component to its prior (at
  // constant attitude: b_a across gravity, traded against roll and pitch);
  // those at or above kHeldByPriorShare are named in `warnings`, and so are
  // those between kObservedShare and it (no clear call).
  std::optional<std::array<double, 6>> bias_prior_share;
  // The variance factors at the final solution (noise_consistency.h), or why
  // they are missing.
  NoiseModel noise_model = NoiseModel::kStated;
  int threads = 1;  // SmootherOptions::num_threads used
  std::optional<NoiseConsistency> noise;
  std::string noise_error;
  // NoiseModel::kEstimated: the factors the stated sigmas of the IMU and the
  // camera were multiplied by, and the solves it took.
  std::vector<std::pair<NoiseGroup, double>> noise_scales;
  int noise_rounds = 0;
  // Pixel tracks rejected as outliers (RefineOptions::reject_outlier_tracks),
  // ascending.
  std::vector<int> rejected_track_ids;
  // The IMU noise the observations between keyframes leave out, at the
  // solution (frame_pose_noise.h); warned about above kFramePoseNoiseShare.
  FramePoseNoise frame_pose_noise;
  // What the user must hear even with --quiet: data left out (summary.json:
  // warnings).
  std::vector<std::string> warnings;
  double build_s = 0.0;
  double wall_time_s = 0.0;
  // RefineOptions::memory_per_phase: the peak resident memory [MB] of each
  // of kRefinePhases in order. Empty where Linux's /proc does not give them.
  std::vector<std::pair<std::string, double>> peak_memory_mb;

  TrajectoryEstimate Estimate() const;
};

// Fails on input the smoother cannot use; a solve that does not converge is
// returned (solve.converged false) for the caller to report.
StatusOr<RefineResult> Refine(const Dataset& dataset, const RefineOptions& options);

}  // namespace obslam

#endif  // OBSLAM_SOLVER_REFINE_H_
