#ifndef OBSLAM_SOLVER_GAUGE_TRANSFORMED_COST_H_
#define OBSLAM_SOLVER_GAUGE_TRANSFORMED_COST_H_

// A factor seen through the solve form's gauge block (gauge_block.h): the
// wrapped cost evaluated at G(g) applied to its blocks that G moves, with g
// appended as its last parameter block:
//   r(x_1, ..., x_n, g) = r_wrapped(G(g) x_1, ..., G(g) x_n),
// G(g) moving nav states (p' = R p + t, v' = R v, C' = R C) and estimated
// landmarks (m' = R m + t), and leaving surveyed landmarks alone; biases are
// moved by a tilted block's TiltBiasShift when one is given (b_a' = b_a + s(g),
// d b'/d b = I), else left alone.
// In tangent coordinates of the moved blocks (dp, dv, psi; dm):
//   d x' / d x = diag(R, R, R),  d m' / d m = R,
//   d x' / d g, d m' / d g = GaugeBlockJacobian,
// so the ambient Jacobians are J_wrapped,tangent(x') * R * MinusJacobian(x).
// The smoother's solve form (solve_form.h) wraps the absolute factors in it,
// and with a tilted gauge block the bias prior too; the factors that see
// gravity take a tilted block through gravity instead (tilted_gravity_cost.h).

#include <vector>

#include <ceres/cost_function.h>

#include "obslam/solver/factor_kind.h"
#include "obslam/solver/gauge_block.h"

namespace obslam {

class GaugeTransformedCost final : public ceres::CostFunction {
 public:
  // `roles`: of the wrapped cost's parameter blocks, in its order;
  // `gauge`: the gauge block's size and centre. Does not own `wrapped` or
  // `bias_shift` (may be null), which must outlive it.
  GaugeTransformedCost(const ceres::CostFunction* wrapped, const std::vector<BlockRole>& roles,
                       const GaugeBlockSpec& gauge, const TiltBiasShift* bias_shift = nullptr);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  bool Shifted(BlockRole role) const;

  const ceres::CostFunction* wrapped_;
  std::vector<BlockRole> roles_;
  GaugeBlockSpec gauge_;
  const TiltBiasShift* bias_shift_;
};

}  // namespace obslam

#endif  // OBSLAM_SOLVER_GAUGE_TRANSFORMED_COST_H_
