// The information at a solution (solver/src/information_at_solution.h),
// shared by the covariances, the noise check and refine's last solve: its
// Gauss-Newton decrease against the dense normal equations, its IsAt against
// changed values, and refine's results through it against the same
// quantities computed afresh at the final solution.

#include "information_at_solution.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "crs_matrix_utils.h"
#include "obslam/core/builtin_scenarios.h"
#include "obslam/core/scenario_loader.h"
#include "obslam/core/simulation.h"
#include "obslam/evaluation/benchmark_flights.h"
#include "obslam/solver/batch_smoother.h"
#include "obslam/solver/marginal_covariance.h"
#include "obslam/solver/noise_consistency.h"
#include "obslam/solver/refine.h"
#include "refine_rounds.h"

namespace obslam::internal {
namespace {

// The paper's Section-6 flight cut to 2 s segments, with random-walk biases:
// a few hundred columns, small enough for dense normal equations.
Dataset ShortFlight(std::uint64_t seed) {
  Scenario s = LoadScenario("paper-section-6").value();
  for (auto& seg : s.trajectory.segments) seg.duration_s = 2.0;
  s.imu.accel_bias_random_walk = 0.003;
  s.imu.gyro_bias_random_walk = 1e-4;
  SimulationOptions options;
  options.seed = seed;
  return SimulateDataset(s, options).value().dataset;
}

std::unique_ptr<SmootherProblem> Built(const Dataset& d) {
  SmootherOptions options;
  options.progress = false;
  options.biases = BiasMode::kRandomWalk;
  return SmootherProblem::Build(d, options).value();
}

// The information at p's current values; fails the test when it cannot be
// computed.
std::unique_ptr<InformationAtSolution> At(SmootherProblem* p) {
  StatusOr<std::unique_ptr<InformationAtSolution>> info = InformationAtSolution::Compute(p, 2);
  if (!info.ok()) ADD_FAILURE() << info.status().message();
  return info.ok() ? std::move(info).value() : nullptr;
}

TEST(InformationAtSolution, GaussNewtonDecreaseIsThatOfTheDenseNormalEquations) {
  std::unique_ptr<SmootherProblem> p = Built(ShortFlight(2));
  const std::unique_ptr<InformationAtSolution> start = At(p.get());
  ASSERT_TRUE(start);
  const Eigen::MatrixXd J = testing::ToDense(start->J());
  const Eigen::VectorXd r = Eigen::Map<const Eigen::VectorXd>(start->residuals().data(),
                                                              static_cast<Eigen::Index>(start->residuals().size()));
  const Eigen::VectorXd g = J.transpose() * r;
  const double expected = 0.5 * g.dot((J.transpose() * J).ldlt().solve(g));
  EXPECT_NEAR(start->GaussNewtonDecrease(), expected, 1e-6 * expected);
  EXPECT_DOUBLE_EQ(start->cost(), 0.5 * r.squaredNorm());
  ASSERT_GT(expected, 1.0);  // the dead-reckoned start is far from the optimum

  SmootherOptions options;
  options.progress = false;
  ASSERT_TRUE(Solve(options, p.get()).converged);
  const std::unique_ptr<InformationAtSolution> solved = At(p.get());
  ASSERT_TRUE(solved);
  EXPECT_LT(solved->GaussNewtonDecrease(), 1e-6) << "at the optimum";
}

// A solve that stops because its next step is forecast to lower the cost by
// less than the tolerances (batch_smoother.cc: the last step's model error)
// has its Gauss-Newton decrease below them too, on flights from four draws.
TEST(InformationAtSolution, ASolveStoppedOnItsForecastHasNothingLeftToDo) {
  int forecast_stops = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    for (double negligible : {1e-6, 0.1}) {
      std::unique_ptr<SmootherProblem> p = Built(ShortFlight(seed));
      SmootherOptions options;
      options.progress = false;
      options.negligible_cost_change = negligible;
      options.forecast_cost_change = negligible;
      const SolveReport solve = Solve(options, p.get());
      ASSERT_TRUE(solve.converged) << solve.termination;
      if (solve.termination.find("forecast") == std::string::npos) continue;
      ++forecast_stops;
      const std::unique_ptr<InformationAtSolution> at = At(p.get());
      ASSERT_TRUE(at);
      EXPECT_LT(at->GaussNewtonDecrease(), ConvergedBelow(options, at->cost()))
          << "seed " << seed << ", negligible " << negligible;
    }
  }
  EXPECT_GT(forecast_stops, 0) << "no solve stopped on its forecast: the test saw nothing";
}

// SettledInformation leaves every start a few iterations short of the
// optimum with a Gauss-Newton decrease below the tolerance, by the step from
// the factor alone where that step's model error forecasts the next below it
// and by a solve on otherwise (both seen); from a converged solution it does
// nothing and keeps the information given.
TEST(InformationAtSolution, SettledInformationFinishesBySteppingFromTheFactorOrSolvingOn) {
  RefineOptions options;
  options.smoother.progress = false;
  options.smoother.biases = BiasMode::kRandomWalk;
  int by_step = 0, by_solve = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    for (int iterations : {1, 2, 3}) {
      RefineResult r;
      r.problem = Built(ShortFlight(seed));
      SmootherOptions short_of = options.smoother;
      short_of.max_iterations = iterations;
      r.solve = Solve(short_of, r.problem.get());
      const std::unique_ptr<InformationAtSolution> before = At(r.problem.get());
      ASSERT_TRUE(before);
      if (!(before->GaussNewtonDecrease() >= ConvergedBelow(options.smoother, before->cost()))) continue;
      const int spent = r.solve.iterations;

      StatusOr<std::unique_ptr<InformationAtSolution>> settled = SettledInformation(options, nullptr, &r);
      ASSERT_TRUE(settled.ok()) << settled.status().message();
      EXPECT_TRUE(r.solve.converged) << r.solve.termination;
      const InformationAtSolution& at = *settled.value();
      EXPECT_TRUE(at.IsAt(*r.problem));
      EXPECT_LT(at.GaussNewtonDecrease(), ConvergedBelow(options.smoother, at.cost()))
          << "seed " << seed << ", " << iterations << " iterations";
      if (r.solve.termination.find("taken from its factor") != std::string::npos) {
        EXPECT_EQ(r.solve.iterations, spent + 1);
        ++by_step;
      } else {
        EXPECT_GT(r.solve.iterations, spent + 1) << r.solve.termination;
        ++by_solve;
      }

      const int done = r.solve.iterations;
      const InformationAtSolution* given = settled.value().get();
      StatusOr<std::unique_ptr<InformationAtSolution>> again =
          SettledInformation(options, std::move(settled).value(), &r);
      ASSERT_TRUE(again.ok()) << again.status().message();
      EXPECT_EQ(r.solve.iterations, done) << "a converged solution is not solved again";
      EXPECT_EQ(again.value().get(), given) << "the information given is kept";
    }
  }
  EXPECT_GT(by_step, 0) << "no start was finished by the factor's step";
  EXPECT_GT(by_solve, 0) << "no start needed a solve on";
}

