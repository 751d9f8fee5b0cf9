#ifndef OBSLAM_SOLVER_PRIOR_FACTORS_H_
#define OBSLAM_SOLVER_PRIOR_FACTORS_H_

// Priors and absolute measurements.
//
// NavStatePriorFactor (9; block x, 10): the paper's P0 on the first state,
//   r = W Minus(x, x_prior) = W (p - p0, v - v0, -Log(C C0^T)),  W = P0^{-1/2} (diagonal),
//   dr/d(dp, dv, psi) = W diag(I, I, Jr^{-1}(-phi)),  phi = Log(C C0^T).
// LandmarkPriorFactor (3; block m, 3): r = (m - m0) / sigma.
// PositionFactor (3; block x, 10): a GPS-like position fix z [m] taken dt [s]
//   after the keyframe (|dt| under one IMU period; 0 when the fix has its own
//   keyframe), the position propagated by the held IMU sample f_b:
//   r = (p + v dt + (C_nb f_b + g_n) dt^2 / 2 - z) / sigma,
//   dr/d(dp, dv, psi) = [I, dt I, [C_nb f_b x] dt^2 / 2] / sigma
//   (C_nb = Exp(-psi) C_hat, so d(C_nb f_b)/dpsi = [C_hat f_b x]).

#include <ceres/sized_cost_function.h>
#include <Eigen/Core>

#include "obslam/core/nav_state.h"
#include "obslam/core/scenario.h"

namespace obslam {

class NavStatePriorFactor final : public ceres::SizedCostFunction<9, 10> {
 public:
  NavStatePriorFactor(const NavState& prior, const PriorSpec& variances);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  double prior_[10];
  Eigen::Matrix<double, 9, 1> inverse_sigma_;
};

class LandmarkPriorFactor final : public ceres::SizedCostFunction<3, 3> {
 public:
  LandmarkPriorFactor(const Eigen::Vector3d& prior, double variance);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  Eigen::Vector3d prior_;
  double inverse_sigma_;
};

class PositionFactor final : public ceres::SizedCostFunction<3, 10> {
 public:
  PositionFactor(const Eigen::Vector3d& z, double sigma, double dt_s = 0.0,
                 const Eigen::Vector3d& f_b = Eigen::Vector3d::Zero(), const Eigen::Vector3d& g_n = Eigen::Vector3d::Zero());
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  Eigen::Vector3d z_;
  double inverse_sigma_;
  double dt_s_;
  Eigen::Vector3d f_b_, g_n_;
};

}  // namespace obslam

#endif  // OBSLAM_SOLVER_PRIOR_FACTORS_H_
