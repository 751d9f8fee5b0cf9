#ifndef OBSLAM_SOLVER_GAUGE_TRANSFORMED_COST_H_
#define OBSLAM_SOLVER_GAUGE_TRANSFORMED_COST_H_

// An absolute factor (factor_kind.h) seen through the gauge group: the wrapped
// cost evaluated at G(g) applied to its blocks that the gauge moves, with the
// 4-dim gauge block g = (t_x, t_y, t_z, theta) of yaw_translation.h appended
// as its last parameter block:
//   r(x_1, ..., x_n, g) = r_wrapped(G(g) x_1, ..., G(g) x_n),
// G(g) moving nav states (p' = R p + t, v' = R v, C' = R C) and estimated
// landmarks (m' = R m + t), and leaving biases and surveyed landmarks alone.
// In tangent coordinates of the moved blocks (dp, dv, psi; dm):
//   d x' / d x = diag(R, R, R),  d m' / d m = R,
//   d x' / d g = GaugeTangent(x'),  d m' / d g = GaugeTangent(m'),
// so the ambient Jacobians are J_wrapped,tangent(x') * R * MinusJacobian(x).
// The smoother's solve form (solve_form.h) uses it to keep the gauge out of
// the stiff part of the problem.

#include <vector>

#include <ceres/cost_function.h>

#include "obslam/solver/factor_kind.h"

namespace obslam {

class GaugeTransformedCost final : public ceres::CostFunction {
 public:
  // `roles`: of the wrapped cost's parameter blocks, in its order. Does not
  // own `wrapped`, which must outlive it.
  GaugeTransformedCost(const ceres::CostFunction* wrapped, const std::vector<BlockRole>& roles);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  const ceres::CostFunction* wrapped_;
  std::vector<BlockRole> roles_;
};

}  // namespace obslam

#endif  // OBSLAM_SOLVER_GAUGE_TRANSFORMED_COST_H_
