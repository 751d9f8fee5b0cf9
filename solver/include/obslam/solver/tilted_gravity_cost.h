#ifndef OBSLAM_SOLVER_TILTED_GRAVITY_COST_H_
#define OBSLAM_SOLVER_TILTED_GRAVITY_COST_H_

// A factor that sees gravity (gravity_dependent_factor.h: the IMU factor, an
// observation between keyframes) seen through the tilted gauge block g
// (gauge_block.h, size 6), with g appended as its last parameter block. It is
// GaugeTransformedCost's r(G(g) x, G(g) m, b + s(g); g_n) for these factors,
// evaluated without moving a state: since r(G x, G m; g_n) = r(x, m; R^T g_n),
//   r(x_1, ..., x_n, g) = r_wrapped(x_1, ..., b + s(g), ...; R(g)^T g_n),
// b_a shifted by s(g) = C_0^T (R^T g_n - g_n) in every bias block. Its
// Jacobians are the wrapped factor's for every block, and for g
//   dr/dg = (dr/dg_n + dr/db_a C_0^T) d(R^T g_n)/dg,
// zero in the translation and yaw columns. (GaugeTransformedCost chains
// every moved block through its tangent and R instead.)

#include <vector>

#include <ceres/cost_function.h>

#include "obslam/solver/factor_kind.h"
#include "obslam/solver/gauge_block.h"
#include "obslam/solver/gravity_dependent_factor.h"

namespace obslam {

class TiltedGravityCost final : public ceres::CostFunction {
 public:
  // `wrapped` (a GravityDependentFactor, relative: factor_kind.h) and
  // `bias_shift` are not owned and must outlive it; `roles`: of the wrapped
  // cost's blocks, in its order. `wrapped`'s gravity must be bias_shift's g_n,
  // along the nav frame's z.
  TiltedGravityCost(const ceres::CostFunction* wrapped, const std::vector<BlockRole>& roles,
                    const TiltBiasShift* bias_shift);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  const GravityDependentFactor* gravity_dependent_;
  std::vector<BlockRole> roles_;
  const TiltBiasShift* bias_shift_;
};

}  // namespace obslam

#endif  // OBSLAM_SOLVER_TILTED_GRAVITY_COST_H_
