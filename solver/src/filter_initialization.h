#ifndef OBSLAM_SOLVER_SRC_FILTER_INITIALIZATION_H_
#define OBSLAM_SOLVER_SRC_FILTER_INITIALIZATION_H_

// The smoother's initial estimate from one forward pass of the invariant EKF
// (error_state_ekf.h; the FEJ EKF when the invariant one is not consistent)
// over the problem's dataset, with the problem's bias model or, when neither
// stays consistent with it, without bias states (the biases then start at
// dataset.yaml's estimate), with landmarks
// marginalised once out of view for a second (so the pass costs O(landmarks
// in view^2) per update: 0.15 s for 600 s and 1,000 landmarks): every
// keyframe takes the filter's estimate at its epoch, every landmark its last
// filtered estimate. The filtered trajectory jumps at each update (the IMU
// factors see those jumps: the initial cost is large) but is close to the
// smoothed one everywhere, where the INS prediction of the growing windows
// (batch_smoother.h) drifts: on the 1,200 s corridor flight the final solve
// then needs 29 iterations instead of 83 plus 38 initialising. When the
// smoother estimates biases, the pass starts with the tilt and velocity
// aligned with its first observations (filter_alignment.h), except for
// pixel tracks (measured: the aligned start slowed the solve, see
// ConsistentPass): there the pass takes the filter's own landmark window
// and relinearisation rule, on one track in k when
// they are dense (about 25 seen per epoch), and the caller triangulates all
// the tracks again from the filtered trajectory (EuRoC V1_02 stereo: 28 s
// instead of 43 s with 216 initialising iterations, the same optimum; with
// every 4th track the pass takes 0.6 s instead of 12 s). With bias states,
// a second pass starts from the first's last bias estimate and covariance
// and replaces it when it stays consistent: a weakly observed bias no longer
// wanders early in the pass and takes the attitude along (bias_observability,
// 300 runs: at most 6 iterations, against 26; EuRoC V1_02: +0.3 to 1 s of
// filtering, 0 to 2 iterations more).

#include <string>
#include <vector>

#include "obslam/solver/smoother_problem.h"

namespace obslam::internal {

// Used when the dataset has a prior on the first state, every keyframe after
// the first is a camera epoch and one of the filters stays consistent (its
// gate rejects at most 5 % of the observations and its mean NIS is below 10).
// Returns false, changing nothing, otherwise, with the reasons in `note`.
// `warnings` receives what the caller should report: with biases estimated, a
// start that could not be aligned.
bool InitializeFromFilter(SmootherProblem* problem, std::string* note, std::vector<std::string>* warnings);

// The dataset with the observations and pixels of every stride-th landmark or
// pixel track (by id: those whose id is a multiple of stride >= 1) and of
// every surveyed landmark, which the pass always keeps: they hold its gauge.
Dataset WithEveryKthTrack(const Dataset& d, int stride);

}  // namespace obslam::internal

#endif  // OBSLAM_SOLVER_SRC_FILTER_INITIALIZATION_H_
