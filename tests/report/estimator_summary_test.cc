#include "obslam/report/estimator_summary.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace obslam {
namespace {

// An EKF result built by hand: the summary states its numbers, its nulls and
// the bias errors over their sigmas.
TEST(EstimatorSummary, EkfSummaryOfAResultBuiltByHand) {
  EkfResult r;
  r.options.variant = EkfVariant::kFej;
  r.options.biases = BiasMode::kRandomWalk;
  r.estimate.t_ns = {0, 100};
  r.estimate.states.resize(2);
  ImuBiases b;
  b.accel = Eigen::Vector3d(0.1, -0.2, 0.3);
  b.gyro = Eigen::Vector3d(1e-3, 2e-3, -3e-3);
  r.estimate.biases = {b, b};
  Eigen::Matrix<double, 6, 1> sigma;
  sigma << 0.1, 0.2, 0.3, 1e-3, 1e-3, 2e-3;
  r.estimate.bias_covariances.assign(2, Eigen::Matrix<double, 6, 6>(sigma.cwiseAbs2().asDiagonal()));
  r.observations = 10;
  r.updates = 4;
  r.nis_sum = 12.0;
  r.gate = std::numeric_limits<double>::infinity();
  r.lost = LostFilter{2.5, "NIS"};
  r.warnings = {"lost at 2.5 s: NIS"};
  TruthEvaluation truth;
  truth.true_final_biases = ImuBiases{};
  truth.note = "RMSE over 1 of 2 estimate times";
  truth.rmse = TrajectoryRmse{0.5, 0.25, 1.5, 1, std::nullopt};
  truth.landmark_rmse_m = 2.0;

  const nlohmann::ordered_json j = EkfSummaryJson(r, truth);
  EXPECT_EQ(j["estimator"], "fej_ekf");
  EXPECT_EQ(j["biases"], "random_walk");
  EXPECT_EQ(j["epochs"], 2);
  EXPECT_DOUBLE_EQ(j["mean_nis"].get<double>(), 3.0);
  EXPECT_TRUE(j["nis_gate"].is_null());  // an infinite gate has no JSON number
  EXPECT_TRUE(j["alignment"].is_null());
  EXPECT_DOUBLE_EQ(j["lost"]["at_s"].get<double>(), 2.5);
  EXPECT_EQ(j["lost"]["why"], "NIS");
  const std::vector<double> z = j["final_biases"]["error_sigmas"].get<std::vector<double>>();
  const double expected[6] = {1.0, -1.0, 1.0, 1.0, 2.0, -1.5};
  ASSERT_EQ(z.size(), 6u);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(z[static_cast<std::size_t>(i)], expected[i], 1e-12) << i;
  EXPECT_DOUBLE_EQ(j["rmse"]["position_m"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(j["rmse"]["velocity_mps"].get<double>(), 0.25);
  EXPECT_DOUBLE_EQ(j["rmse"]["attitude_deg"].get<double>(), 1.5);
  EXPECT_DOUBLE_EQ(j["rmse"]["landmark_m"].get<double>(), 2.0);
  EXPECT_EQ(j["rmse"]["samples"], 1);
  // The evaluation's note ends the estimator's warnings.
  EXPECT_EQ(j["rmse_note"], truth.note);
  EXPECT_EQ(j["warnings"], nlohmann::ordered_json::array({"lost at 2.5 s: NIS", truth.note}));

  // Without ground truth: no rmse, no note, the bias errors not computed.
  const nlohmann::ordered_json blind = EkfSummaryJson(r, TruthEvaluation{});
  EXPECT_FALSE(blind.contains("rmse"));
  EXPECT_FALSE(blind.contains("rmse_note"));
  EXPECT_FALSE(blind["final_biases"].contains("error_sigmas"));
  EXPECT_EQ(blind["warnings"].size(), 1u);
}

}  // namespace
}  // namespace obslam
