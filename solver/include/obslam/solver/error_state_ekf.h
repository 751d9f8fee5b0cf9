#ifndef OBSLAM_SOLVER_ERROR_STATE_EKF_H_
#define OBSLAM_SOLVER_ERROR_STATE_EKF_H_

// Error-state EKF on the strapdown INS (inertial SLAM with landmarks).
//
// Nominal state: the INS (p, v, C) propagated by imu_integration.h's step,
// the IMU bias estimates b_hat = (b_a, b_g) when estimated, and the landmark
// estimates m_l. Error state and covariance P over
//   dx = (dp, dv, psi, [db_a, db_g,] dm_1, ..., dm_L),   C = Exp(-psi) C_hat,
// the error state of ins_error_model.h (biases: ins_bias_error_model.h, with
// db = b - b_hat); the vehicle block has vehicle_dim() = 9 or 15 rows and
// landmarks are appended as they are first seen.
//
// Biases (EkfOptions::biases, bias_mode.h): kNone removes dataset.yaml's
// `biases` from the readings and never changes them; kConstant and
// kRandomWalk estimate them from that start with dataset.yaml's bias_prior
// variances, and kRandomWalk adds the random walks' process noise. The
// invariant variant treats them as the "imperfect" right-invariant EKF does
// (Barrau & Bonnabel 2017, Sec. VI; Hartley et al. 2020): the bias error
// stays outside the group, is corrected additively, and its coupling to the
// invariant error is carried by the transition's bias columns.
//
// Propagation over each IMU sample (held over [t_k, t_k + dt)):
//   P_vv <- Phi P_vv Phi^T + Q,  P_vm <- Phi P_vm,
// with Phi the exact transition along the nominal step (ErrorTransitionAlong,
// e^{F dt} for the step's mean specific force; BiasedErrorTransitionAlong with
// biases) and Q the sample's white noise (per-sample sigmas s_a, s_g):
// Q_pp = s_a^2 dt^4 / 4, Q_pv = s_a^2 dt^3 / 2, Q_vv = s_a^2 dt^2,
// Q_psipsi = s_g^2 dt^2, and with random-walk biases Q_bb = w^2 dt (w per
// sqrt(s), imu.*_bias_random_walk).
//
// Update with the observations z_j of one epoch (camera_model.h; new
// landmarks first enter the state from their first observation at the
// prediction): residuals r_j = z_j - h(x, m) (bearing wrapped) and H_j from
// ErrorStateMeasurementJacobian at the variant's linearisation point,
// stacked (EkfOptions::update; kSequential takes them one at a time),
// S = H P H^T + R, K = P H^T S^-1, and the step dx = K r. kIterated
// relinearises at x_i = x (+) dx_i (the variant's retraction) and takes
//   dx_{i+1} = K_i (r_i + H_i dx_i)
// until it settles. The covariance update at the last linearisation is
// the Joseph form for its gain K = P H^T S^-1,
//   P <- (I - K H) P (I - K H)^T + K R K^T = P - B^T B,
// B = L^-1 H P with S = L L^T (Cholesky; the residuals' NIS below takes
// the diagonal blocks of S^-1 = L^-T L^-1 from the same L^-1), one
// symmetric rank-q product; kSequential's gain of one observation takes the
// Joseph form as written. P is symmetrised after each epoch; then dx is injected (p += dp, v += dv,
// C <- Exp(-psi) C, b += db, m += dm; kInvariant: below). The gate is
// EkfOptions::nis_gate_probability's.
//
// Pixel tracks (UpdatePixels; camera.model pinhole, pinhole_camera.h): a
// pixel uv of camera c is the 2-vector z = pi_c(C_bc^T (C_nb^T (m - p) -
// r_b)) with noise camera.pixel_noise per axis, and
//   H = J_pi C_bc^T C_nb^T [-I, 0, -[r x] | I],  r = m - p
// (camera_model.h's PixelErrorStateJacobian; the observation is unusable
// off the projection's domain). A track that is not in the state waits:
// each of its pixels is kept with a clone of the pose it was seen from (the
// estimate after its epoch's update), cloned into the state, so that the
// clones stay correlated with everything else and are corrected with it
// (stochastic cloning: a clone's error (dp_c, psi_c) is the vehicle's
// (dp, psi) at the cloning, C_c = Exp(-psi_c) C_c_hat; clones are corrected
// additively in every variant and dropped once no waiting pixel needs them).
// Once the track's rays triangulate (triangulation.h's parallax and depth
// tests, at the clones' estimates) and the depth sigma of the point is at
// most EkfOptions::max_depth_sigma_ratio of its depth, all its pixels are
// used at once, as OpenVINS initialises its SLAM features: with the stacked
//   r = z - h(x_c, m0) = H_x dx + H_f dm + n,  H_f = Q [R_f; 0] (QR, 2N x 3),
// the first 3 rows of Q^T r give the landmark, m = m0 + R_f^-1 r_1, with the
// error dm = -R_f^-1 H_1 dx + e, cov(e) = sigma_px^2 R_f^-1 R_f^-T (its
// correlation with the clones, hence with the vehicle); the other 2N - 3
// rows, Q_2^T r = Q_2^T H_x dx + Q_2^T n, free of the landmark, update the
// state as any measurement (the MSCKF's null-space projection, Mourikis &
// Roumeliotis 2007), gated on their chi-square as a whole (a track that
// fails is dropped as an outlier). Both keep the gauge: H_x N + H_f N_m = 0
// gives Q_2^T H_x N = 0 and -R_f^-1 H_1 N = N_m. From then on the landmark is
// updated like any other, at the current pose.
//
// kFej and kInvariant keep the 4 unobservable directions of the true system
// (translation, and yaw N(x) = [u x p; u x v; -u; u x m_1; ...], u up)
// unobservable. Every Jacobian is taken at the current estimate x, where
// Phi(x) N(x) = N(x') along the nominal step and H(x) N(x) = 0; what breaks
// this in the standard EKF is the correction, which moves x while P still
// describes the error about the estimate before it. Both variants carry P
// through every correction x -> x+ by
//   P <- T P T^T,  T = I + W E_psi^T,  W = [(a+ - a) x] in the rows of
//   a = p, v, m_l (zero for the biases; kFej keeps W's yaw column only),
// for which T N(x) = N(x+): the information along N stays zero for all time
// (a prior P0 + lambda N0 N0^T stays P + lambda N N^T). For kFej this is
// first-estimates Jacobians re-anchored at each correction: H(x+) T takes
// its yaw column at the estimate before the correction, as FEJ's transition
// from the prediction (Huang, Mourikis, Roumeliotis, IJRR 2010) and FEJ's
// landmark Jacobian at its previous estimate would. The tilt columns are
// left alone: re-anchoring them too (the invariant EKF's T) diverged from
// an exact start under the paper's 0.3 rad tilt sigma, where W P W^T is
// large and, for an additive correction, not a change of variables. Taking the
// landmark's Jacobian at its first estimate itself fails here: near nadir,
// with a horizontal range of 10 m, the first estimate is off by metres
// (measured: 1 of 50 paper Monte-Carlo runs lost with a 1.8 deg prior;
// mean NIS ~1e16 with every Jacobian at first estimates).
// The two variants differ only in how a correction moves the estimate:
// kFej additively (p + dp, ..., Exp(-psi) C), kInvariant by the group.
//
// kInvariant corrects the estimate and carries the covariance as the
// right-invariant EKF does (Barrau & Bonnabel, IEEE TAC 2017; Brossard et
// al. 2019 for SLAM). Its error xi = T(x) dx,
//   xi_theta = -psi,  xi_a = da - [a x] psi  (a = v, p, m_l),
// makes the gauge directions constant (xi_theta = u for yaw, xi_p = xi_m = t
// for translation) and the transition and H of any estimate annihilate or
// preserve them. The correction is the group's: with R = Exp(xi_theta),
//   C+ = R C,  a+ = R a + J_l(xi_theta) xi_a,
// and P of xi is kept: in dx coordinates the T above, T = T(x+)^-1 T(x).
// That retraction is what carries large attitude errors: with a 17 deg
// tilt error and landmarks 100 m away, an additive correction moves a
// landmark metres off the rotation that explains the observations, and the
// additive variants' tilt sigma collapses within two epochs (measured:
// 0.3 -> 0.03 rad with the error still 0.3 rad; ekf_options.h's
// StartAlignment is their remedy). The standard EKF, whose
// Jacobians follow the changing estimates without T, gains spurious yaw
// information (DESIGN.md).

