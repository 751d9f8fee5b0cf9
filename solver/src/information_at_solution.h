#ifndef OBSLAM_SOLVER_SRC_INFORMATION_AT_SOLUTION_H_
#define OBSLAM_SOLVER_SRC_INFORMATION_AT_SOLUTION_H_

// The smoother's information A = J^T J at one point, in the solve form
// (solve_form.h), factored once for everything that needs A^{-1} there: the
// marginal covariances (marginal_covariance.h), the noise variance factors
// (noise_consistency.h) and refine's test whether a solve has left anything
// to do (the Gauss-Newton decrease, which needs the factor only; the
// selected inverse is computed on first use), and that step when it has.
// refine computes it at each noise round's solution and at the final one,
// and uses it while the parameters stay where it was computed.
//
// Columns: the free parameter blocks of the solve form in the order states,
// biases, gauge block, landmarks (Layout). Rows: the residual blocks kind
// after kind (factor_kind.h), the order the noise fit reads them in. The
// solve form holds landmarks in xyz; the Gauss-Newton decrease does not
// depend on the coordinates (refine's solves move pixel-track landmarks in
// inverse depth).
//
// Invariant: J, residuals and S are those of `problem` at the parameter
// values it had when Compute ran; IsAt says whether that still holds. It
// refers to the problem's parameter blocks and factors: it must not outlive
// the problem.

#include <memory>
#include <set>
#include <vector>

#include <ceres/crs_matrix.h>
#include <ceres/problem.h>

#include "obslam/core/status.h"
#include "obslam/solver/marginal_covariance.h"
#include "obslam/solver/noise_consistency.h"
#include "obslam/solver/smoother_problem.h"
#include "selected_inverse.h"
#include "solve_form.h"

namespace obslam::internal {

// The solve form's Jacobian columns, block by block (states, biases, gauge,
// landmarks), and each item's columns in its full tangent (-1 for a held
// coordinate: x_0's position and yaw, or its whole attitude with a tilted
// gauge block; a held bias; a surveyed landmark).
struct Layout {
  std::vector<double*> blocks;
  int columns = 0;
  std::vector<std::vector<int>> state, bias, landmark;
  std::vector<int> gauge;  // the gauge block's tangent columns (empty without it)
};

class InformationAtSolution {
 public:
  // Fails when the problem cannot be evaluated, or A does not factor even
  // with the largest shift (selected_inverse.h: ComputeWithSmallestShift).
  static StatusOr<std::unique_ptr<InformationAtSolution>> Compute(SmootherProblem* problem, int num_threads);

  InformationAtSolution(const InformationAtSolution&) = delete;
  InformationAtSolution& operator=(const InformationAtSolution&) = delete;

  // Whether `problem` is the one this was computed for, with the same
  // parameter and residual blocks, every parameter at the same value (bit
  // for bit).
  bool IsAt(const SmootherProblem& problem) const;

  const SolveForm& form() const { return *form_; }
  const Layout& layout() const { return layout_; }
  const ceres::CRSMatrix& J() const { return J_; }
  const std::vector<double>& residuals() const { return residuals_; }
  const SelectedInverse& S() const { return *S_; }
  // The shift of the column-scaled A that factored (0: none).
  double shift() const { return shift_; }
  // Ceres' cost (chi-square / 2 through the robust losses), and the decrease
  // of it that the Gauss-Newton step from here predicts, g^T A^{-1} g / 2
  // with g = J^T r (r, J: Ceres' loss-corrected residuals and Jacobian, the
  // model its steps minimise). Ceres' LM step at the smoother's initial
  // radius (1e20) is that step, so below the final tolerance
  // (SmootherOptions::negligible_cost_change) another solve would stop at its
  // first step. Infinity with a shift (A + beta I understates it).
  double cost() const { return cost_; }
  double GaussNewtonDecrease() const;
  // Takes that step, delta = -A^{-1} g, in place: every free parameter block
  // of the solve form moved by its part of delta through its manifold, then
  // the solution written to `problem` (solve_form.h: ApplyGauge). Returns
  // the cost there (as cost()); this information then no longer holds there
  // (IsAt is false). Fails, with `problem` as it was, when this does not
  // hold at `problem` (IsAt), with a shift (no Gauss-Newton step), or when
  // the cost at the step cannot be evaluated.
  StatusOr<double> TakeGaussNewtonStep(SmootherProblem* problem);
  // Writes the parameter values this was computed at back to `problem` (and
  // g = 0 to the solve form's gauge block); false, writing nothing, when
  // `problem` is not the one it was computed for or its blocks changed.
  bool Restore(SmootherProblem* problem);
  // The time Compute took: evaluation and factorization (the selected
  // inverse is timed by its first user).
  double seconds() const { return seconds_; }

 private:
  InformationAtSolution() = default;
  Eigen::VectorXd Gradient() const;  // g = J^T r

  const SmootherProblem* problem_ = nullptr;
  int parameter_blocks_ = 0, residual_blocks_ = 0;  // the problem's
  std::vector<double> values_;  // the problem's parameter blocks, in its order
  std::unique_ptr<SolveForm> form_;
  Layout layout_;
  ceres::CRSMatrix J_;
  std::vector<double> residuals_;
  std::unique_ptr<SelectedInverse> S_;
  double shift_ = 0.0;
  double cost_ = 0.0;
  double seconds_ = 0.0;
};

// What the information gives, defined next to their public entry points
// (ComputeNoiseConsistency, ComputeMarginalCovariances), which compute it
// first; `p` is the problem `info` was computed for.
NoiseConsistency FitNoise(const SmootherProblem& p, const InformationAtSolution& info, const std::set<int>& excluded);
StatusOr<MarginalCovariances> MarginalCovariancesAt(SmootherProblem* p, const InformationAtSolution& info,
                                                    const CrossCovarianceOptions& options, NoiseConsistency* noise);

}  // namespace obslam::internal

#endif  // OBSLAM_SOLVER_SRC_INFORMATION_AT_SOLUTION_H_
