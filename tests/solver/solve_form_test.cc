// The solve form (solver/src/solve_form.h) reaches the optimum of the problem
// as posed, whatever fixes the gauge: for every gauge mode and every kind of
// absolute factor, a plain Ceres solve of the posed problem (no gauge block,
// no held directions beyond the posed ones), started from refine's answer,
// finds nothing to improve.

#include <cmath>
#include <string>
#include <vector>

#include <ceres/solver.h>
#include <gtest/gtest.h>

#include "absolute_factor_flights.h"
#include "obslam/solver/nav_state_manifold.h"
#include "obslam/solver/refine.h"

namespace obslam {
namespace {

using testing::AbsoluteFactorCase;
using testing::AllAbsoluteFactorCases;
using testing::kLandmarkPriors;
using testing::MakeAbsoluteFactorDataset;

double Cost(ceres::Problem* problem) {
  double cost = 0.0;
  problem->Evaluate(ceres::Problem::EvaluateOptions(), &cost, nullptr, nullptr, nullptr);
  return cost;
}

class SolveFormStationarity : public ::testing::TestWithParam<AbsoluteFactorCase> {};

TEST_P(SolveFormStationarity, RefinesToTheOptimumOfTheProblemAsPosed) {
  const AbsoluteFactorCase c = GetParam();
  RefineOptions options;
  options.smoother.gauge = c.gauge;
  options.smoother.progress = false;
  options.smoother.landmark_prior = (c.absolute & kLandmarkPriors) != 0;
  options.smoother.biases = c.biases;
  StatusOr<RefineResult> refined = Refine(MakeAbsoluteFactorDataset(c.absolute, 3), options);
  ASSERT_TRUE(refined.ok()) << refined.status().message();
  RefineResult& r = refined.value();
  ASSERT_TRUE(r.solve.converged) << r.solve.termination;
  ASSERT_TRUE(r.covariances.has_value()) << r.covariance_error;
  SmootherProblem& p = *r.problem;

  std::vector<NavStateBlock> before;
  for (int k = 0; k < p.num_keyframes(); ++k) before.push_back(ToBlock(p.State(k)));
  const double cost_before = Cost(&p.problem());

  // The plain solve: Levenberg-Marquardt on the posed problem, tolerances
  // at the rounding floor.
  ceres::Solver::Options o;
  o.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  o.max_num_iterations = 30;
  o.function_tolerance = 1e-15;
  o.gradient_tolerance = 1e-20;
  o.parameter_tolerance = 1e-15;
  o.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(o, &p.problem(), &summary);
  const double cost_after = Cost(&p.problem());
  EXPECT_LE(cost_before - cost_after, 1e-9 * cost_before)
      << c.Name() << ": cost " << cost_before << " -> " << cost_after << "\n" << summary.BriefReport();

  const NavStateManifold full;
  double worst = 0.0;
  int worst_k = 0;
  for (int k = 0; k < p.num_keyframes(); ++k) {
    Eigen::Matrix<double, 9, 1> d;
    const NavStateBlock after = ToBlock(p.State(k));
    full.Minus(after.data(), before[static_cast<std::size_t>(k)].data(), d.data());
    const Eigen::Matrix<double, 9, 9>& P = r.covariances->states[static_cast<std::size_t>(k)];
    for (int i = 0; i < 9; ++i) {
      const double sigma = std::sqrt(std::max(P(i, i), 0.0));
      // Held coordinates (zero variance) must not move at all.
      const double moved = sigma > 0.0 ? std::abs(d[i]) / sigma : std::abs(d[i]) * 1e9;
      if (moved > worst) {
        worst = moved;
        worst_k = k;
      }
    }
  }
  EXPECT_LT(worst, 1e-3) << c.Name() << ": keyframe " << worst_k << " moved by " << worst << " of its std";
}

INSTANTIATE_TEST_SUITE_P(EveryGaugeAndAbsoluteFactor, SolveFormStationarity,
                         ::testing::ValuesIn(AllAbsoluteFactorCases()), testing::AbsoluteFactorCaseName);
INSTANTIATE_TEST_SUITE_P(TiltedGaugeBlock, SolveFormStationarity,
                         ::testing::ValuesIn(testing::BiasedAbsoluteFactorCases()), testing::AbsoluteFactorCaseName);

}  // namespace
}  // namespace obslam
