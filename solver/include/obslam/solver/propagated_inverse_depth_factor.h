#ifndef OBSLAM_SOLVER_PROPAGATED_INVERSE_DEPTH_FACTOR_H_
#define OBSLAM_SOLVER_PROPAGATED_INVERSE_DEPTH_FACTOR_H_

// A pixel of a camera frame between keyframes (propagated_reprojection_factor.h:
// the frame's pose carried forward from keyframe k by the IMU) of a landmark
// in inverse depth anchored in keyframe a (inverse_depth_factor.h: lambda =
// (alpha, beta, rho) in the anchor camera). With the frame's pose (p_t, C_t),
//   q = C_bc_k^T (C_t^T z - rho r_b_k),  z = rho (p_a - p_t) + C_a w,
//   w = C_bc_a h + rho r_b_a,  h = (alpha, beta, 1),
//   r = (pi(q) - uv) / sigma,
// linear in rho as InverseDepthFactor's. Tangent Jacobians, A = dr/dq C_bc_k^T C_t^T:
//   dr/d(dp_t) = -rho A,  dr/d(psi_t) = -A [z x]   (chained to x_k and b_k
//                                                   as in propagated_pose.h),
//   dr/dx_a = A [rho I, 0, [u x]],  u = C_a w,
//   dr/d(alpha, beta) = A C_a C_bc_a [e_1 e_2],
//   dr/drho = A (p_a - p_t + C_a r_b_a) - dr/dq C_bc_k^T r_b_k,
//   dr/dg_n = -rho A T^2/2   (p_t moves by g_n T^2/2).
// PropagatedInverseDepthFactor: blocks x_a, x_k, b_k, lambda, a != k.
// PropagatedInverseDepthAnchorFactor: the frame follows the anchor keyframe
// itself (a = k): blocks x_k, b_k, lambda, the two x Jacobians summed.
//
// The factors hold pointers to their cameras, which must outlive them, and
// share the frame's preintegration. Evaluate returns false where pi is
// undefined, as InverseDepthFactor's does.

#include <memory>

#include <ceres/sized_cost_function.h>
#include <Eigen/Core>

#include "obslam/core/pinhole_camera.h"
#include "obslam/solver/gravity_dependent_factor.h"
#include "obslam/solver/imu_preintegration.h"

namespace obslam {

// The measurement, cameras and frame the two factors share.
struct PropagatedPixel {
  const PinholeCamera* anchor;  // camera of the anchor keyframe
  const PinholeCamera* camera;  // camera of the frame
  Eigen::Vector2d uv_measured;  // [px], finite
  double pixel_sigma;           // [px], > 0
  std::shared_ptr<const ImuPreintegration> delta;  // from t_k to the frame
  Eigen::Vector3d g_n;
};

class PropagatedInverseDepthFactor final : public ceres::SizedCostFunction<2, 10, 10, 6, 3>,
                                           public GravityDependentFactor {
 public:
  explicit PropagatedInverseDepthFactor(PropagatedPixel pixel);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;
  bool EvaluateAtGravity(const Eigen::Vector3d& g_n, double const* const* parameters, double* residuals,
                         double** jacobians, double* dr_dg) const override;
  const Eigen::Vector3d& gravity() const override { return pixel_.g_n; }

 private:
  PropagatedPixel pixel_;
};

class PropagatedInverseDepthAnchorFactor final : public ceres::SizedCostFunction<2, 10, 6, 3>,
                                                 public GravityDependentFactor {
 public:
  explicit PropagatedInverseDepthAnchorFactor(PropagatedPixel pixel);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;
  bool EvaluateAtGravity(const Eigen::Vector3d& g_n, double const* const* parameters, double* residuals,
                         double** jacobians, double* dr_dg) const override;
  const Eigen::Vector3d& gravity() const override { return pixel_.g_n; }

 private:
  PropagatedPixel pixel_;
};

}  // namespace obslam

#endif  // OBSLAM_SOLVER_PROPAGATED_INVERSE_DEPTH_FACTOR_H_
