#include "obslam/core/imu_simulator.h"

#include <cmath>

#include <gtest/gtest.h>

#include "obslam/core/builtin_scenarios.h"
#include "obslam/core/segments_trajectory.h"
#include "obslam/core/so3.h"
#include "test_utils.h"

namespace obslam {
namespace {

SegmentsTrajectory TiltedFlight() {
  NavState x0;
  x0.p_n = {0, 0, 50};
  x0.v_n = {3, 0, 0};
  x0.C_nb = RotationFromRpy({0.1, -0.2, 0.7});
  return SegmentsTrajectory(x0, {{2.0, {0.5, 0.0, 9.81}}, {3.0, {0.0, -0.3, 9.9}}}, GravityNav(9.81));
}

TEST(ImuSimulator, NoiseFreeSamplesAreTheBodySpecificForce) {
  const SegmentsTrajectory traj = TiltedFlight();
  ImuSpec spec;
  spec.rate_hz = 100;
  const SimulatedImu imu = SimulateImu(traj, spec, 1);
  ASSERT_EQ(imu.samples.size(), 501u);  // 0 .. 5 s inclusive
  EXPECT_EQ(imu.samples[1].t_ns, 10'000'000);
  const Eigen::Matrix3d C = RotationFromRpy({0.1, -0.2, 0.7});
  EXPECT_TRUE(testing::MatricesNear(imu.samples[0].f_b, C.transpose() * Eigen::Vector3d(0.5, 0, 9.81), 1e-14));
  EXPECT_TRUE(testing::MatricesNear(imu.samples[250].f_b, C.transpose() * Eigen::Vector3d(0, -0.3, 9.9), 1e-14));
  EXPECT_TRUE(testing::MatricesNear(imu.samples[199].f_b, C.transpose() * Eigen::Vector3d(0.5, 0, 9.81), 1e-14));
  EXPECT_EQ(imu.samples[17].omega_b.norm(), 0.0);
}

TEST(ImuSimulator, WhiteNoiseHasThePerSampleSigma) {
  const SegmentsTrajectory traj = TiltedFlight();
  ImuSpec spec;
  spec.rate_hz = 10000;
  spec.accel_noise = 0.01;
  spec.gyro_noise = 0.1 * 3.14159265358979 / 180;
  spec.bias.accel = {0.1, -0.2, 0.05};
  spec.bias.gyro = {1e-3, 0, -2e-3};
  const SimulatedImu noisy = SimulateImu(traj, spec, 5);
  ImuSpec clean_spec;
  clean_spec.rate_hz = 10000;
  const SimulatedImu clean = SimulateImu(traj, clean_spec, 5);
  ASSERT_EQ(noisy.samples.size(), clean.samples.size());
  Eigen::Vector3d mean_a = Eigen::Vector3d::Zero(), mean_g = Eigen::Vector3d::Zero();
  Eigen::Vector3d var_a = Eigen::Vector3d::Zero(), var_g = Eigen::Vector3d::Zero();
  const double n = static_cast<double>(noisy.samples.size());
  for (std::size_t k = 0; k < noisy.samples.size(); ++k) {
    const Eigen::Vector3d ea = noisy.samples[k].f_b - clean.samples[k].f_b - spec.bias.accel;
    const Eigen::Vector3d eg = noisy.samples[k].omega_b - clean.samples[k].omega_b - spec.bias.gyro;
    mean_a += ea / n;
    mean_g += eg / n;
    var_a += ea.cwiseAbs2() / n;
    var_g += eg.cwiseAbs2() / n;
  }
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(std::sqrt(var_a[i]), spec.accel_noise, 0.02 * spec.accel_noise);
    EXPECT_NEAR(std::sqrt(var_g[i]), spec.gyro_noise, 0.02 * spec.gyro_noise);
    EXPECT_NEAR(mean_a[i], 0.0, 5 * spec.accel_noise / std::sqrt(n));
  }
  EXPECT_EQ(noisy.true_biases[123].accel, spec.bias.accel);
}

TEST(ImuSimulator, BiasRandomWalkVarianceGrowsLinearly) {
  // Var(b(T) - b(0)) = rw^2 T, checked over 400 independent seeds.
  const SegmentsTrajectory traj = TiltedFlight();
  ImuSpec spec;
  spec.rate_hz = 100;
  spec.accel_bias_random_walk = 0.003;
  double sum2 = 0.0;
  const int seeds = 400;
  for (int seed = 0; seed < seeds; ++seed) {
    const SimulatedImu imu = SimulateImu(traj, spec, static_cast<std::uint64_t>(seed));
    sum2 += (imu.true_biases.back().accel - imu.true_biases.front().accel).squaredNorm();
  }
  const double expected = 3.0 * spec.accel_bias_random_walk * spec.accel_bias_random_walk * 5.0;
  EXPECT_NEAR(sum2 / seeds, expected, 0.15 * expected);
}

TEST(ImuSimulator, SameSeedReproducesBitForBit) {
  const Scenario s = LoadScenario("paper-section-6").value();
  const auto traj = MakeTrajectory(s).value();
  const SimulatedImu a = SimulateImu(*traj, s.imu, 99);
  const SimulatedImu b = SimulateImu(*traj, s.imu, 99);
  const SimulatedImu c = SimulateImu(*traj, s.imu, 100);
  ASSERT_EQ(a.samples.size(), 10001u);
  for (std::size_t k = 0; k < a.samples.size(); k += 97) {
    EXPECT_EQ(a.samples[k].f_b, b.samples[k].f_b);
    EXPECT_EQ(a.samples[k].omega_b, b.samples[k].omega_b);
  }
  EXPECT_NE(a.samples[5].f_b, c.samples[5].f_b);
}

}  // namespace
}  // namespace obslam
