#ifndef OBSLAM_SOLVER_SRC_INERTIAL_ALIGNMENT_H_
#define OBSLAM_SOLVER_SRC_INERTIAL_ALIGNMENT_H_

// Closed-form alignment of the tilt and velocity at a reference time r with
// the landmark observations of the first seconds, for the smoother's first
// keyframe and the EKF's start.
//
// A landmark seen at r and at a later time k (body vectors y_r, y_k)
// satisfies C_r y_r + p_r = C_k y_k + p_k. With the IMU's deltas from r to k
// (C_k = C_r dR, p_k = p_r + v_r T + g_n T^2/2 + C_r dp), each observation
// k of landmark l, at m_l in the body frame of r, gives
//   m_l - a T - b T^2 / 2 = dR y_k + dp + noise (covariance dR S_k dR^T,
//   plus the deltas' own, -dR [y_k x] d_theta + d_p, when given),
// linear in a = C_r^T v_r, b = C_r^T g_n (the gravity seen in the body) and
// m_l. Least squares over every observation in the window, each m_l
// eliminated (Schur complement per landmark), so that every observation's
// noise counts once (the deltas' errors, correlated over the window, are
// counted per observation: the window must stay short).
//
// Other observations enter through the same form with a weight of their
// own (AddRows): a pixel's ray linearised at an estimate gives a rank-2
// weight across the ray (pixel_alignment.cc's Gauss-Newton on the angular
// residuals), and m is then determined only by rays that are not parallel.
//
// The reference attitude is then the smallest rotation of its estimate that
// maps b onto g_n (yaw, unobservable, is kept), and v_r = C_r a. This is
// what lets the estimators start from a prior 17 degrees off in tilt (the
// paper's P0): the smoother's IMU factors are so stiff that a tilt error
// that large is far outside the region where Gauss-Newton converges
// quickly, and an EKF's additive corrections of it claim tilt information
// the data do not hold (README).

#include <map>
#include <optional>
#include <set>
#include <vector>

#include <Eigen/Core>

#include "obslam/core/dataset.h"
#include "obslam/core/nav_state.h"
#include "obslam/core/time.h"
#include "obslam/solver/imu_preintegration.h"
#include "obslam/solver/smoother_problem.h"

namespace obslam::internal {

// The sigma [m/s^2] of |b| = g when the bias corrections are estimated.
constexpr double kGravityMagnitudeSigma = 1e-3;

// IMU deltas from r, composed over consecutive preintegrations.
struct ImuDeltas {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  double T = 0.0;
  void Append(const ImuPreintegration& pre, const ImuBiases& b);
  // The state after the deltas from x_i, and before them from x_j (gravity
  // g_n): C_j = C_i R, v_j = v_i + g_n T + C_i v,
  // p_j = p_i + v_i T + g_n T^2 / 2 + C_i p.
  NavState Predict(const NavState& x_i, const Eigen::Vector3d& g_n) const;
  NavState PredictBackward(const NavState& x_j, const Eigen::Vector3d& g_n) const;
};

// The aligned attitude and velocity at r, the solution (a, b), the bias
// corrections (d_ba, d_bg) to the deltas' biases (zero unless estimated),
// the information of the unknowns solved for, (a, b) or (a, b, d_ba, d_bg)
// (6 x 6 or 12 x 12; the bias prior and |b| = g included), and the tilt's
// standard deviation [rad] (the largest, of b's direction, the bias
// corrections marginalised).
struct TiltVelocityAlignment {
  NavState x_r;
  Eigen::Matrix<double, 6, 1> ab;
  Eigen::Matrix<double, 6, 1> bias_correction = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::MatrixXd information;
  double tilt_sigma = 0.0;
  bool estimates_biases() const { return information.rows() == 12; }
};

// The least squares in (a, b), accumulated observation by observation.
class TiltVelocityLeastSquares {
 public:
  // Observation y_b (covariance S) of `landmark` at deltas `from_r` from r,
  // whose errors (d_theta, d_v, d_p) have covariance `deltas_covariance`.
  void Add(int landmark, const ImuDeltas& from_r, const Eigen::Vector3d& y_b, const Eigen::Matrix3d& covariance,
           const Matrix9d& deltas_covariance = Matrix9d::Zero());
  // The cost |m - [T I, T^2/2 I] theta - K db - s|^2_W of `landmark` at
  // time T from r, W symmetric positive semi-definite (a linearisation in
  // Add's form with a weight of the caller's), K = ds / d(d_ba, d_bg) the
  // bias corrections' part (used once SetBiasPrior is called).
  void AddRows(int landmark, double T, const Eigen::Matrix3d& W, const Eigen::Vector3d& s,
               const Eigen::Matrix<double, 3, 6>& K = Eigen::Matrix<double, 3, 6>::Zero()) {
    Accumulate(landmark, T, W, s, K);
  }
  // Estimates the bias corrections too, with this prior information on
  // them (mean zero), and |b| = g as a measurement; else they are zero.
  void SetBiasPrior(const Eigen::Matrix<double, 6, 6>& information) { bias_information_ = information; }
  // d s_k / d(d_theta, d_v, d_p) for the body vector y_b at k (the deltas'
  // errors in the frame of r).
  static Eigen::Matrix<double, 3, 9> DeltasJacobian(const ImuDeltas& from_r, const Eigen::Vector3d& y_b);
  // Aligns x_r (its position is kept); nullopt when the observations do not
  // determine b (landmarks seen twice or more, along rays not all parallel,
  // at fewer than three distinct times, a singular information, or |b| not
  // within 20 % of g).
  std::optional<TiltVelocityAlignment> Solve(const NavState& x_r, double gravity) const;

