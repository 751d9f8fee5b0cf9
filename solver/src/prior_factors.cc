#include "obslam/solver/prior_factors.h"

#include <cmath>

#include "obslam/core/so3.h"
#include "obslam/solver/nav_state_block.h"
#include "ceres_block_maps.h"
#include "obslam/solver/nav_state_manifold.h"

namespace obslam {

NavStatePriorFactor::NavStatePriorFactor(const NavState& prior, const PriorSpec& v) {
  const NavStateBlock b = ToBlock(prior);
  std::copy(b.begin(), b.end(), prior_);
  inverse_sigma_ << Eigen::Vector3d::Constant(1.0 / std::sqrt(v.position_var)),
      Eigen::Vector3d::Constant(1.0 / std::sqrt(v.velocity_var)),
      Eigen::Vector3d::Constant(1.0 / std::sqrt(v.attitude_var));
}

bool NavStatePriorFactor::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const NavState x = FromBlock(parameters[0]);
  const NavState x0 = FromBlock(prior_);
  const Eigen::Vector3d phi = Log(x.C_nb * x0.C_nb.transpose());
  Eigen::Matrix<double, 9, 1> d;
  d << x.p_n - x0.p_n, x.v_n - x0.v_n, -phi;
  internal::MapResidual<9>(residuals) = inverse_sigma_.cwiseProduct(d);
  if (jacobians != nullptr && jacobians[0] != nullptr) {
    Eigen::Matrix<double, 9, 9> J = Eigen::Matrix<double, 9, 9>::Identity();
    J.block<3, 3>(6, 6) = RightJacobianInverse(-phi);
    internal::MapJacobian<9, 10>(jacobians[0]) =
        inverse_sigma_.asDiagonal() * J * NavStateManifold::FullMinusJacobian(parameters[0]);
  }
  return true;
}

LandmarkPriorFactor::LandmarkPriorFactor(const Eigen::Vector3d& prior, double variance)
    : prior_(prior), inverse_sigma_(1.0 / std::sqrt(variance)) {}

bool LandmarkPriorFactor::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  internal::MapResidual<3>(residuals) = inverse_sigma_ * (Eigen::Map<const Eigen::Vector3d>(parameters[0]) - prior_);
  if (jacobians != nullptr && jacobians[0] != nullptr) {
    internal::MapJacobian<3, 3>(jacobians[0]) = inverse_sigma_ * Eigen::Matrix3d::Identity();
  }
  return true;
}

PositionFactor::PositionFactor(const Eigen::Vector3d& z, double sigma, double dt_s, const Eigen::Vector3d& f_b,
                               const Eigen::Vector3d& g_n)
    : z_(z), inverse_sigma_(1.0 / sigma), dt_s_(dt_s), f_b_(f_b), g_n_(g_n) {}

bool PositionFactor::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const NavState x = FromBlock(parameters[0]);
  const Eigen::Vector3d f_n = x.C_nb * f_b_;
  const double half_dt2 = 0.5 * dt_s_ * dt_s_;
  internal::MapResidual<3>(residuals) = inverse_sigma_ * (x.p_n + x.v_n * dt_s_ + (f_n + g_n_) * half_dt2 - z_);
  if (jacobians != nullptr && jacobians[0] != nullptr) {
    Eigen::Matrix<double, 3, 9> J;
    J << Eigen::Matrix3d::Identity(), dt_s_ * Eigen::Matrix3d::Identity(), half_dt2 * Skew(f_n);
    internal::MapJacobian<3, 10>(jacobians[0]) = inverse_sigma_ * J * NavStateManifold::FullMinusJacobian(parameters[0]);
  }
  return true;
}

}  // namespace obslam
