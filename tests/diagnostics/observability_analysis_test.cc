#include "obslam/diagnostics/observability_analysis.h"

#include <random>

#include <gtest/gtest.h>

#include "obslam/diagnostics/subspace.h"

#include "obslam/diagnostics/observability_report.h"
#include "scenario_fixtures.h"

namespace obslam {
namespace {

const GaugeRow* FindGauge(const ObservabilityReport& r, const std::string& name) {
  for (const GaugeRow& g : r.gauges) {
    if (g.name == name) return &g;
  }
  return nullptr;
}

TEST(ObservabilityAnalysis, PaperCaseTwoReport) {
  const ObservabilityReport r = AnalyzeObservability(testing::PaperCase(2), {}).value();
  EXPECT_EQ(r.states, 15);
  ASSERT_EQ(r.segments.size(), 2u);
  EXPECT_EQ(r.segments[0].lom.rank.rank, 8);
  EXPECT_EQ(r.segments[0].lom.rank.columns, 12);
  EXPECT_EQ(r.pwcs.rank.rank, 12);
  EXPECT_EQ(r.time_varying.rank.rank, 11);
  const GaugeRow* yaw = FindGauge(r, "yaw");
  ASSERT_NE(yaw, nullptr);
  EXPECT_TRUE(yaw->pwcs_observable);
  EXPECT_FALSE(yaw->time_varying_observable);
  EXPECT_LT(yaw->time_varying_angle_rad, 1e-9);
  EXPECT_GT(yaw->pwcs_angle_rad, 1e-3);
  for (const char* t : {"translation_x", "translation_y", "translation_z"}) {
    ASSERT_NE(FindGauge(r, t), nullptr);
    EXPECT_FALSE(FindGauge(r, t)->pwcs_observable);
    EXPECT_FALSE(FindGauge(r, t)->time_varying_observable);
  }
  for (const char* t : {"roll", "pitch"}) EXPECT_TRUE(FindGauge(r, t)->time_varying_observable);
  ASSERT_EQ(r.disagreements.size(), 1u);
  EXPECT_EQ(r.disagreements[0].rfind("yaw:", 0), 0u);
  // The PWCS null space (3 translations) lies inside the time-varying one.
  EXPECT_LT(r.null_space_angle_rad, 1e-9);
}

TEST(ObservabilityAnalysis, JsonHasTheDesignKeys) {
  const nlohmann::ordered_json j =
      ObservabilityJson(AnalyzeObservability(testing::PaperCase(2), {}).value());
  EXPECT_EQ(j["states"], 15);
  EXPECT_EQ(j["pwcs"]["rank"], 12);
  EXPECT_EQ(j["pwcs"]["nullity"], 3);
  EXPECT_EQ(j["pwcs"]["segments"][0]["index"], 1);
  EXPECT_EQ(j["pwcs"]["segments"][0]["states"], 12);
  EXPECT_EQ(j["pwcs"]["segments"][0]["rank"], 8);
  EXPECT_EQ(j["pwcs"]["segments"][1]["states"], 15);
  EXPECT_EQ(j["pwcs"]["segments"][1]["rank"], 11);
  EXPECT_EQ(j["time_varying"]["rank"], 11);
  EXPECT_EQ(j["time_varying"]["nullity"], 4);
  bool found_yaw = false;
  for (const auto& g : j["gauges"]) {
    if (g["name"] == "yaw") {
      found_yaw = true;
      EXPECT_EQ(g["pwcs"], "observable");
      EXPECT_EQ(g["time_varying"], "unobservable");
    }
  }
  EXPECT_TRUE(found_yaw);
}

TEST(ObservabilityAnalysis, NeverSeenLandmarkIsListedAndFree) {
  Scenario s = testing::PaperCase(4);
  s.landmarks.push_back({5, {0, 0, 0}, false});
  const ObservabilityReport r = AnalyzeObservability(s, {}).value();
  EXPECT_EQ(r.never_seen_ids, std::vector<int>({5}));
  EXPECT_EQ(r.time_varying.rank.nullity(), 7);
  const GaugeRow* lm = FindGauge(r, "landmark_5");
  ASSERT_NE(lm, nullptr);
  EXPECT_FALSE(lm->pwcs_observable);
  EXPECT_FALSE(lm->time_varying_observable);
  EXPECT_EQ(FindGauge(r, "landmark_1"), nullptr);  // observed landmarks are not listed
}

TEST(ObservabilityAnalysis, AutoMethodEliminatesLandmarksOnLargeProblems) {
  std::mt19937 rng(3);
  Scenario s = testing::RandomScenario(rng, 0);
  s.camera.rate_hz = 1000.0;
  for (int l = 0; l < 60; ++l) s.landmarks.push_back({100 + l, {l * 1.0, 0, 0}, false});
  const ObservabilityReport r = AnalyzeObservability(s, {}).value();
  EXPECT_EQ(r.time_varying.method, TomMethod::kEliminated);
  EXPECT_EQ(r.time_varying.rank.nullity(), 4 + 3 * 60);
}

ObservabilityReport AnalyzeWith(const Scenario& s, TomMethod method) {
  ObservabilityOptions options;
  options.method = method;
  return AnalyzeObservability(s, options).value();
}

TEST(ObservabilityAnalysis, LomsWithTheLandmarksEliminatedMatchTheDenseLoms) {
  // Random flights, some with landmarks no segment sees, and a segment that
  // sees nothing (its LOM has no rows: nullity 9).
  std::mt19937 rng(29);
  std::vector<Scenario> flights;
  for (int trial = 0; trial < 8; ++trial) flights.push_back(testing::RandomScenario(rng, trial % 2));
  flights[0].visibility->back().clear();
  for (const Scenario& s : flights) {
    const ObservabilityReport dense = AnalyzeWith(s, TomMethod::kDense);
    const ObservabilityReport eliminated = AnalyzeWith(s, TomMethod::kEliminated);
    ASSERT_EQ(dense.segments.size(), eliminated.segments.size());
    for (std::size_t j = 0; j < dense.segments.size(); ++j) {
      const SubspaceAnalysis& d = dense.segments[j].lom;
      const SubspaceAnalysis& e = eliminated.segments[j].lom;
      EXPECT_EQ(e.method, TomMethod::kEliminated);
      EXPECT_EQ(e.rows, d.rows) << "segment " << j;
      EXPECT_EQ(e.rank.columns, d.rank.columns);
      EXPECT_EQ(e.rank.rank, d.rank.rank) << "segment " << j;
      ASSERT_EQ(e.rank.nullity(), d.rank.null_space.cols()) << "segment " << j;
      EXPECT_LT(MaxNullSpaceAngle(e.rank, d.rank), 1e-8) << "segment " << j;
      EXPECT_EQ(e.null_space.gauges, d.null_space.gauges) << "segment " << j;
      EXPECT_EQ(e.modes.named, d.modes.named) << "segment " << j;
    }
    EXPECT_EQ(eliminated.segments.back().lom.rank.nullity() == 9, s.visibility->back().empty());
  }
}

TEST(ObservabilityAnalysis, EliminatedTomsDescribeTheirNullSpacesAsTheDenseOnesDo) {
  // The eliminated TOMs hold the never-seen landmarks' axes apart
  // (RankResult::null_axes); named, counted and compared, they are the same
  // null spaces as the dense TOMs'.
  std::mt19937 rng(31);
  for (int trial = 0; trial < 6; ++trial) {
    const Scenario s = testing::RandomScenario(rng, 1 + trial % 3);
    const ObservabilityReport dense = AnalyzeWith(s, TomMethod::kDense);
    const ObservabilityReport eliminated = AnalyzeWith(s, TomMethod::kEliminated);
    const std::string what = "trial " + std::to_string(trial);
    ASSERT_FALSE(eliminated.never_seen_ids.empty()) << what;
    for (SubspaceAnalysis ObservabilityReport::*tom : {&ObservabilityReport::time_varying, &ObservabilityReport::pwcs}) {
      const SubspaceAnalysis& d = dense.*tom;
      const SubspaceAnalysis& e = eliminated.*tom;
      EXPECT_EQ(e.rank.null_axes.size(), 3 * eliminated.never_seen_ids.size()) << what;
      EXPECT_TRUE(d.rank.null_axes.empty()) << what;
      EXPECT_EQ(e.rank.nullity(), d.rank.nullity()) << what;
      EXPECT_LT(MaxNullSpaceAngle(e.rank, d.rank), 1e-8) << what;
      EXPECT_EQ(e.null_space.gauges, d.null_space.gauges) << what;
      EXPECT_EQ(e.null_space.gauge_dimensions, d.null_space.gauge_dimensions) << what;
      EXPECT_EQ(e.null_space.unexplained.size(), d.null_space.unexplained.size()) << what;
      EXPECT_EQ(e.null_space.count(), e.rank.nullity()) << what;
      EXPECT_EQ(e.modes.named, d.modes.named) << what;
      EXPECT_EQ(e.modes.unnamed_dimension, d.modes.unnamed_dimension) << what;
    }
    EXPECT_NEAR(eliminated.null_space_angle_rad, dense.null_space_angle_rad, 1e-8) << what;
    ASSERT_EQ(eliminated.gauges.size(), dense.gauges.size()) << what;
    for (std::size_t i = 0; i < dense.gauges.size(); ++i) {
      EXPECT_EQ(eliminated.gauges[i].name, dense.gauges[i].name) << what;
      EXPECT_EQ(eliminated.gauges[i].time_varying_observable, dense.gauges[i].time_varying_observable) << what;
      EXPECT_EQ(eliminated.gauges[i].pwcs_observable, dense.gauges[i].pwcs_observable) << what;
    }
  }
}

TEST(ObservabilityAnalysis, TextReportSaysWhereTheyDisagree) {
  const std::string text = FormatObservabilityText(AnalyzeObservability(testing::PaperCase(2), {}).value());
  EXPECT_NE(text.find("12 of 15"), std::string::npos);
  EXPECT_NE(text.find("11 of 15"), std::string::npos);
  EXPECT_NE(text.find("yaw            observable    unobservable  <- differs"), std::string::npos) << text;
  EXPECT_NE(text.find("dv, psi, dp - dm2, dm1 - dm2"), std::string::npos);
}

}  // namespace
}  // namespace obslam
