#include "obslam/solver/imu_preintegration.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "obslam/core/gaussian_noise.h"
#include "obslam/core/imu_simulator.h"
#include "obslam/core/so3.h"
#include "obslam/core/spline_trajectory.h"
#include "obslam/core/strapdown_ins.h"
#include "test_utils.h"

namespace obslam {
namespace {

SplineTrajectory Wiggle() {
  std::vector<StampedPose> poses;
  for (int k = 0; k <= 80; ++k) {
    const double t = 0.05 * k;
    StampedPose p;
    p.t_ns = FromSeconds(t);
    p.p_n = {3 * std::sin(0.8 * t), 2 * std::sin(1.3 * t), 1 + 0.3 * std::cos(t)};
    p.q_nb = Eigen::Quaterniond(RotationFromRpy({0.3 * std::sin(1.1 * t), 0.2 * std::cos(0.9 * t), 0.6 * t}));
    poses.push_back(p);
  }
  return SplineTrajectory::FromPoses(poses, GravityNav(9.81)).value();
}

std::vector<ImuSample> CleanImu(const Trajectory& traj, double rate_hz) {
  ImuSpec spec;
  spec.rate_hz = rate_hz;
  return SimulateImu(traj, spec, 0).samples;
}

TEST(ImuPreintegration, PredictionEqualsTheStrapdownIns) {
  const SplineTrajectory traj = Wiggle();
  const std::vector<ImuSample> imu = CleanImu(traj, 200);
  ImuBiases bias;
  bias.accel = {0.02, -0.01, 0.03};
  bias.gyro = {1e-3, -2e-3, 5e-4};
  std::vector<ImuSample> biased = imu;
  for (ImuSample& s : biased) {
    s.f_b += bias.accel;
    s.omega_b += bias.gyro;
  }
  const NavState x0 = traj.Sample(0).state;
  const InsTrajectory ins = Mechanize(x0, biased, GravityNav(9.81), bias);
  const TimeNs t_j = FromSeconds(3.0);
  const ImuPreintegration pre = ImuPreintegration::Between(biased, 0, t_j, bias, {});
  const NavState predicted = pre.Predict(x0, bias, GravityNav(9.81));
  const NavState& integrated = ins.states[600];
  ASSERT_EQ(ins.t_ns[600], t_j);
  EXPECT_LT((predicted.p_n - integrated.p_n).norm(), 1e-9);
  EXPECT_LT((predicted.v_n - integrated.v_n).norm(), 1e-9);
  EXPECT_LT(Log(predicted.C_nb.transpose() * integrated.C_nb).norm(), 1e-12);
  EXPECT_NEAR(pre.duration(), 3.0, 1e-12);
}

TEST(ImuPreintegration, BackwardPredictionInvertsThePrediction) {
  const SplineTrajectory traj = Wiggle();
  const std::vector<ImuSample> imu = CleanImu(traj, 200);
  ImuBiases bias;
  bias.accel = {0.02, -0.01, 0.03};
  const ImuPreintegration pre = ImuPreintegration::Between(imu, 0, FromSeconds(1.3), {}, {});
  const NavState x_i = traj.Sample(0).state;
  const NavState x_j = pre.Predict(x_i, bias, GravityNav(9.81));
  const NavState back = pre.PredictBackward(x_j, bias, GravityNav(9.81));
  EXPECT_LT((back.p_n - x_i.p_n).norm(), 1e-9);
  EXPECT_LT((back.v_n - x_i.v_n).norm(), 1e-10);
  EXPECT_LT(Log(back.C_nb.transpose() * x_i.C_nb).norm(), 1e-12);
}

// Composition: dR_ac = dR_ab dR_bc, dv_ac = dv_ab + dR_ab dv_bc,
// dp_ac = dp_ab + dv_ab T_bc + dR_ab dp_bc; returns the largest violation.
double CompositionError(const std::vector<ImuSample>& imu, TimeNs a, TimeNs b, TimeNs c) {
  const ImuPreintegration ab = ImuPreintegration::Between(imu, a, b, {}, {});
  const ImuPreintegration bc = ImuPreintegration::Between(imu, b, c, {}, {}, 150);
  const ImuPreintegration ac = ImuPreintegration::Between(imu, a, c, {}, {});
  return std::max({Log((ab.delta_R() * bc.delta_R()).transpose() * ac.delta_R()).norm(),
                   (ab.delta_v() + ab.delta_R() * bc.delta_v() - ac.delta_v()).norm(),
                   (ab.delta_p() + ab.delta_v() * bc.duration() + ab.delta_R() * bc.delta_p() - ac.delta_p()).norm()});
}

TEST(ImuPreintegration, SplitsComposeExactlyAtSampleTimes) {
  const SplineTrajectory traj = Wiggle();
  const std::vector<ImuSample> imu = CleanImu(traj, 100);
  // Partial first and last samples, split on a sample time: exact.
  EXPECT_LT(CompositionError(imu, 12'345'678, 1'500'000'000, 2'999'999'999), 1e-12);
  // Split inside a sample: the held sample's mid-rotation differs between one
  // step and two, by O(|w| |f| dt^2) = O(1e-7) here.
  const double inside = CompositionError(imu, 12'345'678, 1'503'000'001, 2'999'999'999);
  EXPECT_GT(inside, 1e-12);
  EXPECT_LT(inside, 1e-6);
}

TEST(ImuPreintegration, BiasJacobiansMatchReintegration) {
  const SplineTrajectory traj = Wiggle();
  const std::vector<ImuSample> imu = CleanImu(traj, 200);
  const TimeNs t_j = FromSeconds(2.0);
  ImuBiases b0;
  b0.accel = {0.05, 0.0, -0.02};
  b0.gyro = {0.01, -0.005, 0.002};
  const ImuPreintegration pre = ImuPreintegration::Between(imu, 0, t_j, b0, {});
  const double h = 1e-6;
  Eigen::Matrix<double, 9, 6> numeric;
  for (int i = 0; i < 6; ++i) {
    ImuBiases bp = b0, bm = b0;
    (i < 3 ? bp.accel[i] : bp.gyro[i - 3]) += h;
    (i < 3 ? bm.accel[i] : bm.gyro[i - 3]) -= h;
    const ImuPreintegration p = ImuPreintegration::Between(imu, 0, t_j, bp, {});
    const ImuPreintegration m = ImuPreintegration::Between(imu, 0, t_j, bm, {});
    numeric.block<3, 1>(0, i) = Log(m.delta_R().transpose() * p.delta_R()) / (2 * h);
    numeric.block<3, 1>(3, i) = (p.delta_v() - m.delta_v()) / (2 * h);
    numeric.block<3, 1>(6, i) = (p.delta_p() - m.delta_p()) / (2 * h);
  }
  Eigen::Matrix<double, 9, 6> analytic = Eigen::Matrix<double, 9, 6>::Zero();
  analytic.block<3, 3>(0, 3) = pre.dR_dbg();
  analytic.block<3, 3>(3, 0) = pre.dv_dba();
  analytic.block<3, 3>(3, 3) = pre.dv_dbg();
  analytic.block<3, 3>(6, 0) = pre.dp_dba();
  analytic.block<3, 3>(6, 3) = pre.dp_dbg();
  EXPECT_TRUE(testing::MatricesNear(analytic, numeric, 1e-6));
  // The first-order correction is accurate for a small bias change.
  ImuBiases b1 = b0;
  b1.gyro += Eigen::Vector3d(1e-4, -2e-4, 1e-4);
  b1.accel += Eigen::Vector3d(1e-3, 2e-3, -1e-3);
  const ImuPreintegration exact = ImuPreintegration::Between(imu, 0, t_j, b1, {});
  EXPECT_LT((pre.CorrectedDeltaP(b1) - exact.delta_p()).norm(), 1e-6);
  // The remainder is second order in the bias change: (|db_g| T)^2 ~ 2e-7.
  EXPECT_LT(Log(pre.CorrectedDeltaR(b1).transpose() * exact.delta_R()).norm(), 1e-7);
}

TEST(ImuPreintegration, CovarianceMatchesMonteCarlo) {
  const SplineTrajectory traj = Wiggle();
  const std::vector<ImuSample> imu = CleanImu(traj, 100);
  const TimeNs t_j = FromSeconds(1.5);
  const ImuNoise noise{0.05, 0.01};
  const ImuPreintegration pre = ImuPreintegration::Between(imu, 0, t_j, {}, noise);
  GaussianNoise g(17);
  const int runs = 3000;
  Matrix9d sample = Matrix9d::Zero();
  for (int run = 0; run < runs; ++run) {
    std::vector<ImuSample> noisy = imu;
    for (ImuSample& s : noisy) {
      s.omega_b += g.Vector3(noise.gyro_sigma);
      s.f_b += g.Vector3(noise.accel_sigma);
    }
    const ImuPreintegration p = ImuPreintegration::Between(noisy, 0, t_j, {}, noise);
    Eigen::Matrix<double, 9, 1> e;
    e << Log(pre.delta_R().transpose() * p.delta_R()), p.delta_v() - pre.delta_v(), p.delta_p() - pre.delta_p();
    sample += e * e.transpose() / runs;
  }
  // Compare standard deviations and correlations of the main blocks.
  const Matrix9d& cov = pre.covariance();
  for (int i = 0; i < 9; ++i) {
    EXPECT_NEAR(std::sqrt(sample(i, i)), std::sqrt(cov(i, i)), 0.06 * std::sqrt(cov(i, i))) << "component " << i;
  }
  const Matrix9d D = cov.diagonal().cwiseSqrt().cwiseInverse().asDiagonal();
  EXPECT_LT((D * (sample - cov) * D).cwiseAbs().maxCoeff(), 0.1);
}

}  // namespace
}  // namespace obslam
