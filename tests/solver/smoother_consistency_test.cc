// Statistical and real-data bars of the smoother: Monte-Carlo NEES inside the
// 95% chi-square bounds, accuracy against the INS alone, and the real EuRoC
// IMU with simulated landmarks.

#include <cmath>
#include <filesystem>
#include <optional>

#include <gtest/gtest.h>

#include "obslam/core/builtin_scenarios.h"
#include "obslam/core/chi_square.h"
#include "obslam/core/scenario_loader.h"
#include "obslam/core/simulation.h"
#include "obslam/core/trajectory_evaluation.h"
#include "obslam/core/so3.h"
#include "obslam/core/strapdown_ins.h"
#include "obslam/solver/refine.h"
#include "test_utils.h"

namespace obslam {
namespace {

TEST(SmootherConsistency, MonteCarloNeesInsideTheChiSquareBounds) {
  // The paper's Section-6 flight shortened to 2 x 10 s, 50 seeds: every run's
  // dataset draws the initial estimate from the prior and noisy readings. The
  // attitude prior is 1.8 deg instead of the paper's 17 deg: yaw is a gauge
  // fixed only by that prior, and a yaw error of 30 deg or more (the paper's
  // prior draws them) bends the nav-frame velocity error off the straight
  // line u x v that any first-order covariance describes, so the NEES would
  // measure the linearisation, not the smoother.
  Scenario s = LoadScenario("paper-section-6").value();
  for (auto& seg : s.trajectory.segments) seg.duration_s = 10.0;
  s.prior->attitude_var = 1e-3;
  const int runs = 50;
  const std::vector<double> times_s = {2.0, 10.0, 19.96};
  std::vector<Eigen::Vector3d> nees(times_s.size(), Eigen::Vector3d::Zero());  // p, v, psi
  double smoother_sq = 0.0, ins_sq = 0.0;
  int samples = 0;
  for (int run = 0; run < runs; ++run) {
    SimulationOptions sim_options;
    sim_options.seed = static_cast<std::uint64_t>(1000 + run);
    const SimulatedDataset sim = SimulateDataset(s, sim_options).value();
    RefineOptions options;
    options.smoother.progress = false;
    const RefineResult r = Refine(sim.dataset, options).value();
    ASSERT_TRUE(r.solve.converged) << "run " << run << ": " << r.solve.termination;
    ASSERT_TRUE(r.covariances.has_value()) << r.covariance_error;
    const SmootherProblem& p = *r.problem;
    const GroundTruth truth = GroundTruth::FromDataset(sim.dataset).value();
    const InsTrajectory ins = Mechanize(sim.dataset.config.initial, sim.dataset.imu, GravityNav(9.81));
    for (std::size_t i = 0; i < times_s.size(); ++i) {
      const TimeNs t = FromSeconds(times_s[i]);
      int k = 0;
      while (p.keyframe_time(k) < t) ++k;
      const NavState x = p.State(k), x_true = truth.At(p.keyframe_time(k));
      const Eigen::Matrix<double, 9, 1> e = NavErrorState(x_true, x);
      const Eigen::Matrix<double, 9, 9>& P = r.covariances->states[static_cast<std::size_t>(k)];
      for (int b = 0; b < 3; ++b) {
        const Eigen::Vector3d eb = e.segment<3>(3 * b);
        nees[i][b] += eb.dot(P.block<3, 3>(3 * b, 3 * b).ldlt().solve(eb)) / runs;
      }
    }
    for (int k = 0; k < p.num_keyframes(); k += 25) {
      const TimeNs t = p.keyframe_time(k);
      smoother_sq += (p.State(k).p_n - truth.At(t).p_n).squaredNorm();
      ins_sq += (StateAt(ins, sim.dataset.imu, t, GravityNav(9.81)).p_n - truth.At(t).p_n).squaredNorm();
      ++samples;
    }
  }
  const auto [lo, hi] = MeanChiSquareInterval(3, runs);
  for (std::size_t i = 0; i < times_s.size(); ++i) {
    for (int b = 0; b < 3; ++b) {
      EXPECT_GT(nees[i][b], lo) << "block " << b << " at " << times_s[i] << " s";
      EXPECT_LT(nees[i][b], hi) << "block " << b << " at " << times_s[i] << " s";
    }
  }
  const double smoother_rmse = std::sqrt(smoother_sq / samples), ins_rmse = std::sqrt(ins_sq / samples);
  std::printf("NEES (p, v, psi) at %.0f s: %.2f %.2f %.2f (95%% bounds %.2f..%.2f); position RMSE smoother %.2f m, INS alone %.1f m\n",
              times_s.back(), nees.back()[0], nees.back()[1], nees.back()[2], lo, hi, smoother_rmse, ins_rmse);
  EXPECT_LT(10.0 * smoother_rmse, ins_rmse);
}

TEST(SmootherConsistency, BeatsTheInsAloneTenfoldOnThePapersScenario) {
  // The paper's Section 6 as it is: 100 s, its 17 deg attitude prior.
  const Scenario s = LoadScenario("paper-section-6").value();
  const SimulatedDataset sim = SimulateDataset(s, {}).value();
  RefineOptions options;
  options.smoother.progress = false;
  options.covariance = false;
  const RefineResult r = Refine(sim.dataset, options).value();
  ASSERT_TRUE(r.solve.converged) << r.solve.termination;
  const InsTrajectory ins = Mechanize(sim.dataset.config.initial, sim.dataset.imu, GravityNav(9.81));
  std::vector<TimeNs> t(ins.t_ns.begin(), ins.t_ns.end());
  const TrajectoryRmse ins_rmse = ComputeRmse(t, ins.states, GroundTruth::FromDataset(sim.dataset).value(), false);
  const TrajectoryRmse rmse = EvaluateAgainstTruth(sim.dataset, r.Estimate(), /*align=*/false).rmse.value();
  std::printf("paper Section 6: position RMSE smoother %.2f m, INS alone %.0f m\n", rmse.position_m,
              ins_rmse.position_m);
  EXPECT_LT(10.0 * rmse.position_m, ins_rmse.position_m);
}

TEST(SmootherConsistency, RealEurocImuWithSimulatedLandmarks) {
  if (!std::filesystem::exists(testing::SharedDataPath("euroc/V1_02_medium_40s/imu0_data.csv"))) {
    GTEST_SKIP() << "EuRoC data not found at " << testing::SharedDataPath("euroc") << "; skipping";
  }
  const Scenario s = LoadScenarioFile(testing::SourcePath("examples/euroc-v1-02.yaml")).value();
  const SimulatedDataset sim = SimulateDataset(s, {}).value();
  RefineOptions options;
  options.smoother.progress = false;
  options.covariance = false;
  const RefineResult r = Refine(sim.dataset, options).value();
  ASSERT_TRUE(r.solve.converged) << r.solve.termination;
  EXPECT_EQ(r.problem->bias_mode(), BiasMode::kRandomWalk);  // estimated, not taken from the truth
  const std::optional<TrajectoryRmse> rmse = EvaluateAgainstTruth(sim.dataset, r.Estimate(), /*align=*/false).rmse;
  ASSERT_TRUE(rmse.has_value());
  std::printf("EuRoC V1_02, real IMU, biases estimated: position RMSE %.3f m, attitude %.2f deg\n",
              rmse->position_m, rmse->attitude_deg);
  EXPECT_LT(rmse->position_m, 0.05);
  // The estimated gyro bias approaches EuRoC's own estimate.
  const GroundTruth truth = GroundTruth::FromDataset(sim.dataset).value();
  const int mid = r.problem->num_keyframes() / 2;
  EXPECT_LT((r.problem->Biases(mid).gyro - truth.BiasesAt(r.problem->keyframe_time(mid)).gyro).norm(), 5e-3);
}

}  // namespace
}  // namespace obslam
