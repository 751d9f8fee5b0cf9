// The window deltas of the start alignment (inertial_alignment.h): one
// extended preintegration against fresh ones, the first-order bias
// correction against integrating again, and the deltas' predictions.

#include "inertial_alignment.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "obslam/core/dataset.h"
#include "obslam/core/so3.h"

namespace obslam::internal {
namespace {

// 3 s at 200 Hz of a turning, accelerating body, initial biases b0.
Dataset TurningLog(const ImuBiases& b0) {
  Dataset d;
  d.config.biases = b0;
  d.config.imu.accel_noise = 0.01;
  d.config.imu.gyro_noise = 1e-3;
  for (int k = 0; k <= 600; ++k) {
    const double t = 0.005 * k;
    ImuSample s;
    s.t_ns = FromSeconds(t);
    s.omega_b << 0.3 * std::sin(1.3 * t), -0.2 + 0.1 * t, 0.5 * std::cos(0.7 * t);
    s.f_b << 1.0 + std::sin(2.0 * t), 0.5 * std::cos(t), -9.81 + 0.3 * t;
    d.imu.push_back(s);
  }
  return d;
}

double DeltasDistance(const ImuDeltas& a, const ImuDeltas& b) {
  return std::max({Log(a.R.transpose() * b.R).norm(), (a.v - b.v).norm(), (a.p - b.p).norm(), std::abs(a.T - b.T)});
}

TEST(WindowIntegrator, OneExtendedPreintegrationEqualsFreshOnesFromR) {
  const Dataset d = TurningLog(ImuBiases{Eigen::Vector3d(0.1, -0.2, 0.05), Eigen::Vector3d(0.01, 0.02, -0.01)});
  // r and the later times between samples, as camera epochs are, and on
  // them; a time repeated.
  const TimeNs t_r = FromSeconds(0.4025);
  Eigen::Matrix<double, 6, 1> db;
  db << 0.05, 0.02, -0.1, 0.003, -0.002, 0.01;
  const std::vector<TimeNs> times = {t_r, FromSeconds(0.4035), FromSeconds(0.45), FromSeconds(0.4533),
                                     FromSeconds(0.4533), FromSeconds(1.2351), FromSeconds(2.9)};
  const std::vector<WindowDeltas> over = DeltasOver(d, t_r, times, db);
  ASSERT_EQ(over.size(), times.size());
  EXPECT_EQ(over[0].deltas.T, 0.0);
  EXPECT_TRUE(over[0].bias_jacobian.isZero());
  const ImuBiases b = CorrectedBiases(*d.config.biases, db);
  for (std::size_t k = 1; k < times.size(); ++k) {
    const ImuPreintegration fresh = ImuPreintegration::Between(
        d.imu, t_r, times[k], b, ImuNoise{d.config.imu.accel_noise, d.config.imu.gyro_noise});
    ImuDeltas expected;
    expected.Append(fresh, b);
    EXPECT_LT(DeltasDistance(over[k].deltas, expected), 1e-12) << k;
    EXPECT_LT((over[k].covariance - fresh.covariance()).norm(), 1e-12 * fresh.covariance().norm()) << k;
    Eigen::Matrix<double, 9, 6> bias_jacobian = Eigen::Matrix<double, 9, 6>::Zero();
    bias_jacobian << Eigen::Matrix3d::Zero(), fresh.dR_dbg(), fresh.dv_dba(), fresh.dv_dbg(), fresh.dp_dba(),
        fresh.dp_dbg();
    EXPECT_LT((over[k].bias_jacobian - bias_jacobian).norm(), 1e-12 * bias_jacobian.norm()) << k;
    EXPECT_EQ(over[k].linearized_at, db);
  }
}

TEST(WindowDeltas, TheBiasCorrectionIsFirstOrderAboutItsLinearisationPoint) {
  // Corrected(db) against the deltas integrated at db: the error falls as
  // |db - linearized_at|^2 (halving the step quarters it), and it is zero
  // at the linearisation point.
  const Dataset d = TurningLog(ImuBiases{});
  const TimeNs t_r = FromSeconds(0.1), t_k = FromSeconds(2.9);
  Eigen::Matrix<double, 6, 1> at, direction;
  at << 0.02, -0.01, 0.03, 0.004, 0.002, -0.003;
  direction << 0.3, -0.2, 0.1, 0.02, -0.03, 0.035;  // up to 2 deg/s
  const WindowDeltas lin = DeltasOver(d, t_r, {t_k}, at).front();
  EXPECT_LT(DeltasDistance(lin.Corrected(at), lin.deltas), 1e-15);
  std::vector<double> errors;
  for (const double h : {1.0, 0.5, 0.25}) {
    const Eigen::Matrix<double, 6, 1> db = at + h * direction;
    const ImuDeltas truth = DeltasOver(d, t_r, {t_k}, db).front().deltas;
    errors.push_back(DeltasDistance(lin.Corrected(db), truth));
    // Without the correction the deltas are off at first order.
    EXPECT_GT(DeltasDistance(lin.deltas, truth), 10.0 * errors.back()) << h;
  }
  EXPECT_NEAR(errors[0] / errors[1], 4.0, 1.0);
  EXPECT_NEAR(errors[1] / errors[2], 4.0, 1.0);
}

TEST(ImuDeltas, TheBackwardPredictionInvertsThePrediction) {
  const Dataset d = TurningLog(ImuBiases{});
  const ImuDeltas deltas = DeltasFrom(d, FromSeconds(0.2), FromSeconds(2.7)).deltas;
  NavState x;
  x.p_n << 1.0, 2.0, -3.0;
  x.v_n << 0.5, -1.5, 0.2;
  x.C_nb = Exp(Eigen::Vector3d(0.4, 0.1, -2.0));
  const Eigen::Vector3d g_n(0.0, 0.0, -9.81);
  const NavState there = deltas.Predict(x, g_n), back = deltas.PredictBackward(there, g_n);
  EXPECT_GT((there.p_n - x.p_n).norm(), 1.0);
  EXPECT_LT((back.p_n - x.p_n).norm(), 1e-12);
  EXPECT_LT((back.v_n - x.v_n).norm(), 1e-12);
  EXPECT_LT(Log(back.C_nb * x.C_nb.transpose()).norm(), 1e-14);
}

}  // namespace
}  // namespace obslam::internal