 private:
  // Unknowns (a, b, d_ba, d_bg).
  using Vector12 = Eigen::Matrix<double, 12, 1>;
  using Matrix12 = Eigen::Matrix<double, 12, 12>;
  // Sums over one landmark's observations k of W_k, W_k A_k, A_k^T W_k A_k,
  // W_k s_k and A_k^T W_k s_k (above), with A_k = [T I, T^2/2 I, K_k].
  struct Sums {
    Eigen::Matrix3d W = Eigen::Matrix3d::Zero();
    Eigen::Matrix<double, 3, 12> WA = Eigen::Matrix<double, 3, 12>::Zero();
    Matrix12 AWA = Matrix12::Zero();
    Eigen::Vector3d Ws = Eigen::Vector3d::Zero();
    Vector12 AWs = Vector12::Zero();
    std::set<double> times;
    bool has_vector = false;  // an Add, whose W is full rank
    // Whether m is determined: seen at two times or more, and without a
    // vector W's smallest eigenvalue at least 1e-8 of its largest (two rays
    // at angle t: about t^2 / 4, so t of at least 0.01 deg).
    bool Determined() const;
  };
  Sums& Accumulate(int landmark, double T, const Eigen::Matrix3d& W, const Eigen::Vector3d& s,
                   const Eigen::Matrix<double, 3, 6>& K);
  std::map<int, Sums> landmarks_;
  std::optional<Eigen::Matrix<double, 6, 6>> bias_information_;
};

// The biases b corrected by db = (d_ba, d_bg).
ImuBiases CorrectedBiases(const ImuBiases& b, const Eigen::Matrix<double, 6, 1>& db);

// The IMU deltas from t_r to t_k of the dataset's log at its initial biases
// corrected by `linearized_at` = (d_ba, d_bg), the covariance of their errors
// (d_theta, d_v, d_p), and their Jacobian in the biases (d_ba, d_bg)
// (imu_preintegration.h; all zero when t_k <= t_r). Invariant: the deltas
// are one preintegration from r (R starts at I), so that the Jacobian
// applies to them directly.
struct WindowDeltas {
  ImuDeltas deltas;
  Matrix9d covariance = Matrix9d::Zero();
  Eigen::Matrix<double, 9, 6> bias_jacobian = Eigen::Matrix<double, 9, 6>::Zero();
  Eigen::Matrix<double, 6, 1> linearized_at = Eigen::Matrix<double, 6, 1>::Zero();
  // The deltas at biases corrected by db, to first order about
  // linearized_at. The first order does not carry far: a gyro bias 2 deg/s
  // from linearized_at over 2-5 s left the aligned tilt 3-8 sigma off
  // (integrate again at the estimate instead, DeltasOver).
  ImuDeltas Corrected(const Eigen::Matrix<double, 6, 1>& db) const;
};
// The deltas from t_r to later and later times, at the initial biases
// corrected by db: one preintegration, extended, equal to a fresh one from
// t_r to each time (ImuPreintegration::Between). Invariant: it has
// integrated up to t_, the later of t_r and the last sample at or before the
// latest time asked for; each answer extends a copy from there, so that no
// sample is cut in two (each piece would have its own per-sample noise).
class WindowIntegrator {
 public:
  WindowIntegrator(const Dataset& dataset, TimeNs t_r,
                   const Eigen::Matrix<double, 6, 1>& db = Eigen::Matrix<double, 6, 1>::Zero());
  WindowIntegrator(const Dataset&& dataset, TimeNs t_r, const Eigen::Matrix<double, 6, 1>& db) = delete;
  // Requires t_k at or after the previous call's, within the IMU log.
  WindowDeltas To(TimeNs t_k);

 private:
  const Dataset& dataset_;
  Eigen::Matrix<double, 6, 1> db_;
  ImuBiases b_;
  ImuPreintegration pre_;
  TimeNs t_r_, t_, latest_;
  std::size_t sample_ = 0;  // at or before t_
};
// The deltas from t_r to each of `times` (ascending).
std::vector<WindowDeltas> DeltasOver(const Dataset& dataset, TimeNs t_r, const std::vector<TimeNs>& times,
                                     const Eigen::Matrix<double, 6, 1>& db);
inline WindowDeltas DeltasFrom(const Dataset& dataset, TimeNs t_r, TimeNs t_k) {
  return WindowIntegrator(dataset, t_r).To(t_k);
}

// Aligns keyframe 0 using the observations within `window_s` of the start,
// then predicts every later keyframe with the IMU. Returns false (changing
// nothing) when the observations do not determine b.
bool AlignWithLandmarks(SmootherProblem* problem, double window_s);

}  // namespace obslam::internal

#endif  // OBSLAM_SOLVER_SRC_INERTIAL_ALIGNMENT_H_
