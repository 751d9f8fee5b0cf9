#ifndef OBSLAM_SOLVER_INVERSE_DEPTH_FACTOR_H_
#define OBSLAM_SOLVER_INVERSE_DEPTH_FACTOR_H_

// A landmark in inverse depth, anchored in the camera a of a keyframe x_a
// that sees it: lambda = (alpha, beta, rho), the ray h = (alpha, beta, 1) in
// the anchor camera's frame and rho = 1 / depth [1/m] along its z axis:
//   m = p_a + C_a (C_bc_a h / rho + r_b_a)                      (nav frame)
// (frames and extrinsics of pinhole_camera.h; C_a = C_nb of x_a). Seen by
// camera k of keyframe x_k, the pixel is that of the homogeneous point
//   q = rho p_c = C_bc_k^T (C_k^T z - rho r_b_k),  z = rho (p_a - p_k) + C_a w,
//   w = C_bc_a h + rho r_b_a,
// which is linear in rho: a point at infinity (rho = 0) is an ordinary value,
// and a depth drifting out along a weak ray is a bounded step in rho where in
// xyz it is an ever longer one. Residual, as ReprojectionFactor's:
//   r = (pi(q) - uv) / sigma   (pi(q) = pi(p_c) for rho > 0).
// Tangent Jacobians in the error state (dp, dv, psi) of ins_error_model.h,
// C = Exp(-psi) C_hat (so d(C w) = [C w x] psi, d(C^T z) = -C^T [z x] psi):
//   dq/dx_k = C_bc_k^T C_k^T [-rho I, 0, -[z x]],
//   dq/dx_a = C_bc_k^T C_k^T [ rho I, 0,  [u x]],   u = C_a w,
//   dq/d(alpha, beta) = C_bc_k^T C_k^T C_a C_bc_a [e_1 e_2],
//   dq/drho = C_bc_k^T (C_k^T (p_a - p_k + C_a r_b_a) - r_b_k),
// mapped to the ambient blocks by NavStateManifold::FullMinusJacobian.
// When x_k is x_a (the anchor camera again, or the other camera of a stereo
// pair at the anchor's keyframe), q = C_bc_k^T (C_bc_a h + rho (r_b_a -
// r_b_k)) does not depend on the state: InverseDepthSameKeyframeFactor has
// lambda as its only block.
//
// The factors hold pointers to their cameras, which must outlive them.
//
// Evaluate returns false where pi is undefined (q.z <= 0, or the ray outside
// the lens model), as ReprojectionFactor's does. The residual is smooth
// through rho = 0, and the solve lets rho cross it (a lower bound made
// Levenberg-Marquardt reject projected steps for a dozen iterations): a
// slightly negative rho is a point beyond infinity, written back as the point
// at 1 / kMinInverseDepth along the ray (solve_form.h).
//
// Why inverse depth for pixel tracks (SmootherOptions::pixel_landmarks): on the
// EuRoC V1_02 monocular excerpt, xyz landmarks of low-parallax tracks drift
// outwards in the first solve (steps of 1e4 m and more lowering the cost by
// less than 1 each) and the first steps put some behind cameras: 27
// iterations, 11 of them rejected, against 12 in inverse depth; with stereo
// the two are even. README, "Landmark coordinates", has the measurements.

#include <ceres/sized_cost_function.h>
#include <Eigen/Core>

#include "obslam/core/nav_state.h"
#include "obslam/core/pinhole_camera.h"

namespace obslam {

inline constexpr int kInverseDepthSize = 3;

// lambda of the nav-frame point m for anchor camera `anchor` at x_a; false
// when m is not in front of it (p_c.z <= 0).
bool ToInverseDepth(const NavState& x_a, const PinholeCamera& anchor, const Eigen::Vector3d& m_n, double* lambda);
// m of lambda (rho > 0).
Eigen::Vector3d FromInverseDepth(const NavState& x_a, const PinholeCamera& anchor, const double* lambda);

// Blocks x_a (10), x_k (10), lambda (3); x_k is not x_a.
class InverseDepthFactor final : public ceres::SizedCostFunction<2, 10, 10, 3> {
 public:
  // uv_measured finite and pixel_sigma > 0 (as ReprojectionFactor's).
  InverseDepthFactor(const PinholeCamera& anchor, const PinholeCamera& camera, const Eigen::Vector2d& uv_measured,
                     double pixel_sigma);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  const PinholeCamera* anchor_;
  const PinholeCamera* camera_;
  Eigen::Vector2d uv_measured_;
  double inverse_sigma_;
};

// Block lambda (3): camera k at the anchor's own keyframe.
class InverseDepthSameKeyframeFactor final : public ceres::SizedCostFunction<2, 3> {
 public:
  InverseDepthSameKeyframeFactor(const PinholeCamera& anchor, const PinholeCamera& camera,
                                 const Eigen::Vector2d& uv_measured, double pixel_sigma);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  const PinholeCamera* anchor_;
  const PinholeCamera* camera_;
  Eigen::Vector2d uv_measured_;
  double inverse_sigma_;
};

}  // namespace obslam

#endif  // OBSLAM_SOLVER_INVERSE_DEPTH_FACTOR_H_
