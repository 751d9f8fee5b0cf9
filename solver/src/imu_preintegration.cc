#include "obslam/solver/imu_preintegration.h"

#include <algorithm>

#include <glog/logging.h>

#include "obslam/core/so3.h"

namespace obslam {

ImuPreintegration::ImuPreintegration(const ImuBiases& linearization_bias, const ImuNoise& noise)
    : bias_(linearization_bias), noise_(noise) {}

ImuPreintegration ImuPreintegration::Between(const std::vector<ImuSample>& imu, TimeNs t_i, TimeNs t_j,
                                             const ImuBiases& linearization_bias, const ImuNoise& noise,
                                             std::size_t first) {
  CHECK(t_i < t_j) << "preintegration interval [" << t_i << ", " << t_j << "] ns is empty";
  ImuPreintegration pre(linearization_bias, noise);
  pre.Extend(imu, t_i, t_j, &first);
  return pre;
}

void ImuPreintegration::Extend(const std::vector<ImuSample>& imu, TimeNs t_i, TimeNs t_j, std::size_t* first) {
  CHECK(!imu.empty() && imu.front().t_ns <= t_i && t_i <= t_j && t_j <= imu.back().t_ns)
      << "preintegration interval [" << t_i << ", " << t_j << "] ns outside the IMU log";
  std::size_t k = std::min(*first, imu.size() - 1);
  while (k > 0 && imu[k].t_ns > t_i) --k;
  while (k + 1 < imu.size() && imu[k + 1].t_ns <= t_i) ++k;
  TimeNs t = t_i;
  while (t < t_j) {
    const TimeNs next = k + 1 < imu.size() ? std::min(imu[k + 1].t_ns, t_j) : t_j;
    Integrate(imu[k].omega_b, imu[k].f_b, ToSeconds(next - t));
    t = next;
    if (t < t_j) ++k;
  }
  *first = k;
}

void ImuPreintegration::Integrate(const Eigen::Vector3d& omega_m, const Eigen::Vector3d& f_m, double dt) {
  const Eigen::Vector3d w = omega_m - bias_.gyro;
  const Eigen::Vector3d f = f_m - bias_.accel;
  const Eigen::Matrix3d E = Exp(w * dt);
  const Eigen::Matrix3d M = Exp(0.5 * dt * w);
  const Eigen::Matrix3d R_m = dR_ * M;
  const Eigen::Matrix3d Rf = R_m * Skew(f);
  const Eigen::Matrix3d Jr = RightJacobian(w * dt);
  const Eigen::Matrix3d Jr_half = RightJacobian(0.5 * dt * w);

  Matrix9d A = Matrix9d::Identity();
  A.block<3, 3>(0, 0) = E.transpose();
  A.block<3, 3>(3, 0) = -Rf * M.transpose() * dt;
  A.block<3, 3>(6, 0) = -0.5 * Rf * M.transpose() * dt * dt;
  A.block<3, 3>(6, 3) = Eigen::Matrix3d::Identity() * dt;
  Eigen::Matrix<double, 9, 3> B_w;
  B_w.block<3, 3>(0, 0) = Jr * dt;
  B_w.block<3, 3>(3, 0) = -Rf * Jr_half * (0.5 * dt * dt);
  B_w.block<3, 3>(6, 0) = -Rf * Jr_half * (0.25 * dt * dt * dt);
  Eigen::Matrix<double, 9, 3> B_f = Eigen::Matrix<double, 9, 3>::Zero();
  B_f.block<3, 3>(3, 0) = R_m * dt;
  B_f.block<3, 3>(6, 0) = 0.5 * R_m * dt * dt;

  const double var_f = noise_.accel_sigma * noise_.accel_sigma;
  covariance_ = A * covariance_ * A.transpose() + noise_.gyro_sigma * noise_.gyro_sigma * B_w * B_w.transpose() +
                var_f * B_f * B_f.transpose();
  covariance_.block<3, 3>(6, 6) += (var_f * dt * dt * dt * dt / 12.0) * Eigen::Matrix3d::Identity();

  // Bias Jacobians: the error recursion with n = -db.
  Eigen::Matrix<double, 9, 3> J_g, J_a;
  J_g << dR_dbg_, dv_dbg_, dp_dbg_;
  J_a << Eigen::Matrix3d::Zero(), dv_dba_, dp_dba_;
  J_g = A * J_g - B_w;
  J_a = A * J_a - B_f;
  dR_dbg_ = J_g.block<3, 3>(0, 0);
  dv_dbg_ = J_g.block<3, 3>(3, 0);
  dp_dbg_ = J_g.block<3, 3>(6, 0);
  dv_dba_ = J_a.block<3, 3>(3, 0);
  dp_dba_ = J_a.block<3, 3>(6, 0);

  // The deltas (imu_integration.h's step without gravity).
  dp_ += dv_ * dt + 0.5 * R_m * f * dt * dt;
  dv_ += R_m * f * dt;
  dR_ = dR_ * E;
  duration_ += dt;
}

Eigen::Matrix3d ImuPreintegration::CorrectedDeltaR(const ImuBiases& b) const {
  return dR_ * Exp(dR_dbg_ * (b.gyro - bias_.gyro));
}

Eigen::Vector3d ImuPreintegration::CorrectedDeltaV(const ImuBiases& b) const {
  return dv_ + dv_dba_ * (b.accel - bias_.accel) + dv_dbg_ * (b.gyro - bias_.gyro);
}

Eigen::Vector3d ImuPreintegration::CorrectedDeltaP(const ImuBiases& b) const {
  return dp_ + dp_dba_ * (b.accel - bias_.accel) + dp_dbg_ * (b.gyro - bias_.gyro);
}

NavState ImuPreintegration::Predict(const NavState& x_i, const ImuBiases& b, const Eigen::Vector3d& g_n) const {
  const double T = duration_;
  NavState x_j;
  x_j.C_nb = x_i.C_nb * CorrectedDeltaR(b);
  x_j.v_n = x_i.v_n + g_n * T + x_i.C_nb * CorrectedDeltaV(b);
  x_j.p_n = x_i.p_n + x_i.v_n * T + 0.5 * g_n * T * T + x_i.C_nb * CorrectedDeltaP(b);
  return x_j;
}

NavState ImuPreintegration::PredictBackward(const NavState& x_j, const ImuBiases& b, const Eigen::Vector3d& g_n) const {
  const double T = duration_;
  NavState x_i;
  x_i.C_nb = x_j.C_nb * CorrectedDeltaR(b).transpose();
  x_i.v_n = x_j.v_n - g_n * T - x_i.C_nb * CorrectedDeltaV(b);
  x_i.p_n = x_j.p_n - x_i.v_n * T - 0.5 * g_n * T * T - x_i.C_nb * CorrectedDeltaP(b);
  return x_i;
}

}  // namespace obslam
