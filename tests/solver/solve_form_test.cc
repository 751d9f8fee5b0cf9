// The solve form (solver/src/solve_form.h) reaches the optimum of the problem
// as posed, whatever fixes the gauge and whatever coordinates the pixel
// landmarks are solved in: for every gauge mode and every kind of absolute
// factor, and for inverse-depth landmarks, a plain Ceres solve of the posed
// problem (no gauge block, no held directions beyond the posed ones, xyz
// landmarks), started from refine's answer, finds nothing to improve.

#include <cmath>
#include <string>
#include <vector>

#include <ceres/solver.h>
#include <gtest/gtest.h>

#include "absolute_factor_flights.h"
#include "obslam/core/scenario_loader.h"
#include "obslam/core/simulation.h"
#include "obslam/evaluation/benchmark_flights.h"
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

// The plain solve: Levenberg-Marquardt on the posed problem, tolerances at
// the rounding floor.
ceres::Solver::Summary PlainSolve(ceres::Problem* problem, ceres::LinearSolverType solver) {
  ceres::Solver::Options o;
  o.linear_solver_type = solver;
  o.max_num_iterations = 30;
  o.function_tolerance = 1e-15;
  o.gradient_tolerance = 1e-20;
  o.parameter_tolerance = 1e-15;
  o.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(o, problem, &summary);
  return summary;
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

  const ceres::Solver::Summary summary = PlainSolve(&p.problem(), ceres::SPARSE_NORMAL_CHOLESKY);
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

// Refine of d in xyz and in inverse depth (keyframes `interval` apart):
// both converge, to the same cost, and a plain Ceres solve of the xyz problem
// from the inverse-depth answer finds nothing to improve. Returns the
// inverse-depth result.
RefineResult ExpectInverseDepthReachesTheXyzOptimum(const Dataset& d, double interval, const std::string& what) {
  RefineOptions options;
  options.smoother.progress = false;
  options.smoother.keyframe_interval_s = interval;
  options.noise_model = NoiseModel::kStated;
  options.covariance = false;
  options.smoother.pixel_landmarks = PixelLandmarks::kXyz;
  StatusOr<RefineResult> xyz = Refine(d, options);
  options.smoother.pixel_landmarks = PixelLandmarks::kInverseDepth;
  StatusOr<RefineResult> inverse = Refine(d, options);
  EXPECT_TRUE(xyz.ok() && inverse.ok()) << what;
  if (!xyz.ok() || !inverse.ok()) return {};
  EXPECT_TRUE(xyz.value().solve.converged && inverse.value().solve.converged) << what;
  SmootherProblem& p = *inverse.value().problem;
  const double cost_before = Cost(&p.problem());
  EXPECT_NEAR(cost_before, Cost(&xyz.value().problem->problem()), 1e-8 * cost_before) << what;
  const ceres::Solver::Summary summary = PlainSolve(&p.problem(), ceres::SPARSE_SCHUR);
  EXPECT_LE(cost_before - Cost(&p.problem()), 1e-9 * cost_before) << what << "\n" << summary.BriefReport();
  return std::move(inverse).value();
}

// Pixel-track landmarks solved in inverse depth (inverse_depth_factor.h)
// reach the optimum of the problem as posed in xyz.
TEST(SolveFormInverseDepth, ReachesTheXyzOptimumStereoAndMonocular) {
  for (const bool stereo : {true, false}) {
    const Scenario s =
        LoadScenarioFromString(evaluation::SwervePixelScenarioYaml(stereo), "pixels.yaml").value();
    SimulationOptions sim;
    sim.exact_initial = true;
    sim.seed = 5;
    ExpectInverseDepthReachesTheXyzOptimum(SimulateDataset(s, sim).value().dataset, 0.0,
                                           stereo ? "stereo" : "monocular");
  }
}

// The same with keyframes 0.35 s apart (the frames' pixels propagated from
// their keyframes, in inverse depth as well) and random-walk biases (the
// tilted gauge block wraps the propagated factors).
TEST(SolveFormInverseDepth, ReachesTheXyzOptimumWithFramesBetweenKeyframes) {
  std::string yaml = evaluation::SwervePixelScenarioYaml(true);
  const std::string imu = "accel_noise: 0.01, gyro_noise_deg_s: 0.05";
  yaml.replace(yaml.find(imu), imu.size(),
               imu + ", accel_bias_random_walk: 0.002, gyro_bias_random_walk_deg_s: 0.001");
  SimulationOptions sim;
  sim.seed = 6;
  const Dataset d = SimulateDataset(LoadScenarioFromString(yaml, "pixels.yaml").value(), sim).value().dataset;
  const RefineResult r = ExpectInverseDepthReachesTheXyzOptimum(d, 0.35, "keyframes 0.35 s apart");
  ASSERT_NE(r.problem, nullptr);
  EXPECT_EQ(r.problem->bias_mode(), BiasMode::kRandomWalk);
  EXPECT_GT(r.problem->factors(FactorKind::kPropagatedObservation).size(), r.problem->factors(FactorKind::kLandmark).size());
}

// Relative positions with keyframes 0.25 s apart and random-walk biases
// (the dense room flight): the tilted gauge block wraps the propagated
// landmark factors, which see gravity, so the solve's solution is the optimum
// of the problem as posed: a plain solve from it finds nothing to lower.
TEST(SolveForm, RelativePositionsBetweenKeyframesReachTheOptimumOfTheProblemAsPosed) {
  // A start drawn from a prior of 6 degrees in attitude: the solution's tilt
  // lies in the gauge block, which the propagated factors must see.
  std::string yaml = evaluation::DenseRoomScenarioYaml(8.0, 150, 20.0);
  const std::string attitude = "attitude_var: 1.0e-4";
  yaml.replace(yaml.find(attitude), attitude.size(), "attitude_var: 1.0e-2");
  SimulationOptions sim;
  sim.seed = 7;
  const Scenario s = LoadScenarioFromString(yaml, "dense.yaml").value();
  // One solve from the dead-reckoned start (no initialisation, no rounds),
  // so that the solution's tilt is the gauge block's.
  SmootherOptions options;
  options.progress = false;
  options.keyframe_interval_s = 0.25;
  options.initialization = SmootherInitialization::kNone;
  std::unique_ptr<SmootherProblem> p = SmootherProblem::Build(SimulateDataset(s, sim).value().dataset, options).value();
  ASSERT_EQ(p->bias_mode(), BiasMode::kRandomWalk);
  ASSERT_GT(p->factors(FactorKind::kPropagatedObservation).size(), 0u);
  const SolveReport solved = Solve(options, p.get());
  ASSERT_TRUE(solved.converged) << solved.termination;
  const double cost_before = Cost(&p->problem());
  const ceres::Solver::Summary summary = PlainSolve(&p->problem(), ceres::SPARSE_NORMAL_CHOLESKY);
  const double cost_after = Cost(&p->problem());
  EXPECT_LE(cost_before - cost_after, 1e-9 * cost_before)
      << "cost " << cost_before << " -> " << cost_after << "\n" << summary.BriefReport();
}

}  // namespace
}  // namespace obslam