// The step taken from the factor lowers the cost by what it predicts, near
// a solution (one iteration from the filter's start), and the next step's
// decrease is far smaller; Restore puts back every value bit for bit.
TEST(InformationAtSolution, TheGaussNewtonStepLowersTheCostAsPredictedAndRestoreUndoesIt) {
  std::unique_ptr<SmootherProblem> p = Built(ShortFlight(5));
  SmootherOptions one_step;
  one_step.progress = false;
  one_step.max_iterations = 1;
  Solve(one_step, p.get());
  const std::unique_ptr<InformationAtSolution> at = At(p.get());
  ASSERT_TRUE(at);
  const double predicted = at->GaussNewtonDecrease();
  ASSERT_GT(predicted, 1e-3) << "one iteration leaves a step to take";

  std::unique_ptr<SmootherProblem> other = Built(ShortFlight(5));
  EXPECT_FALSE(at->TakeGaussNewtonStep(other.get()).ok()) << "only for its own problem";
  StatusOr<double> cost = at->TakeGaussNewtonStep(p.get());
  ASSERT_TRUE(cost.ok()) << cost.status().message();
  EXPECT_FALSE(at->IsAt(*p));
  double evaluated = 0.0;
  p->problem().Evaluate(ceres::Problem::EvaluateOptions(), &evaluated, nullptr, nullptr, nullptr);
  EXPECT_NEAR(cost.value(), evaluated, 1e-9 * evaluated) << "the cost of the problem as posed, moved by the step";
  EXPECT_NEAR(at->cost() - cost.value(), predicted, 0.05 * predicted);
  const std::unique_ptr<InformationAtSolution> next = At(p.get());
  ASSERT_TRUE(next);
  EXPECT_LT(next->GaussNewtonDecrease(), 1e-2 * predicted);

  EXPECT_FALSE(at->TakeGaussNewtonStep(p.get()).ok()) << "no second step from a stale factor";
  EXPECT_FALSE(at->Restore(other.get()));
  ASSERT_TRUE(at->Restore(p.get()));
  EXPECT_TRUE(at->IsAt(*p));
}

