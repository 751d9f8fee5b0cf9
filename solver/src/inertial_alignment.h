#ifndef OBSLAM_SOLVER_SRC_INERTIAL_ALIGNMENT_H_
#define OBSLAM_SOLVER_SRC_INERTIAL_ALIGNMENT_H_

// Closed-form alignment of the first keyframe's tilt and velocity with the
// landmark observations, before any iteration.
//
// A landmark seen at the reference keyframe r and at keyframe k (body vectors
// y_r, y_k) satisfies C_r y_r + p_r = C_k y_k + p_k. With the IMU's deltas
// from r to k (C_k = C_r dR, p_k = p_r + v_r T + g_n T^2/2 + C_r dp):
//   y_r - dR y_k - dp = (C_r^T v_r) T + (C_r^T g_n) T^2 / 2,
// linear in a = C_r^T v_r and b = C_r^T g_n (the gravity seen in the body),
// solved in least squares (weighted by the observation noise) over every
// such pair in the first seconds. The
// reference attitude is then the smallest rotation of its estimate that maps
// b onto g_n (yaw, unobservable, is kept), and v_r = C_r a. This is what lets
// the smoother start from a prior 17 degrees off in tilt (the paper's P0): the
// IMU factors are so stiff that a tilt error that large is far outside the
// region where Gauss-Newton converges quickly.

#include "obslam/solver/smoother_problem.h"

namespace obslam::internal {

// Aligns keyframe 0 using the observations within `window_s` of the start,
// then predicts every later keyframe with the IMU. Returns false (changing
// nothing) when the observations do not determine b (fewer than three
// distinct times, or |b| not within 20 % of g).
bool AlignWithLandmarks(SmootherProblem* problem, double window_s);

}  // namespace obslam::internal

#endif  // OBSLAM_SOLVER_SRC_INERTIAL_ALIGNMENT_H_