#include <optional>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/QR>

#include "obslam/core/camera_model.h"
#include "obslam/core/dataset.h"
#include "obslam/core/ins_bias_error_model.h"
#include "obslam/core/observation.h"
#include "obslam/core/pixel_observation.h"
#include "obslam/solver/ekf_options.h"

namespace obslam {

class ErrorStateEkf {
 public:
  // The filter at time t0 with the state x0 and covariance P0 of (dp, dv,
  // psi); estimated biases start at dataset.yaml's `biases` with its
  // bias_prior variances, uncorrelated. options.biases is taken as it is,
  // empty as kNone (RunEkf resolves an empty one by bias_mode.h's rule first).
  ErrorStateEkf(const DatasetConfig& config, const EkfOptions& options, TimeNs t0, const NavState& x0,
                const Eigen::Matrix<double, 9, 9>& P0);
  // With estimated biases, a start of the caller's: the biases' estimate b0
  // and the joint covariance P0 of (dp, dv, psi, d_ba, d_bg) (the start
  // aligned with pixel tracks, ekf_options.h's StartAlignment); without
  // estimated biases, as the constructor above with P0's (dp, dv, psi) block.
  ErrorStateEkf(const DatasetConfig& config, const EkfOptions& options, TimeNs t0, const NavState& x0,
                const ImuBiases& b0, const Matrix15d& P0);

