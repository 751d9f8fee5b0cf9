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
// until it settles. The Joseph form at the last linearisation,
//   P <- (I - K H) P (I - K H)^T + K R K^T
//      = P - K H P - P H^T K^T + K S K^T     (the same for any K; O(n^2)),
// is symmetrised after each epoch; then dx is injected (p += dp, v += dv,
// C <- Exp(-psi) C, b += db, m += dm; kInvariant: below). The gate is
// EkfOptions::nis_gate_probability's.
//
// kFej keeps the 4 unobservable directions of the true system (translation,
// and yaw N = [u x p; u x v; -u; u x m_first], u up) unobservable, as
// first-estimates Jacobians do (Huang, Mourikis, Roumeliotis, IJRR 2010),
// but only where they must:
//  - the transition of an epoch starts at the vehicle's prediction x_{k|k-1}:
//    after the epoch's updates P <- T P T^T with T = [I 0 [dp x]; 0 I [dv x];
//    0 0 I] (dp, dv the epoch's correction), since the transition from
//    x_{k|k-1} equals the one along the nominal from x_{k|k} times T; then
//    Phi N(x_{k|k-1}) = N(x_{k+1|k});
//  - H is evaluated at the current estimates except its yaw column,
//    A (u x (m_first - p_{k|k-1})), A = H_landmark: the one column that makes
//    H N = 0 (the observability constraint of Huang et al. 2010's OC-EKF).
//    Changing H least in norm instead (over dp, psi, dm) moves the change
//    into the landmark columns, which near nadir wrecks the bearing model
//    (measured: covariances 30-250 times the smoother's).
// Taking H at the first estimates, as FEJ proper does, fails on the paper's
// scenario: the landmark lies almost below the aircraft, so the bearing's
// Jacobian turns with cm-level horizontal changes, while the first estimate
// (from a 5 m range) is off by decimetres to metres — the filter
// diverges (mean NIS ~1e16 over 100 s). Even this form stays sensitive to
// the first estimate: the yaw uncertainty times the first estimate's error,
// over the horizontal range, biases the predicted bearing (measured: 9 mrad
// against a 2 mrad sigma in one of 50 Monte-Carlo runs, which the NIS gate
// then starves).
//
// kInvariant takes every Jacobian at the current estimates, like the
// standard EKF, but corrects the estimate and carries the covariance as the
// right-invariant EKF does (Barrau & Bonnabel, IEEE TAC 2017; Brossard et
// al. 2019 for SLAM). Its error xi = T(x) dx,
//   xi_theta = -psi,  xi_a = da - [a x] psi  (a = v, p, m_l),
// makes the gauge directions constant (xi_theta = u for yaw, xi_p = xi_m = t
// for translation) and the transition and H of any estimate annihilate or
// preserve them. The correction is the group's: with R = Exp(xi_theta),
//   C+ = R C,  a+ = R a + J_l(xi_theta) xi_a,
// and P of xi is kept, i.e. in dx coordinates P <- T P T^T with
// T = T(x+)^-1 T(x) = I + [(a+ - a) x] in the (a, psi) blocks. Since
// T N(x) = N(x+), the information along the gauge directions stays zero.
// The standard EKF, whose Jacobians follow the changing estimates without
// this reset, gains spurious yaw information (DESIGN.md).

#include <optional>
#include <unordered_map>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "obslam/core/camera_model.h"
#include "obslam/core/dataset.h"
#include "obslam/core/ins_bias_error_model.h"
#include "obslam/core/observation.h"
#include "obslam/solver/ekf_options.h"

namespace obslam {

class ErrorStateEkf {
 public:
  // The filter at time t0 with the state x0 and covariance P0 of (dp, dv,
  // psi); estimated biases start at dataset.yaml's `biases` with its
  // bias_prior variances, uncorrelated. options.biases is taken as it is
  // (RunEkf resolves auto_biases first).
  ErrorStateEkf(const DatasetConfig& config, const EkfOptions& options, TimeNs t0, const NavState& x0,
                const Eigen::Matrix<double, 9, 9>& P0);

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
    double nis_sum = 0.0;  // over the accepted updates
  };
  // Processes the observations of one camera epoch (all at t()).
  EpochStats Update(const std::vector<Observation>& observations);

  TimeNs t() const { return t_; }
  // The NIS gate (chi-square quantile, 3 dof); +inf when off.
  double gate() const { return gate_; }
  const NavState& state() const { return x_; }
  // The bias estimates (dataset.yaml's, constant, when not estimated).
  const ImuBiases& biases() const { return b_; }
  bool estimates_biases() const { return vehicle_dim_ == kBiasedVehicleErrorDim; }
  // 9, or 15 with biases.
  int vehicle_dim() const { return vehicle_dim_; }
  // The full covariance, (dp, dv, psi, [db_a, db_g,] dm_1, ...) in the order
  // landmarks were added.
  const Eigen::MatrixXd& covariance() const { return P_; }
  int num_landmarks() const { return static_cast<int>(ids_.size()); }
  int landmark_id(int slot) const { return ids_[static_cast<std::size_t>(slot)]; }
  Eigen::Vector3d landmark(int slot) const { return m_[static_cast<std::size_t>(slot)]; }
  // Slot of landmark `id`, -1 if not in the state.
  int SlotOf(int id) const;
  // First row and column of landmark `slot` in covariance().
  int LandmarkOffset(int slot) const { return vehicle_dim_ + 3 * slot; }

