#include "commands.h"

#include <iostream>

namespace obslam::apps {

const std::vector<Command>& Commands() {
  static const std::vector<Command> kCommands = {
      {"observability", "PWCS and time-varying observability analysis of a scenario",
       "obslam observability --scenario FILE [--format text|json]",
       "Builds the paper's PWCS local and total observability matrices (r frozen per\n"
       "segment) and the time-varying TOM along the true trajectory, computes their\n"
       "numerical rank and null space (column-scaled SVD, or with the landmarks\n"
       "eliminated for large problems), names the null space in gauge directions\n"
       "(translation_x/y/z, yaw, roll, pitch, landmark_<id>) and the observable modes,\n"
       "and says where the two analyses disagree. FILE is a scenario YAML file or a\n"
       "built-in name (paper-case-1 ... paper-case-4, paper-section-6).",
       {"scenario", "format", "sign", "transition", "method", "rank_tol"}, &RunObservability},
      {"simulate", "simulate a dataset folder (IMU, landmark observations, ground truth) from a scenario",
       "obslam simulate --scenario FILE --out DIR [--seed N] [--exact_initial]",
       "Simulates the scenario's flight and writes a dataset folder DIR:\n"
       "  dataset.yaml      gravity, IMU and camera noise, prior, initial state estimate\n"
       "  imu.csv           EuRoC ASL format, body frame, sample k = mean over [t_k, t_k+1)\n"
       "  observations.csv  landmark measurements in time order\n"
       "  groundtruth.tum   true poses (TUM: t x y z qx qy qz qw), at every IMU sample\n"
       "  groundtruth.csv   true states with velocity and biases (EuRoC ground-truth format)\n"
       "  landmarks.csv     true landmarks\n"
       "Noise values of 0 give exact data; the same seed gives the same files. With a\n"
       "`euroc` trajectory and an `imu` file, imu.csv is the real log (real IMU,\n"
       "simulated landmarks). DIR is replaced as a whole, and only if it is empty or a\n"
       "dataset folder; nothing is left half-written.",
       {"scenario", "out", "seed", "exact_initial", "quiet"}, &RunSimulate},
      {"refine", "batch smoother: refine the trajectory and map of a dataset (Ceres)",
       "obslam refine --dataset DIR --out DIR [--gauge prior|fixed|free]",
       "Estimates the nav state (position, velocity, attitude) at every camera epoch,\n"
       "the IMU biases and the landmarks of the dataset by batch least squares over the\n"
       "whole flight (preintegrated IMU factors, landmark factors, priors), with their\n"
       "marginal covariances, and writes DIR:\n"
       "  trajectory.tum      estimated poses (TUM)\n"
       "  landmarks.csv       estimated landmarks\n"
       "  std_over_time.csv   standard deviations of dp, dv, psi per keyframe\n"
       "  landmarks_std.csv   standard deviations of the landmarks\n"
       "  summary.json        iterations, cost, termination, times, RMSE against the\n"
       "                      ground truth when the dataset has it\n"
       "A solve that fails or does not converge exits with status 1 and writes nothing.",
       {"dataset", "out", "gauge", "biases", "linear_solver", "robust_loss", "landmark_prior", "max_iterations",
        "covariance", "quiet"},
       &RunRefine},
      {"ekf", "error-state EKF over a dataset (standard, first-estimates Jacobians, or covariance simulation)",
       "obslam ekf --dataset DIR --out DIR [--variant standard|fej|truth]",
       "Runs the error-state EKF of the strapdown INS and the landmarks over the\n"
       "dataset: propagation at every IMU sample, updates at every camera epoch\n"
       "(Joseph form, NIS gate), landmarks added when first seen. Writes DIR with the\n"
       "files of `obslam refine` (trajectory.tum, landmarks.csv, std_over_time.csv,\n"
       "landmarks_std.csv, summary.json), one state per camera epoch: the filter's\n"
       "estimate after the epoch's update, so std_over_time.csv holds the filtered,\n"
       "not smoothed, uncertainty. The variant truth linearises about the dataset's\n"
       "ground truth (the paper's covariance simulation): its covariances are those\n"
       "of the paper's Figs. 3-9 and its trajectory is the truth. The filter needs\n"
       "dataset.yaml's prior on the first state and does not estimate IMU biases\n"
       "(dataset.yaml's biases are removed).",
       {"dataset", "out", "variant", "landmark_init", "nis_gate", "sign", "frozen_geometry_s", "quiet"},
       &RunEkf},
      {"gauge", "null space of the stacked Jacobian, its match with the TOM, and the gauge table",
       "obslam gauge --dataset DIR [--gauge prior|fixed|free] [--format text|json]",
       "Builds the smoother's problem for the dataset (with the same flags as refine),\n"
       "solves it (--at solution, the default) or keeps the INS initial estimate\n"
       "(--at initial), and at that linearisation point:\n"
       "  - computes the null space of the stacked Jacobian of the measurements, and\n"
       "    of the problem as posed (column-scaled; dense SVD for small problems,\n"
       "    SuiteSparseQR shifted subspace iteration for large ones), each null vector\n"
       "    verified by |J n| / |J|;\n"
       "  - restricts it to (first state, landmarks) and compares it with the null\n"
       "    space of the time-varying TOM at the same estimate and keyframe times, of\n"
       "    the paper's PWCS TOM of the estimate (--pwcs_segment_s), and of the\n"
       "    paper's linear error-state batch problem;\n"
       "  - names every null direction (translation_x/y/z, yaw, roll, pitch,\n"
       "    landmark_<id>) and says, for each gauge, whether it is free, fixed (by the\n"
       "    data, the held first position and yaw, the first-state prior, position\n"
       "    fixes, surveyed landmarks, landmark priors) or weakly_fixed (the implied\n"
       "    standard deviation exceeds 1 km or 1 rad), and in which gauge the\n"
       "    covariances of `obslam refine` are expressed.",
       {"dataset", "gauge", "biases", "linear_solver", "robust_loss", "landmark_prior", "max_iterations", "at",
        "format", "pwcs_segment_s", "null_space", "rank_tol", "quiet"},
       &RunGauge},
      {"demo", "the paper's scenarios end to end (observability for now)",
       "obslam demo [--out DIR]",
       "Runs the observability analysis of the paper's Table-1 cases and Section-6\n"
       "scenario, prints a summary table and writes per-scenario reports (text and\n"
       "JSON) and summary.json into DIR (default ./obslam-demo).",
       {"out", "quiet"}, &RunDemo},
  };
  return kCommands;
}

int Fail(const std::string& message) {
  std::cerr << "obslam: " << message << "\n";
  return 1;
}

int UsageError(const std::string& message) {
  std::cerr << "obslam: " << message << "\n(see 'obslam help')\n";
  return 2;
}

}  // namespace obslam::apps
