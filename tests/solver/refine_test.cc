// Refine's report of the bias components its data leave to the bias prior
// (refine.h, bias_prior_share): at constant attitude the accelerometer bias
// across gravity, on a flight that turns about every axis none.

#include "obslam/solver/refine.h"

#include <string>

#include <gtest/gtest.h>

#include "obslam/core/builtin_scenarios.h"
#include "obslam/core/simulation.h"
#include "biased_flight.h"

namespace obslam {
namespace {

RefineResult RefineWithConstantBias(const Dataset& d) {
  RefineOptions options;
  options.smoother.progress = false;
  options.smoother.biases = BiasMode::kConstant;
  StatusOr<RefineResult> r = Refine(d, options);
  EXPECT_TRUE(r.ok()) << r.status().message();
  return std::move(r).value();
}

TEST(Refine, NamesTheBiasComponentsHeldByTheirPriorOnly) {
  const Dataset level = SimulateDataset(LoadScenario("paper-case-2").value(), {}).value().dataset;
  const RefineResult r = RefineWithConstantBias(level);
  ASSERT_TRUE(r.solve.converged) << r.solve.termination;
  ASSERT_TRUE(r.bias_prior_share.has_value());
  const std::array<double, 6>& share = *r.bias_prior_share;
  // b_a x and y trade against pitch and roll; b_a z and the gyro are observed.
  EXPECT_GE(share[0], kHeldByPriorShare);
  EXPECT_GE(share[1], kHeldByPriorShare);
  for (int i = 2; i < 6; ++i) EXPECT_LT(share[static_cast<std::size_t>(i)], 0.1) << i;
  bool named = false;
  for (const std::string& w : r.warnings) {
    EXPECT_EQ(w.find("partly held"), std::string::npos) << w;  // the shares are clearly apart
    if (w.find("held by the bias prior only") == std::string::npos) continue;
    named = true;
    EXPECT_NE(w.find("b_a_x"), std::string::npos) << w;
    EXPECT_NE(w.find("b_a_y"), std::string::npos) << w;
    EXPECT_EQ(w.find("b_a_z"), std::string::npos) << w;
  }
  EXPECT_TRUE(named);
}

TEST(Refine, ATurningFlightLeavesNoBiasToItsPrior) {
  const RefineResult r = RefineWithConstantBias(testing::BiasedFlight(3).value());
  ASSERT_TRUE(r.solve.converged) << r.solve.termination;
  ASSERT_TRUE(r.bias_prior_share.has_value());
  for (double s : *r.bias_prior_share) EXPECT_LT(s, 0.5);
  for (const std::string& w : r.warnings) EXPECT_EQ(w.find("held by the bias prior"), std::string::npos) << w;
}

}  // namespace
}  // namespace obslam
