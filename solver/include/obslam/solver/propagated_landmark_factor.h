#ifndef OBSLAM_SOLVER_PROPAGATED_LANDMARK_FACTOR_H_
#define OBSLAM_SOLVER_PROPAGATED_LANDMARK_FACTOR_H_

// A landmark observation (relative position, or range, bearing and
// elevation: landmark_factor.h) from a camera epoch between keyframes, whose
// pose is keyframe k's carried forward by the IMU preintegrated from t_k to
// the epoch's time t, as for a pixel (propagated_reprojection_factor.h):
// parameter blocks x_k (10, nav_state_block.h), b_k (6, [b_a, b_g] of the
// IMU factor leaving k) and m (3, nav-frame landmark [m]); residual (3)
//   r   = W (h(C_t^T (m - p_t)) - z),  W = diag(1 / sigma),
//   C_t = C_k dR(b),  p_t = p_k + v_k T + g_n T^2 / 2 + C_k dp(b),
// with h, z, sigma and the bearing wrap as in LandmarkFactor and the
// bias-corrected deltas and T as in PropagatedReprojectionFactor. The deltas
// are taken as exact: EuRoC's ADIS16448, at the 9 times its datasheet noise
// that refine estimates on its log, moves them over 0.25 s by about 1 mm and
// 7e-4 rad, against a relative-position sigma of centimetres.
//
// Tangent Jacobians, with H = W J_h C_t^T [-I, 0, -[r x]] (the error-state
// measurement Jacobian at the epoch's pose, r = m - p_t), J_p and J_psi its
// position and attitude columns: dr/d(x_k) and dr/d(b_k) by the chain rule of
// propagated_pose.h, dr/dm = -J_p, dr/dg_n = J_p T^2/2.
//
// Evaluation fails where h is not differentiable, as LandmarkFactor's.

#include <memory>

#include <ceres/sized_cost_function.h>
#include <Eigen/Core>

#include "obslam/core/camera_model.h"
#include "obslam/solver/gravity_dependent_factor.h"
#include "obslam/solver/imu_preintegration.h"

namespace obslam {

class PropagatedLandmarkFactor final : public ceres::SizedCostFunction<3, 10, 6, 3>, public GravityDependentFactor {
 public:
  // z finite, sigma > 0 and finite, delta non-null (CHECKed: the problem
  // builds them from validated input).
  PropagatedLandmarkFactor(CameraModel model, const Eigen::Vector3d& z, const Eigen::Vector3d& sigma,
                           std::shared_ptr<const ImuPreintegration> delta, const Eigen::Vector3d& g_n);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;
  bool EvaluateAtGravity(const Eigen::Vector3d& g_n, double const* const* parameters, double* residuals,
                         double** jacobians, double* dr_dg) const override;
  const Eigen::Vector3d& gravity() const override { return g_n_; }
  // The preintegration from t_k to the epoch.
  const std::shared_ptr<const ImuPreintegration>& delta() const { return delta_; }

 private:
  CameraModel model_;
  Eigen::Vector3d z_;
  Eigen::Vector3d inverse_sigma_;
  std::shared_ptr<const ImuPreintegration> delta_;
  Eigen::Vector3d g_n_;
};

}  // namespace obslam

#endif  // OBSLAM_SOLVER_PROPAGATED_LANDMARK_FACTOR_H_
