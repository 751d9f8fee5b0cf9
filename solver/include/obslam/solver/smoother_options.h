#ifndef OBSLAM_SOLVER_SMOOTHER_OPTIONS_H_
#define OBSLAM_SOLVER_SMOOTHER_OPTIONS_H_

// Options of the batch smoother, and the conventions they name.

#include <optional>
#include <string>
#include <string_view>

#include "obslam/solver/bias_mode.h"

namespace obslam {

// How the 4-DoF gauge (translation x, y, z and yaw) of inertial SLAM is handled
// (Zhang, Gallego, Scaramuzza, RA-L 2018).
enum class GaugeMode {
  kPrior,  // a Gaussian prior on the first state (dataset.yaml's prior, the paper's P0)
  kFixed,  // the first position and yaw held at their initial estimate
  kFree,   // nothing: the solution is defined up to the gauge; covariances are
           // pseudo-inverses
};
std::string ToString(GaugeMode mode);
bool FromString(std::string_view text, GaugeMode* mode);


// Ceres linear solver for the Levenberg-Marquardt steps.
enum class LinearSolver {
  // The faster one, measured: the Schur complement for pixel tracks (short
  // tracks, each landmark seen from a few keyframes: EuRoC V1_02 stereo
  // simulated from examples/, 39 vs 57 s), else (benchmarks/smoother_scale)
  // sparse normal Cholesky on every shape tried, 6-8x faster than the Schur complement on the
  // 600 s / 6,000-keyframe / 1,000-landmark flight (150-210 vs 1,250 ms per
  // iteration; CHOLMOD's AMD ordering of the whole system eliminates each
  // landmark next to the keyframes that see it, while the reduced camera
  // system couples all of them), and on the paper's scenario, where eliminating
  // two landmarks seen from 1,250 and 2,500 keyframes would make the reduced
  // system dense.
  kAuto,
  kSparseSchur,           // landmarks eliminated first (SuiteSparse on the reduced system)
  kSparseNormalCholesky,  // J^T J factored as a whole (SuiteSparse)
};
std::string ToString(LinearSolver solver);
bool FromString(std::string_view text, LinearSolver* solver);

// Robust loss on the landmark observations, with its scale in units of the
// whitened residual (sigma): ceres::HuberLoss, ceres::CauchyLoss.
enum class RobustLoss { kNone, kHuber, kCauchy };
std::string ToString(RobustLoss loss);
bool FromString(std::string_view text, RobustLoss* loss);

// The coordinates in which the solve moves the landmarks of pixel tracks
// (the problem, its covariances and outputs keep nav-frame xyz):
enum class PixelLandmarks {
  kXyz,           // nav-frame position [m]
  kInverseDepth,  // ray and inverse depth in the first camera that sees the
                  // track (inverse_depth_factor.h), written back as xyz
};
std::string ToString(PixelLandmarks landmarks);
bool FromString(std::string_view text, PixelLandmarks* landmarks);

// How a poor initial estimate is improved before the solve (batch_smoother.h):
enum class SmootherInitialization {
  kNone,     // not at all: the solve starts from the dataset's estimate
  kWindows,  // the tilt aligned with the first observations, then growing windows
  kFilter,   // a forward pass of the invariant EKF with the same bias model
             // (pixel tracks: then triangulated again from it); the windows
             // where it does not apply (no prior, or the filter inconsistent)
};
std::string ToString(SmootherInitialization initialization);
bool FromString(std::string_view text, SmootherInitialization* initialization);

// The longest keyframe interval [s] (the longest flight a scenario may describe).
inline constexpr double kMaxKeyframeIntervalS = 1e6;

struct SmootherOptions {
  GaugeMode gauge = GaugeMode::kPrior;
  // Bias model (bias_mode.h; kConstant: one bias block for the flight,
  // kRandomWalk: one per keyframe linked by the random-walk factor, both with
  // dataset.yaml's bias_prior on the first); empty: ResolveBiasMode's rule.
  std::optional<BiasMode> biases;
  // Prior on every landmark, around its first-observation estimate, with
  // dataset.yaml's landmark_prior_var (the paper's 1e9 m^2): off by default.
  bool landmark_prior = false;
  RobustLoss robust_loss = RobustLoss::kNone;
  double robust_scale = 3.0;  // [sigma]
  LinearSolver linear_solver = LinearSolver::kAuto;
  PixelLandmarks pixel_landmarks = PixelLandmarks::kInverseDepth;
  int max_iterations = 100;
  int num_threads = 2;  // of Ceres' residual and Jacobian evaluation, and of the covariances' evaluation
  double function_tolerance = 1e-10;  // |dcost| / cost
  double gradient_tolerance = 1e-12;
  double parameter_tolerance = 1e-10;  // |dx| / (|x| + tolerance)
  // Converged also once a successful step lowers the cost (chi-square / 2)
  // by less than this and by less than 1e-6 of it (batch_smoother.cc).
  double negligible_cost_change = 1e-6;
  // Converged also once the next step is forecast to lower it by less than
  // this and 1e-6 of it: the last undamped step's model error
  // (batch_smoother.cc). A forecast, not a bound: it saves the step that
  // only confirms convergence where the Gauss-Newton decrease at the
  // solution is checked next, as refine's noise rounds do at their
  // tolerance. 0: off.
  double forecast_cost_change = 0.0;
  // Ceres' per-iteration line on stderr.
  bool progress = true;
  // Applied when the initial estimate is poor; the growing windows start at
  // initial_window_s and grow window_growth times longer.
  SmootherInitialization initialization = SmootherInitialization::kFilter;
  // Camera epochs closer than this [s] to the last keyframe are no
  // keyframes; their pixels or landmark observations see the pose the IMU
  // carries forward from it (propagated_reprojection_factor.h,
  // propagated_landmark_factor.h), so every observation stays in the problem
  // and the keyframes, not the epochs, set the cost of the linear algebra.
  // 0: every camera epoch is a keyframe. An epoch that sees a surveyed
  // landmark, or that a position fix attaches to, is always one.
  double keyframe_interval_s = 0.0;  // in [0, kMaxKeyframeIntervalS]
  double initial_window_s = 4.0;
  double window_growth = 4.0;
};

}  // namespace obslam

#endif  // OBSLAM_SOLVER_SMOOTHER_OPTIONS_H_
