#include "obslam/solver/error_state_ekf.h"

#include <cmath>
#include <limits>

#include <Eigen/Cholesky>
#include <glog/logging.h>

#include "obslam/core/camera_model.h"
#include "obslam/core/chi_square.h"
#include "obslam/core/imu_integration.h"
#include "obslam/core/ins_error_model.h"
#include "obslam/core/so3.h"
#include "obslam/solver/landmark_factor.h"

namespace obslam {

ErrorStateEkf::ErrorStateEkf(const DatasetConfig& config, const EkfOptions& options, TimeNs t0, const NavState& x0,
                             const Eigen::Matrix<double, 9, 9>& P0)
    : config_(config), options_(options), g_n_(config.gravity_n()), t_(t0), x_(x0), b_(config.initial_biases()) {
  R_ = MeasurementSigma(config.camera).cwiseAbs2().asDiagonal();
  if (options.biases == BiasMode::kNone) {
    P_ = P0;
  } else {
    vehicle_dim_ = kBiasedVehicleErrorDim;
    const BiasPriorSpec bias_prior = config.bias_prior_or_default();
    P_ = Eigen::MatrixXd::Zero(kBiasedVehicleErrorDim, kBiasedVehicleErrorDim);
    P_.topLeftCorner<9, 9>() = P0;
    P_.block<3, 3>(kAccelBias, kAccelBias).diagonal().setConstant(bias_prior.accel_var);
    P_.block<3, 3>(kGyroBias, kGyroBias).diagonal().setConstant(bias_prior.gyro_var);
  }
  gate_ = options.nis_gate_probability > 0.0 && options.variant != EkfVariant::kTruth
              ? ChiSquareQuantile(options.nis_gate_probability, 3.0)
              : std::numeric_limits<double>::infinity();
  if (options.variant == EkfVariant::kTruth) truth_ = x0;
}

int ErrorStateEkf::SlotOf(int id) const {
  const auto it = slot_of_.find(id);
  return it == slot_of_.end() ? -1 : it->second;
}

ErrorStateEkf::RetiredLandmark ErrorStateEkf::Marginalize(int slot) {
  CHECK(slot >= 0 && slot < num_landmarks()) << slot;
  const std::size_t s = static_cast<std::size_t>(slot);
  const Eigen::Index o = LandmarkOffset(slot);
  RetiredLandmark r{ids_[s], m_[s], P_.block<3, 3>(o, o)};
  const Eigen::Index n = P_.rows();
  const Eigen::Index tail = n - o - 3;
  // Shift the trailing rows and columns over the removed ones.
  P_.block(o, 0, tail, n) = P_.block(o + 3, 0, tail, n).eval();
  P_.block(0, o, n, tail) = P_.block(0, o + 3, n, tail).eval();
  P_.conservativeResize(n - 3, n - 3);
  ids_.erase(ids_.begin() + slot);
  m_.erase(m_.begin() + slot);
  m_first_.erase(m_first_.begin() + slot);
  slot_of_.erase(r.id);
  for (std::size_t l = s; l < ids_.size(); ++l) slot_of_[ids_[l]] = static_cast<int>(l);
  return r;
}

void ErrorStateEkf::Propagate(const ImuSample& sample, double dt) {
  NavState from = x_, to;
  if (options_.variant == EkfVariant::kTruth) {
    CHECK(truth_end_.has_value()) << "covariance simulation: SetTruthStep before Propagate";
    from = *truth_;
    to = *truth_end_;
    truth_end_.reset();
  } else {
    to = ImuStep(from, sample.omega_b - b_.gyro, sample.f_b - b_.accel, dt, g_n_);
  }
  const int nv = vehicle_dim_;
  Eigen::MatrixXd Phi;
  if (estimates_biases()) {
    Phi = BiasedErrorTransitionAlong(from, to, dt, g_n_);
  } else {
    Phi = ErrorTransitionAlong(from.p_n, from.v_n, to.p_n, to.v_n, dt, g_n_);
  }

  const double sa2 = config_.imu.accel_noise * config_.imu.accel_noise;
  const double sg2 = config_.imu.gyro_noise * config_.imu.gyro_noise;
  Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(nv, nv);
  Q.block<3, 3>(kPos, kPos).diagonal().setConstant(sa2 * std::pow(dt, 4) / 4.0);
  Q.block<3, 3>(kPos, kVel).diagonal().setConstant(sa2 * std::pow(dt, 3) / 2.0);
  Q.block<3, 3>(kVel, kPos).diagonal().setConstant(sa2 * std::pow(dt, 3) / 2.0);
  Q.block<3, 3>(kVel, kVel).diagonal().setConstant(sa2 * dt * dt);
  Q.block<3, 3>(kAtt, kAtt).diagonal().setConstant(sg2 * dt * dt);
  if (options_.biases == BiasMode::kRandomWalk) {
    const double wa = config_.imu.accel_bias_random_walk, wg = config_.imu.gyro_bias_random_walk;
    Q.block<3, 3>(kAccelBias, kAccelBias).diagonal().setConstant(wa * wa * dt);
    Q.block<3, 3>(kGyroBias, kGyroBias).diagonal().setConstant(wg * wg * dt);
  }

  const Eigen::Index n = P_.rows();
  P_.topLeftCorner(nv, nv) = Phi * P_.topLeftCorner(nv, nv) * Phi.transpose() + Q;
  if (n > nv) {
    P_.topRightCorner(nv, n - nv) = Phi * P_.topRightCorner(nv, n - nv);
    P_.bottomLeftCorner(n - nv, nv) = P_.topRightCorner(nv, n - nv).transpose();
  }
  x_ = to;
  if (options_.variant == EkfVariant::kTruth) truth_ = to;
  t_ += FromSeconds(dt);
}

ErrorStateEkf::Linearization ErrorStateEkf::LinearizationFor(int slot, const NavState& epoch_prior) const {
  Linearization lin;
  if (options_.variant == EkfVariant::kTruth) {
    lin = {frozen_p_.value_or(truth_->p_n), truth_->C_nb, Eigen::Vector3d::Zero(), std::nullopt};
  } else {
    lin = {x_.p_n, x_.C_nb, Eigen::Vector3d::Zero(), std::nullopt};
  }
  if (slot < 0) return lin;
  const std::size_t s = static_cast<std::size_t>(slot);
  if (options_.variant == EkfVariant::kTruth) {
    const auto it = true_landmarks_.find(ids_[s]);
    CHECK(it != true_landmarks_.end()) << "covariance simulation: no true position of landmark " << ids_[s];
    lin.m_n = it->second;
  } else {
    lin.m_n = m_[s];
  }
  if (options_.variant == EkfVariant::kFej) lin.null_reference = NullReference{epoch_prior.p_n, m_first_[s]};
  return lin;
}

void ErrorStateEkf::AddLandmark(int id, const Eigen::Vector3d& y_measured_b, const NavState& epoch_prior) {
  const Eigen::Index n = P_.rows();
  // r = m - p in the nav frame, at the filter's estimate (the truth for kTruth).
  Eigen::Vector3d r, m, m_first;
  Eigen::Vector3d y_b = y_measured_b;
  if (options_.variant == EkfVariant::kTruth) {
    m = true_landmarks_.at(id);
    r = m - LinearizationFor(-1, epoch_prior).p_n;
    y_b = truth_->C_nb.transpose() * r;
    m_first = m;
  } else {
    r = x_.C_nb * y_b;
    m = x_.p_n + r;
    // The yaw gauge direction's landmark entry u x m_first must be the image
    // of the vehicle's, u x p, under dm = dp + [r x] psi (psi = -u) at the
    // epoch's null-space reference p (the prediction, for kFej).
    m_first = (options_.variant == EkfVariant::kFej ? epoch_prior.p_n : x_.p_n) + r;
  }
  P_.conservativeResize(n + 3, n + 3);
  P_.bottomRows(3).setZero();
  P_.rightCols(3).setZero();
  if (options_.landmark_initialization == LandmarkInitialization::kAugmentedPrior) {
    P_.bottomRightCorner<3, 3>() =
        Eigen::Matrix3d::Identity() * config_.landmark_prior_var.value_or(options_.landmark_prior_var);
  } else {
    // m = p + C y with C = Exp(-psi) C_hat: dm = dp + [r x] psi + C dy.
    Matrix39d J = Matrix39d::Zero();
    J.block<3, 3>(0, kPos).setIdentity();
    J.block<3, 3>(0, kAtt) = Skew(r);
    const Eigen::Matrix3d C = options_.variant == EkfVariant::kTruth ? truth_->C_nb : x_.C_nb;
    const Eigen::MatrixXd JP = J * P_.topRows(9).leftCols(n);  // 3 x n
    P_.bottomLeftCorner(3, n) = JP;
    P_.topRightCorner(n, 3) = JP.transpose();
    P_.bottomRightCorner<3, 3>() =
        JP.leftCols(9) * J.transpose() + C * BodyVectorCovariance(config_.camera, y_b) * C.transpose();
  }
  slot_of_[id] = static_cast<int>(ids_.size());
  ids_.push_back(id);
  m_.push_back(m);
  m_first_.push_back(m_first);
}

bool ErrorStateEkf::UpdateOne(int slot, const Eigen::Vector3d& z, const Linearization& lin, EpochStats* stats) {
  MeasurementJacobian H;
  if (!ErrorStateMeasurementJacobian(config_.camera.model, lin.p_n, lin.C_nb, lin.m_n, options_.sign, &H)) {
    ++stats->rejected;
    return false;
  }
  if (lin.null_reference) {
    // H N_yaw = 0 with N_yaw = [u x p; u x v; -u; u x m_first] (u up, p the
    // prediction) holds iff the psi_z column is A (u x r_null), A = H_landmark,
    // r_null = m_first - p, for the consistent sign (-A (u x r_null) for the
    // paper's); H N_translation = 0 holds for any H of this form.
    const double sign = options_.sign == AttitudeSign::kConsistent ? 1.0 : -1.0;
    const Eigen::Vector3d r_null = lin.null_reference->m_n - lin.null_reference->p_n;
    H.vehicle.col(kAtt + 2) = sign * H.landmark * Eigen::Vector3d::UnitZ().cross(r_null);
  }
  const bool known = slot < 0;
  const Eigen::Index o = LandmarkOffset(slot);
  // P H^T from the column blocks H touches (a surveyed landmark has none).
  Eigen::MatrixXd PHt = P_.leftCols(9) * H.vehicle.transpose();
  if (!known) PHt.noalias() += P_.middleCols(o, 3) * H.landmark.transpose();
  Eigen::Matrix3d S = H.vehicle * PHt.topRows(9) + R_;
  if (!known) S.noalias() += H.landmark * PHt.middleRows(o, 3);
  const Eigen::LDLT<Eigen::Matrix3d> S_ldlt(S);
  Eigen::Vector3d nu = Eigen::Vector3d::Zero();
  if (options_.variant != EkfVariant::kTruth) {
    const Eigen::Vector3d m = known ? lin.m_n : m_[static_cast<std::size_t>(slot)];
    const Eigen::Vector3d y_b = x_.C_nb.transpose() * (m - x_.p_n);
    nu = MeasurementResidual(config_.camera.model, z, PredictMeasurement(config_.camera.model, y_b));
    const double nis = nu.dot(S_ldlt.solve(nu));
    if (!(nis <= gate_)) {
      ++stats->rejected;
      return false;
    }
    stats->nis_sum += nis;
  }
  const Eigen::MatrixXd K = S_ldlt.solve(PHt.transpose()).transpose();  // n x 3
  // Joseph form, expanded: P - K (H P) - (P H^T) K^T + K S K^T
  // = P - K A^T - A K^T with A = P H^T - K S / 2: one rank-6 product (one
  // pass over P). Update symmetrises P once per epoch.
  const Eigen::Index n = P_.rows();
  const Eigen::MatrixXd A = PHt - 0.5 * K * S;
  Eigen::Matrix<double, Eigen::Dynamic, 6> U(n, 6), V(n, 6);
  U << K, A;
  V << A, K;
  P_.noalias() -= U * V.transpose();
  if (options_.variant == EkfVariant::kInvariant) {
    InjectInvariant(K * nu);
  } else if (options_.variant != EkfVariant::kTruth) {
    Inject(K * nu);
  }
  ++stats->updates;
  return true;
}

void ErrorStateEkf::Inject(const Eigen::VectorXd& dx) {
  x_.p_n += dx.segment<3>(kPos);
  x_.v_n += dx.segment<3>(kVel);
  x_.C_nb = Exp(-Eigen::Vector3d(dx.segment<3>(kAtt))) * x_.C_nb;
  InjectBiases(dx);
  for (std::size_t l = 0; l < m_.size(); ++l) m_[l] += dx.segment<3>(LandmarkOffset(static_cast<int>(l)));
}

void ErrorStateEkf::InjectBiases(const Eigen::VectorXd& dx) {
  if (!estimates_biases()) return;
  b_.accel += dx.segment<3>(kAccelBias);
  b_.gyro += dx.segment<3>(kGyroBias);
}

void ErrorStateEkf::InjectInvariant(const Eigen::VectorXd& dx) {
  // xi = T(x) dx: xi_psi = -psi, xi_a = da - [a x] psi for a = v, p, m_l.
  const Eigen::Vector3d psi = dx.segment<3>(kAtt);
  const Eigen::Vector3d xi_theta = -psi;
  const Eigen::Matrix3d R = Exp(xi_theta);
  const Eigen::Matrix3d Jl = RightJacobian(-xi_theta);  // left Jacobian of SO(3)
  const auto retract = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& da) -> Eigen::Vector3d {
    return R * a + Jl * (da - a.cross(psi));
  };
  const Eigen::Index n = P_.rows();
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(n, 3);  // [(a+ - a) x] per block
  const Eigen::Vector3d p = retract(x_.p_n, dx.segment<3>(kPos));
  const Eigen::Vector3d v = retract(x_.v_n, dx.segment<3>(kVel));
  W.middleRows<3>(kPos) = Skew(p - x_.p_n);
  W.middleRows<3>(kVel) = Skew(v - x_.v_n);
  x_.p_n = p;
  x_.v_n = v;
  x_.C_nb = R * x_.C_nb;
  InjectBiases(dx);  // outside the group: additive, and T is the identity on them
  for (std::size_t l = 0; l < m_.size(); ++l) {
    const Eigen::Index o = LandmarkOffset(static_cast<int>(l));
    const Eigen::Vector3d m = retract(m_[l], dx.segment<3>(o));
    W.middleRows<3>(o) = Skew(m - m_[l]);
    m_[l] = m;
  }
  // The covariance of xi is kept (the right-invariant EKF's reset); in dx
  // coordinates at the new estimate that is P <- T P T^T with
  // T = T(x+)^-1 T(x) = I + W E_psi^T.
  const Eigen::MatrixXd P_psi = P_.middleRows<3>(kAtt);  // 3 x n
  const Eigen::Matrix3d P_psipsi = P_.block<3, 3>(kAtt, kAtt);
  // T P T^T = P + W P_psi + P_psi^T W^T + W P_psipsi W^T, as one product.
  Eigen::Matrix<double, Eigen::Dynamic, 6> U(n, 6), V(n, 6);
  U << W, P_psi.transpose() + 0.5 * W * P_psipsi;
  V << P_psi.transpose() + 0.5 * W * P_psipsi, W;
  P_.noalias() += U * V.transpose();
}

