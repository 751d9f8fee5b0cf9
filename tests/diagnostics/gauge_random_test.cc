// The gauge analysis on random segment flights (random forces, landmarks,
// visibility; with and without a prior, position fixes, surveyed landmarks,
// landmark priors, in every gauge mode): its data null space (sparse subspace
// iteration) and its posed null space (derived from the data null space and
// the factors beyond the data) against independent dense SVDs of the data
// and posed Jacobians, by principal angles; and every reported count against
// its names.

#include <algorithm>
#include <random>
#include <set>
#include <sstream>

#include <ceres/crs_matrix.h>
#include <gtest/gtest.h>

#include "obslam/core/simulation.h"
#include "obslam/diagnostics/gauge_analysis.h"
#include "obslam/diagnostics/numerical_rank.h"
#include "obslam/diagnostics/problem_jacobian.h"
#include "obslam/diagnostics/subspace.h"
#include "obslam/solver/batch_smoother.h"
#include "scenario_fixtures.h"

namespace obslam {
namespace {

Eigen::MatrixXd Dense(const ceres::CRSMatrix& J) {
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(J.num_rows, J.num_cols);
  for (int r = 0; r < J.num_rows; ++r) {
    for (int i = J.rows[static_cast<std::size_t>(r)]; i < J.rows[static_cast<std::size_t>(r) + 1]; ++i) {
      D(r, J.cols[static_cast<std::size_t>(i)]) = J.values[static_cast<std::size_t>(i)];
    }
  }
  return D;
}

// The posed Jacobian's null space (held directions without columns) in the
// data Jacobian's columns (held coordinates zero).
Eigen::MatrixXd PosedReference(SmootherProblem* p, const ProblemJacobian& data) {
  const ProblemJacobian posed = ExtractJacobian(p, AnyFactor);
  const RankResult r = ComputeNumericalRank(Dense(posed.J));
  Eigen::MatrixXd N = Eigen::MatrixXd::Zero(data.columns, r.nullity());
  const auto place = [&](const std::vector<JacobianBlock>& from, const std::vector<JacobianBlock>& to) {
    for (std::size_t b = 0; b < from.size(); ++b) {
      for (std::size_t i = 0; i < from[b].columns.size(); ++i) {
        if (from[b].columns[i] >= 0) N.row(to[b].columns[i]) = r.null_space.row(from[b].columns[i]);
      }
    }
  };
  place(posed.states, data.states);
  place(posed.biases, data.biases);
  place(posed.landmarks, data.landmarks);
  return N;
}

struct RandomCase {
  Scenario scenario;
  GaugeMode gauge;
  bool known_landmark = false;
  bool landmark_prior = false;
  bool seen_once = false;  // each landmark observed once: the data fix little
  std::string text;
};

RandomCase MakeCase(std::mt19937& rng, int trial) {
  RandomCase c;
  c.scenario = testing::RandomScenario(rng, 0);
  c.scenario.imu.rate_hz = 100.0;
  c.scenario.imu.accel_noise = 0.01;
  c.scenario.imu.gyro_noise = 0.002;
  c.scenario.camera.model = CameraModel::kRelativePosition;
  c.scenario.camera.rate_hz = 4.0;
  c.scenario.camera.position_noise = 0.1;
  c.scenario.prior = PriorSpec{1.0, 1.0, 0.01};
  c.scenario.landmark_prior_var = 1.0;
  const GaugeMode modes[3] = {GaugeMode::kPrior, GaugeMode::kFixed, GaugeMode::kFree};
  c.gauge = modes[trial % 3];
  if (rng() % 3 == 0) c.scenario.gps = PositionFixSpec{1.0, 0.5};
  c.known_landmark = rng() % 3 == 0;
  c.landmark_prior = rng() % 4 == 0;
  c.seen_once = rng() % 5 == 0;
  std::ostringstream text;
  text << ToString(c.gauge) << (c.scenario.gps ? "+fixes" : "") << (c.known_landmark ? "+known" : "")
       << (c.landmark_prior ? "+landmark-priors" : "") << (c.seen_once ? ", landmarks seen once" : "") << ", " << c.scenario.trajectory.segments.size() << " segments, "
       << c.scenario.landmarks.size() << " landmarks";
  c.text = text.str();
  return c;
}

TEST(GaugeRandom, DataAndPosedNullSpacesMatchDenseSvdsAndCountsMatchNames) {
  std::mt19937 rng(2026);
  int rank_deficient_as_posed = 0;
  int data_beyond_the_gauge = 0;  // data nullity above 4
  for (int trial = 0; trial < 20; ++trial) {
    const RandomCase c = MakeCase(rng, trial);
    SimulationOptions so;
    so.seed = static_cast<std::uint64_t>(trial) + 1;
    Dataset d = SimulateDataset(c.scenario, so).value().dataset;
    if (c.known_landmark) (*d.landmarks)[0].known = true;
    if (c.seen_once) {
      std::vector<Observation> first;
      std::set<int> seen;
      for (const Observation& o : d.observations) {
        if (seen.insert(o.landmark_id).second) first.push_back(o);
      }
      d.observations = first;
    }
    SmootherOptions options;
    options.progress = false;
    options.gauge = c.gauge;
    options.landmark_prior = c.landmark_prior;
    std::unique_ptr<SmootherProblem> p = SmootherProblem::Build(d, options).value();
    ASSERT_TRUE(Solve(options, p.get()).converged) << c.text;
    GaugeOptions g;
    g.null_space.method = NullSpaceMethod::kSparse;
    const GaugeReport r = AnalyzeGauges(p.get(), g).value();

    const ProblemJacobian data = ExtractJacobian(p.get(), IsData, true);
    const RankResult dense_data = ComputeNumericalRank(Dense(data.J));
    ASSERT_EQ(r.data.nullity(), dense_data.nullity()) << c.text;
    EXPECT_LT(MaxPrincipalAngle(r.data.basis, dense_data.NullBasis()), 1e-6) << c.text;
    const Eigen::MatrixXd posed = PosedReference(p.get(), data);
    ASSERT_EQ(r.posed.nullity(), posed.cols()) << c.text;
    EXPECT_LT(MaxPrincipalAngle(r.posed.basis, posed), 1e-6) << c.text;
    rank_deficient_as_posed += r.posed.nullity() > 0;
    data_beyond_the_gauge += r.data.nullity() > 4;

    // Counts are those of the names.
    EXPECT_EQ(r.data_description.count(), r.data.nullity()) << c.text << ": " << r.data_description.Text();
    EXPECT_EQ(r.posed_description.count(), r.posed.nullity()) << c.text << ": " << r.posed_description.Text();
    for (const TomComparison* t : {&r.time_varying, &r.pwcs, &r.linear_model}) {
      EXPECT_EQ(t->tom_description.count(), t->tom_nullity) << c.text << ": " << t->against;
      EXPECT_EQ(t->jacobian_description.count(), t->jacobian_nullity) << c.text << ": " << t->against;
    }
    // The data null space is the TOM's at the estimate (with landmarks seen
    // once, the TOM from too few epochs is not the smoother's problem).
    if (!c.seen_once) {
      EXPECT_TRUE(r.time_varying.agree) << c.text << ": " << r.time_varying.max_principal_angle_rad;
    }
    // The table: a gauge is free exactly when it lies in the posed null space.
    for (const GaugeEntry& e : r.gauges) {
      EXPECT_EQ(e.status == GaugeStatus::kFree, e.free_as_posed > 0) << c.text << ": " << e.name;
    }
  }
  // The cases include rank-deficient posed problems (free gauge; one
  // surveyed landmark) and well-posed ones.
  EXPECT_GT(rank_deficient_as_posed, 0);
  EXPECT_LT(rank_deficient_as_posed, 20);
  EXPECT_GT(data_beyond_the_gauge, 0);
}

TEST(GaugeRandom, ThreeSegmentFlightWithAPriorIsWellPosed) {
  // 30 s level, 20 s with f = (0.3, 0, g), 20 s with f = (0, -0.2, 9.91);
  // three landmarks seen in one or two segments; a prior on the first state.
  std::mt19937 rng(1);
  Scenario s = testing::RandomScenario(rng, 0);
  s.initial.p_n = {0, 0, 100};
  s.initial.v_n = {0, 1, 0};
  s.trajectory.segments = {{30.0, {0, 0, 9.81}}, {20.0, {0.3, 0, 9.81}}, {20.0, {0, -0.2, 9.91}}};
  s.landmarks = {{1, {0, 10, 0}, false}, {2, {30, 40, 0}, false}, {3, {60, 30, 10}, false}};
  s.visibility = std::vector<std::vector<int>>{{1}, {1, 2}, {2, 3}};
  s.imu.rate_hz = 100.0;
  s.imu.accel_noise = 0.01;
  s.imu.gyro_noise = 0.1 * 3.14159265358979 / 180.0;
  s.camera.model = CameraModel::kRelativePosition;
  s.camera.rate_hz = 25.0;
  s.camera.position_noise = 0.1;
  s.prior = PriorSpec{1.0, 1.0, 0.0873};
  const Dataset d = SimulateDataset(s, {}).value().dataset;
  SmootherOptions options;
  options.progress = false;
  std::unique_ptr<SmootherProblem> p = SmootherProblem::Build(d, options).value();
  ASSERT_TRUE(Solve(options, p.get()).converged);
  const GaugeReport r = AnalyzeGauges(p.get()).value();
  EXPECT_EQ(r.data.nullity(), 4);
  EXPECT_EQ(r.posed.nullity(), 0);
  EXPECT_TRUE(r.posed.weak.empty());
  for (const char* name : {"translation_x", "translation_y", "translation_z", "yaw"}) {
    const auto e = std::find_if(r.gauges.begin(), r.gauges.end(), [&](const GaugeEntry& x) { return x.name == name; });
    ASSERT_NE(e, r.gauges.end());
    EXPECT_EQ(e->status, GaugeStatus::kFixed) << name;
    EXPECT_EQ(e->fixed_by, std::vector<std::string>{"the first-state prior"}) << name;
  }
  // Three segments, found in the specific force.
  EXPECT_NE(r.pwcs.against.find("3 segments"), std::string::npos) << r.pwcs.against;
}

}  // namespace
}  // namespace obslam