  // Marginalises landmark `slot` out of the state (deletes its rows and
  // columns: the marginal of the others is unchanged), returning its last
  // estimate and covariance. Later slots move down by one.
  struct RetiredLandmark {
    int id = 0;
    Eigen::Vector3d m_n = Eigen::Vector3d::Zero();
    Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  };
  RetiredLandmark Marginalize(int slot);

 private:
  // What the filter estimates besides P.
  struct Estimate {
    NavState x;
    ImuBiases b;
    std::vector<Eigen::Vector3d> m;  // by slot
  };
  // One observation of an epoch: of landmark `slot`, or of the surveyed
  // landmark m_known (slot -1).
  struct EpochObservation {
    int slot = -1;
    Eigen::Vector3d z = Eigen::Vector3d::Zero();
    Eigen::Vector3d m_known = Eigen::Vector3d::Zero();
  };
  struct NullReference {
    Eigen::Vector3d p_n;  // the vehicle's prediction
    Eigen::Vector3d m_n;  // the landmark's first estimate
  };
  struct Linearization {
    Eigen::Vector3d p_n;
    Eigen::Matrix3d C_nb;
    Eigen::Vector3d m_n;
    // kFej: where the gauge directions H must annihilate are taken.
    std::optional<NullReference> null_reference;
  };
  // The variant's linearisation point for observation `o` at the estimate
  // `at` (kTruth: at the truth).
  Linearization LinearizationFor(const EpochObservation& o, const NavState& epoch_prior, const Estimate& at) const;
  // H at `lin` (kFej: its yaw column from the null reference); false where
  // the sensor model has no Jacobian.
  bool JacobianAt(const Linearization& lin, MeasurementJacobian* H) const;
  // z - h at the estimate `at`.
  Eigen::Vector3d Residual(const EpochObservation& o, const Estimate& at) const;
  void AddLandmark(int id, const Eigen::Vector3d& y_measured_b, const NavState& epoch_prior);
  void UpdateOne(const EpochObservation& o, const NavState& epoch_prior, EpochStats* stats);
  // The stacked observations linearised at `at`, the iterate dx from the
  // prediction: P H^T, S = H P H^T + R, r = z - h(at), H dx, and
  // w = S^-1 (r + H dx), so that the next iterate is P H^T w.
  struct EpochLinearization {
    Eigen::MatrixXd PHt, S;
    Eigen::LDLT<Eigen::MatrixXd> S_ldlt;
    Eigen::VectorXd r, Hdx, w;
  };
  // False, with the observation in `unusable`, where the sensor model has
  // no Jacobian.
  bool Linearize(const std::vector<EpochObservation>& observations, const NavState& epoch_prior, const Estimate& at,
                 const Eigen::VectorXd& dx, EpochLinearization* lin, std::size_t* unusable) const;
  // The epoch's MAP cost at `at`, reached by lin's step.
  double MapCost(const std::vector<EpochObservation>& observations, const Estimate& at,
                 const EpochLinearization& lin) const;
  // Per observation, the NIS of its residual after lin's step (what the gate
  // tests, EkfOptions::nis_gate_probability, and what mean_nis averages).
  Eigen::VectorXd ResidualNis(const EpochLinearization& lin) const;
  void UpdateStacked(std::vector<EpochObservation> observations, const NavState& epoch_prior, EpochStats* stats);
  Estimate Current() const { return {x_, b_, m_}; }
  // The estimate moved by dx: with `group`, the right-invariant error's
  // retraction (header comment), else the error state's (p + dp, ...,
  // Exp(-psi) C).
  Estimate Retracted(const Eigen::VectorXd& dx, bool group) const;
  bool GroupRetraction() const { return options_.variant == EkfVariant::kInvariant; }
  // Moves the estimate to `next`; kInvariant also carries P through the
  // reset T = T(next)^-1 T(current) (which maps N(current) to N(next) for any
  // next).
  void MoveTo(Estimate next);

  DatasetConfig config_;
  EkfOptions options_;
  Eigen::Vector3d g_n_;
  Eigen::Matrix3d R_;  // measurement covariance
  double gate_ = 0.0;  // NIS threshold, +inf when off
  int vehicle_dim_ = kVehicleErrorDim;
  TimeNs t_ = 0;
  NavState x_;
  ImuBiases b_;
  Eigen::MatrixXd P_;
  std::vector<int> ids_;
  std::vector<Eigen::Vector3d> m_, m_first_;
  std::unordered_map<int, int> slot_of_;
  std::unordered_map<int, Eigen::Vector3d> known_landmarks_;
  std::optional<NavState> truth_, truth_end_;
  std::unordered_map<int, Eigen::Vector3d> true_landmarks_;
  std::optional<Eigen::Vector3d> frozen_p_;
};

}  // namespace obslam

#endif  // OBSLAM_SOLVER_ERROR_STATE_EKF_H_