  // A surveyed landmark: observations of it update the vehicle only, and it
  // never enters the state.
  void SetKnownLandmark(int id, const Eigen::Vector3d& m_n) { known_landmarks_[id] = m_n; }

  // kTruth: the linearisation point, given by the caller: the true states at
  // the start and the end of the next propagation step (the IMU sample is
  // then unused: the covariance simulation is free of the readings' noise),
  // the true state at each update, and the true landmarks.
  void SetTruthStep(const NavState& start, const NavState& end) {
    truth_ = start;
    truth_end_ = end;
  }
  void SetTruth(const NavState& x) { truth_ = x; }
  void SetTrueLandmark(int id, const Eigen::Vector3d& m_n) { true_landmarks_[id] = m_n; }
  // kTruth with frozen geometry: the vehicle position r is measured from.
  void SetFrozenPosition(const Eigen::Vector3d& p_n) { frozen_p_ = p_n; }

  // Propagates over [t(), t() + dt) with one IMU sample (raw readings; the
  // bias estimates are removed). kTruth needs SetTruthStep first.
  void Propagate(const ImuSample& sample, double dt);

  struct EpochStats {
    int updates = 0;
    int rejected = 0;
    int initialized = 0;
    int waiting = 0;  // pixels of tracks not yet triangulated
    // Pixel tracks tested at their initialisation, and those of them that
    // failed (dropped as outliers), with their pixels of this epoch (part of
    // `rejected`).
    int tracks_tested = 0;
    int tracks_rejected = 0;
    int rejected_track_pixels = 0;
    double nis_sum = 0.0;  // over the accepted updates
  };
  // Processes the observations of one camera epoch (all at t()).
  EpochStats Update(const std::vector<Observation>& observations);
  // The pixel observations of one epoch (all at t(); header comment): the
  // tracks in the state update it; the others wait for a triangulation.
  // EpochStats::initialized counts this epoch's pixels of the tracks that
  // entered the state, `waiting` those of tracks still waiting, `rejected`
  // also those of tracks dropped as outliers (now or at an earlier epoch:
  // a track that failed is not tried again).
  EpochStats UpdatePixels(const std::vector<PixelObservation>& observations);
  // Forgets the tracks waiting for a triangulation last seen before
  // `before` (and the clones only they needed): how many, and the pixels
  // they held.
  struct DroppedTracks {
    int tracks = 0;
    int pixels = 0;
  };
  DroppedTracks DropWaitingTracks(TimeNs before);
  int num_waiting_tracks() const { return static_cast<int>(waiting_.size()); }

