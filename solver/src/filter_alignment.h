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
//     its covariance, the inverse of their summed information.
// The filter must not use the window's observations again. The covariance
// counts the IMU deltas' noise per observation, though it is correlated
// over the window: somewhat optimistic (README, "the aligned start").

#include <optional>
#include <string>

#include <Eigen/Core>

#include "obslam/core/dataset.h"
#include "obslam/core/nav_state.h"
#include "obslam/core/time.h"

namespace obslam::internal {

struct FilterStart {
  NavState x0;
  Eigen::Matrix<double, 9, 9> P0;
  TimeNs window_end = 0;  // the observations up to here are in the start
  int observations = 0;   // the alignment used (all of the window's)
  int mismatched_tracks = 0;  // pixel tracks of the window it left out
};

// The window ends at the first epoch where the alignment's tilt sigma is
// at most target_tilt_sigma [rad], or window_s after the first epoch. With
// `bias_prior` (the filter estimates biases), pixel tracks' alignment
// estimates the biases' corrections over the window too, with that prior,
// and the tilt's covariance counts them (pixel_alignment.h); 3-vector
// observations take the biases at their initial estimate. nullopt, with the
// reason in `why`, when its observations do not determine the tilt.
std::optional<FilterStart> AlignFilterStart(const Dataset& dataset, const NavState& x0,
                                            const Eigen::Matrix<double, 9, 9>& P0, double window_s,
                                            double target_tilt_sigma, const std::optional<BiasPriorSpec>& bias_prior,
                                            std::string* why);

}  // namespace obslam::internal

#endif  // OBSLAM_SOLVER_SRC_FILTER_ALIGNMENT_H_
