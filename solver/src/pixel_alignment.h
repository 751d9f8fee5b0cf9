#ifndef OBSLAM_SOLVER_SRC_PIXEL_ALIGNMENT_H_
#define OBSLAM_SOLVER_SRC_PIXEL_ALIGNMENT_H_

// The tilt and velocity at the first camera epoch r from the pixel tracks of
// the first seconds (filter_alignment.h's step 1 for pixel tracks), in two
// steps:
//  1. the window, and a first estimate, from the stereo points: each track
//     seen by two cameras at one epoch is a body vector, its triangulation
//     (triangulation.h, in the body frame: centres r_b, rays C_bc ray_c;
//     left out when a ray misses the point by more than kMaxStereoSigmas
//     sigma) with the covariance of the rays' angular noise sigma (the
//     pixel noise over the focal length),
//       S = (sum_i P_i / (sigma_i d_i)^2)^-1,  P_i = I - u_i u_i^T,
//     d_i the range from camera i. A far point's stereo depth is not
//     Gaussian, so this estimate is biased (measured on the swerving flight:
//     0.4-1.3 deg off at a sigma of 0.1-0.45 deg);
//  2. Gauss-Newton on the angular residuals of every ray in the window
//     (RefineOnBearings, pixel_alignment.cc), which is not (0.007-0.26 deg,
//     NEES 5.7 in 5 dof over 10 draws). When the filter estimates biases it
//     estimates their corrections too, with |b| = g as a measurement (the
//     accelerometer bias trades off against b), the deltas integrated again
//     at each iterate's biases: with biases of 2 deg/s the gyro bias to
//     0.04 deg/s, tilt errors of 0.4-1.5 deg and a NEES of 5.4 (the first-
//     order correction about the initial biases: 103; bias-blind: 9,400);
//     with other biases or pixel noise 11-21 (README: open).
// Where step 1 never reaches the target sigma (the deltas at the initial
// biases drift from the rays), step 2 runs on the window of its best.
// Monocular tracks have no step 1, and over a window this short their
// bearings fix the metric scale, and with it the tilt along the
// acceleration, only through the accelerometer's excitation (none at
// constant specific force and attitude): they are not aligned.

#include <cstddef>
#include <optional>
#include <set>
#include <string>

#include "inertial_alignment.h"
#include "obslam/core/dataset.h"
#include "obslam/core/nav_state.h"
#include "obslam/core/scenario.h"
#include "obslam/core/time.h"

namespace obslam::internal {

// The window the alignment took: the pixels up to `until`, of which those of
// `start_tracks` are in the start; not the tracks step 2 left out as
// mismatches, nor those that do not triangulate in the window (one view, or
// too little parallax in it).
struct PixelWindow {
  int pixels = 0;
  TimeNs until = 0;
  std::set<int> start_tracks;
  int mismatched_tracks = 0;
  int untriangulated_tracks = 0;
};

// The alignment at r = the time of pixel observation `first`, from the
// epochs up to `window_end`: step 1 stops at the first epoch whose tilt sigma
// is at most target_tilt_sigma [rad], step 2 refines it, and with
// `bias_prior` estimates the biases' corrections (d_ba, d_bg) over the window
// as well (the deltas' bias Jacobians about each iterate's), with that
// prior.
// nullopt, with the reason in `why`, when the stereo points do not determine
// the gravity seen in the body or step 2 fails.
std::optional<TiltVelocityAlignment> AlignWithPixelTracks(const Dataset& dataset, std::size_t first,
                                                          const NavState& x_r, TimeNs window_end,
                                                          double target_tilt_sigma,
                                                          const std::optional<BiasPriorSpec>& bias_prior,
                                                          PixelWindow* window, std::string* why);

}  // namespace obslam::internal

#endif  // OBSLAM_SOLVER_SRC_PIXEL_ALIGNMENT_H_
