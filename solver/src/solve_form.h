#ifndef OBSLAM_SOLVER_SRC_SOLVE_FORM_H_
#define OBSLAM_SOLVER_SRC_SOLVE_FORM_H_

// The smoother's problem as Ceres solves it and as its covariance is computed,
// sharing the parameter memory of the problem as posed (smoother_problem.h).
//
// The data fix the shape of the solution but not its gauge
// (gauge_transform.h): in the as-posed prior gauge the gauge directions are
// held only by the prior (information ~1) against IMU factors of information
// ~1e12, which leaves the normal equations too ill-conditioned to converge
// or to invert. So the first keyframe's position and yaw are held and, with a
// prior, the gauge becomes the explicit 4-dim block g seen by the prior and
// the absolute factors alone. After solving, G(g) is applied to the states and
// landmarks (the same optimum). In the free gauge without absolute factors the
// first position and yaw are held as well (the solution is then expressed in
// the gauge of the initial estimate).

#include <array>
#include <memory>
#include <vector>

#include <ceres/cost_function.h>
#include <ceres/problem.h>

#include "obslam/solver/nav_state_manifold.h"
#include "obslam/solver/smoother_problem.h"

namespace obslam::internal {

struct SolveForm {
  ceres::Problem problem;
  std::vector<std::unique_ptr<ceres::CostFunction>> wrappers;
  std::unique_ptr<NavStateManifold> held_first;  // set when x_0's gauge is held
  double gauge[4] = {0.0, 0.0, 0.0, 0.0};
  bool with_gauge_block = false;

  SolveForm();
};

// With keyframe_limit >= 0, only the residuals among keyframes below it (and
// landmarks first seen there) are included: a window of the flight for the
// progressive initialisation.
void BuildSolveForm(SmootherProblem* p, SolveForm* form, int keyframe_limit = -1);

// Moves the solution by G(g): every state, every estimated landmark.
void ApplyGauge(const double* g, SmootherProblem* p);

}  // namespace obslam::internal

#endif  // OBSLAM_SOLVER_SRC_SOLVE_FORM_H_
