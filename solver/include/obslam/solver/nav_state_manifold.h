#ifndef OBSLAM_SOLVER_NAV_STATE_MANIFOLD_H_
#define OBSLAM_SOLVER_NAV_STATE_MANIFOLD_H_

// The nav-state manifold: ambient layout of nav_state_block.h (p, v, q_xyzw),
// tangent = the INS error state of ins_error_model.h, (dp, dv, psi):
//   Plus(x, d)  = (p + dp, v + dv, Exp(-psi) C)      (nav-frame, left perturbation,
//                                                    C = Exp(-psi) C_hat)
//   Minus(y, x) = (p_y - p_x, v_y - v_x, -Log(C_y C_x^T))
// so Minus(Plus(x, d), x) = d for |psi| < pi, and every Jacobian the solver
// forms is in the coordinates of the observability matrices.
// PlusJacobian at d = 0 is [I 0 0; 0 I 0; 0 0 Q] with the 4 x 3 quaternion block
//   dq_xyz/dpsi = (-q_w I + [q_xyz x]) / 2,  dq_w/dpsi = q_xyz^T / 2,
// and MinusJacobian = [I 0 0; 0 I 0; 0 0 4 Q^T] (Q^T Q = I/4), so
// MinusJacobian * PlusJacobian = I. Plus and Minus work on quaternions and
// keep their sign, so that Plus(x, Minus(y, x)) = y holds in the ambient space
// too (Minus may then return |psi| up to 2 pi for the other sign of q_y).
//
// Some tangent directions can be held (the `fixed` gauge holds dp and
// psi_z of the first keyframe): the tangent then has 9 - held dimensions and
// Plus moves only the free ones.

#include <array>
#include <vector>

#include <ceres/manifold.h>
#include <Eigen/Core>

namespace obslam {

// The tangent directions of a keyframe that, held, fix the gauge of
// yaw_translation.h: dp (translation) and psi_z (yaw about up). The fixed
// gauge holds them on the first keyframe, and so does the solve form.
inline constexpr std::array<bool, 9> kGaugeHeldDirections = {true,  true,  true,  false, false,
                                                             false, false, false, true};

class NavStateManifold final : public ceres::Manifold {
 public:
  // held[i]: tangent direction i (dp_x, ..., psi_z) stays zero.
  explicit NavStateManifold(const std::array<bool, 9>& held = {});

  int AmbientSize() const override { return 10; }
  int TangentSize() const override { return static_cast<int>(free_.size()); }
  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override;
  bool PlusJacobian(const double* x, double* jacobian) const override;
  bool Minus(const double* y, const double* x, double* y_minus_x) const override;
  bool MinusJacobian(const double* x, double* jacobian) const override;

  // The tangent directions (0..8 in dp, dv, psi) of the TangentSize() free
  // coordinates, ascending.
  const std::vector<int>& free_directions() const { return free_; }

  // Full 9-dim versions, used by factors to map tangent Jacobians to ambient
  // ones: J_ambient = J_tangent * FullMinusJacobian(x).
  static Eigen::Matrix<double, 10, 9, Eigen::RowMajor> FullPlusJacobian(const double* x);
  static Eigen::Matrix<double, 9, 10, Eigen::RowMajor> FullMinusJacobian(const double* x);

 private:
  std::vector<int> free_;  // indices of the free tangent directions.
};

}  // namespace obslam

#endif  // OBSLAM_SOLVER_NAV_STATE_MANIFOLD_H_
