#ifndef OBSLAM_SOLVER_LANDMARK_FACTOR_H_
#define OBSLAM_SOLVER_LANDMARK_FACTOR_H_

// A landmark observation: parameter blocks x_k (10, nav_state_block.h) and
// m (3, nav-frame landmark position [m]); residual (3)
//   r = W (h(C_nb^T (m - p)) - z),  W = diag(1 / sigma)
// with h and the bearing wrap of camera_model.h (relative_position: sigma =
// position_noise on each axis; range_bearing_elevation: range, bearing and
// elevation noise). Tangent Jacobians (camera_model.h's error-state Jacobian):
//   dr/d(dp, dv, psi) = W J_h C^T [-I, 0, -[r x]],  dr/dm = W J_h C^T,  r = m - p,
// mapped to the ambient block by MinusJacobian. Evaluation fails (and Ceres
// rejects the step) only where h is not differentiable: on the body z axis for
// the range/bearing/elevation sensor, or at m = p.

#include <ceres/sized_cost_function.h>
#include <Eigen/Core>

#include "obslam/core/camera_model.h"
#include "obslam/core/scenario.h"

namespace obslam {

class LandmarkFactor final : public ceres::SizedCostFunction<3, 10, 3> {
 public:
  LandmarkFactor(CameraModel model, const Eigen::Vector3d& z, const Eigen::Vector3d& sigma);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  CameraModel model_;
  Eigen::Vector3d z_;
  Eigen::Vector3d inverse_sigma_;
};

// The per-axis measurement sigma of a camera.
Eigen::Vector3d MeasurementSigma(const CameraSpec& camera);

// Covariance of the body-frame landmark vector y_b = h^{-1}(z) of a
// measurement: J_h^{-1} diag(sigma^2) J_h^{-T} (J_h = dh/dy_b at y_b), or an
// isotropic bound where h is not differentiable.
Eigen::Matrix3d BodyVectorCovariance(const CameraSpec& camera, const Eigen::Vector3d& y_b);

}  // namespace obslam

#endif  // OBSLAM_SOLVER_LANDMARK_FACTOR_H_
