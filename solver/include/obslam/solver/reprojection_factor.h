#ifndef OBSLAM_SOLVER_REPROJECTION_FACTOR_H_
#define OBSLAM_SOLVER_REPROJECTION_FACTOR_H_

// A pixel observation of a landmark by a calibrated pinhole camera: parameter
// blocks x_k (10, nav_state_block.h) and m (3, nav-frame landmark position
// [m]); residual (2, whitened pixels)
//   r = (pi(p_c) - uv) / sigma,  p_c = C_bc^T (y_b - r_b),  y_b = C_nb^T (m - p),
// with pi the camera's projection to raw pixels (PinholeCamera::Project:
// frames, distortion, pixel convention in pinhole_camera.h), uv the measured
// pixel [px] and sigma the pixel noise [px, standard deviation per axis].
// Tangent Jacobians in the error state of ins_error_model.h (dp, dv, psi;
// C = Exp(-psi) C_hat), the consistent sign of LandmarkFactor:
//   dr/d(dp, dv, psi) = J_pi C_bc^T C_nb^T [-I, 0, -[r x]] / sigma,
//   dr/dm             = J_pi C_bc^T C_nb^T / sigma,   r = m - p,
// J_pi = d pi / d p_c, mapped to the ambient block by MinusJacobian.
//
// Evaluate returns false, which makes Ceres reject a step (and fail the solve
// if it happens at the initial point), where pi is undefined: the landmark on
// or behind the camera's image plane (p_c.z <= 0) or its ray outside the
// distortion model's domain (lens_distortion.h). The predicted pixel may lie
// outside the image; the residual is still defined there.
//
// The factor holds a copy of the camera (a few hundred bytes).

#include <ceres/sized_cost_function.h>
#include <Eigen/Core>

#include "obslam/core/pinhole_camera.h"

namespace obslam {

class ReprojectionFactor final : public ceres::SizedCostFunction<2, 10, 3> {
 public:
  // uv_measured finite and pixel_sigma > 0 and finite (CHECKed: callers
  // validate measurements and noise settings when they read them).
  ReprojectionFactor(const PinholeCamera& camera, const Eigen::Vector2d& uv_measured, double pixel_sigma);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

  const PinholeCamera& camera() const { return camera_; }
  const Eigen::Vector2d& uv_measured() const { return uv_measured_; }
  double pixel_sigma() const { return 1.0 / inverse_sigma_; }

 private:
  PinholeCamera camera_;
  Eigen::Vector2d uv_measured_;
  double inverse_sigma_;
};

}  // namespace obslam

#endif  // OBSLAM_SOLVER_REPROJECTION_FACTOR_H_