  TimeNs t() const { return t_; }
  // The NIS gate (chi-square quantile, measurement_dim() dof); +inf when off.
  double gate() const { return gate_; }
  // Rows of one observation: 2 for a pixel, 3 for the 3-vector sensors.
  int measurement_dim() const { return measurement_dim_; }
  const NavState& state() const { return x_; }
  // The bias estimates (dataset.yaml's, constant, when not estimated).
  const ImuBiases& biases() const { return b_; }
  bool estimates_biases() const { return vehicle_dim_ == kBiasedVehicleErrorDim; }
  // 9, or 15 with biases.
  int vehicle_dim() const { return vehicle_dim_; }
  // The full covariance, (dp, dv, psi, [db_a, db_g,] clones, dm_1, ...):
  // the pose clones of waiting pixel tracks (dp_c, psi_c; header comment),
  // then the landmarks in the order they were added. The reference holds
  // until the filter next propagates or updates.
  const Eigen::MatrixXd& covariance() const { return P(); }
  int num_landmarks() const { return static_cast<int>(ids_.size()); }
  int landmark_id(int slot) const { return ids_[static_cast<std::size_t>(slot)]; }
  Eigen::Vector3d landmark(int slot) const { return m_[static_cast<std::size_t>(slot)]; }
  // Slot of landmark `id`, -1 if not in the state.
  int SlotOf(int id) const;
  // First row and column of landmark `slot` in covariance().
  int LandmarkOffset(int slot) const { return CloneOffset(num_clones()) + 3 * slot; }
  // A pose clone (header comment) and its first row and column in
  // covariance() (dp_c, then psi_c).
  struct PoseClone {
    int id = 0;
    Eigen::Vector3d p_n = Eigen::Vector3d::Zero();
    Eigen::Matrix3d C_nb = Eigen::Matrix3d::Identity();
  };
  int num_clones() const { return static_cast<int>(clones_.size()); }
  const PoseClone& clone(int k) const { return clones_[static_cast<std::size_t>(k)]; }
  int CloneOffset(int k) const { return vehicle_dim_ + 6 * k; }

  // Marginalises the landmarks in `slots` (distinct, valid) out of the state
  // (deletes their rows and columns: the marginal of the others is
  // unchanged), returning their last estimates and covariances in the order
  // given. The other landmarks keep their order, in slots 0, 1, ...
  struct RetiredLandmark {
    int id = 0;
    Eigen::Vector3d m_n = Eigen::Vector3d::Zero();
    Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  };
  std::vector<RetiredLandmark> Marginalize(const std::vector<int>& slots);

