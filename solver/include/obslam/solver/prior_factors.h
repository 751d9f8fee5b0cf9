#ifndef OBSLAM_SOLVER_PRIOR_FACTORS_H_
#define OBSLAM_SOLVER_PRIOR_FACTORS_H_

// Priors and absolute measurements.
//
// NavStatePriorFactor (9; block x, 10): the paper's P0 on the first state,
//   r = W Minus(x, x_prior) = W (p - p0, v - v0, -Log(C C0^T)),  W = P0^{-1/2} (diagonal),
//   dr/d(dp, dv, psi) = W diag(I, I, Jr^{-1}(-phi)),  phi = Log(C C0^T).
// LandmarkPriorFactor (3; block m, 3): r = (m - m0) / sigma.
// PositionFactor (3; block x, 10): a GPS-like position fix, r = (p - z) / sigma.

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
  PositionFactor(const Eigen::Vector3d& z, double sigma);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  Eigen::Vector3d z_;
  double inverse_sigma_;
};

}  // namespace obslam

#endif  // OBSLAM_SOLVER_PRIOR_FACTORS_H_
