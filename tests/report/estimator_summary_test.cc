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
  r.true_final_biases = ImuBiases{};
  r.observations = 10;
  r.updates = 4;
  r.nis_sum = 12.0;
  r.gate = std::numeric_limits<double>::infinity();
  r.lost = LostFilter{2.5, "NIS"};

  const nlohmann::ordered_json j = EkfSummaryJson(r);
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
  EXPECT_FALSE(j.contains("rmse"));
}

}  // namespace
}  // namespace obslam