 private:
  // What the filter estimates besides P.
  struct Estimate {
    NavState x;
    ImuBiases b;
    std::vector<Eigen::Vector3d> m;  // by slot
    std::vector<PoseClone> clones;
  };
  // One observation of an epoch: of landmark `slot`, or of the surveyed
  // landmark m_known (slot -1); a pixel of pinhole camera `camera` (z's
  // first two entries), or a 3-vector sensor's z (camera -1).
  struct EpochObservation {
    int slot = -1;
    int camera = -1;
    Eigen::Vector3d z = Eigen::Vector3d::Zero();
    Eigen::Vector3d m_known = Eigen::Vector3d::Zero();
    Eigen::Index dim() const { return camera < 0 ? 3 : 2; }
  };
  // A measurement (2 or 3 rows), its noise and its Jacobian.
  using MeasurementVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 3, 1>;
  using MeasurementNoise = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 3, 3>;
  struct ObservationJacobian {
    Eigen::Matrix<double, Eigen::Dynamic, 9, 0, 3, 9> vehicle;
    Eigen::Matrix<double, Eigen::Dynamic, 3, 0, 3, 3> landmark;
  };
  // A pixel of a track waiting for its triangulation, with the clone of the
  // pose it was seen from.
  struct WaitingRay {
    int camera = 0;
    Eigen::Vector2d uv = Eigen::Vector2d::Zero();
    Eigen::Vector3d ray_c = Eigen::Vector3d::UnitZ();  // PinholeCamera::Unproject(uv)
    int clone_id = 0;
  };
  struct WaitingTrack {
    std::vector<WaitingRay> rays;
    TimeNs last_seen = 0;
  };
  struct Linearization {
    Eigen::Vector3d p_n;
    Eigen::Matrix3d C_nb;
    Eigen::Vector3d m_n;
  };
  // The linearisation point for observation `o` at the estimate `at`
  // (kTruth: at the truth).
  Linearization LinearizationFor(const EpochObservation& o, const Estimate& at) const;
  // H of `o` at `lin`; false where the sensor model has no Jacobian.
  bool JacobianAt(const EpochObservation& o, const Linearization& lin, ObservationJacobian* H) const;
  // z - h at the estimate `at` (zero for kTruth); false where h is undefined
  // (a pixel behind its camera).
  bool Residual(const EpochObservation& o, const Estimate& at, MeasurementVector* r) const;
  MeasurementNoise NoiseOf(const EpochObservation& o) const;
  void AddLandmark(int id, const Eigen::Vector3d& y_measured_b);
  // A landmark entering the state at m_n with the error dm = J dx + e,
  // cov(e) = Sigma_e (nav frame), e independent of the state and of the
  // other landmarks'.
  struct NewLandmark {
    int id = 0;
    Eigen::Vector3d m_n = Eigen::Vector3d::Zero();
    Eigen::MatrixXd J;  // 3 x (the first columns of the state)
    Eigen::Matrix3d Sigma_e = Eigen::Matrix3d::Zero();
  };
  // Appends them in order (one resize of P).
  void AppendLandmarks(const std::vector<NewLandmark>& landmarks);
  // Waiting track `id` triangulated (header comment): the landmark, and the
  // null-space rows H_2, r_2 over the state's columns; or nothing.
  struct TrackInitialization {
    NewLandmark landmark;
    Eigen::MatrixXd H2;
    Eigen::VectorXd r2;
  };
  std::optional<TrackInitialization> Triangulated(int id, const WaitingTrack& track) const;
  // Clones the current pose (the truth for kTruth) into the state.
  int AddClone();
  int CloneSlot(int clone_id) const;
  void DropUnreferencedClones();
  // The update with the measurement rows r = H dx + n, cov(n) = var I (H
  // over all of the state's columns), in one step at the current estimate;
  // false, changing nothing, when H P H^T + var I is not positive definite.
  bool UpdateWithRows(const Eigen::MatrixXd& H, const Eigen::VectorXd& r, double var);
  const PinholeCamera& Camera(int camera) const {
    return config_.camera.pinhole_cameras[static_cast<std::size_t>(camera)];
  }
  void UpdateOne(const EpochObservation& o, EpochStats* stats);
  // The stacked observations linearised at `at`, the iterate dx from the
  // prediction: P H^T, S = H P H^T + R, r = z - h(at), H dx, and
  // w = S^-1 (r + H dx), so that the next iterate is P H^T w.
  struct EpochLinearization {
    std::vector<Eigen::Index> rows;  // of observation j: [rows[j], rows[j + 1])
    Eigen::MatrixXd PHt, S;
    Eigen::LLT<Eigen::MatrixXd> S_llt;
    Eigen::VectorXd r, Hdx, w;
  };
  // False, with the observation in `unusable`, where the sensor model has
  // no Jacobian; `unusable` = observations.size() when S is not positive
  // definite (P lost its definiteness).
  bool Linearize(const std::vector<EpochObservation>& observations, const Estimate& at, const Eigen::VectorXd& dx,
                 EpochLinearization* lin, std::size_t* unusable) const;
  // The epoch's MAP cost at `at`, reached by lin's step.
  double MapCost(const std::vector<EpochObservation>& observations, const Estimate& at,
                 const EpochLinearization& lin) const;
  // Per observation, the NIS of its residual after lin's step (what the gate
  // tests, EkfOptions::nis_gate_probability, and what mean_nis averages).
  Eigen::VectorXd ResidualNis(const EpochLinearization& lin) const;
  void UpdateStacked(std::vector<EpochObservation> observations, EpochStats* stats);
  // The epoch's observations of landmarks in the state, sequentially or
  // stacked (EkfOptions::update).
  void UpdateWith(std::vector<EpochObservation> observations, EpochStats* stats);
  Estimate Current() const { return {x_, b_, m_, clones_}; }
  // The estimate moved by dx: with `group`, the right-invariant error's
  // retraction (header comment), else the error state's (p + dp, ...,
  // Exp(-psi) C).
  Estimate Retracted(const Eigen::VectorXd& dx, bool group) const;
  bool GroupRetraction() const { return options_.variant == EkfVariant::kInvariant; }
  bool ResetsCovariance() const {
    return options_.variant == EkfVariant::kFej || options_.variant == EkfVariant::kInvariant;
  }
  // T's block for a move da of one of p, v, m_l: [da x], of which kFej
  // keeps the yaw column only (header comment).
  Eigen::Matrix3d ResetBlock(const Eigen::Vector3d& da) const;
  // Moves the estimate to `next`; kFej and kInvariant also carry P through
  // T (header comment), which maps N(current) to N(next) for any next.
  void MoveTo(Estimate next);

