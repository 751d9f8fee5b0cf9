#ifndef OBSLAM_SOLVER_PROPAGATED_REPROJECTION_FACTOR_H_
#define OBSLAM_SOLVER_PROPAGATED_REPROJECTION_FACTOR_H_

// A pixel observation from a camera frame between keyframes, whose pose is
// keyframe k's carried forward by the IMU preintegrated from t_k to the
// frame's time t (imu_preintegration.h): parameter blocks x_k (10,
// nav_state_block.h), b_k (6, [b_a, b_g] of the IMU factor leaving k) and m
// (3, nav-frame landmark [m]); residual (2, whitened pixels)
//   r   = (pi(p_c) - uv) / sigma,  p_c = C_bc^T (C_t^T (m - p_t) - r_b),
//   C_t = C_k dR(b),  p_t = p_k + v_k T + g_n T^2 / 2 + C_k dp(b),
// with dR(b) = dR Exp(J_R_bg (b_g - b_lin)) and dp(b) the first-order
// bias-corrected deltas, T = t - t_k, and pi, uv, sigma as in
// reprojection_factor.h.
//
// The preintegrated deltas are taken as exact: their noise over T (EuRoC's
// ADIS16448 over 0.2 s: 8e-5 rad, 1e-4 m) is a small fraction of a pixel's
// angle (2e-3 rad), so the frame needs no nav state of its own and the
// keyframes alone carry the trajectory (smoother_options.h:
// keyframe_interval_s).
//
// Tangent Jacobians in the error state of ins_error_model.h (dp, dv, psi;
// C = Exp(-psi) C_hat), with J_m = J_pi C_bc^T C_t^T / sigma, r = m - p_t,
// a = C_k dp(b), phi = J_R_bg (b_g - b_lin):
//   dr/d(dp_k, dv_k, psi_k) = -J_m [I, T I, [(a + r) x]],
//   dr/db_a = -J_m C_k J_p_ba,
//   dr/db_g = -J_m C_k J_p_bg + J_m [r x] C_t Jr(phi) J_R_bg,
//   dr/dm   =  J_m,  dr/dg_n = -J_m T^2/2,
// since psi_t = psi_k - C_t Jr(phi) J_R_bg db_g and
// dp_t = dp_k + T dv_k + [a x] psi_k + C_k (J_p_ba db_a + J_p_bg db_g).
//
// Evaluate returns false where pi is undefined, as ReprojectionFactor does.
// The preintegration is shared by the pixels of one frame.

#include <memory>

#include <ceres/sized_cost_function.h>
#include <Eigen/Core>

#include "obslam/core/pinhole_camera.h"
#include "obslam/solver/gravity_dependent_factor.h"
#include "obslam/solver/imu_preintegration.h"

namespace obslam {

class PropagatedReprojectionFactor final : public ceres::SizedCostFunction<2, 10, 6, 3>,
                                           public GravityDependentFactor {
 public:
  // uv_measured finite, pixel_sigma > 0 and finite, delta non-null (CHECKed:
  // the problem builds them from validated input).
  PropagatedReprojectionFactor(const PinholeCamera& camera, const Eigen::Vector2d& uv_measured, double pixel_sigma,
                               std::shared_ptr<const ImuPreintegration> delta, const Eigen::Vector3d& g_n);

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;
  bool EvaluateAtGravity(const Eigen::Vector3d& g_n, double const* const* parameters, double* residuals,
                         double** jacobians, double* dr_dg) const override;
  const Eigen::Vector3d& gravity() const override { return g_n_; }

  const PinholeCamera& camera() const { return camera_; }
  const Eigen::Vector2d& uv_measured() const { return uv_measured_; }
  double pixel_sigma() const { return 1.0 / inverse_sigma_; }
  const std::shared_ptr<const ImuPreintegration>& delta() const { return delta_; }
  const Eigen::Vector3d& g_n() const { return g_n_; }

 private:
  PinholeCamera camera_;
  Eigen::Vector2d uv_measured_;
  double inverse_sigma_;
  std::shared_ptr<const ImuPreintegration> delta_;
  Eigen::Vector3d g_n_;
};

}  // namespace obslam

#endif  // OBSLAM_SOLVER_PROPAGATED_REPROJECTION_FACTOR_H_