// FitNoise's redundancies, m_g - tr(J_g A^{-1} J_g^T) per noise group g,
// against the dense inverse of A = J^T J, on a stereo flight with frames
// between its keyframes (the propagated pixels in the camera group); with two
// tracks' pixels left out, their rows in no group.
TEST(InformationAtSolution, FitNoiseHasEachGroupsDenseRedundancy) {
  std::string yaml = evaluation::SwervePixelScenarioYaml(true);
  for (std::size_t at = yaml.find("{duration: 4,"); at != std::string::npos; at = yaml.find("{duration: 4,", at)) {
    yaml.replace(at, 13, "{duration: 2,");  // 6 s: a few hundred columns
  }
  SimulationOptions sim;
  sim.seed = 8;
  const Dataset d = SimulateDataset(LoadScenarioFromString(yaml, "pixels.yaml").value(), sim).value().dataset;
  SmootherOptions options;
  options.progress = false;
  options.keyframe_interval_s = 0.35;
  std::unique_ptr<SmootherProblem> p = SmootherProblem::Build(d, options).value();
  ASSERT_FALSE(p->frames().empty());
  ASSERT_TRUE(Solve(options, p.get()).converged);
  const std::unique_ptr<InformationAtSolution> info = At(p.get());
  ASSERT_TRUE(info);
  const Eigen::MatrixXd J = testing::ToDense(info->J());
  ASSERT_LT(J.cols(), 3000) << "dense inverse";
  const Eigen::MatrixXd A_inv = (J.transpose() * J).ldlt().solve(Eigen::MatrixXd::Identity(J.cols(), J.cols()));
  const std::set<int> excluded = {0, p->num_landmarks() / 2};

  std::map<NoiseGroup, double> expected;
  int row = 0;
  for (FactorKind kind : kAllFactorKinds) {
    for (ceres::ResidualBlockId id : info->form().factors[static_cast<std::size_t>(kind)]) {
      const int m = info->form().problem.GetCostFunctionForResidualBlock(id)->num_residuals();
      std::vector<double*> blocks;
      info->form().problem.GetParameterBlocksForResidualBlock(id, &blocks);
      const bool left_out = GroupOf(kind) == NoiseGroup::kCamera &&
                            std::any_of(blocks.begin(), blocks.end(), [&](double* b) {
                              return excluded.count(p->LandmarkOf(b)) > 0;
                            });
      if (!left_out) {
        const Eigen::MatrixXd J_b = J.middleRows(row, m);
        expected[GroupOf(kind)] += m - (J_b * A_inv * J_b.transpose()).trace();
      }
      row += m;
    }
  }
  const NoiseConsistency fit = FitNoise(*p, *info, excluded);
  ASSERT_EQ(fit.groups.size(), expected.size());
  for (const NoiseGroupFit& g : fit.groups) {
    EXPECT_NEAR(g.redundancy, expected.at(g.group), 1e-6 * g.residuals) << ToString(g.group);
  }
}

