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

namespace {

// The iterated update stops once no component of its step changes by more
// than this [m, m/s, rad, m/s^2, rad/s].
constexpr double kIterationSettled = 1e-9;

// Joseph form with gain K (n x q), P H^T and S, expanded:
// P - K (H P) - (P H^T) K^T + K S K^T = P - K A^T - A K^T with
// A = P H^T - K S / 2: one rank-2q product, of which only the lower triangle
// is computed (half the flops) and then mirrored.
void JosephUpdate(const Eigen::MatrixXd& K, const Eigen::MatrixXd& PHt, const Eigen::MatrixXd& S, Eigen::MatrixXd* P) {
  const Eigen::MatrixXd A = PHt - 0.5 * K * S;
  P->triangularView<Eigen::Lower>() -= K * A.transpose();
  P->triangularView<Eigen::Lower>() -= A * K.transpose();
  P->triangularView<Eigen::StrictlyUpper>() = P->transpose();
}

}  // namespace

ErrorStateEkf::ErrorStateEkf(const DatasetConfig& config, const EkfOptions& options, TimeNs t0, const NavState& x0,
                             const Eigen::Matrix<double, 9, 9>& P0)
    : config_(config), options_(options), g_n_(config.gravity_n()), t_(t0), x_(x0), b_(config.initial_biases()) {
  R_ = MeasurementSigma(config.camera).cwiseAbs2().asDiagonal();
  if (options.biases.value_or(BiasMode::kNone) == BiasMode::kNone) {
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

ErrorStateEkf::Linearization ErrorStateEkf::LinearizationFor(const EpochObservation& o, const Estimate& at) const {
  Linearization lin;
  if (options_.variant == EkfVariant::kTruth) {
    lin = {frozen_p_.value_or(truth_->p_n), truth_->C_nb, o.m_known};
  } else {
    lin = {at.x.p_n, at.x.C_nb, o.m_known};
  }
  if (o.slot < 0) return lin;
  const std::size_t s = static_cast<std::size_t>(o.slot);
  if (options_.variant == EkfVariant::kTruth) {
    const auto it = true_landmarks_.find(ids_[s]);
    CHECK(it != true_landmarks_.end()) << "covariance simulation: no true position of landmark " << ids_[s];
    lin.m_n = it->second;
  } else {
    lin.m_n = at.m[s];
  }
  return lin;
}

bool ErrorStateEkf::JacobianAt(const Linearization& lin, MeasurementJacobian* H) const {
  return ErrorStateMeasurementJacobian(config_.camera.model, lin.p_n, lin.C_nb, lin.m_n, options_.sign, H);
}

Eigen::Vector3d ErrorStateEkf::Residual(const EpochObservation& o, const Estimate& at) const {
  if (options_.variant == EkfVariant::kTruth) return Eigen::Vector3d::Zero();
  const Eigen::Vector3d m = o.slot < 0 ? o.m_known : at.m[static_cast<std::size_t>(o.slot)];
  const Eigen::Vector3d y_b = at.x.C_nb.transpose() * (m - at.x.p_n);
  return MeasurementResidual(config_.camera.model, o.z, PredictMeasurement(config_.camera.model, y_b));
}

void ErrorStateEkf::AddLandmark(int id, const Eigen::Vector3d& y_measured_b) {
  const Eigen::Index n = P_.rows();
  // r = m - p in the nav frame, at the filter's estimate (the truth for kTruth).
  Eigen::Vector3d r, m;
  Eigen::Vector3d y_b = y_measured_b;
  if (options_.variant == EkfVariant::kTruth) {
    m = true_landmarks_.at(id);
    r = m - frozen_p_.value_or(truth_->p_n);
    y_b = truth_->C_nb.transpose() * r;
  } else {
    r = x_.C_nb * y_b;
    m = x_.p_n + r;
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
}

void ErrorStateEkf::UpdateOne(const EpochObservation& o, EpochStats* stats) {
  const Estimate at = Current();
  MeasurementJacobian H;
  if (!JacobianAt(LinearizationFor(o, at), &H)) {
    ++stats->rejected;
    return;
  }
  const bool known = o.slot < 0;
  const Eigen::Index o_l = LandmarkOffset(o.slot);
  // P H^T from the column blocks H touches (a surveyed landmark has none).
  Eigen::MatrixXd PHt = P_.leftCols(9) * H.vehicle.transpose();
  if (!known) PHt.noalias() += P_.middleCols(o_l, 3) * H.landmark.transpose();
  Eigen::Matrix3d S = H.vehicle * PHt.topRows(9) + R_;
  if (!known) S.noalias() += H.landmark * PHt.middleRows(o_l, 3);
  const Eigen::LDLT<Eigen::Matrix3d> S_ldlt(S);
  const Eigen::Vector3d nu = Residual(o, at);
  if (options_.variant != EkfVariant::kTruth) {
    const double nis = nu.dot(S_ldlt.solve(nu));
    if (!(nis <= gate_)) {
      ++stats->rejected;
      return;
    }
    stats->nis_sum += nis;
  }
  const Eigen::MatrixXd K = S_ldlt.solve(PHt.transpose()).transpose();  // n x 3
  JosephUpdate(K, PHt, S, &P_);
  if (options_.variant != EkfVariant::kTruth) MoveTo(Retracted(K * nu, GroupRetraction()));
  ++stats->updates;
}

bool ErrorStateEkf::Linearize(const std::vector<EpochObservation>& obs, const Estimate& at,
                              const Eigen::VectorXd& dx, EpochLinearization* lin, std::size_t* unusable) const {
  const Eigen::Index a = static_cast<Eigen::Index>(obs.size()), n = P_.rows();
  lin->PHt.resize(n, 3 * a);
  lin->S.resize(3 * a, 3 * a);
  lin->r.resize(3 * a);
  lin->Hdx.resize(3 * a);
  std::vector<MeasurementJacobian> H(obs.size());
  for (std::size_t j = 0; j < obs.size(); ++j) {
    const Eigen::Index row = 3 * static_cast<Eigen::Index>(j);
    if (!JacobianAt(LinearizationFor(obs[j], at), &H[j])) {
      *unusable = j;
      return false;
    }
    if (ResetsCovariance()) {
      // P is carried to the iterate by T = I + W E_psi^T, W = [(a_at - a_x) x]
      // per block (MoveTo), so H at the iterate acts on the prior's error as
      // H T: H_p [(p_at - p) x] + H_m [(m_at - m) x] join its psi columns.
      H[j].vehicle.middleCols<3>(kAtt) += H[j].vehicle.middleCols<3>(kPos) * ResetBlock(at.x.p_n - x_.p_n);
      if (obs[j].slot >= 0) {
        const std::size_t l = static_cast<std::size_t>(obs[j].slot);
        H[j].vehicle.middleCols<3>(kAtt) += H[j].landmark * ResetBlock(at.m[l] - m_[l]);
      }
    }
    lin->r.segment<3>(row) = Residual(obs[j], at);
    lin->Hdx.segment<3>(row) = H[j].vehicle * dx.head<9>();
    lin->PHt.middleCols<3>(row) = P_.leftCols(9) * H[j].vehicle.transpose();
    if (obs[j].slot >= 0) {
      const Eigen::Index o_l = LandmarkOffset(obs[j].slot);
      lin->Hdx.segment<3>(row) += H[j].landmark * dx.segment<3>(o_l);
      lin->PHt.middleCols<3>(row).noalias() += P_.middleCols(o_l, 3) * H[j].landmark.transpose();
    }
  }
  for (std::size_t j = 0; j < obs.size(); ++j) {
    const Eigen::Index row = 3 * static_cast<Eigen::Index>(j);
    lin->S.middleRows<3>(row) = H[j].vehicle * lin->PHt.topRows(9);
    if (obs[j].slot >= 0) {
      lin->S.middleRows<3>(row).noalias() += H[j].landmark * lin->PHt.middleRows(LandmarkOffset(obs[j].slot), 3);
    }
    lin->S.block<3, 3>(row, row) += R_;
  }
  lin->S_ldlt.compute(lin->S);
  // The step dx+ = P H^T w, w = S^-1 (r + H dx); its residuals
  // r + H dx - H dx+ = R w.
  lin->w = lin->S_ldlt.solve(lin->r + lin->Hdx);
  return true;
}

double ErrorStateEkf::MapCost(const std::vector<EpochObservation>& obs, const Estimate& at,
                              const EpochLinearization& lin) const {
  // Measurement terms at `at`, and the prior's dx^T P^-1 dx = w^T H P H^T w
  // for the step dx = P H^T w that led there.
  const Eigen::Matrix3d R_inv = R_.inverse();
  double cost = 0.0;
  for (std::size_t j = 0; j < obs.size(); ++j) {
    const Eigen::Vector3d r = Residual(obs[j], at);
    cost += r.dot(R_inv * r);
    const Eigen::Vector3d w_j = lin.w.segment<3>(3 * static_cast<Eigen::Index>(j));
    cost -= w_j.dot(R_ * w_j);
  }
  return cost + lin.w.dot(lin.S * lin.w);
}

void ErrorStateEkf::UpdateStacked(std::vector<EpochObservation> obs, EpochStats* stats) {
  const bool truth = options_.variant == EkfVariant::kTruth;
  const int max_iterations =
      truth || options_.update != EkfUpdate::kIterated ? 1 : std::max(1, options_.max_update_iterations);
  const Estimate prior = Current();
  while (!obs.empty()) {
    const Eigen::Index a = static_cast<Eigen::Index>(obs.size());
    // Gauss-Newton on the epoch's MAP cost from the prediction; an iterate
    // that raises the cost ends the iteration at the one before.
    // The accepted linearisation and the next one, in turn (never copied:
    // an LDLT is not copyable before it has factored something).
    EpochLinearization linearizations[2];
    int accepted = 0, next_slot = 0;
    Eigen::VectorXd dx = Eigen::VectorXd::Zero(P_.rows());
    Estimate at = prior;
    std::size_t unusable = 0;
    bool usable = true;
    double cost = std::numeric_limits<double>::infinity();
    for (int iteration = 0; iteration < max_iterations; ++iteration) {
      EpochLinearization& candidate = linearizations[next_slot];
      if (!Linearize(obs, at, dx, &candidate, &unusable)) {
        usable = iteration > 0;  // keep the last good iterate
        break;
      }
      const Eigen::VectorXd next = candidate.PHt * candidate.w;
      if (truth) {
        accepted = next_slot;
        break;
      }
      Estimate moved = Retracted(next, GroupRetraction());
      const double moved_cost = MapCost(obs, moved, candidate);
      if (iteration > 0 && !(moved_cost < cost)) break;
      const double change = (next - dx).cwiseAbs().maxCoeff();
      accepted = next_slot;
      next_slot = 1 - next_slot;
      dx = next;
      at = std::move(moved);
      cost = moved_cost;
      if (change <= kIterationSettled) break;
      // The first step's quadratic model predicted the cost r^T S^-1 r.
      if (iteration == 0 && moved_cost - candidate.r.dot(candidate.w) <= options_.relinearization_cost) break;
    }
    const EpochLinearization& lin = linearizations[accepted];
    if (!usable) {  // where the sensor model has no Jacobian (range 0)
      ++stats->rejected;
      obs.erase(obs.begin() + static_cast<std::ptrdiff_t>(unusable));
      continue;
    }
    if (!truth) {
      const Eigen::VectorXd nis = ResidualNis(lin);
      Eigen::Index worst = 0;
      const double worst_nis = nis.maxCoeff(&worst);
      if (!(worst_nis <= gate_)) {
        ++stats->rejected;
        obs.erase(obs.begin() + worst);
        continue;
      }
      stats->nis_sum += nis.sum();
    }
    const Eigen::MatrixXd K = lin.S_ldlt.solve(lin.PHt.transpose()).transpose();  // n x 3a
    JosephUpdate(K, lin.PHt, lin.S, &P_);
    if (!truth) MoveTo(std::move(at));
    stats->updates += static_cast<int>(a);
    return;
  }
}

Eigen::VectorXd ErrorStateEkf::ResidualNis(const EpochLinearization& lin) const {
  // Each residual after the step, e_j = R w_j, against its covariance
  // R (S^-1)_jj R: e^T (R (S^-1)_jj R)^-1 e = w_j^T ((S^-1)_jj)^-1 w_j, the
  // NIS of observation j against the estimate from the prior and all the
  // others (the innovation's NIS when it is alone).
  const Eigen::Index q = lin.S.rows();
  Eigen::VectorXd nis(q / 3);
  for (Eigen::Index row = 0; row < q; row += 3) {
    Eigen::MatrixXd E = Eigen::MatrixXd::Zero(q, 3);
    E.middleRows<3>(row).setIdentity();
    const Eigen::Matrix3d S_inv_jj = lin.S_ldlt.solve(E).middleRows<3>(row);
    const Eigen::Vector3d w_j = lin.w.segment<3>(row);
    nis[row / 3] = w_j.dot(S_inv_jj.ldlt().solve(w_j));
  }
  return nis;
}

ErrorStateEkf::Estimate ErrorStateEkf::Retracted(const Eigen::VectorXd& dx, bool group) const {
  Estimate e = Current();
  if (estimates_biases()) {
    e.b.accel += dx.segment<3>(kAccelBias);
    e.b.gyro += dx.segment<3>(kGyroBias);
  }
  const Eigen::Vector3d psi = dx.segment<3>(kAtt);
  if (!group) {
    e.x.p_n += dx.segment<3>(kPos);
    e.x.v_n += dx.segment<3>(kVel);
    e.x.C_nb = Exp(-psi) * x_.C_nb;
    for (std::size_t l = 0; l < m_.size(); ++l) e.m[l] += dx.segment<3>(LandmarkOffset(static_cast<int>(l)));
    return e;
  }
  // xi = T(x) dx: xi_theta = -psi, xi_a = da - [a x] psi for a = v, p, m_l;
  // C+ = Exp(xi_theta) C, a+ = Exp(xi_theta) a + J_l(xi_theta) xi_a.
  const Eigen::Vector3d xi_theta = -psi;
  const Eigen::Matrix3d R = Exp(xi_theta);
  const Eigen::Matrix3d Jl = RightJacobian(-xi_theta);  // left Jacobian of SO(3)
  const auto retract = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& da) -> Eigen::Vector3d {
    return R * a + Jl * (da - a.cross(psi));
  };
  e.x.p_n = retract(x_.p_n, dx.segment<3>(kPos));
  e.x.v_n = retract(x_.v_n, dx.segment<3>(kVel));
  e.x.C_nb = R * x_.C_nb;
  for (std::size_t l = 0; l < m_.size(); ++l) {
    e.m[l] = retract(m_[l], dx.segment<3>(LandmarkOffset(static_cast<int>(l))));
  }
  return e;
}

Eigen::Matrix3d ErrorStateEkf::ResetBlock(const Eigen::Vector3d& da) const {
  Eigen::Matrix3d W = Skew(da);
  if (options_.variant == EkfVariant::kFej) W.leftCols<2>().setZero();
  return W;
}

void ErrorStateEkf::MoveTo(Estimate next) {
  if (ResetsCovariance()) {
    // P <- T P T^T with T = I + W E_psi^T, W = [(a+ - a) x] per block (zero
    // for the biases): kInvariant keeps the covariance of xi, since
    // T = T(x+)^-1 T(x); for both, T N(x) = N(x+) (header comment).
    const Eigen::Index n = P_.rows();
    Eigen::MatrixXd W = Eigen::MatrixXd::Zero(n, 3);
    W.middleRows<3>(kPos) = ResetBlock(next.x.p_n - x_.p_n);
    W.middleRows<3>(kVel) = ResetBlock(next.x.v_n - x_.v_n);
    for (std::size_t l = 0; l < m_.size(); ++l) {
      W.middleRows<3>(LandmarkOffset(static_cast<int>(l))) = ResetBlock(next.m[l] - m_[l]);
    }
    const Eigen::MatrixXd P_psi = P_.middleRows<3>(kAtt);  // 3 x n
    const Eigen::Matrix3d P_psipsi = P_.block<3, 3>(kAtt, kAtt);
    // T P T^T = P + W P_psi + P_psi^T W^T + W P_psipsi W^T, as one product.
    Eigen::Matrix<double, Eigen::Dynamic, 6> U(n, 6), V(n, 6);
    U << W, P_psi.transpose() + 0.5 * W * P_psipsi;
    V << P_psi.transpose() + 0.5 * W * P_psipsi, W;
    P_.noalias() += U * V.transpose();
  }
  x_ = next.x;
  b_ = next.b;
  m_ = std::move(next.m);
}

ErrorStateEkf::EpochStats ErrorStateEkf::Update(const std::vector<Observation>& observations) {
  EpochStats stats;
  std::vector<EpochObservation> epoch;
  for (const Observation& o : observations) {
    EpochObservation e;
    e.z = o.z;
    if (const auto known = known_landmarks_.find(o.landmark_id); known != known_landmarks_.end()) {
      e.m_known = known->second;
    } else {
      e.slot = SlotOf(o.landmark_id);
      if (e.slot < 0) {
        AddLandmark(o.landmark_id, BodyVectorFromMeasurement(config_.camera.model, o.z));
        e.slot = SlotOf(o.landmark_id);
        ++stats.initialized;
        // The first observation initialised the landmark; only the paper's
        // augmented prior uses it again as a measurement.
        if (options_.landmark_initialization == LandmarkInitialization::kFirstObservation) continue;
      }
    }
    // The sequential update takes each observation before the next landmark
    // enters the state, as EKF-SLAM does.
    if (options_.update == EkfUpdate::kSequential) {
      UpdateOne(e, &stats);
    } else {
      epoch.push_back(e);
    }
  }
  if (!epoch.empty()) UpdateStacked(std::move(epoch), &stats);
  // The rank updates above are symmetric up to rounding: take the lower triangle.
  P_.triangularView<Eigen::StrictlyUpper>() = P_.transpose();
  return stats;
}

}  // namespace obslam


