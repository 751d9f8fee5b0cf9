#ifndef OBSLAM_SOLVER_IMU_PREINTEGRATION_H_
#define OBSLAM_SOLVER_IMU_PREINTEGRATION_H_

// On-manifold IMU preintegration between two keyframes (Forster, Carlone,
// Dellaert, Scaramuzza, T-RO 2017), with the second-order step of
// imu_integration.h so that it agrees exactly with the strapdown INS.
//
// Over the held samples between t_i and t_j, with bias-corrected readings
// w = w_m - b_g, f = f_m - b_a (b the linearisation bias):
//   dR_mid = dR Exp(w dt / 2)
//   dp    += dv dt + dR_mid f dt^2 / 2
//   dv    += dR_mid f dt
//   dR     = dR Exp(w dt)
// (body frame of keyframe i), so that for the nav states
//   C_j = C_i dR,  v_j = v_i + g_n T + C_i dv,  p_j = p_i + v_i T + g_n T^2/2 + C_i dp,
// T = t_j - t_i, exactly as ImuStep integrates.
//
// Errors of the deltas, e = (d_theta, d_v, d_p) with dR_true = dR Exp(d_theta),
// propagate per sample as e+ = A e + B_w n_w + B_f n_f (n the per-sample
// reading errors, covariance sigma^2 I from the noise model):
//   A   = [E^T, 0, 0;  -R_m [f x] M^T dt, I, 0;  -R_m [f x] M^T dt^2/2, I dt, I]
//   B_w = [Jr(w dt) dt;  -R_m [f x] Jr(w dt/2) dt^2/2;  -R_m [f x] Jr(w dt/2) dt^3/4]
//   B_f = [0;  R_m dt;  R_m dt^2/2]
// with E = Exp(w dt), M = Exp(w dt/2), R_m = dR M. One held sample alone
// ties the position error to the velocity error (B_f's rows: dp = dv dt / 2),
// so an interval of one step would have a singular covariance; the
// accelerometer noise is integrated as white within each step instead (density
// sigma_f^2 dt, equal velocity variance), which adds sigma_f^2 dt^4 / 12 I to
// the position block per step: the exact continuous-time covariance of the
// double integrator, positive definite for any interval. The same recursion with
// n = -db gives the first-order bias Jacobians used for bias correction:
//   dR(b) = dR Exp(J_R_bg db_g),  dv(b) = dv + J_v_ba db_a + J_v_bg db_g,  dp likewise.

#include <vector>

#include <Eigen/Core>

#include "obslam/core/imu_sample.h"
#include "obslam/core/nav_state.h"
#include "obslam/core/time.h"

namespace obslam {

using Matrix9d = Eigen::Matrix<double, 9, 9>;

struct ImuNoise {
  double accel_sigma = 0.0;  // [m/s^2] per sample
  double gyro_sigma = 0.0;   // [rad/s] per sample
};

class ImuPreintegration {
 public:
  ImuPreintegration(const ImuBiases& linearization_bias, const ImuNoise& noise);

  // Integrates the samples of `imu` covering [t_i, t_j] (sample k holds over
  // [t_k, t_{k+1}); partial first and last intervals are integrated for
  // their part). Requires imu[0].t_ns <= t_i < t_j <= imu.back().t_ns.
  // `first` is a hint: the index of the sample at or before t_i.
  static ImuPreintegration Between(const std::vector<ImuSample>& imu, TimeNs t_i, TimeNs t_j,
                                   const ImuBiases& linearization_bias, const ImuNoise& noise,
                                   std::size_t first = 0);

  // Continues over [t_i, t_j] of `imu` as Between does; *first is the hint
  // there, and is left at the sample at or before t_j (the next call's).
  // Requires imu[0].t_ns <= t_i <= t_j <= imu.back().t_ns.
  void Extend(const std::vector<ImuSample>& imu, TimeNs t_i, TimeNs t_j, std::size_t* first);

  // One held sample (raw readings) over dt seconds.
  void Integrate(const Eigen::Vector3d& omega_m, const Eigen::Vector3d& f_m, double dt);

  double duration() const { return duration_; }
  const ImuBiases& linearization_bias() const { return bias_; }
  const Eigen::Matrix3d& delta_R() const { return dR_; }
  const Eigen::Vector3d& delta_v() const { return dv_; }
  const Eigen::Vector3d& delta_p() const { return dp_; }
  // Covariance of (d_theta, d_v, d_p).
  const Matrix9d& covariance() const { return covariance_; }
  const Eigen::Matrix3d& dR_dbg() const { return dR_dbg_; }
  const Eigen::Matrix3d& dv_dba() const { return dv_dba_; }
  const Eigen::Matrix3d& dv_dbg() const { return dv_dbg_; }
  const Eigen::Matrix3d& dp_dba() const { return dp_dba_; }
  const Eigen::Matrix3d& dp_dbg() const { return dp_dbg_; }

  // Deltas corrected to first order for bias b (db = b - linearization bias).
  Eigen::Matrix3d CorrectedDeltaR(const ImuBiases& b) const;
  Eigen::Vector3d CorrectedDeltaV(const ImuBiases& b) const;
  Eigen::Vector3d CorrectedDeltaP(const ImuBiases& b) const;

  // x_j predicted from x_i with bias b, and its exact inverse: x_i from x_j
  // (C_i = C_j dR^T, v_i = v_j - g_n T - C_i dv, p_i = p_j - v_i T - g_n T^2/2 - C_i dp).
  NavState Predict(const NavState& x_i, const ImuBiases& b, const Eigen::Vector3d& g_n) const;
  NavState PredictBackward(const NavState& x_j, const ImuBiases& b, const Eigen::Vector3d& g_n) const;

 private:
  ImuBiases bias_;
  ImuNoise noise_;
  double duration_ = 0.0;
  Eigen::Matrix3d dR_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d dv_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d dp_ = Eigen::Vector3d::Zero();
  Matrix9d covariance_ = Matrix9d::Zero();
  Eigen::Matrix3d dR_dbg_ = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d dv_dba_ = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d dv_dbg_ = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d dp_dba_ = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d dp_dbg_ = Eigen::Matrix3d::Zero();
};

}  // namespace obslam

#endif  // OBSLAM_SOLVER_IMU_PREINTEGRATION_H_
