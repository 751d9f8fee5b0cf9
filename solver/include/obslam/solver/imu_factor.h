#ifndef OBSLAM_SOLVER_IMU_FACTOR_H_
#define OBSLAM_SOLVER_IMU_FACTOR_H_

// IMU factor between keyframes i and j from their preintegration.
//
// Parameter blocks: x_i (10, nav_state_block.h), x_j (10), b_i (6: b_a [m/s^2],
// b_g [rad/s]), the bias held over [t_i, t_j]. Residual (9), in the order of
// the error state:
//   r_p     = C_i^T (p_j - p_i - v_i T - g_n T^2/2) - dp(b_i)   [m]
//   r_v     = C_i^T (v_j - v_i - g_n T) - dv(b_i)                [m/s]
//   r_theta = Log(dR(b_i)^T C_i^T C_j)                            [rad]
// with the first-order bias-corrected deltas of imu_preintegration.h,
// whitened by L^T, L L^T = Cov^{-1} (the preintegration covariance reordered
// to (p, v, theta)). Jacobians are analytic in the tangent of the nav-state
// manifold and mapped to the ambient block by MinusJacobian:
//   dr_p/d(dp_i) = -C_i^T, dr_p/d(dv_i) = -C_i^T T, dr_p/d(psi_i) = -C_i^T [w_p x],
//   dr_v/d(dv_i) = -C_i^T, dr_v/d(psi_i) = -C_i^T [w_v x],
//   dr_theta/d(psi_i) = Jr^{-1}(r_theta) C_j^T, dr_theta/d(psi_j) = -Jr^{-1}(r_theta) C_j^T,
//   dr_p/d(dp_j) = C_i^T, dr_v/d(dv_j) = C_i^T,
//   dr/db from the preintegration's bias Jacobians,
// where w_p, w_v are the bracketed vectors above, and with respect to gravity
//   dr_p/dg_n = -C_i^T T^2/2,  dr_v/dg_n = -C_i^T T,  dr_theta/dg_n = 0.

#include <ceres/sized_cost_function.h>
#include <Eigen/Core>

#include "obslam/solver/gravity_dependent_factor.h"
#include "obslam/solver/imu_preintegration.h"

namespace obslam {

class ImuFactor final : public ceres::SizedCostFunction<9, 10, 10, 6>, public GravityDependentFactor {
 public:
  ImuFactor(ImuPreintegration preintegration, const Eigen::Vector3d& g_n);
  // False when the preintegration covariance is not positive definite in
  // double precision (the factor is then unusable: its whitening is zero).
  bool ok() const { return ok_; }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;
  bool EvaluateAtGravity(const Eigen::Vector3d& g_n, double const* const* parameters, double* residuals,
                         double** jacobians, double* dr_dg) const override;
  const Eigen::Vector3d& gravity() const override { return g_n_; }

  // The unwhitened residual and its tangent Jacobians (9 x 9, 9 x 9, 9 x 6).
  void Linearize(const double* x_i, const double* x_j, const double* b_i, Eigen::Matrix<double, 9, 1>* r,
                 Matrix9d* J_i, Matrix9d* J_j, Eigen::Matrix<double, 9, 6>* J_b) const {
    LinearizeAt(g_n_, x_i, x_j, b_i, r, J_i, J_j, J_b);
  }

  const ImuPreintegration& preintegration() const { return pre_; }
  // Whitening: residual_whitened = sqrt_information * residual.
  const Matrix9d& sqrt_information() const { return sqrt_information_; }

 private:
  void LinearizeAt(const Eigen::Vector3d& g_n, const double* x_i, const double* x_j, const double* b_i,
                   Eigen::Matrix<double, 9, 1>* r, Matrix9d* J_i, Matrix9d* J_j, Eigen::Matrix<double, 9, 6>* J_b) const;

  ImuPreintegration pre_;
  Eigen::Vector3d g_n_;
  Matrix9d sqrt_information_;
  bool ok_ = false;
};

// Bias random walk between consecutive bias blocks b_i, b_j (6 each):
//   r = (b_j - b_i) ./ (random_walk * sqrt(T))   per component (accel, gyro).
class BiasRandomWalkFactor final : public ceres::SizedCostFunction<6, 6, 6> {
 public:
  BiasRandomWalkFactor(double accel_random_walk, double gyro_random_walk, double duration_s);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  Eigen::Matrix<double, 6, 1> inverse_sigma_;
};

// Gaussian prior on a bias block: r = (b - b_prior) ./ sigma (6).
class BiasPriorFactor final : public ceres::SizedCostFunction<6, 6> {
 public:
  BiasPriorFactor(const ImuBiases& prior, double accel_sigma, double gyro_sigma);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  Eigen::Matrix<double, 6, 1> mean_;
  Eigen::Matrix<double, 6, 1> inverse_sigma_;
};

// Bias block layout: [b_a (3), b_g (3)].
inline ImuBiases BiasesFromBlock(const double* b) {
  ImuBiases out;
  out.accel = Eigen::Map<const Eigen::Vector3d>(b);
  out.gyro = Eigen::Map<const Eigen::Vector3d>(b + 3);
  return out;
}

}  // namespace obslam

#endif  // OBSLAM_SOLVER_IMU_FACTOR_H_
