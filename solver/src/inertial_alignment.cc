#include "inertial_alignment.h"

#include <cmath>
#include <map>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <glog/logging.h>

#include "obslam/core/so3.h"
#include "obslam/solver/nav_state_block.h"

namespace obslam::internal {

void ImuDeltas::Append(const ImuPreintegration& pre, const ImuBiases& b) {
  p += v * pre.duration() + R * pre.CorrectedDeltaP(b);
  v += R * pre.CorrectedDeltaV(b);
  R = R * pre.CorrectedDeltaR(b);
  T += pre.duration();
}

NavState ImuDeltas::Predict(const NavState& x_i, const Eigen::Vector3d& g_n) const {
  NavState x_j;
  x_j.C_nb = x_i.C_nb * R;
  x_j.v_n = x_i.v_n + g_n * T + x_i.C_nb * v;
  x_j.p_n = x_i.p_n + x_i.v_n * T + 0.5 * g_n * T * T + x_i.C_nb * p;
  return x_j;
}

NavState ImuDeltas::PredictBackward(const NavState& x_j, const Eigen::Vector3d& g_n) const {
  NavState x_i;
  x_i.C_nb = x_j.C_nb * R.transpose();
  x_i.v_n = x_j.v_n - g_n * T - x_i.C_nb * v;
  x_i.p_n = x_j.p_n - x_i.v_n * T - 0.5 * g_n * T * T - x_i.C_nb * p;
  return x_i;
}

Eigen::Matrix<double, 3, 9> TiltVelocityLeastSquares::DeltasJacobian(const ImuDeltas& d, const Eigen::Vector3d& y_b) {
  Eigen::Matrix<double, 3, 9> J = Eigen::Matrix<double, 3, 9>::Zero();
  J.leftCols<3>() = -d.R * Skew(y_b);
  J.rightCols<3>().setIdentity();
  return J;
}

void TiltVelocityLeastSquares::Add(int landmark, const ImuDeltas& d, const Eigen::Vector3d& y_b,
                                   const Eigen::Matrix3d& covariance, const Matrix9d& deltas_covariance) {
  // Weighted by the observation's noise (range noise is large along y).
  const Eigen::Matrix<double, 3, 9> J = DeltasJacobian(d, y_b);
  const Eigen::Matrix3d W =
      (d.R * covariance * d.R.transpose() + J * deltas_covariance * J.transpose()).inverse();
  Accumulate(landmark, d.T, W, d.R * y_b + d.p, Eigen::Matrix<double, 3, 6>::Zero()).has_vector = true;
}

TiltVelocityLeastSquares::Sums& TiltVelocityLeastSquares::Accumulate(int landmark, double T, const Eigen::Matrix3d& W,
                                                                     const Eigen::Vector3d& s,
                                                                     const Eigen::Matrix<double, 3, 6>& K) {
  Eigen::Matrix<double, 3, 12> A;
  A << T * Eigen::Matrix3d::Identity(), 0.5 * T * T * Eigen::Matrix3d::Identity(), K;
  Sums& l = landmarks_[landmark];
  l.W += W;
  l.WA += W * A;
  l.AWA += A.transpose() * W * A;
  l.Ws += W * s;
  l.AWs += A.transpose() * W * s;
  l.times.insert(T);
  return l;
}

bool TiltVelocityLeastSquares::Sums::Determined() const {
  if (times.size() < 2) return false;
  if (has_vector) return true;
  const Eigen::Vector3d lambda =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(W, Eigen::EigenvaluesOnly).eigenvalues();
  return lambda[0] >= 1e-8 * lambda[2];
}

std::optional<TiltVelocityAlignment> TiltVelocityLeastSquares::Solve(const NavState& x_r, double gravity) const {
  // The cost sum_k |m - A_k theta - s_k|^2_{W_k} per landmark, minimised
  // over m = W^-1 (WA theta + Ws): H theta = g with
  // H = AWA - WA^T W^-1 WA, g = WA^T W^-1 Ws - AWs, summed; with a bias
  // prior its information joins H's bias block, else theta = (a, b) only.
  Matrix12 H = Matrix12::Zero();
  Vector12 g = Vector12::Zero();
  std::set<double> times;
  for (const auto& [id, l] : landmarks_) {
    if (!l.Determined()) continue;  // m absorbs the observations
    const Eigen::LDLT<Eigen::Matrix3d> W(l.W);
    H += l.AWA - l.WA.transpose() * W.solve(l.WA);
    g += l.WA.transpose() * W.solve(l.Ws) - l.AWs;
    times.insert(l.times.begin(), l.times.end());
  }
  if (times.size() < 3) return std::nullopt;
  const int unknowns = bias_information_ ? 12 : 6;
  if (bias_information_) H.bottomRightCorner<6, 6>() += *bias_information_;
  Eigen::LDLT<Eigen::MatrixXd> ldlt(H.topLeftCorner(unknowns, unknowns));
  // A singular information (too few independent rays) has no solution.
  const auto positive_definite = [&] {
    return ldlt.info() == Eigen::Success && ldlt.isPositive() && (ldlt.vectorD().array() > 0.0).all();
  };
  if (!positive_definite()) return std::nullopt;
  Eigen::VectorXd theta = ldlt.solve(g.head(unknowns));
  if (bias_information_) {
    // At constant attitude the accelerometer bias trades off against all of
    // b; |b| = g fixes the part along b: n^T b = g, n = b / |b| at the first
    // solution, as a measurement of sigma kGravityMagnitudeSigma (the tilt,
    // across n, rests on the bias prior and the attitude changes).
    const Eigen::Vector3d n = theta.segment<3>(3).normalized();
    const double w = 1.0 / (kGravityMagnitudeSigma * kGravityMagnitudeSigma);
    H.block<3, 3>(3, 3) += w * n * n.transpose();
    g.segment<3>(3) += w * gravity * n;
    ldlt.compute(H);
    if (!positive_definite()) return std::nullopt;
    theta = ldlt.solve(g);
  }
  // The covariance of (a, b), the bias corrections marginalised.
  const Eigen::Matrix<double, 6, 6> S_ab =
      ldlt.solve(Eigen::MatrixXd::Identity(unknowns, unknowns)).topLeftCorner<6, 6>();
  const Eigen::Matrix<double, 6, 1> ab = theta.head<6>();
  const Eigen::Vector3d a = ab.head<3>(), b = ab.tail<3>();
  if (!(std::abs(b.norm() - gravity) < 0.2 * gravity)) return std::nullopt;

  // Smallest rotation taking the estimated gravity direction onto g_n.
  TiltVelocityAlignment r;
  r.x_r = x_r;
  const Eigen::Vector3d g_n = GravityNav(gravity);
  const Eigen::Vector3d d1 = (x_r.C_nb * b).normalized(), d2 = g_n.normalized();
  const Eigen::Vector3d axis = d1.cross(d2);
  const double angle = std::atan2(axis.norm(), d1.dot(d2));
  if (axis.norm() > 1e-12) r.x_r.C_nb = Exp(angle * axis.normalized()) * x_r.C_nb;
  r.x_r.v_n = r.x_r.C_nb * a;
  r.ab = ab;
  r.information = H.topLeftCorner(unknowns, unknowns);
  if (bias_information_) r.bias_correction = theta.tail<6>();
  // b's covariance across its direction, over |b|^2: the tilt's.
  const Eigen::Matrix3d S_bb = S_ab.bottomRightCorner<3, 3>();
  const Eigen::Vector3d n = b.normalized();
  const Eigen::Matrix3d across = Eigen::Matrix3d::Identity() - n * n.transpose();
  r.tilt_sigma = std::sqrt(std::max(0.0, Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(across * S_bb * across)
                                             .eigenvalues()
                                             .maxCoeff())) /
                 b.norm();
  return r;
}

ImuBiases CorrectedBiases(const ImuBiases& b, const Eigen::Matrix<double, 6, 1>& db) {
  return {b.accel + db.head<3>(), b.gyro + db.tail<3>()};
}

WindowIntegrator::WindowIntegrator(const Dataset& d, TimeNs t_r, const Eigen::Matrix<double, 6, 1>& db)
    : dataset_(d),
      db_(db),
      b_(CorrectedBiases(d.config.initial_biases(), db)),
      pre_(b_, ImuNoise{d.config.imu.accel_noise, d.config.imu.gyro_noise}),
      t_r_(t_r),
      t_(t_r),
      latest_(t_r) {}

WindowDeltas WindowIntegrator::To(TimeNs t_k) {
  CHECK_GE(t_k, latest_) << "WindowIntegrator::To asked for an earlier time";
  latest_ = t_k;
  WindowDeltas w;
  w.linearized_at = db_;
  if (t_k <= t_r_) return w;
  const std::vector<ImuSample>& imu = dataset_.imu;
  while (sample_ + 1 < imu.size() && imu[sample_ + 1].t_ns <= t_k) ++sample_;
  if (const TimeNs s = imu[sample_].t_ns; s > t_) {
    std::size_t hint = sample_;
    pre_.Extend(imu, t_, s, &hint);
    t_ = s;
  }
  ImuPreintegration to_k = pre_;
  std::size_t hint = sample_;
  to_k.Extend(imu, t_, t_k, &hint);
  w.deltas.Append(to_k, b_);
  w.covariance = to_k.covariance();
  w.bias_jacobian.block<3, 3>(0, 3) = to_k.dR_dbg();
  w.bias_jacobian.block<3, 3>(3, 0) = to_k.dv_dba();
  w.bias_jacobian.block<3, 3>(3, 3) = to_k.dv_dbg();
  w.bias_jacobian.block<3, 3>(6, 0) = to_k.dp_dba();
  w.bias_jacobian.block<3, 3>(6, 3) = to_k.dp_dbg();
  return w;
}

std::vector<WindowDeltas> DeltasOver(const Dataset& d, TimeNs t_r, const std::vector<TimeNs>& times,
                                     const Eigen::Matrix<double, 6, 1>& db) {
  WindowIntegrator integrator(d, t_r, db);
  std::vector<WindowDeltas> over;
  over.reserve(times.size());
  for (const TimeNs t_k : times) over.push_back(integrator.To(t_k));
  return over;
}

ImuDeltas WindowDeltas::Corrected(const Eigen::Matrix<double, 6, 1>& db) const {
  const Eigen::Matrix<double, 9, 1> change = bias_jacobian * (db - linearized_at);
  ImuDeltas d = deltas;
  d.R = deltas.R * Exp(Eigen::Vector3d(change.head<3>()));
  d.v += change.segment<3>(3);
  d.p += change.tail<3>();
  return d;
}

bool AlignWithLandmarks(SmootherProblem* p, double window_s) {
  const auto& obs = p->body_observations();
  if (obs.empty()) return false;
  const int r = obs.front().keyframe;  // first keyframe with observations
  const TimeNs end = p->keyframe_time(r) + FromSeconds(window_s);
  // Deltas from r to every keyframe in the window.
  std::vector<ImuDeltas> deltas(1);
  for (int k = r; k + 1 < p->num_keyframes() && p->keyframe_time(k + 1) <= end; ++k) {
    ImuDeltas d = deltas.back();
    d.Append(p->Preintegration(k), p->Biases(k));
    deltas.push_back(d);
  }
  TiltVelocityLeastSquares ls;
  for (const auto& o : obs) {
    const int j = o.keyframe - r;
    if (j < 0 || j >= static_cast<int>(deltas.size())) continue;
    ImuDeltas d = deltas[static_cast<std::size_t>(j)];
    if (o.frame >= 0) d.Append(*p->frames()[static_cast<std::size_t>(o.frame)].delta, p->Biases(o.keyframe));
    ls.Add(o.landmark, d, o.y_b, o.covariance);
  }
  const std::optional<TiltVelocityAlignment> aligned = ls.Solve(p->State(r), p->gravity());
  if (!aligned) return false;
  const NavState& x_r = aligned->x_r;

  // Back to keyframe 0 through the IMU, keeping its position; then forward.
  NavState x0 = p->State(0);
  if (r == 0) {
    x0.C_nb = x_r.C_nb;
    x0.v_n = x_r.v_n;
  } else {
    ImuDeltas d;
    for (int k = 0; k < r; ++k) d.Append(p->Preintegration(k), p->Biases(k));
    const NavState before = d.PredictBackward(x_r, GravityNav(p->gravity()));
    x0.C_nb = before.C_nb;
    x0.v_n = before.v_n;
  }
  const NavStateBlock block = ToBlock(x0);
  std::copy(block.begin(), block.end(), p->state_block(0));
  p->PredictFrom(0);
  return true;
}

}  // namespace obslam::internal
