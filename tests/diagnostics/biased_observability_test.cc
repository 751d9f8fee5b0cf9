// The time-varying TOM with constant IMU bias errors (time_varying_observability.h's
// biased rows, gauge_directions.h's BiasDirections), by directions: the closed-form
// world motions annihilate it, the tilt/accelerometer-bias pairs exactly when the
// attitude stays constant, and the eliminated path spans the dense null space.

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "obslam/core/ins_bias_error_model.h"
#include "obslam/diagnostics/dense_tom.h"
#include "obslam/diagnostics/landmark_eliminated_tom.h"
#include "obslam/diagnostics/observability_analysis.h"
#include "obslam/diagnostics/subspace.h"
#include "obslam/diagnostics/time_varying_observability.h"
#include "scenario_fixtures.h"

namespace obslam {
namespace {

constexpr double kImuRateHz = 100.0;

// A circle of radius 60 m at 0.1 rad/s, climbing and sinking by 2 m; with
// `rotate`, heading along the track and rolling by 0.2 sin(0.7 t), else at the
// fixed attitude C0.
class CircleFlight final : public Trajectory {
 public:
  CircleFlight(bool rotate, const Eigen::Matrix3d& C0) : rotate_(rotate), C0_(C0) {}
  TimeNs start_ns() const override { return 0; }
  TimeNs end_ns() const override { return FromSeconds(30.0); }
  Eigen::Vector3d gravity_n() const override { return GravityNav(9.81); }
  TrajectorySample Sample(TimeNs t_ns) const override {
    const double t = ToSeconds(t_ns), w = 0.1, R = 60.0;
    TrajectorySample s;
    s.state.p_n = {R * std::cos(w * t), R * std::sin(w * t), 100.0 + 2.0 * std::sin(0.3 * t)};
    s.state.v_n = {-R * w * std::sin(w * t), R * w * std::cos(w * t), 0.6 * std::cos(0.3 * t)};
    s.a_n = {-R * w * w * std::cos(w * t), -R * w * w * std::sin(w * t), -0.18 * std::sin(0.3 * t)};
    s.f_n = s.a_n - gravity_n();
    s.state.C_nb = rotate_ ? Eigen::Matrix3d(Eigen::AngleAxisd(w * t + 1.5708, Eigen::Vector3d::UnitZ()) *
                                             Eigen::AngleAxisd(0.2 * std::sin(0.7 * t), Eigen::Vector3d::UnitX()))
                           : C0_;
    return s;
  }

