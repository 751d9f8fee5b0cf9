#ifndef OBSLAM_SOLVER_GRAVITY_DEPENDENT_FACTOR_H_
#define OBSLAM_SOLVER_GRAVITY_DEPENDENT_FACTOR_H_

// A factor whose residual sees gravity g_n [m/s^2, nav frame], the one it was
// built with: the IMU factor (imu_factor.h) and the observations between
// keyframes (propagated_*_factor.h), whose frame pose is carried forward
// through g_n. Each is relative (factor_kind.h) in the strong sense that a
// world motion G = (R, t) of its nav states and estimated landmarks is a turn
// of gravity the other way and nothing else:
//   r(G x, G m, b; g_n) = r(x, m, b; R^T g_n),
// since every residual is a body- or camera-frame quantity of differences of
// positions, of velocities and of attitudes. A landmark in inverse depth
// anchored in a keyframe's camera turns with that keyframe unmoved; a
// surveyed landmark does not turn, and a factor on one is not of this kind.
// The tilted gauge block acts on these factors through gravity alone
// (tilted_gravity_cost.h).
//
// A mixin beside ceres::CostFunction: the factors stay sized cost functions,
// and their Evaluate is EvaluateAtGravity at their own g_n.

#include <Eigen/Core>

namespace obslam {

class GravityDependentFactor {
 public:
  // The residual and the ambient Jacobians (as Evaluate's, each may be null)
  // at gravity `g_n` instead of gravity(), and, when jacobians and dr_dg are
  // both non-null, dr/dg_n (num_residuals x 3, row-major) in dr_dg.
  virtual bool EvaluateAtGravity(const Eigen::Vector3d& g_n, double const* const* parameters, double* residuals,
                                 double** jacobians, double* dr_dg) const = 0;
  // The gravity the factor was built with.
  virtual const Eigen::Vector3d& gravity() const = 0;

 protected:
  ~GravityDependentFactor() = default;
};

}  // namespace obslam

#endif  // OBSLAM_SOLVER_GRAVITY_DEPENDENT_FACTOR_H_
