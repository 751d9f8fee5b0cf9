#ifndef OBSLAM_SOLVER_SRC_SOLVE_FORM_H_
#define OBSLAM_SOLVER_SRC_SOLVE_FORM_H_

// The smoother's problem as Ceres solves it and as its covariance is computed,
// sharing the parameter memory of the problem as posed (smoother_problem.h).
//
// The relative factors fix the shape of the solution but not its gauge
// (yaw_translation.h, factor_kind.h): in the prior gauge the gauge directions
// are held only by the prior (information ~1) against IMU factors of
// information ~1e12, which leaves the normal equations too ill-conditioned to
// converge or to invert. So, in the prior and free gauges, the first
// keyframe's kGaugeHeldDirections (position and yaw) are held, and the world
// is the shape moved by an explicit gauge block g (gauge_block.h), seen
// through GaugeTransformedCost by every absolute factor and, without the
// tilt below, by nothing else:
//   x = G(g) x_shape,  r_relative(x) = r_relative(x_shape),
//   r_absolute(x) = r_absolute(G(g) x_shape),
// the same problem in other coordinates, with the same optimum. After solving,
// ApplyGauge moves every state and estimated landmark by G(g).
//
// With IMU biases estimated, x_0's roll and pitch are held as well and g has
// the tilt (size 6), which moves the accelerometer biases too: the IMU
// factors, the observations of frames between keyframes (propagated from
// their keyframe through gravity and the biases) and the bias prior see g as
// well (gauge_block.h), the first two through gravity alone
// (tilted_gravity_cost.h), the bias prior through GaugeTransformedCost. At
// constant attitude the tilt trades against the accelerometer bias, and this
// way that near-null valley is a plane of the solver's coordinates, seen by the weak
// priors only, instead of a sphere through every position and the bias.
//
// The absolute factors may leave part of the gauge unfixed (one surveyed
// landmark: yaw about it; one position fix: yaw): the directions of (t, theta)
// along which their Jacobian J_g = d r_absolute / d g vanishes (eigenvalues
// of the column-scaled J_g^T J_g below kUnseenGauge of the largest) are held
// at g = 0, i.e. at the gauge of the initial estimate, by a manifold on g.
// Without any absolute factor all four are (the free gauge). The tilt is
// never held: gravity fixes it. `unfixed_gauge` holds the basis of the held
// directions in g coordinates; marginal_covariance.h projects them out.
// The fixed gauge holds x_0's position and yaw in the problem as posed, which
// is then solved as it is.
//
// With inverse depth (SmootherOptions::pixel_landmarks), each estimated
// landmark that only pixel tracks see is solved as lambda of
// inverse_depth_factor.h, anchored in the earliest keyframe (of the window)
// that sees it and the camera that does; landmarks behind their anchor
// camera, and those seen from frames between keyframes only (no keyframe
// camera to anchor in), stay xyz. Its reprojection factors, those of frames
// too (propagated_inverse_depth_factor.h), are replaced by the inverse-depth
// ones (the same residuals: the same problem in other coordinates);
// ApplyGauge writes the landmark back as xyz, with rho at least
// kMinInverseDepth.

#include <array>
#include <memory>
#include <vector>

#include <ceres/cost_function.h>
#include <ceres/manifold.h>
#include <ceres/problem.h>
#include <Eigen/Core>

#include "obslam/core/pinhole_camera.h"
#include "obslam/solver/factor_kind.h"
#include "obslam/solver/gauge_block.h"
#include "obslam/solver/inverse_depth_factor.h"
#include "obslam/solver/nav_state_manifold.h"
#include "obslam/solver/smoother_options.h"
#include "obslam/solver/smoother_problem.h"

namespace obslam::internal {

// Relative eigenvalue of J_g^T J_g below which a gauge direction counts as
// unseen by the absolute factors (exactly unseen ones sit at ~1e-16).
inline constexpr double kUnseenGauge = 1e-12;

// [1/m]: 1,000 km, the farthest a landmark is written back.
inline constexpr double kMinInverseDepth = 1e-6;

// A landmark solved in inverse depth: its anchor and lambda.
struct InverseDepthLandmark {
  int anchor = -1;  // keyframe; -1: the landmark is solved in xyz
  const PinholeCamera* camera = nullptr;  // that of the anchor's reprojection factor (the problem's)
  std::array<double, kInverseDepthSize> lambda = {0.0, 0.0, 0.0};
};

struct SolveForm {
  ceres::Problem problem;
  std::vector<std::unique_ptr<ceres::CostFunction>> wrappers;
  // The residual blocks of each kind (factor_kind.h), as SmootherProblem's.
  std::array<std::vector<ceres::ResidualBlockId>, kAllFactorKinds.size()> factors;
  std::unique_ptr<NavStateManifold> held_first;    // set when x_0's gauge is held here
  std::unique_ptr<ceres::Manifold> gauge_manifold;  // set when part of g is held
  double gauge[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  GaugeBlockSpec gauge_spec;  // size 4, or 6 with the tilt; centre x_0's position
  TiltBiasShift bias_shift;  // used with the tilt
  bool with_gauge_block = false;
  // Orthonormal basis (gauge_spec.size x r) of the gauge directions nothing fixes,
  // in g coordinates (t_x, t_y, t_z, theta[, tau_x, tau_y]); empty in the
  // fixed gauge.
  Eigen::MatrixXd unfixed_gauge = Eigen::MatrixXd(4, 0);
  // Per landmark slot of the problem; empty without inverse depth. Sized
  // once: the lambda arrays are parameter blocks.
  std::vector<InverseDepthLandmark> inverse_depth;
  bool IsInverseDepth(const double* block) const;

  SolveForm();
};

// With keyframe_limit >= 0, only the residuals among keyframes below it (and
// landmarks first seen there) are included: a window of the flight for the
// progressive initialisation.
void BuildSolveForm(SmootherProblem* p, SolveForm* form, int keyframe_limit = -1,
                    PixelLandmarks landmarks = PixelLandmarks::kXyz);

// Writes the solution to the problem: the landmarks solved in inverse depth
// as xyz, then moves it by G(g): every state, every estimated landmark, and
// with the tilt every bias; then resets g to 0.
void ApplyGauge(SolveForm* form, SmootherProblem* p);

}  // namespace obslam::internal

#endif  // OBSLAM_SOLVER_SRC_SOLVE_FORM_H_