ErrorStateEkf::EpochStats ErrorStateEkf::Update(const std::vector<Observation>& observations) {
  EpochStats stats;
  const NavState prior = x_;
  for (const Observation& o : observations) {
    const auto known = known_landmarks_.find(o.landmark_id);
    if (known != known_landmarks_.end()) {
      Linearization lin = LinearizationFor(-1, prior);
      lin.m_n = known->second;
      UpdateOne(-1, o.z, lin, &stats);
      continue;
    }
    int slot = SlotOf(o.landmark_id);
    const bool is_new = slot < 0;
    if (is_new) {
      AddLandmark(o.landmark_id, BodyVectorFromMeasurement(config_.camera.model, o.z), prior);
      slot = SlotOf(o.landmark_id);
      ++stats.initialized;
      // The first observation initialised the landmark; only the paper's
      // augmented prior uses it again as a measurement.
      if (options_.landmark_initialization == LandmarkInitialization::kFirstObservation) continue;
    }
    UpdateOne(slot, o.z, LinearizationFor(slot, prior), &stats);
  }
  if (options_.variant == EkfVariant::kFej) {
    // T = [I 0 [dp x]; 0 I [dv x]; 0 0 I]: P <- T P T^T on the vehicle rows and columns.
    Matrix9d T = Matrix9d::Identity();
    T.block<3, 3>(kPos, kAtt) = Skew(x_.p_n - prior.p_n);
    T.block<3, 3>(kVel, kAtt) = Skew(x_.v_n - prior.v_n);
    const Eigen::MatrixXd rows = T * P_.topRows(9);
    P_.topRows(9) = rows;
    const Eigen::MatrixXd cols = P_.leftCols(9) * T.transpose();
    P_.leftCols(9) = cols;
  }
  // The rank updates above are symmetric up to rounding: take the lower triangle.
  P_.triangularView<Eigen::StrictlyUpper>() = P_.transpose();
  return stats;
}

}  // namespace obslam
