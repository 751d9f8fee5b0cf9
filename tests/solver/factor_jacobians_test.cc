// Every factor's analytic Jacobian against central differences taken
// through the manifold's Plus, at random points (cost_function_checker.h).

#include <memory>
#include <random>

#include <gtest/gtest.h>

#include "obslam/core/imu_simulator.h"
#include "obslam/core/so3.h"
#include "obslam/core/spline_trajectory.h"
#include "obslam/solver/imu_factor.h"
#include "obslam/solver/landmark_factor.h"
#include "obslam/solver/nav_state_block.h"
#include "obslam/solver/nav_state_manifold.h"
#include "obslam/solver/prior_factors.h"
#include "cost_function_checker.h"
#include "test_utils.h"

namespace obslam {
namespace {

NavState RandomState(std::mt19937& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  NavState x;
  x.p_n = {20 * g(rng), 20 * g(rng), 5 * g(rng)};
  x.v_n = {2 * g(rng), 2 * g(rng), 0.5 * g(rng)};
  x.C_nb = Exp(Eigen::Vector3d(g(rng), g(rng), g(rng)));
  return x;
}

void ExpectJacobiansCorrect(const ceres::CostFunction& cost, std::vector<double*> blocks, double tolerance,
                            const std::string& what) {
  testing::ExpectJacobiansMatchCentralDifferences(cost, std::move(blocks), tolerance, what);
}

std::vector<ImuSample> Imu(double duration_s) {
  std::vector<StampedPose> poses;
  for (int k = 0; k <= 60; ++k) {
    const double t = 0.05 * k;
    poses.push_back({FromSeconds(t), {std::sin(t), 2 * std::cos(0.7 * t), 0.2 * t},
                     Eigen::Quaterniond(RotationFromRpy({0.2 * std::sin(t), 0.1 * t, 0.5 * t}))});
  }
  const SplineTrajectory traj = SplineTrajectory::FromPoses(poses, GravityNav(9.81)).value();
  ImuSpec spec;
  spec.rate_hz = 200;
  std::vector<ImuSample> imu = SimulateImu(traj, spec, 0).samples;
  imu.resize(static_cast<std::size_t>(duration_s * 200) + 1);
  return imu;
}

TEST(FactorJacobians, ImuFactor) {
  std::mt19937 rng(1);
  const std::vector<ImuSample> imu = Imu(0.5);
  ImuBiases lin;
  lin.accel = {0.01, -0.02, 0.03};
  lin.gyro = {1e-3, 2e-3, -1e-3};
  const ImuFactor factor(ImuPreintegration::Between(imu, 0, imu.back().t_ns, lin, {0.02, 0.002}),
                         GravityNav(9.81));
  for (int trial = 0; trial < 10; ++trial) {
    NavStateBlock a = ToBlock(RandomState(rng)), b = ToBlock(RandomState(rng));
    double bias[6] = {0.02, -0.01, 0.04, 3e-3, 1e-3, -2e-3};
    ExpectJacobiansCorrect(factor, {a.data(), b.data(), bias}, 1e-6, "imu factor trial " + std::to_string(trial));
  }
}

TEST(FactorJacobians, ImuFactorResidualVanishesOnConsistentStates) {
  const std::vector<ImuSample> imu = Imu(0.5);
  const ImuPreintegration pre = ImuPreintegration::Between(imu, 0, imu.back().t_ns, {}, {0.02, 0.002});
  std::mt19937 rng(2);
  const NavState x_i = RandomState(rng);
  const NavState x_j = pre.Predict(x_i, {}, GravityNav(9.81));
  const ImuFactor factor(pre, GravityNav(9.81));
  NavStateBlock a = ToBlock(x_i), b = ToBlock(x_j);
  double bias[6] = {0, 0, 0, 0, 0, 0};
  const double* params[3] = {a.data(), b.data(), bias};
  Eigen::Matrix<double, 9, 1> r;
  ASSERT_TRUE(factor.Evaluate(params, r.data(), nullptr));
  EXPECT_LT(r.norm(), 1e-8);
}

TEST(FactorJacobians, LandmarkFactorBothSensors) {
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  for (CameraModel model : {CameraModel::kRelativePosition, CameraModel::kRangeBearingElevation}) {
    for (int trial = 0; trial < 10; ++trial) {
      const NavState x = RandomState(rng);
      Eigen::Vector3d m = x.p_n + Eigen::Vector3d(10 * g(rng), 10 * g(rng), 10 * g(rng));
      const Eigen::Vector3d z =
          PredictMeasurement(model, x.C_nb.transpose() * (m - x.p_n)) + Eigen::Vector3d(0.1, 0.01, -0.02);
      const LandmarkFactor factor(model, z, {0.5, 0.01, 0.02});
      NavStateBlock a = ToBlock(x);
      ExpectJacobiansCorrect(factor, {a.data(), m.data()}, 1e-6, ToString(model));
    }
  }
}

TEST(FactorJacobians, PriorsAndBiasFactors) {
  std::mt19937 rng(4);
  for (int trial = 0; trial < 10; ++trial) {
    const NavState x = RandomState(rng);
    NavState x0 = x;
    x0.C_nb = Exp(Eigen::Vector3d(0.3, -0.2, 0.5)) * x.C_nb;
    x0.p_n += Eigen::Vector3d(1, 2, 3);
    NavStateBlock a = ToBlock(x);
    ExpectJacobiansCorrect(NavStatePriorFactor(x0, {1.0, 0.5, 0.01}), {a.data()}, 1e-6, "nav state prior");
    ExpectJacobiansCorrect(PositionFactor({1, 2, 3}, 0.3), {a.data()}, 1e-6, "position factor");
    ExpectJacobiansCorrect(PositionFactor({1, 2, 3}, 0.3, -0.008, {0.5, -0.2, 9.7}, GravityNav(9.81)), {a.data()},
                           1e-6, "position factor with a propagated offset");
    Eigen::Vector3d m(1, 2, 3);
    ExpectJacobiansCorrect(LandmarkPriorFactor({0, 1, 0}, 4.0), {m.data()}, 1e-6, "landmark prior");
    double bi[6] = {0.1, 0.2, 0.3, 0.01, 0.02, 0.03}, bj[6] = {0.2, 0.1, 0.3, 0.02, 0.01, 0.0};
    ExpectJacobiansCorrect(BiasRandomWalkFactor(0.003, 2e-5, 0.1), {bi, bj}, 1e-6, "bias random walk");
    ExpectJacobiansCorrect(BiasPriorFactor({}, 0.1, 0.01), {bi}, 1e-6, "bias prior");
  }
  // The prior's residual is the error state of the prior mean: zero at it.
  std::mt19937 rng2(5);
  const NavState x = RandomState(rng2);
  NavStateBlock a = ToBlock(x);
  const double* params[1] = {a.data()};
  Eigen::Matrix<double, 9, 1> r;
  ASSERT_TRUE(NavStatePriorFactor(x, {1, 1, 1}).Evaluate(params, r.data(), nullptr));
  EXPECT_LT(r.norm(), 1e-12);
}

}  // namespace
}  // namespace obslam
