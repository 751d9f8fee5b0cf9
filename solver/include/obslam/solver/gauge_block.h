#ifndef OBSLAM_SOLVER_GAUGE_BLOCK_H_
#define OBSLAM_SOLVER_GAUGE_BLOCK_H_

// The gauge block g of the smoother's solve form (solve_form.h) and the world
// motion it stands for (yaw_translation.h), a rotation R about a centre c [m]
// (the solve form's: x_0's position, held) and a translation t:
//   p' = R (p - c) + c + t,  v' = R v,  C' = R C,  m' = R (m - c) + c + t,
//   size 4: g = (t_x, t_y, t_z, theta),               R = Rz(theta);
//   size 6: g = (t_x, t_y, t_z, theta, tau_x, tau_y), R = Rz(theta) Exp((tau_x, tau_y, 0)).
// About c, x_0's position moves by t alone: the priors and fixes near x_0
// see t and R apart, which they would not, to second order in the angle,
// for a rotation about a far origin.
// Size 4 is the gauge group. The tilt tau [rad] of size 6 is no gauge freedom,
// gravity sees it: moving the world by R is the same as tilting gravity in
// the frame of the unmoved states, since the IMU factor (imu_factor.h) obeys
//   r_imu(R x_i, R x_j; g_n) = r_imu(x_i, x_j; R^T g_n).
// With biases estimated, roll and pitch trade against the accelerometer bias
// at constant attitude (gauge_directions.h); with the tilt in g that trade is
// a move of this block and the bias alone, where as a rotation of every
// state about x_0 it would move the positions to second order in the angle
// against the stiff IMU factors.
//
// Jacobians of x' (in its tangent, ins_error_model.h) and m' with respect to
// the additive g, at any g: with y = x' - c - t (the position R (p - c)), and
// the columns (e, a) of WorldMotionTangent(y),
//   d/dt     = e,
//   d/dtheta = a along e_z,
//   d/dtau   = a along Rz(theta) Jl(tau) [I_2; 0]   (Jl the left Jacobian of SO(3)),
// since R(theta + d, tau) = Rz(d) R and R(theta, tau + d) = Exp(Rz Jl d) R.
//
// With the tilt, G also moves the accelerometer bias, by the change of
// gravity in the body frame of x_0 (TiltBiasShift):
//   b_a' = b_a + s(g),  s(g) = C_0^T (R^T g_n - g_n) = C_0^T (Exp(tau)^T g_n - g_n),
// C_0 the attitude of x_0 before the move (the solve form holds it). At the
// attitude C_0 the IMU factors then do not see the tilt at all, since
//   C_0 (f - b_a') + R^T g_n = C_0 (f - b_a) + g_n
// (f the specific force, body frame): the tilt/accelerometer-bias valley of a
// constant-attitude flight (gauge_directions.h), a sphere of radius |g_n| in
// (tau, b_a), is a coordinate plane of the solve form, curved only in the
// weak priors on x_0's attitude and on the bias. Its Jacobian:
//   d s / d tau = C_0^T Exp(tau)^T [g_n x] Jl(tau) [I_2; 0],  d s / d (t, theta) = 0.

#include <Eigen/Core>

#include "obslam/core/nav_state.h"
#include "obslam/core/yaw_translation.h"

namespace obslam {

inline constexpr int kYawTranslationBlockSize = 4;
inline constexpr int kTiltedGaugeBlockSize = 6;

struct GaugeBlockSpec {
  int size = kYawTranslationBlockSize;               // 4 or 6
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // c [m], nav frame
};

// The world motion of the block g.
WorldMotion GaugeBlockMotion(const double* g, const GaugeBlockSpec& spec);

// Rows x size, size <= kTiltedGaugeBlockSize, without heap allocation.
template <int Rows>
using GaugeJacobian = Eigen::Matrix<double, Rows, Eigen::Dynamic, Eigen::ColMajor, Rows, kTiltedGaugeBlockSize>;

// d x' / d g (9 x size) and d m' / d g (3 x size) at the moved state x' or
// estimated landmark m'.
GaugeJacobian<9> GaugeBlockJacobian(const NavState& moved, const double* g, const GaugeBlockSpec& spec);
GaugeJacobian<3> GaugeBlockJacobian(const Eigen::Vector3d& moved_m, const double* g, const GaugeBlockSpec& spec);

// The accelerometer-bias shift s(g) of a tilted gauge block (size 6), above,
// and the gravity R^T g_n = Exp(tau)^T g_n that the unmoved states see under
// G(g) (g_n along the nav frame's z, which the yaw leaves alone), with
//   d (R^T g_n) / d tau = Exp(tau)^T [g_n x] Jl(tau) [I_2; 0],
// zero in (t, theta): s(g) = C_0^T (R^T g_n - g_n).
struct TiltBiasShift {
  Eigen::Matrix3d C_0 = Eigen::Matrix3d::Identity();  // x_0's attitude before the move, C_nb
  Eigen::Vector3d g_n = Eigen::Vector3d::Zero();      // gravity [m/s^2], nav frame

  Eigen::Vector3d Shift(const double* g) const { return ShiftAt(Gravity(g)); }
  Eigen::Matrix<double, 3, kTiltedGaugeBlockSize> Jacobian(const double* g) const;
  Eigen::Vector3d Gravity(const double* g) const;
  // s from the tilted gravity R^T g_n.
  Eigen::Vector3d ShiftAt(const Eigen::Vector3d& tilted_gravity) const { return C_0.transpose() * (tilted_gravity - g_n); }
  Eigen::Matrix<double, 3, kTiltedGaugeBlockSize> GravityJacobian(const double* g) const;
};

}  // namespace obslam

#endif  // OBSLAM_SOLVER_GAUGE_BLOCK_H_
