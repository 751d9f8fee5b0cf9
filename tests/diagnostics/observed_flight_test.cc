// The observability analyses of flights given as states: a dataset folder's
// (ground truth or the smoother's estimate), a pose-file scenario's; and the
// observability over time.

#include "obslam/diagnostics/observed_flight.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "obslam/core/builtin_scenarios.h"
#include "obslam/core/so3.h"
#include "obslam/core/simulation.h"
#include "obslam/diagnostics/observability_over_time.h"
#include "obslam/diagnostics/subspace.h"
#include "smoother_fixtures.h"

namespace obslam {
namespace {

ObservabilityOptions Options() { return {}; }

TEST(ObservedFlight, DatasetFromGroundTruthAgreesWithTheScenario) {
  const Scenario s = LoadScenario("paper-case-2").value();
  const Dataset d = SimulateDataset(s, {}).value().dataset;
  const ObservedFlight f = ObservedFlightOfDataset(d, "case-2", {}).value();
  EXPECT_EQ(f.source, "the ground truth");
  const ObservabilityReport from_data = AnalyzeObservability(f, Options()).value();
  const ObservabilityReport from_scenario = AnalyzeObservability(s, Options()).value();
  EXPECT_EQ(from_data.time_varying.rank.nullity(), 4);
  EXPECT_LT(MaxPrincipalAngle(from_data.time_varying.rank.null_space, from_scenario.time_varying.rank.null_space), 1e-6);
  ASSERT_TRUE(from_data.has_pwcs);
  // The two 50 s segments, found in the IMU log's specific force.
  ASSERT_EQ(from_data.segments.size(), 2u);
  EXPECT_NEAR(from_data.segments[1].start_s, 50.0, 0.05);
  EXPECT_EQ(from_data.pwcs.rank.nullity(), from_scenario.pwcs.rank.nullity());
  EXPECT_LT(MaxPrincipalAngle(from_data.pwcs.rank.null_space, from_scenario.pwcs.rank.null_space), 1e-6);
  EXPECT_EQ(from_data.time_varying.null_space.count(), from_data.time_varying.rank.nullity());
  EXPECT_EQ(from_data.pwcs.null_space.count(), from_data.pwcs.rank.nullity());
}

TEST(ObservedFlight, DatasetWithoutGroundTruthUsesTheSmoothersEstimate) {
  Scenario s = testing::Shortened("paper-case-2", 5.0);
  Dataset d = SimulateDataset(s, {}).value().dataset;
  d.groundtruth.reset();
  d.groundtruth_states.reset();
  DatasetFlightOptions o;
  o.smoother.progress = false;
  const ObservedFlight f = ObservedFlightOfDataset(d, "case-2-short", o).value();
  EXPECT_NE(f.source.find("estimate"), std::string::npos);
  const ObservabilityReport r = AnalyzeObservability(f, Options()).value();
  EXPECT_EQ(r.time_varying.rank.nullity(), 4);
  EXPECT_EQ(r.time_varying.null_space.Text(), "translation_x, translation_y, translation_z, yaw");
}

TEST(ObservedFlight, PoseFileScenarioGetsPwcsSegmentsFromItsSpecificForce) {
  const Scenario s = testing::TurningFlight(12.0, 5, "observed_flight");
  const ObservabilityReport r = AnalyzeObservability(s, Options()).value();
  ASSERT_TRUE(r.has_pwcs);
  EXPECT_GT(r.segments.size(), 1u);
  EXPECT_NE(r.segments_source.find("found"), std::string::npos);
  EXPECT_EQ(r.time_varying.rank.nullity(), 4);
  EXPECT_EQ(r.pwcs.null_space.count(), r.pwcs.rank.nullity());
}

TEST(ObservabilityOverTime, YawStaysAtItsPriorAlongTheTrueTrajectoryAndFallsWithFrozenGeometry) {
  const Scenario s = LoadScenario("paper-case-2").value();
  const ObservedFlight f = ObservedFlightOfScenario(s).value();
  OverTimeOptions o;
  o.prior_attitude_rad = 0.3;
  o.prior_position_m = 1.0;
  o.prior_landmark_m = 1e4;  // a landmark prior of 100 m would give yaw some information through landmark 2
  const ObservabilityOverTime over = ComputeObservabilityOverTime(f, o);
  const auto rows = [&](const char* analysis, const char* direction) {
    std::vector<OverTimeRow> out;
    std::copy_if(over.rows.begin(), over.rows.end(), std::back_inserter(out),
                 [&](const OverTimeRow& r) { return r.analysis == analysis && r.direction == direction; });
    return out;
  };
  const std::vector<OverTimeRow> yaw_tv = rows("time_varying", "yaw");
  const std::vector<OverTimeRow> yaw_pwcs = rows("pwcs", "yaw");
  ASSERT_GT(yaw_tv.size(), 50u);
  for (const OverTimeRow& r : yaw_tv) EXPECT_NEAR(r.std, 0.3, 1e-3) << "t = " << r.t_s;
  for (const OverTimeRow& r : yaw_pwcs) {
    if (r.t_s < 49.9) {
      EXPECT_NEAR(r.std, 0.3, 1e-3) << "t = " << r.t_s;
    } else if (r.t_s > 51.0) {
      EXPECT_LT(r.std, 0.03) << "t = " << r.t_s;
    }
  }
  // Roll is observable from the start; the positions never.
  EXPECT_LT(rows("time_varying", "roll").back().std, 1e-3);
  for (const OverTimeRow& r : rows("time_varying", "position_x")) EXPECT_GT(r.std, 0.99);
  EXPECT_NE(OverTimeCsv(over).find("#t [s],analysis,direction,std,unit\n"), std::string::npos);
}

// The standard deviations of one direction of one analysis, in time order.
std::vector<double> StdOver(const ObservabilityOverTime& over, const char* analysis, const char* direction) {
  std::vector<double> out;
  for (const OverTimeRow& r : over.rows) {
    if (r.analysis == analysis && r.direction == direction) out.push_back(r.std);
  }
  return out;
}

TEST(ObservabilityOverTime, WithBiasesAnAttitudeChangeMakesTheAccelerometerBiasAcrossGravityObservable) {
  const Scenario s = LoadScenario("paper-case-2").value();
  const ObservedFlight level = ObservedFlightOfScenario(s).value();
  // The same positions flown while turning and rocking: any attitude history
  // goes with the same translational motion (the IMU reads what it must).
  ObservedFlight turning = level;
  for (StateEpoch& e : turning.epochs) {
    const double t = ToSeconds(e.t_ns - level.first.t_ns);
    e.state.C_nb = RotationFromRpy({0.3 * std::sin(0.4 * t), 0.2 * std::sin(0.3 * t), 0.05 * t});
  }
  OverTimeOptions o;
  o.biases = true;
  o.prior_attitude_rad = 0.3;
  o.prior_accel_bias = 0.5;
  o.prior_gyro_bias = 0.05;
  const ObservabilityOverTime at_level = ComputeObservabilityOverTime(level, o);
  const ObservabilityOverTime rocking = ComputeObservabilityOverTime(turning, o);
  for (const char* axis : {"accel_bias_x", "accel_bias_y"}) {
    // Level: held by its prior only (the tilt/bias pair), all flight long.
    const std::vector<double> held = StdOver(at_level, "time_varying", axis);
    ASSERT_GT(held.size(), 50u);
    for (double std : held) EXPECT_GT(std, 0.45) << axis;
    // Rocking: observed.
    EXPECT_LT(StdOver(rocking, "time_varying", axis).back(), 0.05) << axis;
  }
  // Along gravity the accelerometer bias is observed either way.
  EXPECT_LT(StdOver(at_level, "time_varying", "accel_bias_z").back(), 0.05);
  const auto note = [](const ObservabilityOverTime& over, const std::string& start) {
    return std::find_if(over.notes.begin(), over.notes.end(),
                        [&](const std::string& n) { return n.rfind(start, 0) == 0; });
  };
  const auto never = note(at_level, "accel_bias_x (time_varying)");
  ASSERT_NE(never, at_level.notes.end());
  EXPECT_NE(never->find("never below half its prior"), std::string::npos) << *never;
  const auto observed = note(rocking, "accel_bias_x (time_varying)");
  ASSERT_NE(observed, rocking.notes.end());
  EXPECT_NE(observed->find("below half its prior from t = "), std::string::npos) << *observed;
}

TEST(ObservedFlight, SegmentsThatSeeNothingArePureInsSegments) {
  // Issue: the LOM of a segment without landmarks crashed the SVD.
  Scenario s = LoadScenario("paper-case-2").value();
  s.visibility = std::vector<std::vector<int>>{{1}, {}};
  const ObservabilityReport one = AnalyzeObservability(s, Options()).value();
  ASSERT_EQ(one.segments.size(), 2u);
  EXPECT_EQ(one.segments[1].lom.rows, 0);
  EXPECT_EQ(one.segments[1].lom.rank.nullity(), 9);
  EXPECT_EQ(one.segments[1].lom.null_space.count(), 9);
  s.visibility = std::vector<std::vector<int>>{{}, {}};
  const ObservabilityReport none = AnalyzeObservability(s, Options()).value();
  EXPECT_EQ(none.time_varying.rank.nullity(), 15);
  s.landmarks.clear();
  s.visibility = std::vector<std::vector<int>>{{}, {}};
  const ObservabilityReport no_map = AnalyzeObservability(s, Options()).value();
  EXPECT_EQ(no_map.time_varying.rank.nullity(), 9);
  EXPECT_EQ(no_map.time_varying.null_space.count(), 9);
}

TEST(ObservedFlight, EveryBuiltInReportCountsWhatItNames) {
  for (const char* name : {"paper-case-1", "paper-case-2", "paper-case-3", "paper-case-4", "paper-section-6"}) {
    const ObservabilityReport r = AnalyzeObservability(LoadScenario(name).value(), Options()).value();
    EXPECT_EQ(r.time_varying.null_space.count(), r.time_varying.rank.nullity()) << name;
    EXPECT_EQ(r.pwcs.null_space.count(), r.pwcs.rank.nullity()) << name;
    for (const SegmentLom& lom : r.segments) {
      EXPECT_EQ(lom.lom.null_space.count(), lom.lom.rank.nullity()) << name << " segment " << lom.index;
    }
  }
}

}  // namespace
}  // namespace obslam
