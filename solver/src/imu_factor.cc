#include "obslam/solver/imu_factor.h"

#include <Eigen/Cholesky>

#include "obslam/core/so3.h"
#include "obslam/solver/nav_state_block.h"
#include "ceres_block_maps.h"
#include "obslam/solver/nav_state_manifold.h"

namespace obslam {

namespace {

// Cov^{-1/2} (upper Cholesky factor of the inverse: r^T Cov^{-1} r = |U r|^2);
// false when Cov is not positive definite in double precision.
bool SqrtInformation(const Matrix9d& covariance, Matrix9d* sqrt_information) {
  Eigen::LLT<Matrix9d> cov_llt(covariance);
  if (cov_llt.info() != Eigen::Success) return false;
  const Matrix9d information = cov_llt.solve(Matrix9d::Identity());
  Eigen::LLT<Matrix9d> llt(0.5 * (information + information.transpose()));
  if (llt.info() != Eigen::Success || !llt.matrixU().toDenseMatrix().allFinite()) return false;
  *sqrt_information = llt.matrixU();
  return true;
}
}  // namespace

ImuFactor::ImuFactor(ImuPreintegration preintegration, const Eigen::Vector3d& g_n)
    : pre_(std::move(preintegration)), g_n_(g_n) {
  // (theta, v, p) -> (p, v, theta).
  Eigen::Matrix<int, 9, 1> order;
  order << 6, 7, 8, 3, 4, 5, 0, 1, 2;
  Matrix9d cov;
  for (int r = 0; r < 9; ++r) {
    for (int c = 0; c < 9; ++c) cov(r, c) = pre_.covariance()(order[r], order[c]);
  }
  sqrt_information_.setZero();
  ok_ = SqrtInformation(cov, &sqrt_information_);
}

void ImuFactor::LinearizeAt(const Eigen::Vector3d& g_n, const double* xi, const double* xj, const double* bi,
                            Eigen::Matrix<double, 9, 1>* r, Matrix9d* J_i, Matrix9d* J_j,
                            Eigen::Matrix<double, 9, 6>* J_b) const {
  const NavState a = FromBlock(xi);
  const NavState b = FromBlock(xj);
  const ImuBiases bias = BiasesFromBlock(bi);
  const double T = pre_.duration();
  const Eigen::Matrix3d Ct = a.C_nb.transpose();
  const Eigen::Vector3d w_p = b.p_n - a.p_n - a.v_n * T - 0.5 * g_n * T * T;
  const Eigen::Vector3d w_v = b.v_n - a.v_n - g_n * T;
  const Eigen::Vector3d db_g = bias.gyro - pre_.linearization_bias().gyro;
  const Eigen::Vector3d phi = pre_.dR_dbg() * db_g;
  const Eigen::Matrix3d dR = pre_.delta_R() * Exp(phi);
  const Eigen::Vector3d r_theta = Log(dR.transpose() * Ct * b.C_nb);
  r->segment<3>(0) = Ct * w_p - pre_.CorrectedDeltaP(bias);
  r->segment<3>(3) = Ct * w_v - pre_.CorrectedDeltaV(bias);
  r->segment<3>(6) = r_theta;
  if (J_i == nullptr) return;

  const Eigen::Matrix3d Jr_inv = RightJacobianInverse(r_theta);
  const Eigen::Matrix3d Cj_t = b.C_nb.transpose();
  J_i->setZero();
  J_i->block<3, 3>(0, 0) = -Ct;
  J_i->block<3, 3>(0, 3) = -Ct * T;
  J_i->block<3, 3>(0, 6) = -Ct * Skew(w_p);
  J_i->block<3, 3>(3, 3) = -Ct;
  J_i->block<3, 3>(3, 6) = -Ct * Skew(w_v);
  J_i->block<3, 3>(6, 6) = Jr_inv * Cj_t;
  J_j->setZero();
  J_j->block<3, 3>(0, 0) = Ct;
  J_j->block<3, 3>(3, 3) = Ct;
  J_j->block<3, 3>(6, 6) = -Jr_inv * Cj_t;
  // r_theta = Log(Exp(-phi) X), X = dR0^T C_i^T C_j, phi = J_R_bg db_g. For a
  // change d of b_g, Exp(-phi - J d) = Exp(-phi) Exp(u), u = -Jr(-phi) J d, and
  // Exp(u) X = X Exp(X^T u), so r_theta moves by Jr^{-1}(r_theta) X^T u.
  const Eigen::Matrix3d X = pre_.delta_R().transpose() * Ct * b.C_nb;
  J_b->setZero();
  J_b->block<3, 3>(0, 0) = -pre_.dp_dba();
  J_b->block<3, 3>(0, 3) = -pre_.dp_dbg();
  J_b->block<3, 3>(3, 0) = -pre_.dv_dba();
  J_b->block<3, 3>(3, 3) = -pre_.dv_dbg();
  J_b->block<3, 3>(6, 3) = -Jr_inv * X.transpose() * RightJacobian(-phi) * pre_.dR_dbg();
}

bool ImuFactor::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  return EvaluateAtGravity(g_n_, parameters, residuals, jacobians, nullptr);
}