  DatasetConfig config_;
  EkfOptions options_;
  Eigen::Vector3d g_n_;
  Eigen::Matrix3d R_;  // measurement covariance of the 3-vector sensors
  int measurement_dim_ = 3;
  double gate_ = 0.0;  // NIS threshold, +inf when off
  int vehicle_dim_ = kVehicleErrorDim;
  TimeNs t_ = 0;
  NavState x_;
  ImuBiases b_;
  // The covariance, read and changed through P(). Propagation moves only the
  // vehicle block and the vehicle rows of the cross block, P_vr <- Phi P_vr:
  // it updates P_'s vehicle block and accumulates the product of the Phi's in
  // pending_phi_, which P() applies to the cross block (and its transpose)
  // first, so that a step between two updates costs nv^3, not nv^2 (n - nv).
  mutable Eigen::MatrixXd P_;
  mutable Eigen::MatrixXd pending_phi_;  // empty when P_ is up to date
  Eigen::MatrixXd& P();
  const Eigen::MatrixXd& P() const;
  std::vector<int> ids_;
  std::vector<Eigen::Vector3d> m_;
  std::unordered_map<int, int> slot_of_;
  std::unordered_map<int, Eigen::Vector3d> known_landmarks_;
  std::optional<NavState> truth_, truth_end_;
  std::unordered_map<int, Eigen::Vector3d> true_landmarks_;
  std::optional<Eigen::Vector3d> frozen_p_;
  std::unordered_map<int, WaitingTrack> waiting_;  // by track id
  std::unordered_set<int> outlier_tracks_;  // failed their initialisation: their later pixels are rejected
  std::vector<PoseClone> clones_;
  int next_clone_id_ = 0;
};

}  // namespace obslam

#endif  // OBSLAM_SOLVER_ERROR_STATE_EKF_H_
