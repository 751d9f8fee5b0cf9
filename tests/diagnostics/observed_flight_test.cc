// The observability analyses of flights given as states: a dataset folder's
// (ground truth or the smoother's estimate), a pose-file scenario's.

#include "obslam/diagnostics/observed_flight.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "obslam/core/builtin_scenarios.h"
#include "obslam/core/simulation.h"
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
  EXPECT_LT(MaxNullSpaceAngle(from_data.time_varying.rank, from_scenario.time_varying.rank), 1e-6);
  ASSERT_TRUE(from_data.has_pwcs);
  // The two 50 s segments, found in the IMU log's specific force.
  ASSERT_EQ(from_data.segments.size(), 2u);
  EXPECT_NEAR(from_data.segments[1].start_s, 50.0, 0.05);
  EXPECT_EQ(from_data.pwcs.rank.nullity(), from_scenario.pwcs.rank.nullity());
  EXPECT_LT(MaxNullSpaceAngle(from_data.pwcs.rank, from_scenario.pwcs.rank), 1e-6);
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

// A problem's TOM epochs with keyframes 0.25 s apart on a 20 Hz relative-
// position camera: every camera epoch that sees something, the frames at
// their time and the state the IMU carries them to, each with the landmarks
// observed there, in time order.
TEST(ObservedFlight, ProblemEpochsHoldTheFramesAtTheirPredictedStates) {
  Scenario s = testing::TurningFlight(5.0, 5, "epochs");
  s.camera.rate_hz = 20.0;
  testing::BuiltProblem b = testing::Build(s, GaugeMode::kPrior, false,
                                           [](SmootherOptions* o) { o->keyframe_interval_s = 0.25; });
  const SmootherProblem& p = *b.problem;
  ASSERT_FALSE(p.frames().empty());
  std::map<TimeNs, std::size_t> seen;  // observations per camera epoch
  for (const Observation& o : b.sim.dataset.observations) ++seen[o.t_ns];
  const std::vector<StateEpoch> epochs = ProblemEpochs(p, [](int l) { return l; });
  ASSERT_EQ(epochs.size(), seen.size());
  std::map<TimeNs, NavState> frame_state;
  for (std::size_t f = 0; f < p.frames().size(); ++f) {
    frame_state[p.frames()[f].t_ns] = p.EpochState(p.frames()[f].keyframe, static_cast<int>(f));
  }
  for (std::size_t e = 0; e < epochs.size(); ++e) {
    if (e > 0) EXPECT_LT(epochs[e - 1].t_ns, epochs[e].t_ns);
    ASSERT_EQ(seen.count(epochs[e].t_ns), 1u) << epochs[e].t_ns;
    EXPECT_EQ(epochs[e].landmarks.size(), seen.at(epochs[e].t_ns)) << epochs[e].t_ns;
    const auto frame = frame_state.find(epochs[e].t_ns);
    if (frame == frame_state.end()) continue;
    EXPECT_LT((epochs[e].state.p_n - frame->second.p_n).norm(), 1e-12 * (1.0 + frame->second.p_n.norm()));
    EXPECT_LT((epochs[e].state.C_nb - frame->second.C_nb).norm(), 1e-12);
  }
}

}  // namespace
}  // namespace obslam
