// The window deltas of the start alignment (inertial_alignment.h): one
// extended preintegration against fresh ones, and the first-order bias
// correction against integrating again.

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
  // r between samples, as camera epochs are; the later times on samples, so
  // that no sample is cut in two (its discretisation and its per-sample
  // noise would differ at O(dt^2), a 0.4% covariance change here).
  const TimeNs t_r = FromSeconds(0.4025);
  Eigen::Matrix<double, 6, 1> db;
  db << 0.05, 0.02, -0.1, 0.003, -0.002, 0.01;
  const std::vector<TimeNs> times = {t_r, FromSeconds(0.45), FromSeconds(0.45), FromSeconds(1.235),
                                     FromSeconds(2.9)};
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
    EXPECT_LT((over[k].bias_jacobian.block<3, 3>(0, 3) - fresh.dR_dbg()).norm(), 1e-12) << k;
    EXPECT_LT((over[k].bias_jacobian.block<3, 3>(6, 0) - fresh.dp_dba()).norm(), 1e-12) << k;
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

}  // namespace
}  // namespace obslam::internal
