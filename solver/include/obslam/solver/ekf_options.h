#ifndef OBSLAM_SOLVER_EKF_OPTIONS_H_
#define OBSLAM_SOLVER_EKF_OPTIONS_H_

// Options of the error-state EKF (error_state_ekf.h), and the variants it
// names.

#include <optional>
#include <string>
#include <string_view>

#include "obslam/core/ins_error_model.h"
#include "obslam/solver/bias_mode.h"

namespace obslam {

// Where the filter's Jacobians (the transition and the measurement matrices)
// are evaluated.
enum class EkfVariant {
  kStandard,  // at the filter's current estimates (a real filter)
  kFej,       // first-estimates Jacobians re-anchored at every correction:
              // Jacobians at the current estimates, the covariance carried
              // through each correction so that the 4-dim unobservable
              // subspace stays unobservable; additive corrections
              // (error_state_ekf.h)
  kInvariant, // the same covariance, with the right-invariant EKF's
              // corrections by the group (Barrau & Bonnabel 2017): also
              // robust to large initial attitude errors (error_state_ekf.h)
  kTruth,     // at the true trajectory and map (the paper's covariance
              // simulation): covariances only, no estimate
};
std::string ToString(EkfVariant variant);
bool FromString(std::string_view text, EkfVariant* variant);

// How a landmark enters the state when it is first seen.
enum class LandmarkInitialization {
  kFirstObservation,  // m = p + C y from the first observation, with its
                      // covariance and correlation to the vehicle (the default)
  kAugmentedPrior,    // the paper's eq. 17: at the first observation's
                      // position, uncorrelated, with variance U_m
                      // (landmark_prior_var), then updated with that observation
};
std::string ToString(LandmarkInitialization init);
bool FromString(std::string_view text, LandmarkInitialization* init);

// How the observations of one camera epoch update the filter. Measured
// against each other by benchmarks/ekf_gating (README: "The EKF's update and
// gate").
enum class EkfUpdate {
  kSequential,  // one observation after the other, each gated on its own NIS
                // after the updates before it: the textbook EKF-SLAM update.
                // After one update at a badly linearised point (a large
                // attitude error) the covariance is already small, so the
                // next observations fail the gate and the filter starves.
  kStacked,     // all at once, gated afterwards (below); one linearisation
  kIterated,    // all at once, relinearised at the updated estimate until
                // the step settles (the iterated EKF, Bell & Cathey 1993:
                // Gauss-Newton on the epoch's MAP cost), gated afterwards
};
std::string ToString(EkfUpdate update);
bool FromString(std::string_view text, EkfUpdate* update);

// Whether the filter's start is aligned first: the tilt and velocity at the
// first camera epoch solved in closed form from the landmark observations
// (of pixel tracks, their stereo pairs; a single camera's tracks cannot be
// aligned, the filter warns and starts from the prior) and the IMU
// (inertial_alignment.h, the smoother's alignment), epoch by
// epoch until the tilt sigma is alignment_tilt_sigma_deg or
// alignment_window_s has passed, and fused with the prior; the filter then
// skips those observations (they are in its start) and predicts through
// them.
enum class StartAlignment {
  kAuto,  // for kStandard and kFej when the prior's attitude sigma exceeds
          // kAutoAlignAttitudeSigmaDeg and landmarks are estimated (their
          // additive corrections fail there; the invariant EKF's corrections
          // by the group, and surveyed landmarks, carry such errors; the
          // alignment costs the window's updates)
  kOn,
  kOff,
};
std::string ToString(StartAlignment alignment);
bool FromString(std::string_view text, StartAlignment* alignment);
// Above this attitude prior sigma an additive filter's first corrections
// leave their linear range on the paper's flight (README: its 17 deg prior
// loses the standard and FEJ filters in 17 and 20 of 20 runs, aligned in
// none; 1.8 deg loses none unaligned).
constexpr double kAutoAlignAttitudeSigmaDeg = 5.0;

// landmark_window_s of pixel tracks when none is given [s]: a track missing
// from 10 frames at 20 Hz has ended. The tracks waiting for a triangulation
// (error_state_ekf.h) are forgotten after it too.
constexpr double kPixelTrackWindowS = 0.5;

struct EkfOptions {
  EkfVariant variant = EkfVariant::kStandard;
  // IMU bias states (error_state_ekf.h); empty: bias_mode.h's rule (random
  // walk when dataset.yaml gives both random walks), like refine.
  std::optional<BiasMode> biases;
  LandmarkInitialization landmark_initialization = LandmarkInitialization::kFirstObservation;
  // U_m of kAugmentedPrior when dataset.yaml has no landmark_prior_var [m^2].
  double landmark_prior_var = 1e9;
  AttitudeSign sign = AttitudeSign::kConsistent;
  // kTruth only: freeze the geometry r = m - p at the start of segments of
  // this length [s], as the paper's PWCS model does (0: the true r(t)).
  double frozen_geometry_s = 0.0;
  EkfUpdate update = EkfUpdate::kIterated;
  int max_update_iterations = 10;  // kIterated
  // kIterated relinearises only when the cost after the first step exceeds
  // the step's quadratic prediction by more than this; the default is the
  // 0.95 quantile of chi2(1), a linearisation error the data can tell from
  // noise. Relinearising every epoch (-1) measured worse on the paper's
  // flight, whose bearing of a landmark almost below is far from linear (the
  // invariant EKF's Monte-Carlo velocity NEES 7.8 against 4.8), and better
  // as the smoother's initialisation with a constant bias there.
  double relinearization_cost = 3.84;
  // Observations whose NIS exceeds the chi-square quantile of this
  // probability (3 degrees of freedom) are rejected; 0 disables the gate.
  // kSequential: the innovation's NIS before the observation's update.
  // kStacked, kIterated: the NIS of each observation's residual after the
  // epoch's update, against its covariance R S^-1 R (the innovation's NIS
  // when the epoch has one observation); the worst one failing is left out
  // and the update repeated without it. A badly linearised prior then fails
  // nobody, an outlier still fails.
  double nis_gate_probability = 0.9999;
  // Marginalise a landmark out of the state once it has not been observed
  // for this long [s], keeping the state (and the O(n^2) update) to the
  // landmarks in view; 0 keeps every landmark (EKF-SLAM). A landmark seen
  // again after that enters the state anew. For pixel tracks 0 means
  // kPixelTrackWindowS: a frontend's track that ends does not come back.
  double landmark_window_s = 0.0;
  // Update at most this often [s]: epochs closer to the last update are
  // propagated through and their observations skipped (counted); 0 uses
  // every epoch. The smoother's initialisation uses it to bound the cost of
  // dense visual-inertial data (O(n^2) per update, n the state).
  double min_update_interval_s = 0.0;
  // Pixel tracks: a track enters the state once the depth sigma of its
  // triangulated point is at most this fraction of its depth
  // (error_state_ekf.h).
  double max_depth_sigma_ratio = 0.1;
  StartAlignment alignment = StartAlignment::kAuto;
  double alignment_window_s = 10.0;      // at most [s]
  double alignment_tilt_sigma_deg = 1.0;  // enough [deg]
};

}  // namespace obslam

#endif  // OBSLAM_SOLVER_EKF_OPTIONS_H_
