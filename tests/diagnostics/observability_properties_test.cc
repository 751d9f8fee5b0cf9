// Properties every TOM has, whatever the flight: nullity bounds on generic
// random scenarios, and ranks that do not depend on units.

#include <random>

#include <gtest/gtest.h>

#include "obslam/diagnostics/observability_analysis.h"
#include "scenario_fixtures.h"

namespace obslam {
namespace {

using testing::TomInputs;

TEST(ObservabilityProperties, GenericFlightsHaveTheExpectedNullity) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 60; ++trial) {
    const int never_seen = trial % 3;
    const TomInputs in(testing::RandomScenario(rng, never_seen));
    const RankResult pwcs = ComputeNumericalRank(in.DensePwcs());
    const RankResult tv = ComputeNumericalRank(in.DenseTimeVarying());
    EXPECT_GE(pwcs.nullity(), 3 + 3 * never_seen) << "trial " << trial;
    EXPECT_EQ(tv.nullity(), 4 + 3 * never_seen) << "trial " << trial;
    EXPECT_EQ(in.EliminatedTimeVarying().nullity(), 4 + 3 * never_seen) << "trial " << trial;
    EXPECT_GE(in.EliminatedPwcs().nullity(), 3 + 3 * never_seen) << "trial " << trial;
    // The yaw null vector is always annihilated by the time-varying TOM.
    const Eigen::MatrixXd Q = in.DenseTimeVarying();
    const Eigen::VectorXd n = testing::YawNullVector(in.scenario);
    EXPECT_LT(testing::ScaledResidual(Q, n), 1e-13) << "trial " << trial;
  }
}

TEST(ObservabilityProperties, EveryRankIsUnchangedInKilometres) {
  std::vector<Scenario> scenarios;
  for (int c = 1; c <= 4; ++c) scenarios.push_back(testing::PaperCase(c));
  std::mt19937 rng(9);
  for (int i = 0; i < 5; ++i) scenarios.push_back(testing::RandomScenario(rng, i % 2));
  for (const Scenario& s : scenarios) {
    for (TomMethod method : {TomMethod::kDense, TomMethod::kEliminated}) {
      ObservabilityOptions options;
      options.method = method;
      const ObservabilityReport m = AnalyzeObservability(s, options).value();
      const ObservabilityReport km = AnalyzeObservability(testing::InKilometres(s), options).value();
      EXPECT_EQ(m.pwcs.rank.rank, km.pwcs.rank.rank) << s.name;
      EXPECT_EQ(m.time_varying.rank.rank, km.time_varying.rank.rank) << s.name;
      ASSERT_EQ(m.segments.size(), km.segments.size());
      for (std::size_t j = 0; j < m.segments.size(); ++j) {
        EXPECT_EQ(m.segments[j].lom.rank.rank, km.segments[j].lom.rank.rank) << s.name << " seg " << j;
      }
      EXPECT_EQ(m.time_varying.null_space.gauges, km.time_varying.null_space.gauges) << s.name;
      EXPECT_EQ(m.pwcs.null_space.gauges, km.pwcs.null_space.gauges) << s.name;
    }
  }
}

}  // namespace
}  // namespace obslam
