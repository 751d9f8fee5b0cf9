// The estimators evaluated the way their reports say (truth_evaluation.h):
// the smoother aligned by position and yaw exactly when its gauge is free, the
// covariance simulation not at all.

#include "obslam/report/truth_evaluation.h"

#include <gtest/gtest.h>

#include "obslam/core/builtin_scenarios.h"
#include "obslam/core/simulation.h"

namespace obslam {
namespace {

Dataset PaperCase2() {
  SimulationOptions o;
  o.exact_initial = true;
  return SimulateDataset(LoadScenario("paper-case-2").value(), o).value().dataset;
}

TEST(TruthEvaluation, TheSmootherIsAlignedExactlyWhenItsGaugeIsFree) {
  const Dataset d = PaperCase2();
  for (GaugeMode gauge : {GaugeMode::kFree, GaugeMode::kPrior}) {
    RefineOptions o;
    o.smoother.progress = false;
    o.smoother.gauge = gauge;
    o.covariance = false;
    const RefineResult r = Refine(d, o).value();
    ASSERT_TRUE(r.solve.converged) << ToString(gauge);
    const TruthEvaluation e = EvaluateAgainstTruth(d, r);
    ASSERT_TRUE(e.rmse.has_value()) << ToString(gauge);
    EXPECT_EQ(e.rmse->alignment.has_value(), gauge == GaugeMode::kFree) << ToString(gauge);
    EXPECT_EQ(e.rmse->samples, r.problem->num_keyframes()) << ToString(gauge);
  }
}

TEST(TruthEvaluation, TheCovarianceSimulationHasNothingToEvaluateTheFiltersDo) {
  const Dataset d = PaperCase2();
  EkfOptions o;
  o.variant = EkfVariant::kTruth;
  const TruthEvaluation simulated = EvaluateAgainstTruth(d, RunEkf(d, o).value());
  EXPECT_FALSE(simulated.rmse.has_value());
  EXPECT_TRUE(simulated.note.empty());
  o.variant = EkfVariant::kInvariant;
  const EkfResult filtered = RunEkf(d, o).value();
  const TruthEvaluation e = EvaluateAgainstTruth(d, filtered);
  ASSERT_TRUE(e.rmse.has_value());
  EXPECT_FALSE(e.rmse->alignment.has_value());
  EXPECT_EQ(e.rmse->samples, static_cast<int>(filtered.estimate.t_ns.size()));
}

}  // namespace
}  // namespace obslam
