#include "obslam/solver/error_state_ekf.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>
#include <glog/logging.h>

#include "obslam/core/camera_model.h"
#include "obslam/core/chi_square.h"
#include "obslam/core/imu_integration.h"
#include "obslam/core/ins_error_model.h"
#include "obslam/core/so3.h"
#include "obslam/core/triangulation.h"
#include "obslam/solver/landmark_factor.h"

namespace obslam {

namespace {

// The iterated update stops once no component of its step changes by more
// than this [m, m/s, rad, m/s^2, rad/s].
constexpr double kIterationSettled = 1e-9;

// The pixel least-squares refinement of a waiting track's point stops after
// a step below this fraction of its distance, or after this many steps.
constexpr double kPixelTriangulationSettled = 1e-10;
constexpr int kMaxPixelTriangulationIterations = 10;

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

// dm/d(dp, dv, psi) for m = p + r at fixed r: [I, 0, [r x]] (C = Exp(-psi) C_hat).
Matrix39d RelativeLandmarkJacobian(const Eigen::Vector3d& r) {
  Matrix39d J = Matrix39d::Zero();
  J.block<3, 3>(0, kPos).setIdentity();
  J.block<3, 3>(0, kAtt) = Skew(r);
  return J;
}

// The covariance update of an optimal gain, P <- P - B^T B with
// B = L^-1 (P H^T)^T and S = L L^T (header comment), symmetric.
void CholeskyUpdate(const Eigen::LLT<Eigen::MatrixXd>& S_llt, const Eigen::MatrixXd& PHt, Eigen::MatrixXd* P) {
  Eigen::MatrixXd B = PHt.transpose();
  S_llt.matrixL().solveInPlace(B);
  P->selfadjointView<Eigen::Lower>().rankUpdate(B.transpose(), -1.0);
  P->triangularView<Eigen::StrictlyUpper>() = P->transpose();
}

}  // namespace

ErrorStateEkf::ErrorStateEkf(const DatasetConfig& config, const EkfOptions& options, TimeNs t0, const NavState& x0,
                             const ImuBiases& b0, const Matrix15d& P0)
    : ErrorStateEkf(config, options, t0, x0, P0.topLeftCorner<9, 9>()) {
  if (!estimates_biases()) return;
  b_ = b0;
  P() = P0;
}

ErrorStateEkf::ErrorStateEkf(const DatasetConfig& config, const EkfOptions& options, TimeNs t0, const NavState& x0,
                             const Eigen::Matrix<double, 9, 9>& P0)
    : config_(config), options_(options), g_n_(config.gravity_n()), t_(t0), x_(x0), b_(config.initial_biases()) {
  if (config.camera.model == CameraModel::kPinhole) {
    measurement_dim_ = 2;
    R_.setZero();
  } else {
    R_ = MeasurementSigma(config.camera).cwiseAbs2().asDiagonal();
  }
  if (options.biases.value_or(BiasMode::kNone) == BiasMode::kNone) {
    P() = P0;
  } else {
    vehicle_dim_ = kBiasedVehicleErrorDim;
    const BiasPriorSpec bias_prior = config.bias_prior_or_default();
    P() = Eigen::MatrixXd::Zero(kBiasedVehicleErrorDim, kBiasedVehicleErrorDim);
    P().topLeftCorner<9, 9>() = P0;
    P().block<3, 3>(kAccelBias, kAccelBias).diagonal().setConstant(bias_prior.accel_var);
    P().block<3, 3>(kGyroBias, kGyroBias).diagonal().setConstant(bias_prior.gyro_var);
  }
  gate_ = options.nis_gate_probability > 0.0 && options.variant != EkfVariant::kTruth
              ? ChiSquareQuantile(options.nis_gate_probability, measurement_dim_)
              : std::numeric_limits<double>::infinity();
  if (options.variant == EkfVariant::kTruth) truth_ = x0;
}

int ErrorStateEkf::SlotOf(int id) const {
  const auto it = slot_of_.find(id);
  return it == slot_of_.end() ? -1 : it->second;
}

std::vector<ErrorStateEkf::RetiredLandmark> ErrorStateEkf::Marginalize(const std::vector<int>& slots) {
  std::vector<RetiredLandmark> gone;
  std::vector<bool> removed(ids_.size(), false);
  for (const int slot : slots) {
    CHECK(slot >= 0 && slot < num_landmarks() && !removed[static_cast<std::size_t>(slot)]) << slot;
    const std::size_t s = static_cast<std::size_t>(slot);
    const Eigen::Index o = LandmarkOffset(slot);
    gone.push_back({ids_[s], m_[s], P().block<3, 3>(o, o)});
    removed[s] = true;
  }
  if (gone.empty()) return gone;
  std::vector<Eigen::Index> keep;  // rows and columns of P that stay
  for (Eigen::Index i = 0; i < LandmarkOffset(0); ++i) keep.push_back(i);  // the vehicle and the clones
  std::vector<int> ids;
  std::vector<Eigen::Vector3d> m;
  for (std::size_t l = 0; l < ids_.size(); ++l) {
    if (removed[l]) continue;
    for (Eigen::Index i = 0; i < 3; ++i) keep.push_back(LandmarkOffset(static_cast<int>(l)) + i);
    ids.push_back(ids_[l]);
    m.push_back(m_[l]);
  }
  P() = P()(keep, keep).eval();
  ids_ = std::move(ids);
  m_ = std::move(m);
  slot_of_.clear();
  for (std::size_t l = 0; l < ids_.size(); ++l) slot_of_[ids_[l]] = static_cast<int>(l);
  return gone;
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

  P_.topLeftCorner(nv, nv) = Phi * P_.topLeftCorner(nv, nv) * Phi.transpose() + Q;
  if (P_.rows() > nv) pending_phi_ = pending_phi_.size() == 0 ? Phi : (Phi * pending_phi_).eval();
  x_ = to;
  if (options_.variant == EkfVariant::kTruth) truth_ = to;
  t_ += FromSeconds(dt);
}

Eigen::MatrixXd& ErrorStateEkf::P() {
  static_cast<const ErrorStateEkf&>(*this).P();  // brings P_ up to date
  return P_;
}

const Eigen::MatrixXd& ErrorStateEkf::P() const {
  if (pending_phi_.size() > 0) {
    const Eigen::Index nv = vehicle_dim_, rest = P_.rows() - nv;
    P_.topRightCorner(nv, rest) = pending_phi_ * P_.topRightCorner(nv, rest);
    P_.bottomLeftCorner(rest, nv) = P_.topRightCorner(nv, rest).transpose();
    pending_phi_.resize(0, 0);
  }
  return P_;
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

bool ErrorStateEkf::JacobianAt(const EpochObservation& o, const Linearization& lin, ObservationJacobian* H) const {
  if (o.camera >= 0) {
    PixelJacobian H_uv;
    if (!PixelErrorStateJacobian(Camera(o.camera), lin.p_n, lin.C_nb, lin.m_n, options_.sign, &H_uv)) return false;
    H->vehicle = H_uv.vehicle;
    H->landmark = H_uv.landmark;
    return true;
  }
  MeasurementJacobian H_z;
  if (!ErrorStateMeasurementJacobian(config_.camera.model, lin.p_n, lin.C_nb, lin.m_n, options_.sign, &H_z)) {
    return false;
  }
  H->vehicle = H_z.vehicle;
  H->landmark = H_z.landmark;
  return true;
}

bool ErrorStateEkf::Residual(const EpochObservation& o, const Estimate& at, MeasurementVector* r) const {
  if (options_.variant == EkfVariant::kTruth) {
    r->setZero(o.dim());
    return true;
  }
  const Eigen::Vector3d m = o.slot < 0 ? o.m_known : at.m[static_cast<std::size_t>(o.slot)];
  const Eigen::Vector3d y_b = at.x.C_nb.transpose() * (m - at.x.p_n);
  if (o.camera < 0) {
    *r = MeasurementResidual(config_.camera.model, o.z, PredictMeasurement(config_.camera.model, y_b));
    return true;
  }
  const PinholeCamera& camera = Camera(o.camera);
  Eigen::Vector2d uv;
  if (!camera.Project(camera.CameraFromBody(y_b), &uv)) return false;
  *r = o.z.head<2>() - uv;
  return true;
}

ErrorStateEkf::MeasurementNoise ErrorStateEkf::NoiseOf(const EpochObservation& o) const {
  if (o.camera < 0) return R_;
  const double var = config_.camera.pixel_noise * config_.camera.pixel_noise;
  return MeasurementNoise::Identity(2, 2) * var;
}

void ErrorStateEkf::AddLandmark(int id, const Eigen::Vector3d& y_measured_b) {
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
  if (options_.landmark_initialization == LandmarkInitialization::kAugmentedPrior) {
    AppendLandmarks({{id, m, Matrix39d::Zero(),
                      Eigen::Matrix3d::Identity() * config_.landmark_prior_var.value_or(options_.landmark_prior_var)}});
    return;
  }
  // m = p + C y with C = Exp(-psi) C_hat: dm = dp + [r x] psi + C dy.
  const Eigen::Matrix3d C = options_.variant == EkfVariant::kTruth ? truth_->C_nb : x_.C_nb;
  AppendLandmarks(
      {{id, m, RelativeLandmarkJacobian(r), C * BodyVectorCovariance(config_.camera, y_b) * C.transpose()}});
}

void ErrorStateEkf::AppendLandmarks(const std::vector<NewLandmark>& landmarks) {
  const Eigen::Index n = P().rows(), k = 3 * static_cast<Eigen::Index>(landmarks.size());
  if (k == 0) return;
  Eigen::Index width = 0;
  for (const NewLandmark& l : landmarks) width = std::max(width, l.J.cols());
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(k, width);  // of all of them, stacked
  for (std::size_t i = 0; i < landmarks.size(); ++i) {
    J.block(3 * static_cast<Eigen::Index>(i), 0, 3, landmarks[i].J.cols()) = landmarks[i].J;
  }
  const Eigen::MatrixXd JP = J * P().topRows(width);  // k x n
  const Eigen::MatrixXd JPJt = JP.leftCols(width) * J.transpose();
  P().conservativeResize(n + k, n + k);
  P().bottomLeftCorner(k, n) = JP;
  P().topRightCorner(n, k) = JP.transpose();
  P().bottomRightCorner(k, k) = JPJt;
  for (const NewLandmark& l : landmarks) {
    const Eigen::Index o = LandmarkOffset(num_landmarks());
    P().block<3, 3>(o, o) += l.Sigma_e;
    slot_of_[l.id] = static_cast<int>(ids_.size());
    ids_.push_back(l.id);
    m_.push_back(l.m_n);
  }
}

int ErrorStateEkf::AddClone() {
  // The clone's error is the vehicle's (dp, psi): P gains the rows and
  // columns of those, placed after the other clones.
  const Eigen::Index n = P().rows(), at = CloneOffset(num_clones());
  std::vector<Eigen::Index> from;  // row of P each row of the new P copies
  for (Eigen::Index i = 0; i < at; ++i) from.push_back(i);
  for (Eigen::Index i = 0; i < 3; ++i) from.push_back(kPos + i);
  for (Eigen::Index i = 0; i < 3; ++i) from.push_back(kAtt + i);
  for (Eigen::Index i = at; i < n; ++i) from.push_back(i);
  P() = P()(from, from).eval();
  clones_.push_back({next_clone_id_, x_.p_n, x_.C_nb});
  return next_clone_id_++;
}

int ErrorStateEkf::CloneSlot(int clone_id) const {
  for (std::size_t k = 0; k < clones_.size(); ++k) {
    if (clones_[k].id == clone_id) return static_cast<int>(k);
  }
  return -1;
}

void ErrorStateEkf::DropUnreferencedClones() {
  std::vector<bool> needed(clones_.size(), false);
  for (const auto& [id, track] : waiting_) {
    for (const WaitingRay& w : track.rays) needed[static_cast<std::size_t>(CloneSlot(w.clone_id))] = true;
  }
  if (std::all_of(needed.begin(), needed.end(), [](bool b) { return b; })) return;
  std::vector<Eigen::Index> keep;
  for (Eigen::Index i = 0; i < vehicle_dim_; ++i) keep.push_back(i);
  std::vector<PoseClone> clones;
  for (std::size_t k = 0; k < clones_.size(); ++k) {
    if (!needed[k]) continue;
    for (Eigen::Index i = 0; i < 6; ++i) keep.push_back(CloneOffset(static_cast<int>(k)) + i);
    clones.push_back(clones_[k]);
  }
  for (Eigen::Index i = LandmarkOffset(0); i < P().rows(); ++i) keep.push_back(i);
  P() = P()(keep, keep).eval();
  clones_ = std::move(clones);
}

bool ErrorStateEkf::UpdateWithRows(const Eigen::MatrixXd& H, const Eigen::VectorXd& r, double var) {
  if (H.rows() == 0) return true;
  const Eigen::MatrixXd PHt = P() * H.transpose();
  Eigen::MatrixXd S = H * PHt;
  S.diagonal().array() += var;
  const Eigen::LLT<Eigen::MatrixXd> llt(S);
  if (llt.info() != Eigen::Success) return false;
  const Eigen::VectorXd dx = PHt * llt.solve(r);
  CholeskyUpdate(llt, PHt, &P());
  if (options_.variant != EkfVariant::kTruth) MoveTo(Retracted(dx, GroupRetraction()));
  return true;
}

std::optional<ErrorStateEkf::TrackInitialization> ErrorStateEkf::Triangulated(int id,
                                                                               const WaitingTrack& track) const {
  if (track.rays.size() < 2) return std::nullopt;
  std::vector<const PoseClone*> pose;  // of each ray
  std::vector<TriangulationRay> rays;
  for (const WaitingRay& w : track.rays) {
    pose.push_back(&clones_[static_cast<std::size_t>(CloneSlot(w.clone_id))]);
    const PinholeCamera& camera = Camera(w.camera);
    rays.push_back({pose.back()->p_n + pose.back()->C_nb * camera.r_b(), pose.back()->C_nb * camera.C_bc() * w.ray_c});
  }
  const StatusOr<TriangulatedPoint> point = TriangulatePoint(rays);
  if (!point.ok()) return std::nullopt;
  const bool truth = options_.variant == EkfVariant::kTruth;
  Eigen::Vector3d m0 = point.value().m_n;
  if (truth) {
    const auto it = true_landmarks_.find(id);
    if (it == true_landmarks_.end()) return std::nullopt;
    m0 = it->second;
  }
  // r = H_x dx + H_f dm + n over the track's pixels, H_x in the clones'
  // columns, at m0 refined to the pixels' least squares (Gauss-Newton from
  // the angular triangulation): there H_f^T r = 0, so the 3 landmark rows
  // of Q^T r vanish and m0 is the landmark, the point at which H_f and the
  // gauge direction N_m are taken.
  const Eigen::Index q = 2 * static_cast<Eigen::Index>(track.rays.size()), n = P().rows();
  Eigen::MatrixXd H_f(q, 3), H_x;
  Eigen::VectorXd r = Eigen::VectorXd::Zero(q);
  // H_f and r at m0, and H_x with `clones`.
  const auto linearize = [&](bool clones) {
    if (clones) H_x.setZero(q, n);
    for (std::size_t i = 0; i < track.rays.size(); ++i) {
      const WaitingRay& w = track.rays[i];
      const PinholeCamera& camera = Camera(w.camera);
      PixelJacobian H;
      if (!PixelErrorStateJacobian(camera, pose[i]->p_n, pose[i]->C_nb, m0, options_.sign, &H)) return false;
      const Eigen::Index row = 2 * static_cast<Eigen::Index>(i), o = CloneOffset(CloneSlot(w.clone_id));
      H_f.middleRows<2>(row) = H.landmark;
      if (clones) {
        H_x.block<2, 3>(row, o) = H.vehicle.middleCols<3>(kPos);
        H_x.block<2, 3>(row, o + 3) = H.vehicle.middleCols<3>(kAtt);
      }
      if (!truth) {
        Eigen::Vector2d uv;
        camera.Project(camera.CameraFromBody(pose[i]->C_nb.transpose() * (m0 - pose[i]->p_n)), &uv);
        r.segment<2>(row) = w.uv - uv;
      }
    }
    return true;
  };
  if (!linearize(false)) return std::nullopt;
  for (int iteration = 0; !truth && iteration < kMaxPixelTriangulationIterations; ++iteration) {
    const Eigen::Vector3d step = (H_f.transpose() * H_f).ldlt().solve(H_f.transpose() * r);
    m0 += step;
    if (!linearize(false)) return std::nullopt;
    if (step.norm() <= kPixelTriangulationSettled * (m0 - pose.back()->p_n).norm()) break;
  }
  if (!linearize(true)) return std::nullopt;
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(H_f);
  const Eigen::Matrix3d R_f = qr.matrixQR().topRows<3>().triangularView<Eigen::Upper>();
  if (!(R_f.diagonal().cwiseAbs().minCoeff() > 1e-9 * R_f.diagonal().cwiseAbs().maxCoeff())) return std::nullopt;
  const Eigen::MatrixXd QtH = qr.householderQ().transpose() * H_x;
  const Eigen::VectorXd Qtr = qr.householderQ().transpose() * r;
  const Eigen::Matrix3d R_f_inv = R_f.triangularView<Eigen::Upper>().solve(Eigen::Matrix3d::Identity());
  const double var = config_.camera.pixel_noise * config_.camera.pixel_noise;
  TrackInitialization init;
  init.landmark.id = id;
  init.landmark.m_n = m0;
  init.landmark.J = -R_f_inv * QtH.topRows<3>();
  init.landmark.Sigma_e = var * R_f_inv * R_f_inv.transpose();
  // The linearity test: the depth sigma along the newest ray.
  const WaitingRay& newest = track.rays.back();
  const Eigen::Vector3d ray = init.landmark.m_n - (pose.back()->p_n + pose.back()->C_nb * Camera(newest.camera).r_b());
  const double depth = ray.norm();
  const Eigen::Vector3d u = ray / depth;
  if (!(std::sqrt(u.dot(init.landmark.Sigma_e * u)) <= options_.max_depth_sigma_ratio * depth)) return std::nullopt;
  init.H2 = QtH.bottomRows(q - 3);
  init.r2 = Qtr.tail(q - 3);
  return init;
}

void ErrorStateEkf::UpdateOne(const EpochObservation& o, EpochStats* stats) {
  const Estimate at = Current();
  ObservationJacobian H;
  MeasurementVector nu;
  if (!JacobianAt(o, LinearizationFor(o, at), &H) || !Residual(o, at, &nu)) {
    ++stats->rejected;
    return;
  }
  const bool known = o.slot < 0;
  const Eigen::Index o_l = LandmarkOffset(o.slot);
  // P H^T from the column blocks H touches (a surveyed landmark has none).
  Eigen::MatrixXd PHt = P().leftCols(9) * H.vehicle.transpose();
  if (!known) PHt.noalias() += P().middleCols(o_l, 3) * H.landmark.transpose();
  Eigen::MatrixXd S = H.vehicle * PHt.topRows(9) + NoiseOf(o);
  if (!known) S.noalias() += H.landmark * PHt.middleRows(o_l, 3);
  const Eigen::LDLT<Eigen::MatrixXd> S_ldlt(S);
  if (options_.variant != EkfVariant::kTruth) {
    const double nis = nu.dot(S_ldlt.solve(nu));
    if (!(nis <= gate_)) {
      ++stats->rejected;
      return;
    }
    stats->nis_sum += nis;
  }
  const Eigen::MatrixXd K = S_ldlt.solve(PHt.transpose()).transpose();  // n x dim
  JosephUpdate(K, PHt, S, &P());
  if (options_.variant != EkfVariant::kTruth) MoveTo(Retracted(K * nu, GroupRetraction()));
  ++stats->updates;
}

bool ErrorStateEkf::Linearize(const std::vector<EpochObservation>& obs, const Estimate& at,
                              const Eigen::VectorXd& dx, EpochLinearization* lin, std::size_t* unusable) const {
  const Eigen::Index n = P().rows();
  lin->rows.assign(1, 0);
  for (const EpochObservation& o : obs) lin->rows.push_back(lin->rows.back() + o.dim());
  const Eigen::Index q = lin->rows.back();
  lin->PHt.resize(n, q);
  lin->S.resize(q, q);
  lin->r.resize(q);
  lin->Hdx.resize(q);
  std::vector<ObservationJacobian> H(obs.size());
  for (std::size_t j = 0; j < obs.size(); ++j) {
    const Eigen::Index row = lin->rows[j], d = obs[j].dim();
    MeasurementVector r_j;
    if (!JacobianAt(obs[j], LinearizationFor(obs[j], at), &H[j]) || !Residual(obs[j], at, &r_j)) {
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
    lin->r.segment(row, d) = r_j;
    lin->Hdx.segment(row, d) = H[j].vehicle * dx.head<9>();
    lin->PHt.middleCols(row, d) = P().leftCols(9) * H[j].vehicle.transpose();
    if (obs[j].slot >= 0) {
      const Eigen::Index o_l = LandmarkOffset(obs[j].slot);
      lin->Hdx.segment(row, d) += H[j].landmark * dx.segment<3>(o_l);
      lin->PHt.middleCols(row, d).noalias() += P().middleCols(o_l, 3) * H[j].landmark.transpose();
    }
  }
  for (std::size_t j = 0; j < obs.size(); ++j) {
    const Eigen::Index row = lin->rows[j], d = obs[j].dim();
    lin->S.middleRows(row, d) = H[j].vehicle * lin->PHt.topRows(9);
    if (obs[j].slot >= 0) {
      lin->S.middleRows(row, d).noalias() += H[j].landmark * lin->PHt.middleRows(LandmarkOffset(obs[j].slot), 3);
    }
    lin->S.block(row, row, d, d) += NoiseOf(obs[j]);
  }
  lin->S_llt.compute(lin->S);
  if (lin->S_llt.info() != Eigen::Success) {
    *unusable = obs.size();
    return false;
  }
  // The step dx+ = P H^T w, w = S^-1 (r + H dx); its residuals
  // r + H dx - H dx+ = R w.
  lin->w = lin->S_llt.solve(lin->r + lin->Hdx);
  return true;
}

double ErrorStateEkf::MapCost(const std::vector<EpochObservation>& obs, const Estimate& at,
                              const EpochLinearization& lin) const {
  // Measurement terms at `at`, and the prior's dx^T P^-1 dx = w^T H P H^T w
  // for the step dx = P H^T w that led there.
  double cost = 0.0;
  for (std::size_t j = 0; j < obs.size(); ++j) {
    MeasurementVector r;
    if (!Residual(obs[j], at, &r)) return std::numeric_limits<double>::infinity();
    const MeasurementNoise R = NoiseOf(obs[j]);
    cost += r.dot(R.ldlt().solve(r));
    const MeasurementVector w_j = lin.w.segment(lin.rows[j], obs[j].dim());
    cost -= w_j.dot(R * w_j);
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
    // an LLT is not copyable before it has factored something).
    EpochLinearization linearizations[2];
    int accepted = 0, next_slot = 0;
    Eigen::VectorXd dx = Eigen::VectorXd::Zero(P().rows());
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
    if (!usable && unusable == obs.size()) {  // S not positive definite: no update
      stats->rejected += static_cast<int>(a);
      return;
    }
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
    CholeskyUpdate(lin.S_llt, lin.PHt, &P());
    if (!truth) MoveTo(std::move(at));
    stats->updates += static_cast<int>(a);
    return;
  }
}

Eigen::VectorXd ErrorStateEkf::ResidualNis(const EpochLinearization& lin) const {
  // Each residual after the step, e_j = R w_j, against its covariance
  // R (S^-1)_jj R: e^T (R (S^-1)_jj R)^-1 e = w_j^T ((S^-1)_jj)^-1 w_j, the
  // NIS of observation j against the estimate from the prior and all the
  // others (the innovation's NIS when it is alone). With S = L L^T,
  // (S^-1)_jj = G_j^T G_j for G_j the block column j of L^-1 (lower
  // triangular: its rows from j on).
  const Eigen::Index q = lin.S.rows(), a = static_cast<Eigen::Index>(lin.rows.size()) - 1;
  Eigen::MatrixXd L_inv = Eigen::MatrixXd::Identity(q, q);
  lin.S_llt.matrixL().solveInPlace(L_inv);
  Eigen::VectorXd nis(a);
  for (Eigen::Index j = 0; j < a; ++j) {
    const Eigen::Index row = lin.rows[static_cast<std::size_t>(j)];
    const Eigen::Index d = lin.rows[static_cast<std::size_t>(j) + 1] - row;
    const auto G_j = L_inv.block(row, row, q - row, d);
    const MeasurementNoise S_inv_jj = G_j.transpose() * G_j;
    const MeasurementVector w_j = lin.w.segment(row, d);
    nis[j] = w_j.dot(S_inv_jj.ldlt().solve(w_j));
  }
  return nis;
}

ErrorStateEkf::Estimate ErrorStateEkf::Retracted(const Eigen::VectorXd& dx, bool group) const {
  Estimate e = Current();
  if (estimates_biases()) {
    e.b.accel += dx.segment<3>(kAccelBias);
    e.b.gyro += dx.segment<3>(kGyroBias);
  }
  // The clones, additively in every variant (header comment).
  for (std::size_t k = 0; k < clones_.size(); ++k) {
    const Eigen::Index o = CloneOffset(static_cast<int>(k));
    e.clones[k].p_n += dx.segment<3>(o);
    e.clones[k].C_nb = Exp(-Eigen::Vector3d(dx.segment<3>(o + 3))) * clones_[k].C_nb;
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
    const Eigen::Index n = P().rows();
    Eigen::MatrixXd W = Eigen::MatrixXd::Zero(n, 3);
    W.middleRows<3>(kPos) = ResetBlock(next.x.p_n - x_.p_n);
    W.middleRows<3>(kVel) = ResetBlock(next.x.v_n - x_.v_n);
    for (std::size_t l = 0; l < m_.size(); ++l) {
      W.middleRows<3>(LandmarkOffset(static_cast<int>(l))) = ResetBlock(next.m[l] - m_[l]);
    }
    // A clone's position moves with the yaw gauge as a landmark does; its
    // attitude, like the vehicle's, by -u whatever the estimate.
    for (std::size_t k = 0; k < clones_.size(); ++k) {
      W.middleRows<3>(CloneOffset(static_cast<int>(k))) = ResetBlock(next.clones[k].p_n - clones_[k].p_n);
    }
    const Eigen::MatrixXd P_psi = P().middleRows<3>(kAtt);  // 3 x n
    const Eigen::Matrix3d P_psipsi = P().block<3, 3>(kAtt, kAtt);
    // T P T^T = P + W P_psi + P_psi^T W^T + W P_psipsi W^T, as one product.
    Eigen::Matrix<double, Eigen::Dynamic, 6> U(n, 6), V(n, 6);
    U << W, P_psi.transpose() + 0.5 * W * P_psipsi;
    V << P_psi.transpose() + 0.5 * W * P_psipsi, W;
    P().noalias() += U * V.transpose();
  }
  x_ = next.x;
  b_ = next.b;
  m_ = std::move(next.m);
  clones_ = std::move(next.clones);
}

void ErrorStateEkf::UpdateWith(std::vector<EpochObservation> observations, EpochStats* stats) {
  if (options_.update == EkfUpdate::kSequential) {
    for (const EpochObservation& o : observations) UpdateOne(o, stats);
  } else if (!observations.empty()) {
    UpdateStacked(std::move(observations), stats);
  }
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
  UpdateWith(std::move(epoch), &stats);
  // The rank updates above are symmetric up to rounding: take the lower triangle.
  P().triangularView<Eigen::StrictlyUpper>() = P().transpose();
  return stats;
}

ErrorStateEkf::EpochStats ErrorStateEkf::UpdatePixels(const std::vector<PixelObservation>& observations) {
  EpochStats stats;
  std::vector<EpochObservation> epoch;
  std::vector<const PixelObservation*> untracked;
  for (const PixelObservation& o : observations) {
    EpochObservation e;
    e.slot = SlotOf(o.track_id);
    e.camera = o.camera;
    e.z.head<2>() = o.uv;
    if (e.slot >= 0) {
      epoch.push_back(e);
    } else if (outlier_tracks_.count(o.track_id) > 0) {
      ++stats.rejected;
      ++stats.rejected_track_pixels;
    } else {
      untracked.push_back(&o);
    }
  }
  UpdateWith(std::move(epoch), &stats);
  P().triangularView<Eigen::StrictlyUpper>() = P().transpose();

  // The waiting tracks' pixels, seen from a clone of the updated pose.
  std::optional<int> clone_id;
  std::vector<int> seen;  // tracks with a new pixel, once each
  std::unordered_map<int, int> epoch_pixels;
  for (const PixelObservation* o : untracked) {
    Eigen::Vector3d ray_c;
    if (!Camera(o->camera).Unproject(o->uv, &ray_c)) {  // no ray through that pixel
      ++stats.rejected;
      continue;
    }
    if (!clone_id) clone_id = AddClone();
    WaitingTrack& track = waiting_[o->track_id];
    if (track.rays.empty() || track.last_seen != t_) seen.push_back(o->track_id);
    track.last_seen = t_;
    track.rays.push_back({o->camera, o->uv, ray_c, *clone_id});
    ++epoch_pixels[o->track_id];
  }
  // The tracks that triangulate enter the state; the null-space rows of
  // all of them update it together. A track whose rows fail the gate is an
  // outlier: dropped.
  const double var = config_.camera.pixel_noise * config_.camera.pixel_noise;
  std::vector<TrackInitialization> entering;
  int entering_pixels = 0;  // of this epoch
  for (const int id : seen) {
    const auto it = waiting_.find(id);
    std::optional<TrackInitialization> init = Triangulated(id, it->second);
    if (!init) {
      stats.waiting += epoch_pixels[id];
      continue;
    }
    ++stats.tracks_tested;
    // The gate (off, +inf, for kTruth) on the null-space rows as a whole.
    if (init->r2.size() > 0 && std::isfinite(gate_)) {
      Eigen::MatrixXd S = init->H2 * P() * init->H2.transpose();
      S.diagonal().array() += var;
      const double nis = init->r2.dot(S.ldlt().solve(init->r2));
      if (!(nis <= ChiSquareQuantile(options_.nis_gate_probability, static_cast<double>(init->r2.size())))) {
        ++stats.tracks_rejected;
        stats.rejected += epoch_pixels[id];
        stats.rejected_track_pixels += epoch_pixels[id];
        outlier_tracks_.insert(id);
        waiting_.erase(it);
        continue;
      }
    }
    entering_pixels += epoch_pixels[id];
    waiting_.erase(it);
    entering.push_back(std::move(*init));
  }
  const Eigen::Index n = P().rows();
  Eigen::Index rows = 0;
  std::vector<NewLandmark> landmarks;
  for (const TrackInitialization& e : entering) {
    rows += e.r2.size();
    landmarks.push_back(e.landmark);
  }
  AppendLandmarks(landmarks);
  Eigen::MatrixXd H2 = Eigen::MatrixXd::Zero(rows, P().rows());
  Eigen::VectorXd r2(rows);
  rows = 0;
  for (const TrackInitialization& e : entering) {
    H2.block(rows, 0, e.r2.size(), n) = e.H2;
    r2.segment(rows, e.r2.size()) = e.r2;
    rows += e.r2.size();
  }
  // The landmarks stand on their own rows; when S of the others is not
  // positive definite (P lost its definiteness) those pixels are rejected.
  if (UpdateWithRows(H2, r2, var)) {
    stats.initialized += entering_pixels;
  } else {
    stats.rejected += entering_pixels;
  }
  DropUnreferencedClones();
  return stats;
}

ErrorStateEkf::DroppedTracks ErrorStateEkf::DropWaitingTracks(TimeNs before) {
  DroppedTracks dropped;
  for (auto it = waiting_.begin(); it != waiting_.end();) {
    if (it->second.last_seen < before) {
      ++dropped.tracks;
      dropped.pixels += static_cast<int>(it->second.rays.size());
      it = waiting_.erase(it);
    } else {
      ++it;
    }
  }
  if (dropped.tracks > 0) DropUnreferencedClones();
  return dropped;
}

}  // namespace obslam
