#ifndef OBSLAM_REPORT_ESTIMATOR_SUMMARY_H_
#define OBSLAM_REPORT_ESTIMATOR_SUMMARY_H_

// summary.json of `obslam refine` and `obslam ekf`, as JSON: the estimators
// (solver/refine.h, solver/ekf_run.h) return plain result structs; their
// reports for the command line, the benchmarks and the Python module are
// built here, with their evaluation against the ground truth
// (truth_evaluation.h; empty without ground truth). The evaluation's note
// (the RMSE over part of the flight, or none) ends the warnings.
//
// refine's keys: estimator ("batch"), wall_time_s, converged, termination,
// iterations, initialization (none, filter or windows), initialization_note
// (what it did, or why the filter was not used; when it ran),
// initialization_iterations, initial_cost, final_cost, keyframes,
// keyframe_interval_s and frames_between_keyframes (smoother_options.h),
// frame_pose_noise {observations, median_share, largest_share} with frames
// (frame_pose_noise.h: the share of the camera's stated variance the IMU
// noise over the interval adds, which their factors leave out),
// landmarks, observations, dropped_observations, parameters, residuals, gauge, biases,
// linear_solver, covariance_gauge (and covariance_shift, covariance_note when
// marginal_covariance.h shifted; covariance_error when they failed), times_s
// {build, initialization, solve, evaluation, linear_solver, covariance}, and
// with ground truth rmse {samples, position_m, velocity_mps, attitude_deg,
// landmark_m, aligned_4dof} (aligned by position and yaw when the gauge is
// free) and rmse_note when the truth does not cover every keyframe (no rmse
// at all when it covers none), and warnings [...].
//
// ekf's keys (those of refine's where they apply): estimator ("ekf",
// "fej_ekf", "invariant_ekf" or "ekf_truth"), wall_time_s, variant,
// landmark_initialization, epochs, landmarks, observations (those used),
// updates, rejected, dropped_observations, skipped_observations, initialized,
// biases (none, constant or random_walk), update, alignment (null, or
// {window_s, observations, tilt_sigma_deg, mismatched_tracks} when the start
// was aligned: ekf_options.h's StartAlignment; observations: those in the
// start, not used again; mismatched_tracks: pixel tracks it left out), mean_nis (of the accepted observations, the statistic the gate
// tests: ekf_options.h's nis_gate_probability; 3 for a consistent filter),
// nis_gate, lost ({at_s, why} when filter_divergence.h judged the filter
// lost, else null), times_s {propagation, update}, rmse_note, warnings, and
// with ground truth rmse {samples, position_m, velocity_mps, attitude_deg,
// landmark_m}; with `obslam ekf --noise_from DIR` (added by the command),
// noise_from {summary, sigma_scale} (noise_scales.h). With biases estimated, final_biases {accel [m/s^2], gyro
// [rad/s], accel_sigma, gyro_sigma, and with groundtruth.csv's biases
// true_accel, true_gyro, error_sigmas (the six errors over their sigmas)}.

#include <nlohmann/json.hpp>

#include "obslam/core/trajectory_evaluation.h"
#include "obslam/solver/ekf_run.h"
#include "obslam/solver/refine.h"

namespace obslam {

nlohmann::ordered_json RefineSummaryJson(const RefineResult& r, const TruthEvaluation& truth);
nlohmann::ordered_json EkfSummaryJson(const EkfResult& r, const TruthEvaluation& truth);

}  // namespace obslam

#endif  // OBSLAM_REPORT_ESTIMATOR_SUMMARY_H_
