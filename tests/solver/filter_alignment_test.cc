// The EKF's start from the alignment (filter_alignment.h): the map of the
// start to the alignment's unknowns at r against its definition and its
// Jacobian against central differences; the fused start's covariance
// against the estimator's own response to its inputs.

#include "filter_alignment.h"

#include <gtest/gtest.h>

#include "obslam/core/so3.h"
#include "test_utils.h"

namespace obslam::internal {
namespace {

// A start at t0, in general position.
NavState AStart() {
  NavState x;
  x.p_n << 1.0, -2.0, 3.0;
  x.v_n << 1.5, -0.4, 0.2;
  x.C_nb = Exp(Eigen::Vector3d(0.3, -0.2, 1.1));
  return x;
}

// Deltas from t0 to r, bias Jacobian entries of up to `bias_jacobian_scale`,
// linearised at small bias corrections.
WindowDeltas DeltasToR(double bias_jacobian_scale) {
  WindowDeltas to_r;
  to_r.deltas.R = Exp(Eigen::Vector3d(0.05, 0.02, -0.08));
  to_r.deltas.v << 0.2, -0.1, 0.05;
  to_r.deltas.p << 0.01, 0.004, -0.002;
  to_r.deltas.T = 0.07;
  to_r.bias_jacobian = bias_jacobian_scale * Eigen::Matrix<double, 9, 6>::Random();
  to_r.linearized_at << 0.01, 0.0, -0.02, 0.001, 0.0, 0.002;
  return to_r;
}

const Eigen::Vector3d kGravity(0.0, 0.0, -9.81);

// Bias corrections (d_ba [m/s^2], d_bg [rad/s]).
Eigen::Matrix<double, 6, 1> BiasCorrections() {
  Eigen::Matrix<double, 6, 1> db;
  db << 0.05, -0.03, 0.02, 0.004, -0.002, 0.003;
  return db;
}

TEST(AlignmentUnknownsAtR, TheJacobianMatchesCentralDifferences) {
  // Bias Jacobian entries of order 1, so that SO(3)'s right Jacobian in the
  // bias columns is well above the tolerance.
  const NavState x = AStart();
  const WindowDeltas to_r = DeltasToR(1.0);
  const Eigen::Matrix<double, 6, 1> db = BiasCorrections();
  const Eigen::Vector3d& g_n = kGravity;

  const AlignmentUnknowns f = AlignmentUnknownsAtR(x, to_r, db, g_n);
  // x (+) dx = (p + dp, v + dv, Exp(-psi) C), db additively.
  const auto at = [&](const Eigen::VectorXd& dz) -> Eigen::VectorXd {
    NavState y = x;
    y.p_n += dz.segment<3>(0);
    y.v_n += dz.segment<3>(3);
    y.C_nb = Exp(-Eigen::Vector3d(dz.segment<3>(6))) * x.C_nb;
    return AlignmentUnknownsAtR(y, to_r, db + dz.tail<6>(), g_n).ab;
  };
  const Eigen::MatrixXd numeric = testing::NumericJacobian(at, Eigen::VectorXd::Zero(15));
  EXPECT_TRUE(testing::MatricesNear(f.J, numeric, 1e-6)) << "analytic\n" << f.J << "\nnumeric\n" << numeric;
  // The body velocity and gravity at r, C_r^T v_r and C_r^T g_n.
  const ImuDeltas d = to_r.Corrected(db);
  const Eigen::Matrix3d C_r = x.C_nb * d.R;
  const Eigen::Vector3d v_r = x.v_n + g_n * d.T + x.C_nb * d.v;
  EXPECT_TRUE(testing::MatricesNear(Eigen::Vector3d(f.ab.head<3>()), C_r.transpose() * v_r, 1e-12));
  EXPECT_TRUE(testing::MatricesNear(Eigen::Vector3d(f.ab.tail<3>()), C_r.transpose() * g_n, 1e-12));
}

// x (-) y in the error state: (p - p_y, v - v_y, psi) with C = Exp(-psi) C_y.
Eigen::Matrix<double, 9, 1> Minus(const NavState& x, const NavState& y) {
  Eigen::Matrix<double, 9, 1> d;
  d << x.p_n - y.p_n, x.v_n - y.v_n, -Log(x.C_nb * y.C_nb.transpose());
  return d;
}

TEST(FuseWithPrior, TheStartsCovarianceWithTheBiasesIsTheEstimatorsResponseToItsInputs) {
  // The fused start (x, db) is a function of the alignment's solution
  // (a, b, db_hat), of information H, and of the prior's mean x0, of
  // covariance P0. To first order its covariance is then
  //   S_a H^-1 S_a^T + S_p P0 S_p^T,
  // S_a and S_p its responses to them (central differences of the whole
  // Gauss-Newton): the 15 x 15 covariance the filter starts from, its cross
  // terms between the biases and (dp, dv, psi) included, must be that.
  const NavState truth = AStart();
  const WindowDeltas to_r = DeltasToR(0.05);
  const Eigen::Matrix<double, 6, 1> db_true = BiasCorrections();
  const Eigen::Vector3d& g_n = kGravity;

  TiltVelocityAlignment aligned;
  aligned.ab = AlignmentUnknownsAtR(truth, to_r, db_true, g_n).ab;
  aligned.bias_correction = db_true;
  const Eigen::Matrix<double, 12, 12> M = Eigen::Matrix<double, 12, 12>::Random();
  aligned.information = 10.0 * M * M.transpose() + Eigen::Matrix<double, 12, 12>::Identity();
  Eigen::Matrix<double, 9, 1> prior_variances;
  prior_variances << 1e-2, 2e-2, 3e-2, 1e-3, 2e-3, 1e-3, 0.09, 0.09, 0.09;
  const Eigen::Matrix<double, 9, 9> P0 = prior_variances.asDiagonal();

  // The fused start from inputs perturbed by (d_ab_db, d_x0).
  const auto fuse = [&](const Eigen::Matrix<double, 12, 1>& d_input, const Eigen::Matrix<double, 9, 1>& d_x0,
                        Eigen::MatrixXd* information) {
    TiltVelocityAlignment in = aligned;
    in.ab += d_input.head<6>();
    in.bias_correction += d_input.tail<6>();
    NavState x0 = truth;
    x0.p_n += d_x0.segment<3>(0);
    x0.v_n += d_x0.segment<3>(3);
    x0.C_nb = Exp(-Eigen::Vector3d(d_x0.segment<3>(6))) * truth.C_nb;
    NavState start = truth;
    Eigen::Matrix<double, 6, 1> db;
    const Eigen::MatrixXd info = FuseWithPrior(in, to_r, g_n, x0, P0, &start, &db);
    if (information != nullptr) *information = info;
    Eigen::Matrix<double, 15, 1> z;
    z << Minus(start, truth), db - db_true;
    return z;
  };
  Eigen::MatrixXd information;
  const Eigen::Matrix<double, 15, 1> at_truth = fuse(Eigen::Matrix<double, 12, 1>::Zero(),
                                                     Eigen::Matrix<double, 9, 1>::Zero(), &information);
  ASSERT_EQ(information.rows(), 15);
  EXPECT_LT(at_truth.norm(), 1e-12) << "consistent inputs: the start is the truth";

  const Eigen::MatrixXd S_a = testing::NumericJacobian(
      [&](const Eigen::VectorXd& e) -> Eigen::VectorXd { return fuse(e, Eigen::Matrix<double, 9, 1>::Zero(), nullptr); },
      Eigen::VectorXd::Zero(12));
  const Eigen::MatrixXd S_p = testing::NumericJacobian(
      [&](const Eigen::VectorXd& e) -> Eigen::VectorXd { return fuse(Eigen::Matrix<double, 12, 1>::Zero(), e, nullptr); },
      Eigen::VectorXd::Zero(9));
  const Eigen::MatrixXd response_covariance =
      S_a * aligned.information.inverse() * S_a.transpose() + S_p * P0 * S_p.transpose();
  const Eigen::MatrixXd covariance = information.inverse();
  EXPECT_TRUE(testing::MatricesNear(covariance, response_covariance, 1e-6 * covariance.norm()))
      << "reported\n" << covariance << "\nresponse\n" << response_covariance;
  // The cross terms between the biases and (dp, dv, psi) are there.
  EXPECT_GT((covariance.topRightCorner<9, 6>().norm()), 1e-3 * covariance.norm());
}

}  // namespace
}  // namespace obslam::internal
