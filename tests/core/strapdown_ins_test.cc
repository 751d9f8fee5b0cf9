#include "obslam/core/strapdown_ins.h"

#include <cmath>

#include <gtest/gtest.h>

#include "obslam/core/builtin_scenarios.h"
#include "obslam/core/imu_simulator.h"
#include "obslam/core/so3.h"
#include "obslam/core/spline_trajectory.h"
#include "test_utils.h"

namespace obslam {
namespace {

double FinalPositionError(const Trajectory& traj, const ImuSpec& spec) {
  const SimulatedImu imu = SimulateImu(traj, spec, 0);
  const NavState x0 = traj.Sample(traj.start_ns()).state;
  const InsTrajectory ins = Mechanize(x0, imu.samples, traj.gravity_n());
  return (ins.states.back().p_n - traj.Sample(ins.t_ns.back()).state.p_n).norm();
}

TEST(StrapdownIns, NoiseFreePaperFlightReturnsTheTruth) {
  const Scenario s = LoadScenario("paper-section-6").value();
  const auto traj = MakeTrajectory(s).value();
  ImuSpec spec = s.imu;
  spec.accel_noise = spec.gyro_noise = 0.0;
  EXPECT_LT(FinalPositionError(*traj, spec), 1e-3);  // issue bar: under 1 mm after 100 s
  const SimulatedImu imu = SimulateImu(*traj, spec, 0);
  const InsTrajectory ins = Mechanize(s.initial, imu.samples, traj->gravity_n());
  double worst = 0.0;
  for (std::size_t k = 0; k < ins.states.size(); k += 50) {
    worst = std::max(worst, (ins.states[k].p_n - traj->Sample(ins.t_ns[k]).state.p_n).norm());
    EXPECT_LT((ins.states[k].v_n - traj->Sample(ins.t_ns[k]).state.v_n).norm(), 1e-9);
  }
  EXPECT_LT(worst, 1e-6);
}

TEST(StrapdownIns, SecondOrderOnASmoothSpline) {
  // The error of the midpoint scheme shrinks four-fold when the rate doubles.
  std::vector<StampedPose> poses;
  for (int k = 0; k <= 200; ++k) {
    const double t = 0.1 * k;
    StampedPose p;
    p.t_ns = FromSeconds(t);
    p.p_n = {20 * std::sin(0.2 * t), 10 * std::sin(0.4 * t), 5 + std::cos(0.3 * t)};
    p.q_nb = Eigen::Quaterniond(RotationFromRpy({0.3 * std::sin(0.7 * t), 0.2 * std::cos(0.5 * t), 0.4 * t}));
    poses.push_back(p);
  }
  const SplineTrajectory traj = SplineTrajectory::FromPoses(poses, GravityNav(9.81)).value();
  ImuSpec spec;
  std::vector<double> errors;
  for (double rate : {50.0, 100.0, 200.0, 400.0}) {
    spec.rate_hz = rate;
    errors.push_back(FinalPositionError(traj, spec));
  }
  for (std::size_t i = 1; i < errors.size(); ++i) {
    const double ratio = errors[i - 1] / errors[i];
    EXPECT_GT(ratio, 3.4) << "rates " << i;
    EXPECT_LT(ratio, 4.6) << "rates " << i;
  }
  EXPECT_LT(errors.back(), 0.05);
}

TEST(StrapdownIns, KnownBiasesAreRemoved) {
  const Scenario s = LoadScenario("paper-case-2").value();
  const auto traj = MakeTrajectory(s).value();
  ImuSpec spec = s.imu;
  spec.accel_noise = spec.gyro_noise = 0.0;
  spec.bias.accel = {0.02, -0.01, 0.03};
  spec.bias.gyro = {1e-4, 2e-4, -1e-4};
  const SimulatedImu imu = SimulateImu(*traj, spec, 0);
  const InsTrajectory biased = Mechanize(s.initial, imu.samples, traj->gravity_n());
  const InsTrajectory corrected = Mechanize(s.initial, imu.samples, traj->gravity_n(), spec.bias);
  const Eigen::Vector3d truth = traj->Sample(traj->end_ns()).state.p_n;
  EXPECT_GT((biased.states.back().p_n - truth).norm(), 10.0);
  EXPECT_LT((corrected.states.back().p_n - truth).norm(), 1e-6);
  // StateAt between samples continues the same step.
  const TimeNs t = imu.samples[10].t_ns + 3'000'000;
  const NavState x = StateAt(corrected, imu.samples, t, traj->gravity_n(), spec.bias);
  EXPECT_LT((x.p_n - traj->Sample(t).state.p_n).norm(), 1e-9);
}

}  // namespace
}  // namespace obslam
