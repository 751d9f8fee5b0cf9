#include "obslam/core/ins_bias_error_model.h"

#include <random>

#include <gtest/gtest.h>
#include <unsupported/Eigen/MatrixFunctions>

#include "obslam/core/imu_integration.h"
#include "obslam/core/so3.h"
#include "imu_step_error.h"
#include "test_utils.h"

namespace obslam {
namespace {

using Vector15d = Eigen::Matrix<double, 15, 1>;

TEST(InsBiasErrorModel, TransitionIsTheJacobianOfTheImuStep) {
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  const auto random3 = [&](double s) { return Eigen::Vector3d(s * n(rng), s * n(rng), s * n(rng)); };
  const Eigen::Vector3d g_n = GravityNav(9.81);
  for (int trial = 0; trial < 20; ++trial) {
    testing::ImuStepCase c;
    c.x_hat.p_n = random3(10.0);
    c.x_hat.v_n = random3(3.0);
    c.x_hat.C_nb = Exp(random3(1.0));
    c.reading.omega_b = random3(1.0);
    c.reading.f_b = Eigen::Vector3d(0, 0, 9.81) + random3(2.0);
    c.b_hat = {random3(0.1), random3(0.01)};
    c.g_n = g_n;
    c.dt = trial % 2 == 0 ? 0.005 : 0.2;  // a 200 Hz sample and a long one
    const Matrix15d Phi = BiasedErrorTransitionAlong(c.x_hat, c.NominalEnd(), c.dt, g_n);
    const Eigen::MatrixXd numeric = testing::NumericJacobian(
        [&](const Eigen::VectorXd& dx) { return testing::ImuStepError(c, dx); }, Eigen::VectorXd::Zero(15));
    EXPECT_LT((Phi - numeric).cwiseAbs().maxCoeff(), 1e-7) << "trial " << trial << "\n" << Phi - numeric;
    // The bias columns are really there (the test would not notice them missing otherwise).
    EXPECT_GT((numeric.block<9, 6>(0, 9)).norm(), 0.5 * c.dt);
  }
}

TEST(InsBiasErrorModel, OneShortStepIsTheExponentialOfTheDynamics) {
  // Without rotation the step's transition is e^{F dt} up to O(dt^3) terms
  // (the bias coupling through psi is second order in dt).
  const Eigen::Vector3d g_n = GravityNav(9.81);
  NavState x;
  x.v_n = Eigen::Vector3d(1, 2, 0);
  x.C_nb = Exp(Eigen::Vector3d(0.1, -0.2, 0.7));
  const Eigen::Vector3d f_b(0.4, -0.3, 9.81);
  for (double dt : {1e-2, 1e-3}) {
    const NavState to = ImuStep(x, Eigen::Vector3d::Zero(), f_b, dt, g_n);
    const Matrix15d F = BiasedErrorDynamics(x.C_nb * f_b, x.C_nb);
    const Matrix15d expm = (F * dt).exp();
    EXPECT_LT((BiasedErrorTransitionAlong(x, to, dt, g_n) - expm).cwiseAbs().maxCoeff(), 10.0 * dt * dt * dt)
        << "dt = " << dt;
  }
}

TEST(InsBiasErrorModel, GaugeDirectionsIgnoreTheBiasColumns) {
  // Translation and yaw with zero bias entries map to translation and yaw at
  // the next state (N_yaw = [u x p; u x v; -u; 0; 0], u up).
  const Eigen::Vector3d g_n = GravityNav(9.81);
  NavState x;
  x.p_n = Eigen::Vector3d(3, -4, 20);
  x.v_n = Eigen::Vector3d(2, 1, 0.5);
  x.C_nb = Exp(Eigen::Vector3d(0.2, 0.1, -1.0));
  const double dt = 0.01;
  const NavState to = ImuStep(x, Eigen::Vector3d(0.3, -0.2, 0.5), Eigen::Vector3d(0.5, 0.2, 9.7), dt, g_n);
  const Eigen::Vector3d u = Eigen::Vector3d::UnitZ();
  const auto yaw = [&](const NavState& s) {
    Vector15d N = Vector15d::Zero();
    N.segment<3>(kPos) = u.cross(s.p_n);
    N.segment<3>(kVel) = u.cross(s.v_n);
    N.segment<3>(kAtt) = -u;
    return N;
  };
  const Matrix15d Phi = BiasedErrorTransitionAlong(x, to, dt, g_n);
  EXPECT_LT((Phi * yaw(x) - yaw(to)).norm(), 1e-12);
  for (int axis = 0; axis < 3; ++axis) {
    Vector15d t = Vector15d::Zero();
    t(kPos + axis) = 1.0;
    EXPECT_LT((Phi * t - t).norm(), 1e-15);
  }
}

}  // namespace
}  // namespace obslam
