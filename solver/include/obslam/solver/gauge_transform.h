#ifndef OBSLAM_SOLVER_GAUGE_TRANSFORM_H_
#define OBSLAM_SOLVER_GAUGE_TRANSFORM_H_

// The gauge of inertial SLAM as explicit parameters.
//
// g = (t_x, t_y, t_z, theta) moves the world by a rotation R = Rz(theta) about
// the up axis and a translation t:
//   p' = R p + t,  v' = R v,  C' = R C,  m' = R m + t.
// Every IMU and relative landmark residual is invariant under it (R leaves
// g_n alone), so the data fix the "shape" of the solution and only priors and
// absolute measurements see g. In tangent coordinates (dp, dv, psi) of the
// nav-state manifold:
//   d x' / d x = diag(R, R, R),
//   d x' / d(t, theta) = [I, u x p'; 0, u x v'; 0, -u],  u = (0, 0, 1)
// (psi' = -u dtheta because C = Exp(-psi) C_hat).
//
// GaugeTransformedCost wraps a cost function whose nav-state blocks (size 10)
// are to be seen through G(g): it appends the 4-dim block g and evaluates the
// wrapped cost at G(g) x. The smoother uses it to keep the gauge out of the
// stiff part of the problem (batch_smoother.h).

#include <ceres/cost_function.h>
#include <Eigen/Core>

#include "obslam/core/nav_state.h"

namespace obslam {

struct GaugeTransform {
  Eigen::Vector3d t_n = Eigen::Vector3d::Zero();
  double theta_rad = 0.0;

  static GaugeTransform FromBlock(const double* g) {
    return {Eigen::Vector3d(g[0], g[1], g[2]), g[3]};
  }
  Eigen::Matrix3d R() const;
  NavState Apply(const NavState& x) const;
  Eigen::Vector3d Apply(const Eigen::Vector3d& m) const { return R() * m + t_n; }
  // d x' / d(t, theta) at the transformed state x'.
  static Eigen::Matrix<double, 9, 4> JacobianWrtGauge(const NavState& transformed);
};

// Does not own `wrapped`, which must outlive it.
class GaugeTransformedCost final : public ceres::CostFunction {
 public:
  explicit GaugeTransformedCost(const ceres::CostFunction* wrapped);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  const ceres::CostFunction* wrapped_;
};

}  // namespace obslam

#endif  // OBSLAM_SOLVER_GAUGE_TRANSFORM_H_
