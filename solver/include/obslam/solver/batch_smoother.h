#ifndef OBSLAM_SOLVER_BATCH_SMOOTHER_H_
#define OBSLAM_SOLVER_BATCH_SMOOTHER_H_

// Solving the smoother's problem (smoother_problem.h) with Ceres'
// Levenberg-Marquardt: SuiteSparse, either the Schur complement with the
// landmarks eliminated first or sparse normal Cholesky, multi-threaded, with
// one progress line per iteration on stderr. When the initial estimate is
// poor (mean whitened residual above 5 sigma), the tilt is first aligned with
// the landmark observations in closed form and the flight solved in sliding
// windows from its start (progressive initialisation), so that a bad initial
// attitude does not leave the solver kilometres from the optimum. The problem is solved in its
// solve form (solve_form.h): the optimum of the problem as posed, reached
// without its ill-conditioning in the gauge directions.

#include <string>
#include <vector>

#include "obslam/core/status.h"
#include "obslam/solver/smoother_options.h"
#include "obslam/solver/smoother_problem.h"

namespace obslam {

struct SolveReport {
  bool converged = false;      // Ceres' tolerances met, or a negligible cost change
  std::string termination;     // Ceres' termination type and message
  int iterations = 0;
  double initial_cost = 0.0;
  double final_cost = 0.0;
  int parameters = 0;          // tangent dimension of the free blocks
  int residuals = 0;
  std::string linear_solver;   // as Ceres names it, with its ordering
  // Wall time [s]: total (with the initialisation), the progressive
  // initialisation, then the final solve's residual and Jacobian evaluation
  // and linear solves.
  double total_s = 0.0;
  double initialization_s = 0.0;
  int initialization_iterations = 0;
  // How the initial estimate was improved before the solve: kNone when it
  // was close enough (or the options said so), else kFilter
  // (filter_initialization.h) or kWindows (alignment and growing windows).
  SmootherInitialization initialization = SmootherInitialization::kNone;
  // What the initialisation did, or why the filter was not used: "initialised
  // by the invariant EKF (biases random_walk, one pixel track in 4, a second
  // pass from the first's biases, mean NIS 2.17, 1.1 s)", "windows: ...";
  // empty when the start was kept.
  std::string initialization_note;
  bool aligned = false;  // tilt and velocity aligned with the landmarks first
  std::vector<std::string> warnings;  // the initialisation's (the filter's start not aligned, ...)
  double evaluation_s = 0.0;
  double linear_solver_s = 0.0;
  std::string brief;           // Ceres' BriefReport
};

SolveReport Solve(const SmootherOptions& options, SmootherProblem* problem);

}  // namespace obslam

#endif  // OBSLAM_SOLVER_BATCH_SMOOTHER_H_