 private:
  bool rotate_;
  Eigen::Matrix3d C0_;
};

struct BiasedFlight {
  std::vector<Eigen::Vector3d> landmarks_n;
  ObservationSchedule schedule;
};

// Every landmark seen at 5 Hz.
BiasedFlight LandmarksInView(std::mt19937& rng, int landmarks) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  BiasedFlight f;
  for (int l = 0; l < landmarks; ++l) f.landmarks_n.push_back({100 * u(rng), 100 * u(rng), 5 * u(rng)});
  for (int k = 1; k <= 150; ++k) {
    CameraEpoch e{FromSeconds(0.2 * k), {}};
    for (int l = 0; l < landmarks; ++l) e.landmarks.push_back(l);
    f.schedule.epochs.push_back(e);
    f.schedule.num_observations += static_cast<std::size_t>(landmarks);
  }
  return f;
}

Eigen::MatrixXd DenseBiasedTom(const Trajectory& trajectory, const std::vector<Eigen::Vector3d>& landmarks_n,
                               const ObservationSchedule& schedule) {
  BiasedDenseTom tom(static_cast<int>(landmarks_n.size()));
  AppendBiasedTimeVaryingTomRows(trajectory, landmarks_n, schedule, kImuRateHz, &tom);
  return tom.Matrix();
}

// The world rotated by 1 rad about `axis` (through the origin), with the
// constant accelerometer bias that keeps the IMU's specific force at constant
// attitude C0 (gauge_directions.h): (a x p0, a x v0, -a, C0^T (g x a), 0, a x m_l).
Eigen::VectorXd WorldRotation(const NavState& x0, const Eigen::Vector3d& g_n,
                              const std::vector<Eigen::Vector3d>& landmarks_n, const Eigen::Vector3d& a,
                              bool with_bias) {
  Eigen::VectorXd n = Eigen::VectorXd::Zero(15 + 3 * static_cast<int>(landmarks_n.size()));
  n.head<3>() = a.cross(x0.p_n);
  n.segment<3>(3) = a.cross(x0.v_n);
  n.segment<3>(6) = -a;
  if (with_bias) n.segment<3>(kAccelBias) = x0.C_nb.transpose() * g_n.cross(a);
  for (std::size_t l = 0; l < landmarks_n.size(); ++l) n.segment<3>(15 + 3 * static_cast<int>(l)) = a.cross(landmarks_n[l]);
  return n;
}

Eigen::VectorXd WorldTranslation(int axis, int landmarks) {
  Eigen::VectorXd n = Eigen::VectorXd::Zero(15 + 3 * landmarks);
  n[axis] = 1.0;
  for (int l = 0; l < landmarks; ++l) n[15 + 3 * l + axis] = 1.0;
  return n;
}

TEST(BiasedObservability, AtConstantAttitudeTheTiltBiasPairsAreNullAndATurnMakesThemObservable) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::Matrix3d C0 = Eigen::Quaterniond::UnitRandom().toRotationMatrix();
    const BiasedFlight f = LandmarksInView(rng, 3 + trial);
    const int L = static_cast<int>(f.landmarks_n.size());
    for (bool rotate : {false, true}) {
      const CircleFlight trajectory(rotate, C0);
      const NavState x0 = trajectory.Sample(0).state;
      const Eigen::MatrixXd Q = DenseBiasedTom(trajectory, f.landmarks_n, f.schedule);
      const RankResult r = ComputeNumericalRank(Q);
      const std::string what = (rotate ? "turning, trial " : "constant attitude, trial ") + std::to_string(trial);
      EXPECT_EQ(r.nullity(), rotate ? 4 : 6) << what;
      EXPECT_GT(r.gap, 1e6) << what;
      // The gauges of inertial SLAM annihilate the TOM with biases, whatever the motion.
      for (int i = 0; i < 3; ++i) EXPECT_LT(testing::ScaledResidual(Q, WorldTranslation(i, L)), 1e-10) << what;
      const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
      EXPECT_LT(testing::ScaledResidual(Q, WorldRotation(x0, trajectory.gravity_n(), f.landmarks_n, up, false)), 1e-10)
          << what;
      for (int i = 0; i < 2; ++i) {
        const Eigen::Vector3d a = Eigen::Vector3d::Unit(i);
        const Eigen::VectorXd tilt = WorldRotation(x0, trajectory.gravity_n(), f.landmarks_n, a, true);
        const double residual = testing::ScaledResidual(Q, tilt);
        if (rotate) {
          EXPECT_GT(residual, 1e-4) << what << " axis " << i;
        } else {
          EXPECT_LT(residual, 1e-10) << what << " axis " << i;
        }
        // A tilt alone, without the bias that hides it, is observable either way.
        EXPECT_GT(testing::ScaledResidual(Q, WorldRotation(x0, trajectory.gravity_n(), f.landmarks_n, a, false)), 1e-4)
            << what << " axis " << i;
      }
      // The null space is spanned by exactly those closed-form directions.
      Eigen::MatrixXd expected(Q.cols(), rotate ? 4 : 6);
      for (int i = 0; i < 3; ++i) expected.col(i) = WorldTranslation(i, L);
      expected.col(3) = WorldRotation(x0, trajectory.gravity_n(), f.landmarks_n, up, false);
      if (!rotate) {
        for (int i = 0; i < 2; ++i) {
          expected.col(4 + i) = WorldRotation(x0, trajectory.gravity_n(), f.landmarks_n, Eigen::Vector3d::Unit(i), true);
        }
      }
      if (r.nullity() == expected.cols()) {
        EXPECT_LT(MaxPrincipalAngle(r.NullBasis(), OrthonormalBasis(expected)), 1e-6) << what;
      }
    }
  }
}

