// The observability over time (observability_over_time.h): the standard
// deviations implied along the first state's directions as the rows of the
// time-varying and PWCS TOMs come in, with relative-position rows, with bias
// states, and with the bearing rows of pinhole cameras.

#include "obslam/diagnostics/observability_over_time.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

#include "obslam/core/builtin_scenarios.h"
#include "obslam/core/scenario_loader.h"
#include "obslam/core/so3.h"
#include "obslam/diagnostics/dense_tom.h"
#include "obslam/diagnostics/observed_flight.h"
#include "obslam/diagnostics/time_varying_observability.h"

namespace obslam {
namespace {

// The standard deviations of one direction of one analysis, in time order.
std::vector<double> StdOver(const ObservabilityOverTime& over, const char* analysis, const char* direction) {
  std::vector<double> out;
  for (const OverTimeRow& r : over.rows) {
    if (r.analysis == analysis && r.direction == direction) out.push_back(r.std);
  }
  return out;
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


// A 4 s flight past 150 landmarks, seen by one or two pinhole cameras looking
// ahead: every landmark in view, a bearing each.
Scenario PinholeFlight(bool stereo) {
  std::string yaml =
      "name: over-time-pinhole\n"
      "initial: {position: [0, 0, 2], velocity: [1.5, 0.3, 0]}\n"
      "trajectory: {kind: segments, segments: [{duration: 2, specific_force: [0, 0.4, 9.81]},\n"
      "                                        {duration: 2, specific_force: [0.3, -0.4, 10.1]}]}\n"
      "landmarks: {random: {count: 150, min: [2, -12, -4], max: [30, 12, 8], seed: 4}}\n"
      "imu: {rate_hz: 100, accel_noise: 0.01, gyro_noise_deg_s: 0.05}\n"
      "camera:\n  model: pinhole\n  rate_hz: 5\n  pixel_noise: 1\n  cameras:\n"
      "    - {T_BS: [0, 0, 1, 0.1, -1, 0, 0, 0.05, 0, -1, 0, 0, 0, 0, 0, 1], resolution: [640, 480],\n"
      "       intrinsics: [400, 400, 319.5, 239.5], distortion_model: none}\n";
  if (stereo) {
    yaml +=
        "    - {T_BS: [0, 0, 1, 0.1, -1, 0, 0, -0.05, 0, -1, 0, 0, 0, 0, 0, 1], resolution: [640, 480],\n"
        "       intrinsics: [405, 402, 321, 238], distortion_model: none}\n";
  }
  return LoadScenarioFromString(yaml, "over-time-pinhole.yaml").value();
}

OverTimeOptions BearingOptions() {
  OverTimeOptions o;
  o.bearing_noise_rad = 2.5e-3;
  o.prior_position_m = 1.0;
  o.prior_velocity_mps = 0.5;
  o.prior_attitude_rad = 0.3;
  return o;
}

TEST(ObservabilityOverTime, BearingsLeaveTranslationAndYawToTheirPriorsAndObserveRollAndPitch) {
  for (const bool stereo : {true, false}) {
    const ObservedFlight f = ObservedFlightOfScenario(PinholeFlight(stereo)).value();
    ASSERT_FALSE(f.epochs.empty());
    ASSERT_FALSE(f.epochs.back().r_bc.empty()) << "bearing rows expected";
    const OverTimeOptions o = BearingOptions();
    const ObservabilityOverTime over = ComputeObservabilityOverTime(f, o);
    // Translation: the null vector is dp = e_i (and every landmark moved
    // with it), held by the position prior alone.
    for (const char* translation : {"position_x", "position_y", "position_z"}) {
      const std::vector<double> held = StdOver(over, "time_varying", translation);
      ASSERT_GT(held.size(), 10u) << translation;
      for (double std : held) EXPECT_NEAR(std, o.prior_position_m, 1e-3 * o.prior_position_m) << stereo << translation;
    }
    // Yaw: the null vector is psi = e_z, dp = e_z x p0, dv = e_z x v0 (and
    // the landmarks turned with it), so once the data fix everything else
    // the priors on p0 and v0 along it add to the yaw prior's information.
    const NavState& x0 = f.first.state;
    const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
    const double yaw_end =
        1.0 / std::sqrt(1.0 / std::pow(o.prior_attitude_rad, 2) +
                        z.cross(x0.p_n).squaredNorm() / std::pow(o.prior_position_m, 2) +
                        z.cross(x0.v_n).squaredNorm() / std::pow(o.prior_velocity_mps, 2));
    ASSERT_LT(yaw_end, 0.8 * o.prior_attitude_rad) << "the velocity prior should matter here";
    const std::vector<double> yaw = StdOver(over, "time_varying", "yaw");
    for (double std : yaw) {
      EXPECT_GE(std, yaw_end * (1.0 - 1e-3)) << stereo;
      EXPECT_LE(std, o.prior_attitude_rad * (1.0 + 1e-3)) << stereo;
    }
    EXPECT_NEAR(yaw.back(), yaw_end, 1e-3 * yaw_end) << stereo;
    for (const char* observable : {"roll", "pitch"}) {
      EXPECT_LT(StdOver(over, "time_varying", observable).back(), 0.05 * o.prior_attitude_rad)
          << stereo << " " << observable;
    }
    // No frozen-geometry analysis of bearings, and a note that says so.
    EXPECT_TRUE(StdOver(over, "pwcs", "roll").empty());
    EXPECT_NE(std::find_if(over.notes.begin(), over.notes.end(),
                           [](const std::string& n) { return n.rfind("pwcs: not applied", 0) == 0; }),
              over.notes.end());
  }
}

// The landmark-eliminated information of the whole flight equals the dense
// one: the whitened stacked TOM with bearing rows, J^T J plus the priors,
// inverted, gives the same first-state variances.
TEST(ObservabilityOverTime, BearingInformationIsTheWhitenedDenseTomsAtTheEnd) {
  const ObservedFlight f = ObservedFlightOfScenario(PinholeFlight(true)).value();
  const OverTimeOptions o = BearingOptions();
  const ObservabilityOverTime over = ComputeObservabilityOverTime(f, o);

  const int L = static_cast<int>(f.landmarks_n.size());
  DenseTom dense(L);
  AppendTimeVaryingTomRows(f.first, f.epochs, f.landmarks_n, f.g_n, AttitudeSign::kConsistent, &dense);
  const Eigen::MatrixXd J = dense.Matrix() / o.bearing_noise_rad;
  Eigen::VectorXd prior_std(dense.columns());
  prior_std << Eigen::Vector3d::Constant(o.prior_position_m), Eigen::Vector3d::Constant(o.prior_velocity_mps),
      Eigen::Vector3d::Constant(o.prior_attitude_rad), Eigen::VectorXd::Constant(3 * L, o.prior_landmark_m);
  Eigen::MatrixXd information = J.transpose() * J;
  information.diagonal() += prior_std.cwiseProduct(prior_std).cwiseInverse();
  const Eigen::MatrixXd covariance = information.ldlt().solve(Eigen::MatrixXd::Identity(dense.columns(), dense.columns()));
  const std::pair<const char*, int> observed[] = {{"roll", 6}, {"pitch", 7}};
  for (const auto& [name, column] : observed) {
    const double expected = std::sqrt(covariance(column, column));
    EXPECT_NEAR(StdOver(over, "time_varying", name).back(), expected, 1e-6 * expected) << name;
  }
  // The whitening: twice the bearing noise, twice the standard deviation
  // where the rows dominate the prior.
  OverTimeOptions noisier = o;
  noisier.bearing_noise_rad = 2.0 * o.bearing_noise_rad;
  const ObservabilityOverTime twice = ComputeObservabilityOverTime(f, noisier);
  EXPECT_NEAR(StdOver(twice, "time_varying", "roll").back() / StdOver(over, "time_varying", "roll").back(), 2.0, 1e-2);
}

// A camera's options: the pixel noise over its focal length, as an angle.
TEST(ObservabilityOverTime, PinholeOptionsWhitenByThePixelNoiseOverTheFocalLength) {
  const Scenario s = PinholeFlight(true);
  const OverTimeOptions o = OverTimeOptionsOf(s.camera, s.prior, s.landmark_prior_var, false, s.bias_prior);
  const double mean_focal = 0.5 * (400.0 + std::sqrt(405.0 * 402.0));
  EXPECT_NEAR(o.bearing_noise_rad, 1.0 / mean_focal, 1e-12);
}

}  // namespace
}  // namespace obslam
