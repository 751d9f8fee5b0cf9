// The EKF's update and gate (ekf_options.h's EkfUpdate) on the flight that
// starved the per-observation gate: a large initial attitude error seen
// through three surveyed landmarks.

#include <gtest/gtest.h>

#include "obslam/core/builtin_scenarios.h"
#include "obslam/core/simulation.h"
#include "obslam/core/trajectory_evaluation.h"
#include "obslam/solver/ekf_run.h"

namespace obslam {
namespace {

Dataset LargeAttitudeError(std::uint64_t seed) {
  SimulationOptions o;
  o.seed = seed;
  return SimulateDataset(LoadScenario("large-attitude-error").value(), o).value().dataset;
}

TrajectoryRmse Rmse(const Dataset& d, const EkfResult& r) {
  return EvaluateAgainstTruth(d, r.estimate, /*align=*/false).rmse.value();
}

EkfResult RunFilter(const Dataset& d, EkfVariant variant, EkfUpdate update) {
  EkfOptions o;
  o.variant = variant;
  o.update = update;
  o.alignment = StartAlignment::kOff;  // the policies from the drawn estimate
  return RunEkf(d, o).value();
}

TEST(EkfGate, TheIteratedUpdateKeepsLockWhereTheSequentialGateStarved) {
  // Seed 2: the sequential update's first observation, linearised at the
  // drawn attitude, leaves a covariance the next ones fail, and the filter
  // runs open loop (measured: all 90 rejected, position RMSE 1 km).
  const Dataset d = LargeAttitudeError(2);
  for (EkfVariant v : {EkfVariant::kStandard, EkfVariant::kFej, EkfVariant::kInvariant}) {
    const EkfResult sequential = RunFilter(d, v, EkfUpdate::kSequential);
    EXPECT_GT(2 * sequential.rejected, sequential.observations) << ToString(v);
    EXPECT_GT(Rmse(d, sequential).position_m, 10.0) << ToString(v);
    const EkfResult iterated = RunFilter(d, v, EkfUpdate::kIterated);
    EXPECT_EQ(iterated.rejected, 0) << ToString(v);
    EXPECT_LT(Rmse(d, iterated).position_m, 0.25) << ToString(v);
    EXPECT_LT(Rmse(d, iterated).attitude_deg, 1.2) << ToString(v);
  }
}

TEST(EkfGate, AnOutlierAmongTheEpochsObservationsIsTheOneLeftOut) {
  const Dataset clean = LargeAttitudeError(3);
  Dataset corrupted = clean, removed = clean;
  const std::size_t k = clean.observations.size() / 2 + 1;  // the middle of an epoch of three
  ASSERT_EQ(clean.observations[k].t_ns, clean.observations[k - 1].t_ns);
  corrupted.observations[k].z += Eigen::Vector3d(0.0, 3.0, 0.0);  // 30 sigma
  removed.observations.erase(removed.observations.begin() + static_cast<long>(k));
  for (EkfUpdate update : {EkfUpdate::kStacked, EkfUpdate::kIterated}) {
    const EkfResult base = RunFilter(clean, EkfVariant::kInvariant, update);
    const EkfResult with = RunFilter(corrupted, EkfVariant::kInvariant, update);
    const EkfResult without = RunFilter(removed, EkfVariant::kInvariant, update);
    EXPECT_EQ(with.rejected, base.rejected + 1) << ToString(update);
    EXPECT_LT((with.estimate.states.back().p_n - without.estimate.states.back().p_n).norm(), 1e-9)
        << ToString(update);
  }
}

}  // namespace
}  // namespace obslam