bool ImuFactor::EvaluateAtGravity(const Eigen::Vector3d& g_n, double const* const* parameters, double* residuals,
                                  double** jacobians, double* dr_dg) const {
  Eigen::Matrix<double, 9, 1> r;
  Matrix9d J_i, J_j;
  Eigen::Matrix<double, 9, 6> J_b;
  const bool want = jacobians != nullptr;
  LinearizeAt(g_n, parameters[0], parameters[1], parameters[2], &r, want ? &J_i : nullptr, &J_j, &J_b);
  internal::MapResidual<9>(residuals) = sqrt_information_ * r;
  if (!want) return true;
  if (dr_dg != nullptr) {
    // J_j's (r_p, dp_j) block is C_i^T.
    const double T = pre_.duration();
    internal::MapJacobian<9, 3>(dr_dg) =
        sqrt_information_.leftCols<6>() *
        (Eigen::Matrix<double, 6, 3>() << -0.5 * T * T * J_j.block<3, 3>(0, 0), -T * J_j.block<3, 3>(0, 0)).finished();
  }
  if (jacobians[0] != nullptr) {
    internal::MapJacobian<9, 10>(jacobians[0]) =
        sqrt_information_ * J_i * NavStateManifold::FullMinusJacobian(parameters[0]);
  }
  if (jacobians[1] != nullptr) {
    internal::MapJacobian<9, 10>(jacobians[1]) =
        sqrt_information_ * J_j * NavStateManifold::FullMinusJacobian(parameters[1]);
  }
  if (jacobians[2] != nullptr) internal::MapJacobian<9, 6>(jacobians[2]) = sqrt_information_ * J_b;
  return true;
}

BiasRandomWalkFactor::BiasRandomWalkFactor(double accel_random_walk, double gyro_random_walk, double duration_s) {
  const double s = std::sqrt(duration_s);
  inverse_sigma_ << Eigen::Vector3d::Constant(1.0 / (accel_random_walk * s)),
      Eigen::Vector3d::Constant(1.0 / (gyro_random_walk * s));
}

bool BiasRandomWalkFactor::Evaluate(double const* const* parameters, double* residuals,
                                    double** jacobians) const {
  const Eigen::Map<const Eigen::Matrix<double, 6, 1>> bi(parameters[0]);
  const Eigen::Map<const Eigen::Matrix<double, 6, 1>> bj(parameters[1]);
  internal::MapResidual<6>(residuals) = inverse_sigma_.cwiseProduct(bj - bi);
  if (jacobians == nullptr) return true;
  if (jacobians[0] != nullptr) internal::MapJacobian<6, 6>(jacobians[0]) = -inverse_sigma_.asDiagonal().toDenseMatrix();
  if (jacobians[1] != nullptr) internal::MapJacobian<6, 6>(jacobians[1]) = inverse_sigma_.asDiagonal().toDenseMatrix();
  return true;
}

BiasPriorFactor::BiasPriorFactor(const ImuBiases& prior, double accel_sigma, double gyro_sigma) {
  mean_ << prior.accel, prior.gyro;
  inverse_sigma_ << Eigen::Vector3d::Constant(1.0 / accel_sigma), Eigen::Vector3d::Constant(1.0 / gyro_sigma);
}

bool BiasPriorFactor::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const Eigen::Map<const Eigen::Matrix<double, 6, 1>> b(parameters[0]);
  internal::MapResidual<6>(residuals) = inverse_sigma_.cwiseProduct(b - mean_);
  if (jacobians != nullptr && jacobians[0] != nullptr) {
    internal::MapJacobian<6, 6>(jacobians[0]) =
        inverse_sigma_.asDiagonal().toDenseMatrix();
  }
  return true;
}

}  // namespace obslam
