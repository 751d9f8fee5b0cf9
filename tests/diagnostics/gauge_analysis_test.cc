// The gauge analysis of smoother problems: which gauge is free and what fixes
// it, and the match of the Jacobian's null space with the TOMs.

#include "obslam/diagnostics/gauge_analysis.h"
#include "obslam/diagnostics/gauge_report.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include <gtest/gtest.h>

#include "smoother_fixtures.h"

namespace obslam {
namespace {

using testing::Build;
using testing::BuiltProblem;
using testing::Shortened;
using testing::TurningFlight;

const GaugeEntry* Find(const GaugeReport& r, const std::string& name) {
  for (const GaugeEntry& e : r.gauges) {
    if (e.name == name) return &e;
  }
  return nullptr;
}

std::vector<std::string> Names(const GaugeReport& r, GaugeStatus status) {
  std::vector<std::string> names;
  for (const GaugeEntry& e : r.gauges) {
    if (e.status == status) names.push_back(e.name);
  }
  return names;
}

bool FixedBy(const GaugeEntry& e, const std::string& what) {
  return std::find(e.fixed_by.begin(), e.fixed_by.end(), what) != e.fixed_by.end();
}

const std::vector<std::string> kFourGauges = {"translation_x", "translation_y", "translation_z", "yaw"};

TEST(GaugeAnalysis, FreeGaugeLeavesTranslationAndYawFree) {
  BuiltProblem b = Build(Shortened("paper-case-2", 3.0), GaugeMode::kFree);
  const GaugeReport r = AnalyzeGauges(b.problem.get()).value();
  EXPECT_EQ(r.data.nullity(), 4);
  EXPECT_EQ(r.posed.nullity(), 4);
  EXPECT_EQ(Names(r, GaugeStatus::kFree), kFourGauges);
  EXPECT_EQ(r.data_description.gauges, kFourGauges);
  EXPECT_TRUE(r.data_description.unexplained.empty());
  for (const char* observable : {"roll", "pitch"}) {
    ASSERT_NE(Find(r, observable), nullptr);
    EXPECT_EQ(Find(r, observable)->status, GaugeStatus::kFixed);
    EXPECT_TRUE(FixedBy(*Find(r, observable), "the data (observable)"));
  }
  EXPECT_NE(r.covariance_gauge.find("pseudo-inverse"), std::string::npos);
}

TEST(GaugeAnalysis, FixedAndPriorGaugesAreFixedByTheFirstState) {
  for (GaugeMode mode : {GaugeMode::kFixed, GaugeMode::kPrior}) {
    BuiltProblem b = Build(Shortened("paper-case-2", 3.0), mode);
    const GaugeReport r = AnalyzeGauges(b.problem.get()).value();
    EXPECT_EQ(r.data.nullity(), 4) << ToString(mode);
    EXPECT_EQ(r.posed.nullity(), 0) << ToString(mode);
    for (const std::string& g : kFourGauges) {
      const GaugeEntry* e = Find(r, g);
      ASSERT_NE(e, nullptr);
      EXPECT_EQ(e->status, GaugeStatus::kFixed) << g;
      EXPECT_EQ(e->fixed_by, std::vector<std::string>{mode == GaugeMode::kFixed ? "the held first position and yaw"
                                                                                : "the first-state prior"})
          << g;
    }
    if (mode == GaugeMode::kPrior) {
      // The prior's information along the gauge: 1 / (1 m^2) for a
      // translation; for yaw, which also turns the first position and
      // velocity (dp = u x p0, dv = u x v0), 1 / 0.0873 + |u x p0|^2 / 1 +
      // |u x v0|^2 / 1.
      EXPECT_NEAR(Find(r, "translation_x")->std, 1.0, 1e-9);
      const NavState x0 = b.problem->State(0);
      const Eigen::Vector3d u = Eigen::Vector3d::UnitZ();
      const double information = 1.0 / 0.0873 + u.cross(x0.p_n).squaredNorm() + u.cross(x0.v_n).squaredNorm();
      // (to the curvature of the prior's attitude residual, Log of an error
      // of the prior's size: 1%)
      EXPECT_NEAR(Find(r, "yaw")->std, 1.0 / std::sqrt(information), 1e-2 / std::sqrt(information));
    } else {
      EXPECT_FALSE(r.held.empty());
    }
  }
}

TEST(GaugeAnalysis, PositionFixesFixEverythingWhenTheFlightTurns) {
  Scenario s = TurningFlight(6.0, 6, "gps");
  const auto without = Build(s, GaugeMode::kFree);
  const GaugeReport r0 = AnalyzeGauges(without.problem.get()).value();
  EXPECT_EQ(Names(r0, GaugeStatus::kFree), kFourGauges);

  s.gps = PositionFixSpec{2.0, 0.5};
  const auto with = Build(s, GaugeMode::kFree);
  const GaugeReport r = AnalyzeGauges(with.problem.get()).value();
  EXPECT_EQ(r.posed.nullity(), 0);
  EXPECT_TRUE(Names(r, GaugeStatus::kFree).empty());
  for (const std::string& g : kFourGauges) {
    ASSERT_NE(Find(r, g), nullptr);
    EXPECT_EQ(Find(r, g)->status, GaugeStatus::kFixed) << g;
    EXPECT_EQ(Find(r, g)->fixed_by, std::vector<std::string>{"the position fixes"}) << g;
  }
  EXPECT_NE(r.covariance_gauge.find("position fixes"), std::string::npos);
}

TEST(GaugeAnalysis, LandmarkSeenOnceIsDeterminedAndUnobservedOneIsFree) {
  Scenario s = Shortened("paper-case-2", 3.0);
  BuiltProblem b;
  b.sim = SimulateDataset(s, {}).value();
  // Landmark 2 seen from one keyframe only (relative-position sensor).
  std::vector<Observation> kept;
  bool seen = false;
  for (const Observation& o : b.sim.dataset.observations) {
    if (o.landmark_id == 2) {
      if (seen) continue;
      seen = true;
    }
    kept.push_back(o);
  }
  b.sim.dataset.observations = kept;
  SmootherOptions options;
  options.progress = false;
  options.gauge = GaugeMode::kFree;
  b.problem = SmootherProblem::Build(b.sim.dataset, options).value();
  GaugeOptions g;
  g.unobserved_landmarks = {{7, {50, 50, 0}, false}};
  const GaugeReport r = AnalyzeGauges(b.problem.get(), g).value();
  EXPECT_EQ(r.data.nullity(), 4 + 3);
  EXPECT_EQ(Find(r, "landmark_2"), nullptr);  // determined: not a gauge
  const GaugeEntry* m7 = Find(r, "landmark_7");
  ASSERT_NE(m7, nullptr);
  EXPECT_EQ(m7->status, GaugeStatus::kFree);
  EXPECT_EQ(m7->free_in_data, 3);
  EXPECT_EQ(Names(r, GaugeStatus::kFree),
            (std::vector<std::string>{"translation_x", "translation_y", "translation_z", "yaw", "landmark_7"}));
}

TEST(GaugeAnalysis, OnlyTheLandmarkPriorHoldsTheGaugeWeakly) {
  BuiltProblem b = Build(Shortened("paper-case-2", 3.0), GaugeMode::kFree, true,
                         [](SmootherOptions* o) { o->landmark_prior = true; });
  const GaugeReport r = AnalyzeGauges(b.problem.get()).value();
  for (const std::string& g : kFourGauges) {
    const GaugeEntry* e = Find(r, g);
    ASSERT_NE(e, nullptr);
    EXPECT_EQ(e->status, GaugeStatus::kWeaklyFixed) << g;
    EXPECT_TRUE(FixedBy(*e, "the landmark priors")) << g;
    EXPECT_GT(e->singular_value, 0.0) << g;
  }
  // Two landmarks with 1e9 m^2 each: sigma = sqrt(1e9 / 2) m along a translation.
  EXPECT_NEAR(Find(r, "translation_x")->std, std::sqrt(1e9 / 2.0), 1e-3 * std::sqrt(1e9 / 2.0));
}

TEST(GaugeAnalysis, JacobianNullSpaceMatchesTheTimeVaryingTom) {
  std::vector<Scenario> scenarios;
  for (const char* name : {"paper-case-1", "paper-case-2", "paper-case-3", "paper-case-4"}) {
    scenarios.push_back(Shortened(name, 3.0));
  }
  scenarios.push_back(TurningFlight(5.0, 5, "tom"));
  for (const Scenario& s : scenarios) {
    BuiltProblem b = Build(s, GaugeMode::kPrior);
    const GaugeReport r = AnalyzeGauges(b.problem.get()).value();
    ASSERT_TRUE(r.time_varying.computed);
    EXPECT_EQ(r.time_varying.jacobian_nullity, r.data.nullity()) << s.name;
    EXPECT_EQ(r.time_varying.tom_nullity, r.time_varying.jacobian_nullity) << s.name;
    EXPECT_LT(r.time_varying.max_principal_angle_rad, 1e-6) << s.name;
    EXPECT_TRUE(r.time_varying.differences.empty()) << s.name;
  }
}

// Keyframes 0.25 s apart on the turning flight (a 20 Hz camera), the
// landmark observations between them seen from the IMU's prediction
// (propagated_landmark_factor.h; their TOM epochs at the predicted states):
// the four gauges, the Jacobian and the TOM agreeing, biases estimated too.
TEST(GaugeAnalysis, ObservationsBetweenKeyframesLeaveTheFourGaugesAndMatchTheTom) {
  Scenario s = TurningFlight(5.0, 5, "apart");
  s.camera.rate_hz = 20.0;
  for (const std::optional<BiasMode> biases : {std::optional<BiasMode>(), std::optional<BiasMode>(BiasMode::kConstant)}) {
    BuiltProblem b = Build(s, GaugeMode::kFree, true, [&](SmootherOptions* o) {
      o->keyframe_interval_s = 0.25;
      o->biases = biases;
    });
    ASSERT_GT(b.problem->factors(FactorKind::kPropagatedObservation).size(), 0u);
    ASSERT_LT(b.problem->num_keyframes(), 30);
    const GaugeReport r = AnalyzeGauges(b.problem.get()).value();
    EXPECT_EQ(r.data.nullity(), 4);
    EXPECT_EQ(r.data_description.gauges, kFourGauges);
    ASSERT_TRUE(r.time_varying.computed);
    EXPECT_EQ(r.time_varying.tom_nullity, 4);
    EXPECT_LT(r.time_varying.max_principal_angle_rad, 1e-6);
    if (biases) {
      ASSERT_TRUE(r.time_varying_biases.computed);
      EXPECT_LT(r.time_varying_biases.max_principal_angle_rad, 1e-6);
    }
  }
}

TEST(GaugeAnalysis, PwcsTomReportsSpuriousYawAndTheLinearProblemMatchesIt) {
  // Paper case 2 as flown (two 50 s segments, the specific force changes
  // direction): the PWCS TOM of the estimate loses yaw from its null space.
  BuiltProblem b = Build(LoadScenario("paper-case-2").value(), GaugeMode::kPrior);
  const GaugeReport r = AnalyzeGauges(b.problem.get()).value();
  ASSERT_TRUE(r.pwcs.computed);
  EXPECT_EQ(r.pwcs.tom_nullity, 3);
  EXPECT_EQ(r.pwcs.jacobian_nullity, 4);
  EXPECT_EQ(r.pwcs.tom_description.gauges, (std::vector<std::string>{"translation_x", "translation_y", "translation_z"}));
  ASSERT_EQ(r.pwcs.differences.size(), 1u);
  EXPECT_EQ(r.pwcs.differences[0].rfind("yaw:", 0), 0u);
  // The translations lie in both: the PWCS null space inside the Jacobian's.
  EXPECT_LT(r.pwcs.max_principal_angle_rad, 1e-6);
  ASSERT_TRUE(r.linear_model.computed);
  EXPECT_EQ(r.linear_model.jacobian_nullity, r.pwcs.tom_nullity);
  EXPECT_LT(r.linear_model.max_principal_angle_rad, 1e-8);
  EXPECT_TRUE(r.linear_model.differences.empty());
}

// The tilt/accelerometer-bias pairs with a constant bias estimated: at the
// truth of a noise-free constant-attitude flight the data leave them free and
// the priors hold them; a turning flight's data fix them.
TEST(GaugeAnalysis, TheTiltBiasPairsAreHeldByThePriorsAtConstantAttitudeAndByTheDataWhenTheFlightTurns) {
  const auto with_constant_bias = [](SmootherOptions* o) { o->biases = BiasMode::kConstant; };
  Scenario level = Shortened("paper-case-2", 5.0);
  const ImuSpec noisy_imu = level.imu;
  const CameraSpec noisy_camera = level.camera;
  level.imu.accel_noise = level.imu.gyro_noise = 0.0;
  level.camera.position_noise = 0.0;
  // Noise-free data from the exact initial state, weighed as the noisy sensors: the solution is the truth.
  SmootherOptions options;
  options.progress = false;
  options.biases = BiasMode::kConstant;
  SimulationOptions exact;
  exact.exact_initial = true;
  SimulatedDataset sim = SimulateDataset(level, exact).value();
  sim.dataset.config.imu = noisy_imu;
  sim.dataset.config.camera = noisy_camera;
  auto p = SmootherProblem::Build(sim.dataset, options).value();
  ASSERT_TRUE(Solve(options, p.get()).converged);
  const GaugeReport r = AnalyzeGauges(p.get()).value();
  EXPECT_EQ(r.bias_blocks, 1);
  // The data null space with the bias block is the TOM's with bias errors.
  ASSERT_TRUE(r.time_varying_biases.computed);
  EXPECT_EQ(r.time_varying_biases.jacobian_nullity, 6);
  EXPECT_EQ(r.time_varying_biases.tom_nullity, 6);
  EXPECT_LT(r.time_varying_biases.max_principal_angle_rad, kSubspacesAgreeRad);
  EXPECT_TRUE(r.time_varying_biases.agree);
  for (const char* name : {"roll_accel_bias", "pitch_accel_bias"}) {
    const GaugeEntry* e = Find(r, name);
    ASSERT_NE(e, nullptr) << name;
    EXPECT_EQ(e->free_in_data, 1) << name;
    EXPECT_EQ(e->status, GaugeStatus::kFixed) << name;
    EXPECT_TRUE(FixedBy(*e, "the bias prior")) << name;
    // Held mostly by the bias prior: sigma_b / g = 0.5 / 9.81 rad, less with the attitude prior.
    EXPECT_LT(e->std, 0.5 / 9.81 * 1.001) << name;
    EXPECT_GT(e->std, 0.5 / 9.81 * 0.9) << name;
  }

  BuiltProblem turning = Build(TurningFlight(20.0, 6, "tilt_bias"), GaugeMode::kPrior, true, with_constant_bias);
  const GaugeReport rt = AnalyzeGauges(turning.problem.get()).value();
  for (const char* name : {"roll_accel_bias", "pitch_accel_bias"}) {
    const GaugeEntry* e = Find(rt, name);
    ASSERT_NE(e, nullptr) << name;
    EXPECT_EQ(e->free_in_data, 0) << name;
    EXPECT_EQ(e->status, GaugeStatus::kFixed) << name;
    ASSERT_FALSE(e->fixed_by.empty());
    EXPECT_EQ(e->fixed_by.front().rfind("the data (std ", 0), 0u) << e->fixed_by.front();
    EXPECT_LT(e->std, 0.01) << name;  // the turns fix the tilt far below the bias prior's 0.05 rad
  }
}

// The scenario simulated from its exact initial state (seed) and solved with
// a constant bias estimated.
std::unique_ptr<SmootherProblem> SolvedWithConstantBias(const Scenario& scenario, std::uint64_t seed = 1) {
  SmootherOptions options;
  options.progress = false;
  options.biases = BiasMode::kConstant;
  SimulationOptions exact;
  exact.exact_initial = true;
  exact.seed = seed;
  auto p = SmootherProblem::Build(SimulateDataset(scenario, exact).value().dataset, options).value();
  EXPECT_TRUE(Solve(options, p.get()).converged) << scenario.name;
  return p;
}

// At the solution of a noisy constant-attitude flight the estimate's attitude
// errors make the tilt/accelerometer-bias pairs weakly observable in the data
// Jacobian and in the TOM at the estimate, at different levels relative to
// their sigma_1 (here 1.3e-8 and 1.3e-7 in the Jacobian, above 1e-6 in the
// TOM). A tolerance between them makes the nullities differ (6 against 4);
// the comparison then names the two directions as resolved above the
// Jacobian's exact ones, and the exact null spaces agree. Directions at
// rounding (the PWCS TOM's spurious yaw) are not excused so.
TEST(GaugeAnalysis, NullSpacesThatDifferByDirectionsNearTheToleranceAgreeOnTheExactOnes) {
  const std::unique_ptr<SmootherProblem> p = SolvedWithConstantBias(Shortened("paper-case-2", 10.0), 3);
  const GaugeReport r = AnalyzeGauges(p.get()).value();
  const Eigen::VectorXd s = r.data.smallest_singular_values / r.data.sigma_max;
  ASSERT_GE(s.size(), 7);
  // Four exact gauges at rounding, the pairs resolved above them.
  ASSERT_LT(s[3], 1e-13);
  ASSERT_GT(s[4], 1e-11);
  EXPECT_TRUE(r.time_varying_biases.agree);

  GaugeOptions g;
  g.null_space.relative_tolerance = 2.0 * s[5];
  g.null_space.min_gap = 0.5 * s[6] / s[5];
  ASSERT_GT(g.null_space.min_gap, 2.0);
  const GaugeReport q = AnalyzeGauges(p.get(), g).value();
  const TomComparison& c = q.time_varying_biases;
  ASSERT_TRUE(c.computed);
  EXPECT_EQ(c.jacobian_nullity, 6);
  EXPECT_EQ(c.tom_nullity, 4);
  EXPECT_LT(c.max_principal_angle_rad, kSubspacesAgreeRad);
  EXPECT_FALSE(c.agree);
  EXPECT_TRUE(c.agree_exact);
  EXPECT_TRUE(c.differences.empty()) << c.differences.front();
  EXPECT_EQ(c.near_tolerance.count, 2);
  EXPECT_EQ(c.near_tolerance.in, "the Jacobian");
  ASSERT_EQ(c.near_tolerance.singular_values.size(), 2);
  const Eigen::VectorXd sq = q.data.smallest_singular_values / q.data.sigma_max;
  EXPECT_EQ(c.near_tolerance.singular_values[0], sq[4]);
  EXPECT_EQ(c.near_tolerance.singular_values[1], sq[5]);
  EXPECT_DOUBLE_EQ(c.near_tolerance.gap, sq[4] / sq[3]);
  // The four exact directions of the Jacobian are the TOM's null space: the
  // gauges (translation, yaw).
  EXPECT_EQ(c.tom_description.gauges, kFourGauges);
  // The PWCS TOM's null space (translation only) lies in the Jacobian's too,
  // but the yaw it misses is exact in the Jacobian, not near the tolerance.
  ASSERT_TRUE(q.pwcs.computed);
  EXPECT_LT(q.pwcs.max_principal_angle_rad, kSubspacesAgreeRad);
  EXPECT_FALSE(q.pwcs.agree_exact);
  EXPECT_EQ(q.pwcs.near_tolerance.count, 0);
  EXPECT_FALSE(q.pwcs.differences.empty());

  const std::string text = FormatGaugeText(q);
  EXPECT_NE(text.find("the exact null spaces agree"), std::string::npos) << text;
  EXPECT_NE(text.find("near the tolerance: the Jacobian's 2 further null directions"), std::string::npos) << text;
  const nlohmann::ordered_json j = GaugeJson(q);
  EXPECT_TRUE(j["tom_match_biases"]["agree_exact"].get<bool>());
  EXPECT_EQ(j["tom_match_biases"]["near_tolerance"]["count"].get<int>(), 2);
  EXPECT_FALSE(j["pwcs"].contains("near_tolerance"));
}

// With every landmark surveyed the data are the IMU alone, which leave every
// bias axis free: each is listed, held by the bias prior and the surveyed
// landmarks, at most at the prior's sigma. Where the landmarks are estimated
// the data see the bias axes and none is listed.
TEST(GaugeAnalysis, BiasAxesTheDataLeaveFreeAreListedWithWhatHoldsThem) {
  const std::unique_ptr<SmootherProblem> p = SolvedWithConstantBias(LoadScenario("large-attitude-error").value());
  const GaugeReport r = AnalyzeGauges(p.get()).value();
  const BiasPriorSpec prior = p->dataset().config.bias_prior_or_default();
  for (const char* name : {"accel_bias_x", "accel_bias_y", "accel_bias_z", "gyro_bias_x", "gyro_bias_y", "gyro_bias_z"}) {
    const GaugeEntry* e = Find(r, name);
    ASSERT_NE(e, nullptr) << name;
    EXPECT_EQ(e->free_in_data, 1) << name;
    EXPECT_EQ(e->status, GaugeStatus::kFixed) << name;
    EXPECT_TRUE(FixedBy(*e, "the bias prior")) << name;
    EXPECT_TRUE(FixedBy(*e, "the surveyed landmarks")) << name;
    const bool accel = std::string(name).rfind("accel", 0) == 0;
    EXPECT_EQ(e->unit, accel ? "m/s^2" : "rad/s") << name;
    EXPECT_GT(e->std, 0.0) << name;
    EXPECT_LE(e->std, std::sqrt(accel ? prior.accel_var : prior.gyro_var)) << name;
  }

  const std::unique_ptr<SmootherProblem> q = SolvedWithConstantBias(Shortened("paper-case-2", 10.0));
  const GaugeReport rq = AnalyzeGauges(q.get()).value();
  for (const char* name : {"accel_bias_x", "accel_bias_y", "accel_bias_z", "gyro_bias_x", "gyro_bias_y", "gyro_bias_z"}) {
    EXPECT_EQ(Find(rq, name), nullptr) << name;
  }
  EXPECT_NE(Find(rq, "roll_accel_bias"), nullptr);
}

TEST(GaugeAnalysis, SummaryLineNamesTheSameGauges) {
  BuiltProblem free_gauge = Build(Shortened("paper-case-2", 3.0), GaugeMode::kFree);
  EXPECT_EQ(GaugeSummaryLine(free_gauge.problem.get()), "gauge free: translation_x, translation_y, translation_z, yaw");
  BuiltProblem prior = Build(Shortened("paper-case-2", 3.0), GaugeMode::kPrior);
  EXPECT_EQ(GaugeSummaryLine(prior.problem.get()),
            "gauge translation_x, translation_y, translation_z, yaw fixed by the first-state prior");
}

}  // namespace
}  // namespace obslam
