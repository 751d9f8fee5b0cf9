#ifndef OBSLAM_SOLVER_SRC_FILTER_ALIGNMENT_H_
#define OBSLAM_SOLVER_SRC_FILTER_ALIGNMENT_H_

// The EKF's start aligned with the landmark observations of its first
// seconds (ekf_options.h's StartAlignment):
//  1. the tilt and velocity at the first camera epoch r, in closed form from
//     the window's observations and the IMU deltas (inertial_alignment.h's
//     least squares in (a, b), with information H), the window growing
//     epoch by epoch until the tilt sigma is small enough; pixel tracks
//     enter as the body vectors of their stereo pairs (a track seen by two
//     cameras at one epoch, triangulated), so monocular tracks cannot align;
//  2. the start x at the first IMU sample t0 minimising
//     |f(x) - (a, b)|^2_H + |x0 (-) x|^2_{P0^-1} (the alignment's and the
//     prior's costs; f below) by Gauss-Newton from the aligned state, and
//     its covariance, the inverse of their summed information. Where the
//     alignment estimated the biases' corrections db too (pixel tracks, the
//     filter estimating biases), the start is (x, db), its first cost
//     |(f(x, db), db) - (a, b, db_hat)|^2_H with H the joint information,
//     and its covariance 15 x 15 with the cross terms between the biases
//     and the tilt: the biases start at their estimate, not at the prior's.
// The filter must not use the window's observations again. The covariance
// counts the IMU deltas' noise per observation, though it is correlated
// over the window: somewhat optimistic (README, "the aligned start").

#include <optional>
#include <set>
#include <string>

#include <Eigen/Core>

#include "inertial_alignment.h"
#include "obslam/core/dataset.h"
#include "obslam/core/imu_sample.h"
#include "obslam/core/nav_state.h"
#include "obslam/core/time.h"

namespace obslam::internal {

// Invariant: P0 is 9 x 9, of (dp, dv, psi), without `biases`, and 15 x 15,
// of (dp, dv, psi, d_ba, d_bg), with them.
struct FilterStart {
  NavState x0;
  std::optional<ImuBiases> biases;
  Eigen::MatrixXd P0;
  TimeNs window_end = 0;  // the observations up to here are in the start
  int observations = 0;   // relative positions: the window's; pixels: all up to window_end
  // Pixel tracks: those whose pixels up to window_end are in the start, and
  // those of the others that the alignment left out as mismatches or could
  // not triangulate.
  std::set<int> start_tracks;
  int mismatched_tracks = 0;
  int untriangulated_tracks = 0;
};

// The alignment's unknowns at r, f(x, db) = (C_r^T v_r, C_r^T g_n), of the
// start x at t0 and the bias corrections db, with C_r = C dR and
// v_r = v + g_n T + C dv (`to_r`: the deltas from t0 to r,
// WindowDeltas::Corrected at db), and J = df/d(dp, dv, psi, db) for
// x (+) dx = (p + dp, v + dv, Exp(-psi) C). With C^T = C_hat^T Exp(psi),
//   d(C_r^T v_r) = dR^T C^T (dv - [(v + g_n T) x] psi),
//   d(C_r^T g_n) = -dR^T C^T [g_n x] psi,
// and with dR (+) = dR Exp(phi), phi = J_R (db - db_lin), dv (+) = dv + J_v
// (db - db_lin) (the bias Jacobian about linearized_at),
//   d f_a / d db = [f_a x] Jr(phi) J_R + dR^T J_v,
//   d f_b / d db = [f_b x] Jr(phi) J_R   (Jr: SO(3)'s right Jacobian).
struct AlignmentUnknowns {
  Eigen::Matrix<double, 6, 1> ab;
  Eigen::Matrix<double, 6, 15> J;
};
AlignmentUnknowns AlignmentUnknownsAtR(const NavState& x, const WindowDeltas& to_r,
                                       const Eigen::Matrix<double, 6, 1>& db, const Eigen::Vector3d& g_n);

// Gauss-Newton on |f(x, db) - (a, b), db - db_hat|^2_H + |x0 (-) x|^2_{P0^-1}
// (f: AlignmentUnknownsAtR; H: aligned.information) from *start, the bias
// corrections db and their rows only where the alignment estimated them
// (*db: zero otherwise). The prior's velocity, with the aligned body
// velocity, is yaw information. Returns the information of (dp, dv, psi)
// or (dp, dv, psi, db) at the minimum.
Eigen::MatrixXd FuseWithPrior(const TiltVelocityAlignment& aligned, const WindowDeltas& to_r, const Eigen::Vector3d& g_n,
                              const NavState& x0, const Eigen::Matrix<double, 9, 9>& P0, NavState* start,
                              Eigen::Matrix<double, 6, 1>* db);

// The window ends at the first epoch where the alignment's tilt sigma is
// at most target_tilt_sigma [rad], or window_s after the first epoch. With
// `bias_prior` (the filter estimates biases), pixel tracks' alignment
// estimates the biases' corrections over the window too, with that prior,
// and the start holds them (`biases`); 3-vector observations take the
// biases at their initial estimate. nullopt, with the
// reason in `why`, when its observations do not determine the tilt.
std::optional<FilterStart> AlignFilterStart(const Dataset& dataset, const NavState& x0,
                                            const Eigen::Matrix<double, 9, 9>& P0, double window_s,
                                            double target_tilt_sigma, const std::optional<BiasPriorSpec>& bias_prior,
                                            std::string* why);

}  // namespace obslam::internal

#endif  // OBSLAM_SOLVER_SRC_FILTER_ALIGNMENT_H_
