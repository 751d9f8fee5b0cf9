// The EKF with IMU bias states (error_state_ekf.h): the propagation of every
// variant against the numeric Jacobian of the IMU step, and the biases of a
// turning flight recovered within the filter's own sigmas.

#include <cmath>

#include <gtest/gtest.h>

#include "biased_flight.h"
#include "imu_step_error.h"
#include "obslam/core/chi_square.h"
#include "obslam/core/ins_bias_error_model.h"
#include "obslam/core/trajectory_evaluation.h"
#include "obslam/solver/ekf_run.h"
#include "test_utils.h"

namespace obslam {
namespace {

constexpr EkfVariant kVariants[] = {EkfVariant::kStandard, EkfVariant::kFej, EkfVariant::kInvariant,
                                    EkfVariant::kTruth};

DatasetConfig BiasedConfig() {
  DatasetConfig c;
  c.imu.rate_hz = 200.0;
  c.imu.accel_noise = 0.02;
  c.imu.gyro_noise = 0.002;
  c.imu.accel_bias_random_walk = 0.003;
  c.imu.gyro_bias_random_walk = 2e-5;
  c.camera.model = CameraModel::kRelativePosition;
  c.camera.position_noise = 0.05;
  c.biases = ImuBiases{Eigen::Vector3d(0.05, -0.02, 0.1), Eigen::Vector3d(0.003, -0.001, 0.002)};
  c.bias_prior = BiasPriorSpec{0.04, 1e-4};
  return c;
}

TEST(ErrorStateEkfBiases, EveryVariantPropagatesThroughTheJacobianOfTheImuStep) {
  const DatasetConfig config = BiasedConfig();
  testing::ImuStepCase step;
  step.x_hat.p_n = Eigen::Vector3d(3, -2, 10);
  step.x_hat.v_n = Eigen::Vector3d(1.5, 0.5, -0.2);
  step.x_hat.C_nb = Exp(Eigen::Vector3d(0.3, -0.2, 1.1));
  step.reading = {0, Eigen::Vector3d(0.4, -0.7, 0.9), Eigen::Vector3d(0.8, 0.3, 9.6)};
  step.b_hat = *config.biases;
  step.g_n = config.gravity_n();
  step.dt = 0.005;
  const Eigen::MatrixXd Phi = testing::NumericJacobian(
      [&](const Eigen::VectorXd& dx) { return testing::ImuStepError(step, dx); }, Eigen::VectorXd::Zero(15));

  Eigen::Matrix<double, 9, 9> P0 = Eigen::Matrix<double, 9, 9>::Identity() * 0.01;
  P0(0, 6) = P0(6, 0) = 0.003;  // correlated, so that every block of Phi acts
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(15, 15);
  P.topLeftCorner<9, 9>() = P0;
  P.block<3, 3>(kAccelBias, kAccelBias).diagonal().setConstant(config.bias_prior->accel_var);
  P.block<3, 3>(kGyroBias, kGyroBias).diagonal().setConstant(config.bias_prior->gyro_var);
  const double dt = step.dt, sa2 = std::pow(config.imu.accel_noise, 2), sg2 = std::pow(config.imu.gyro_noise, 2);
  Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(15, 15);
  Q.block<3, 3>(kPos, kPos).diagonal().setConstant(sa2 * std::pow(dt, 4) / 4.0);
  Q.block<3, 3>(kPos, kVel).diagonal().setConstant(sa2 * std::pow(dt, 3) / 2.0);
  Q.block<3, 3>(kVel, kPos).diagonal().setConstant(sa2 * std::pow(dt, 3) / 2.0);
  Q.block<3, 3>(kVel, kVel).diagonal().setConstant(sa2 * dt * dt);
  Q.block<3, 3>(kAtt, kAtt).diagonal().setConstant(sg2 * dt * dt);
  Q.block<3, 3>(kAccelBias, kAccelBias).diagonal().setConstant(std::pow(config.imu.accel_bias_random_walk, 2) * dt);
  Q.block<3, 3>(kGyroBias, kGyroBias).diagonal().setConstant(std::pow(config.imu.gyro_bias_random_walk, 2) * dt);
  const Eigen::MatrixXd expected = Phi * P * Phi.transpose() + Q;

  for (EkfVariant v : kVariants) {
    EkfOptions o;
    o.variant = v;
    o.biases = BiasMode::kRandomWalk;
    ErrorStateEkf ekf(config, o, 0, step.x_hat, P0);
    ASSERT_EQ(ekf.vehicle_dim(), 15);
    if (v == EkfVariant::kTruth) ekf.SetTruthStep(step.x_hat, step.NominalEnd());
    ekf.Propagate(step.reading, dt);
    EXPECT_TRUE(testing::MatricesNear(ekf.covariance(), expected, 1e-9)) << ToString(v);
    if (v != EkfVariant::kTruth) {
      EXPECT_LT((ekf.state().p_n - step.NominalEnd().p_n).norm(), 1e-15) << "the bias estimate is removed";
    }
  }
}

TEST(ErrorStateEkfBiases, ATurningFlightsBiasesAreFoundWithinTheFiltersSigmas) {
  const Dataset d = testing::BiasedFlight(/*seed=*/3).value();
  EkfOptions none;
  none.variant = EkfVariant::kInvariant;
  none.biases = BiasMode::kNone;
  const EkfResult blind = RunEkf(d, none).value();
  const double blind_rmse_m = EvaluateAgainstTruth(d, blind.estimate, /*align=*/false).rmse.value().position_m;
  const double nees_bound = ChiSquareQuantile(0.999, 6.0);
  for (EkfVariant v : {EkfVariant::kStandard, EkfVariant::kFej, EkfVariant::kInvariant}) {
    EkfOptions o;
    o.variant = v;  // auto: dataset.yaml has random walks
    const EkfResult r = RunEkf(d, o).value();
    EXPECT_EQ(r.options.biases, BiasMode::kRandomWalk) << ToString(v);
    const TruthEvaluation truth = EvaluateAgainstTruth(d, r.estimate, /*align=*/false);
    ASSERT_TRUE(truth.true_final_biases.has_value());
    ASSERT_EQ(r.estimate.biases.size(), r.estimate.t_ns.size());
    Eigen::Matrix<double, 6, 1> e;
    e << r.estimate.biases.back().accel - truth.true_final_biases->accel,
        r.estimate.biases.back().gyro - truth.true_final_biases->gyro;
    const double nees = e.dot(r.estimate.bias_covariances.back().ldlt().solve(e));
    EXPECT_LT(nees, nees_bound) << ToString(v) << ": bias error " << e.transpose();
    // The biases were learnt, not held by their prior: sigmas well under it.
    const Eigen::Matrix<double, 6, 1> sigma = r.estimate.bias_covariances.back().diagonal().cwiseSqrt();
    EXPECT_LT(sigma.head<3>().maxCoeff(), 0.1 * std::sqrt(d.config.bias_prior->accel_var)) << ToString(v);
    EXPECT_LT(sigma.tail<3>().maxCoeff(), 0.1 * std::sqrt(d.config.bias_prior->gyro_var)) << ToString(v);
    EXPECT_NEAR(r.nis_sum / r.updates, 3.0, 0.3) << ToString(v);
    // A gate at 0.9999 rejects one in 1e4 consistent innovations.
    EXPECT_LE(r.rejected, 1e-3 * r.observations) << ToString(v);
    EXPECT_LT(truth.rmse.value().position_m, 0.25 * blind_rmse_m) << ToString(v);
  }
}

TEST(ErrorStateEkfBiases, AnExplicitRandomWalkNeedsTheRandomWalks) {
  Dataset d = testing::BiasedFlight(/*seed=*/4).value();
  d.config.imu.gyro_bias_random_walk = 0.0;
  EkfOptions o;
  o.biases = BiasMode::kRandomWalk;
  const StatusOr<EkfResult> r = RunEkf(d, o);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("imu.gyro_bias_random_walk_deg_s"), std::string::npos);
  o.biases = BiasMode::kConstant;  // constant biases need no random walk
  EXPECT_TRUE(RunEkf(d, o).ok());
}

}  // namespace
}  // namespace obslam
