// The solve form's gauge block (solver/gauge_block.h): its Jacobians against
// central differences at a moved gauge, and the property the tilt is there
// for: at constant attitude the IMU factor, seen through a tilted block with
// the accelerometer-bias shift, does not see the tilt at all.

#include <random>

#include <gtest/gtest.h>

#include "obslam/core/so3.h"
#include "obslam/solver/gauge_block.h"
#include "obslam/solver/gauge_transformed_cost.h"
#include "obslam/solver/imu_factor.h"
#include "obslam/solver/nav_state_block.h"
#include "obslam/solver/nav_state_manifold.h"
#include "cost_function_checker.h"
#include "test_utils.h"

namespace obslam {
namespace {

using testing::MatricesNear;

constexpr double kG = 9.81;

// A gauge block with every coordinate away from zero (the translation too:
// the rotation columns are taken about the origin, not about x' itself).
std::vector<double> MovedGauge(int size) {
  std::vector<double> g = {12.0, -7.0, 3.0, 0.4, 0.15, -0.2};
  g.resize(static_cast<std::size_t>(size));
  return g;
}

NavState SomeState() {
  NavState x;
  x.p_n = {30.0, -12.0, 101.0};
  x.v_n = {4.0, 1.0, -0.3};
  x.C_nb = RotationFromRpy({0.1, -0.2, 0.7});
  return x;
}

TEST(GaugeBlock, TurnsAboutItsCentre) {
  const GaugeBlockSpec spec{kTiltedGaugeBlockSize, Eigen::Vector3d(5.0, -3.0, 100.0)};
  const std::vector<double> g = MovedGauge(spec.size);
  const WorldMotion G = GaugeBlockMotion(g.data(), spec);
  EXPECT_TRUE(MatricesNear(G.Apply(spec.centre), spec.centre + Eigen::Vector3d(g[0], g[1], g[2]), 1e-12));
  EXPECT_TRUE(MatricesNear(G.R, RotationFromRpy({0.0, 0.0, g[3]}) * Exp(Eigen::Vector3d(g[4], g[5], 0.0)), 1e-12));
}

TEST(GaugeBlock, JacobiansMatchCentralDifferencesAtAMovedGauge) {
  const NavStateManifold nav;
  const double h = 1e-6;
  for (int size : {kYawTranslationBlockSize, kTiltedGaugeBlockSize}) {
    const GaugeBlockSpec spec{size, Eigen::Vector3d(5.0, -3.0, 100.0)};
    const std::vector<double> g = MovedGauge(size);
    const NavState x = SomeState();
    const Eigen::Vector3d m(-40.0, 25.0, 3.0);
    const NavStateBlock moved = ToBlock(GaugeBlockMotion(g.data(), spec).Apply(x));
    Eigen::MatrixXd numeric_x(9, size), numeric_m(3, size);
    for (int i = 0; i < size; ++i) {
      std::vector<double> plus = g, minus = g;
      plus[static_cast<std::size_t>(i)] += h;
      minus[static_cast<std::size_t>(i)] -= h;
      const NavStateBlock xp = ToBlock(GaugeBlockMotion(plus.data(), spec).Apply(x));
      const NavStateBlock xm = ToBlock(GaugeBlockMotion(minus.data(), spec).Apply(x));
      Eigen::Matrix<double, 9, 1> dp, dm;
      nav.Minus(xp.data(), moved.data(), dp.data());
      nav.Minus(xm.data(), moved.data(), dm.data());
      numeric_x.col(i) = (dp - dm) / (2 * h);
      numeric_m.col(i) = (GaugeBlockMotion(plus.data(), spec).Apply(m) - GaugeBlockMotion(minus.data(), spec).Apply(m)) /
                         (2 * h);
    }
    EXPECT_TRUE(MatricesNear(GaugeBlockJacobian(FromBlock(moved.data()), g.data(), spec), numeric_x, 1e-6))
        << "state, size " << size;
    EXPECT_TRUE(MatricesNear(GaugeBlockJacobian(GaugeBlockMotion(g.data(), spec).Apply(m), g.data(), spec), numeric_m,
                             1e-6))
        << "landmark, size " << size;
  }
}

TEST(GaugeBlock, TiltBiasShiftIsTheChangeOfGravityInTheFirstBodyFrame) {
  const TiltBiasShift shift{RotationFromRpy({0.3, 0.1, -1.2}), GravityNav(kG)};
  const std::vector<double> g = MovedGauge(kTiltedGaugeBlockSize);
  // s(g) = C_0^T (R^T g_n - g_n), whatever the yaw and translation.
  const Eigen::Matrix3d R = GaugeBlockMotion(g.data(), {kTiltedGaugeBlockSize, Eigen::Vector3d::Zero()}).R;
  EXPECT_TRUE(MatricesNear(shift.Shift(g.data()), shift.C_0.transpose() * (R.transpose() * shift.g_n - shift.g_n), 1e-12));
  Eigen::MatrixXd numeric(3, kTiltedGaugeBlockSize);
  for (int i = 0; i < kTiltedGaugeBlockSize; ++i) {
    std::vector<double> plus = g, minus = g;
    plus[static_cast<std::size_t>(i)] += 1e-6;
    minus[static_cast<std::size_t>(i)] -= 1e-6;
    numeric.col(i) = (shift.Shift(plus.data()) - shift.Shift(minus.data())) / 2e-6;
  }
  EXPECT_TRUE(MatricesNear(shift.Jacobian(g.data()), numeric, 1e-7));
}

// IMU samples of 1 s at 100 Hz with the attitude held at C_nb and a constant
// nav-frame acceleration, read with the accelerometer bias b_a.
std::vector<ImuSample> ConstantAttitudeImu(const Eigen::Matrix3d& C_nb, const Eigen::Vector3d& a_n,
                                           const Eigen::Vector3d& b_a, const Eigen::Vector3d& w_b) {
  std::vector<ImuSample> imu;
  for (int k = 0; k <= 100; ++k) imu.push_back({FromSeconds(0.01 * k), w_b, C_nb.transpose() * (a_n - GravityNav(kG)) + b_a});
  return imu;
}

// r(G(g) x_i, G(g) x_j, b + s(g)) with world gravity against r(x_i, x_j, b).
double LargestChangeUnderTilts(const Eigen::Vector3d& w_b) {
  const NavState x_i = SomeState();
  const ImuBiases bias{Eigen::Vector3d(0.05, -0.03, 0.02), Eigen::Vector3d::Zero()};
  const std::vector<ImuSample> imu = ConstantAttitudeImu(x_i.C_nb, {0.3, -0.2, 0.1}, bias.accel, w_b);
  const ImuPreintegration pre = ImuPreintegration::Between(imu, 0, imu.back().t_ns, ImuBiases{}, {0.01, 0.001});
  const ImuFactor factor(pre, GravityNav(kG));
  NavStateBlock a = ToBlock(x_i), b = ToBlock(pre.Predict(x_i, bias, GravityNav(kG)));
  double bias_block[6] = {bias.accel.x(), bias.accel.y(), bias.accel.z(), 0.0, 0.0, 0.0};
  const TiltBiasShift shift{x_i.C_nb, GravityNav(kG)};
  const GaugeTransformedCost seen(&factor, BlockRoles(FactorKind::kImu), {kTiltedGaugeBlockSize, x_i.p_n}, &shift);
  double zero[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  const double* at_zero[] = {a.data(), b.data(), bias_block, zero};
  Eigen::Matrix<double, 9, 1> r0, r;
  EXPECT_TRUE(seen.Evaluate(at_zero, r0.data(), nullptr));
  double largest = 0.0;
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 0.3);
  for (int trial = 0; trial < 10; ++trial) {
    double g[6] = {10 * n(rng), 10 * n(rng), 10 * n(rng), n(rng), n(rng), n(rng)};
    const double* at[] = {a.data(), b.data(), bias_block, g};
    EXPECT_TRUE(seen.Evaluate(at, r.data(), nullptr));
    largest = std::max(largest, (r - r0).norm());
  }
  return largest;
}

TEST(GaugeBlock, AtConstantAttitudeTheImuFactorDoesNotSeeTheTilt) {
  // Whitened residuals: the IMU factor's information is ~1e4 per unit here.
  EXPECT_LT(LargestChangeUnderTilts(Eigen::Vector3d::Zero()), 1e-6);
  // Turning, it does: the tilt is observable then, as it should be.
  EXPECT_GT(LargestChangeUnderTilts({0.0, 0.0, 0.5}), 1.0);
}

TEST(GaugeTransformedCost, JacobiansMatchCentralDifferencesWithTheTiltAndTheBiasShift) {
  const ImuBiases lin{Eigen::Vector3d(0.01, -0.02, 0.03), Eigen::Vector3d(1e-3, 2e-3, -1e-3)};
  const std::vector<ImuSample> imu = ConstantAttitudeImu(SomeState().C_nb, {0.3, -0.2, 0.1}, lin.accel, {0.1, -0.2, 0.3});
  const ImuFactor factor(ImuPreintegration::Between(imu, 0, imu.back().t_ns, lin, {0.02, 0.002}), GravityNav(kG));
  const TiltBiasShift shift{RotationFromRpy({0.2, 0.1, 0.3}), GravityNav(kG)};
  for (int size : {kYawTranslationBlockSize, kTiltedGaugeBlockSize}) {
    const GaugeTransformedCost seen(&factor, BlockRoles(FactorKind::kImu), {size, Eigen::Vector3d(5.0, -3.0, 100.0)},
                                    size == kTiltedGaugeBlockSize ? &shift : nullptr);
    NavStateBlock a = ToBlock(SomeState());
    NavState x_j = SomeState();
    x_j.p_n += Eigen::Vector3d(4.0, 1.2, -0.4);
    x_j.C_nb = x_j.C_nb * Exp(Eigen::Vector3d(0.1, -0.2, 0.3));
    NavStateBlock b = ToBlock(x_j);
    double bias[6] = {0.02, -0.01, 0.04, 3e-3, 1e-3, -2e-3};
    std::vector<double> g = MovedGauge(size);
    testing::ExpectJacobiansMatchCentralDifferences(seen, {a.data(), b.data(), bias, g.data()}, 1e-5,
                                                    "imu factor through a gauge block of size " + std::to_string(size));
  }
}

}  // namespace
}  // namespace obslam