TEST(BiasedObservability, TheEliminatedPathSpansTheDenseNullSpace) {
  std::mt19937 rng(11);
  for (bool rotate : {false, true}) {
    const BiasedFlight f = LandmarksInView(rng, 4);
    const CircleFlight trajectory(rotate, Eigen::Matrix3d::Identity());
    // A fifth landmark nobody sees: its three axes are null.
    std::vector<Eigen::Vector3d> landmarks_n = f.landmarks_n;
    landmarks_n.push_back({10.0, 20.0, 0.0});
    BiasedLandmarkEliminatedTom eliminated(static_cast<int>(landmarks_n.size()));
    AppendBiasedTimeVaryingTomRows(trajectory, landmarks_n, f.schedule, kImuRateHz, &eliminated);
    const RankResult e = eliminated.Analyze({});
    const RankResult d = ComputeNumericalRank(DenseBiasedTom(trajectory, landmarks_n, f.schedule));
    EXPECT_EQ(e.nullity(), (rotate ? 4 : 6) + 3);
    ASSERT_EQ(e.nullity(), d.nullity());
    EXPECT_LT(MaxPrincipalAngle(e.NullBasis(), d.NullBasis()), 1e-6);
  }
}

TEST(BiasedObservability, ThePapersFlightsNameTheTiltBiasPairsOnRandomFlightsToo) {
  std::vector<Scenario> scenarios;
  for (int c = 1; c <= 4; ++c) scenarios.push_back(testing::PaperCase(c));
  scenarios.push_back(LoadScenario("paper-section-6").value());
  std::mt19937 rng(5);
  for (int i = 0; i < 20; ++i) {
    Scenario s = testing::RandomScenario(rng, /*never_seen=*/i % 2);
    s.initial.C_nb = Eigen::Quaterniond::UnitRandom().toRotationMatrix();
    scenarios.push_back(s);
  }
  for (const Scenario& s : scenarios) {
    ObservabilityOptions options;
    options.biases = true;
    const ObservabilityReport r = AnalyzeObservability(s, options).value();
    ASSERT_TRUE(r.has_biases) << s.name;
    const std::vector<std::string>& null = r.biased.null_space.gauges;
    for (const char* g : {"translation_x", "translation_y", "translation_z", "yaw", "roll_accel_bias",
                          "pitch_accel_bias"}) {
      EXPECT_NE(std::find(null.begin(), null.end(), g), null.end()) << s.name << ": " << g << " not in "
                                                                     << r.biased.null_space.Text();
    }
    EXPECT_TRUE(r.biased.null_space.unexplained.empty()) << s.name << ": " << r.biased.null_space.Text();
    EXPECT_EQ(r.biased.rank.nullity(), 6 + 3 * static_cast<int>(r.never_seen_ids.size())) << s.name;
    EXPECT_EQ(r.biased.rank.weak, 0) << s.name;
    // The bias-free analysis is the one it was: the pairs' extra nullity is
    // the biases' (two more null directions, six more columns).
    EXPECT_EQ(r.biased.rank.nullity(), r.time_varying.rank.nullity() + 2) << s.name;
  }
}

TEST(BiasedObservability, ThePaperSignIsRefusedWithBiases) {
  ObservabilityOptions options;
  options.biases = true;
  options.sign = AttitudeSign::kPaper;
  const StatusOr<ObservabilityReport> r = AnalyzeObservability(testing::PaperCase(2), options);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("consistent"), std::string::npos) << r.status().message();
}

}  // namespace
}  // namespace obslam