TEST(InformationAtSolution, IsAtOnlyTheProblemAndValuesItWasComputedFor) {
  const Dataset d = ShortFlight(3);
  std::unique_ptr<SmootherProblem> p = Built(d);
  const std::unique_ptr<InformationAtSolution> info = At(p.get());
  ASSERT_TRUE(info);
  EXPECT_TRUE(info->IsAt(*p));
  double* m = p->landmark_block(0);
  const double kept = m[2];
  m[2] = std::nextafter(kept, 1e300);
  EXPECT_FALSE(info->IsAt(*p)) << "one unit in the last place moved";
  m[2] = kept;
  EXPECT_TRUE(info->IsAt(*p));
  const std::unique_ptr<SmootherProblem> other = Built(d);
  EXPECT_FALSE(info->IsAt(*other)) << "the same values in another problem";
}

// Refine factors its solution once for the last solve's convergence test,
// the covariances and the noise check: the test ends the run without a last
// Ceres solve (termination says so), each result equals the one computed
// afresh at refine's final solution, and the final cost is that of a refine
// that polishes without the test, to the final tolerances.
TEST(InformationAtSolution, RefineResultsAreThoseAtTheFinalSolution) {
  const Dataset d = ShortFlight(4);
  for (NoiseModel model : {NoiseModel::kStated, NoiseModel::kEstimated}) {
    RefineOptions options;
    options.smoother.progress = false;
    options.smoother.biases = BiasMode::kRandomWalk;
    options.noise_model = model;
    StatusOr<RefineResult> shared = Refine(d, options);
    ASSERT_TRUE(shared.ok()) << shared.status().message();
    RefineResult& r = shared.value();
    ASSERT_TRUE(r.covariances && r.noise);
    EXPECT_EQ(r.solve.termination.rfind("CONVERGENCE: the Gauss-Newton step from the solution", 0), 0u)
        << r.solve.termination;
    const MarginalCovariances fresh = ComputeMarginalCovariances(r.problem.get()).value();
    ASSERT_EQ(fresh.states.size(), r.covariances->states.size());
    for (std::size_t k = 0; k < fresh.states.size(); ++k) {
      ASSERT_LT((r.covariances->states[k] - fresh.states[k]).norm(), 1e-12 * fresh.states[k].norm()) << k;
    }
    const NoiseConsistency fit = ComputeNoiseConsistency(r.problem.get()).value();
    for (const NoiseGroupFit& g : fit.groups) {
      EXPECT_NEAR(r.noise->Find(g.group)->redundancy, g.redundancy, 1e-9 * g.redundancy) << ToString(g.group);
      EXPECT_EQ(r.noise->Find(g.group)->chi_square, g.chi_square) << ToString(g.group);
    }

    RefineOptions polished = options;
    polished.covariance = false;
    polished.noise_check = false;
    polished.noise_model = NoiseModel::kStated;  // no factorization before the last solve
    Dataset weighted = d;
    for (const auto& [group, scale] : r.noise_scales) ScaleNoise(group, scale, &weighted);
    StatusOr<RefineResult> reference = Refine(weighted, polished);
    ASSERT_TRUE(reference.ok()) << reference.status().message();
    EXPECT_EQ(reference.value().solve.termination.find("Gauss-Newton"), std::string::npos)
        << "the reference polishes with Ceres: " << reference.value().solve.termination;
    // The test stops where the next step would lower the cost by less than
    // the tolerances; the polish where a step did.
    const double cost = reference.value().solve.final_cost;
    EXPECT_NEAR(r.solve.final_cost, cost,
                1e-9 * cost + std::max(options.smoother.negligible_cost_change,
                                       options.smoother.function_tolerance * cost))
        << ToString(model);
  }
}

}  // namespace
}  // namespace obslam::internal
