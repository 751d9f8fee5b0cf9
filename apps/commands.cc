#include "commands.h"

#include <iostream>

#include "flags.h"
#include "obslam/core/dataset_io.h"
#include "obslam/core/message_text.h"

namespace obslam::apps {

const std::vector<Command>& Commands() {
  static const std::vector<Command> kCommands = {
      {"observability", "PWCS and time-varying observability analysis of a scenario or a recorded flight",
       "obslam observability (--scenario FILE | --dataset DIR) [--format text|json] [--over_time DIR] [--biases constant]",
       "Builds the paper's PWCS local and total observability matrices (r frozen per\n"
       "segment) and the time-varying TOM along the trajectory, computes their\n"
       "numerical rank and null space (column-scaled SVD, or with the landmarks\n"
       "eliminated for large problems; null only across a gap of 1e3, weak below the\n"
       "tolerance without one), names the null space in gauge directions\n"
       "(translation_x/y/z, yaw, roll, pitch, velocity_x/y/z, landmark_<id>) and the\n"
       "observable modes, and says where the two analyses disagree. Pinhole cameras\n"
       "(pixel tracks): a bearing per pixel in the time-varying TOM, `scale` and\n"
       "landmark_<id>_depth among the names, no PWCS analysis.\n"
       "  --scenario FILE  a scenario YAML file or a built-in name (paper-case-1 ...\n"
       "                   paper-case-4, paper-section-6); the PWCS segments are its\n"
       "                   own, or found in the specific force of a pose-file flight\n"
       "  --dataset DIR    a dataset folder: its ground truth when it covers the flight\n"
       "                   and landmarks.csv lists every observed landmark, else the\n"
       "                   smoother's estimate (refine); its observation schedule; the\n"
       "                   PWCS segments found in the specific force of its IMU log\n"
       "                   (--pwcs_segment_s S: segments of S seconds instead)\n"
       "  --biases constant  also the time-varying TOM with constant IMU bias errors\n"
       "                   (dp, dv, psi, dba, dbg, dm): which bias directions the flight\n"
       "                   makes observable; at constant attitude the tilt/bias pairs\n"
       "                   roll_accel_bias and pitch_accel_bias are free (random_walk:\n"
       "                   the same analysis; for a dataset, also the smoother's model)\n"
       "  --over_time DIR  also the standard deviation implied along each gauge and the\n"
       "                   two weakest observable modes as the flight goes on, for both\n"
       "                   analyses: DIR/observability_over_time.csv, .txt (when each\n"
       "                   became observable) and figures/observability_over_time.png;\n"
       "                   with --biases, the bias axes too (when each bias component\n"
       "                   became observable); pixel tracks: the time-varying analysis,\n"
       "                   a bearing per pixel whitened by pixel_noise / focal length",
       {"scenario", "dataset", "format", "sign", "transition", "method", "rank_tol", "pwcs_segment_s", "over_time",
        "gauge", "biases", "quiet"},
       &RunObservability},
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
       "simulated landmarks). DIR is replaced only if it is new, empty or written by\n"
       "obslam simulate (obslam-output.txt), never if it holds the scenario's files;\n"
       "files simulate did not write are never deleted (--overwrite keeps them).",
       {"scenario", "out", "overwrite", "seed", "exact_initial", "quiet"}, &RunSimulate},
      {"refine", "batch smoother: refine the trajectory and map of a dataset (Ceres)",
       "obslam refine --dataset DIR --out DIR [--gauge prior|fixed|free]",
       "Estimates the nav state (position, velocity, attitude) at every camera epoch\n"
       "(with --keyframe_interval S: at keyframes S seconds apart, the camera epochs\n"
       "between them seen from the IMU's prediction), the IMU biases and\n"
       "the landmarks of the dataset by batch least squares over the whole flight\n"
       "(preintegrated IMU factors, landmark factors, priors), with their marginal\n"
       "covariances, and writes DIR:\n"
       "  trajectory.tum      estimated poses (TUM)\n"
       "  landmarks.csv       estimated landmarks\n"
       "  std_over_time.csv   standard deviations of dp, dv, psi per keyframe\n"
       "  landmarks_std.csv   standard deviations of the landmarks\n"
       "  biases.csv          the estimated IMU biases per keyframe (and their sigmas),\n"
       "                      when --biases estimates them\n"
       "  summary.json        iterations, cost, termination, times, RMSE against the\n"
       "                      ground truth when the dataset has it, and `noise`: per\n"
       "                      sensor, the variance factor of its stated noise (1 when\n"
       "                      it fits the residuals)\n"
       "--noise_model estimated (default) scales the IMU's and the camera's noise by\n"
       "their variance factors where these are significantly off 1 and solves again\n"
       "until they settle; `stated` keeps dataset.yaml's.\n"
       "A solve that fails or does not converge exits with status 1 and writes nothing.\n"
       "DIR is replaced only if refine wrote it, never if it holds the dataset.",
       {"dataset", "out", "overwrite", "gauge", "biases", "linear_solver", "pixel_landmarks", "robust_loss",
        "keyframe_interval", "landmark_prior", "max_iterations", "threads", "noise_model", "covariance", "quiet"},
       &RunRefine},
      {"ekf", "error-state EKF over a dataset (standard, FEJ, invariant, or covariance simulation)",
       "obslam ekf --dataset DIR --out DIR [--variant standard|fej|invariant|truth]",
       "Runs the error-state EKF of the strapdown INS and the landmarks over the\n"
       "dataset: propagation at every IMU sample, updates at every camera epoch\n"
       "(Joseph form, NIS gate), landmarks added when first seen. Writes DIR with the\n"
       "files of `obslam refine` (trajectory.tum, landmarks.csv, std_over_time.csv,\n"
       "landmarks_std.csv, biases.csv, summary.json), one state per camera epoch: the filter's\n"
       "estimate after the epoch's update, so std_over_time.csv holds the filtered,\n"
       "not smoothed, uncertainty. Variants: standard (Jacobians at the current\n"
       "estimates; gains spurious yaw information), fej (first-estimates Jacobians\n"
       "re-anchored at every correction: the 4 unobservable directions stay\n"
       "unobservable), invariant (the right-invariant EKF's correction and\n"
       "covariance reset: consistent, and robust to large initial attitude\n"
       "errors), truth (linearised about the dataset's ground\n"
       "truth: the paper's covariance simulation, whose covariances are those of its\n"
       "Figs. 3-9 and whose trajectory is the truth). The filter needs\n"
       "dataset.yaml's prior on the first state. IMU biases (--biases): auto\n"
       "estimates them as random walks when dataset.yaml gives imu.*_bias_random_walk,\n"
       "else holds dataset.yaml's `biases`; constant and random_walk estimate them\n"
       "from `biases` with the bias_prior variances; estimates and sigmas per epoch\n"
       "in biases.csv. --alignment: the start's tilt and velocity from the first\n"
       "seconds' observations (auto: for standard and fej when the attitude prior's\n"
       "sigma exceeds 5 deg and landmarks are estimated, where their additive\n"
       "corrections fail; not for pixel tracks). Pixel tracks (camera.model\n"
       "pinhole): a track enters the state once its rays, seen from pose clones in\n"
       "the state, triangulate with a depth sigma of at most --track_depth_sigma of\n"
       "the depth; then all its pixels are used at once (the landmark, and MSCKF\n"
       "null-space rows gated as one: outlier tracks are dropped). Tracks leave the\n"
       "state --landmark_window_s after their last pixel (0: 0.5 s for pixels).\n"
       "--noise_from DIR: the noise `obslam refine --out DIR` estimated for this\n"
       "dataset (DIR/summary.json's noise.sigma_scale) instead of dataset.yaml's.",
       {"dataset", "out", "overwrite", "variant", "landmark_init", "nis_gate", "sign", "frozen_geometry_s", "landmark_window_s",
        "track_depth_sigma", "biases", "update", "alignment", "noise_from", "quiet"},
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
       "    paper's linear error-state batch problem (pixel tracks: bearing rows, no\n"
       "    PWCS comparisons); when the nullities differ only by directions one\n"
       "    analysis resolves above its exact ones (weakly observable at the\n"
       "    estimate, null by the rank tolerance), it says so: the exact null\n"
       "    spaces agree;\n"
       "  - names every null direction (translation_x/y/z, yaw, roll, pitch, scale\n"
       "    for pixel tracks, landmark_<id>) and says, for each gauge, whether it is\n"
       "    free, fixed (by the data, the held first position and yaw, the\n"
       "    first-state prior, position fixes, surveyed landmarks, landmark priors)\n"
       "    or weakly_fixed (the implied standard deviation exceeds 1 km, 1 rad or a\n"
       "    scale of 10%), and in which gauge the\n"
       "    covariances of `obslam refine` are expressed;\n"
       "  - with biases estimated (--biases constant|random_walk), also the\n"
       "    tilt/accelerometer-bias pairs roll_accel_bias and pitch_accel_bias (free\n"
       "    at constant attitude: held by the bias prior), the bias axes\n"
       "    accel_bias_x..gyro_bias_z the data leave free, and, with a constant bias,\n"
       "    the match with the time-varying TOM with bias errors.",
       {"dataset", "gauge", "biases", "linear_solver", "pixel_landmarks", "robust_loss", "keyframe_interval",
        "landmark_prior", "max_iterations", "threads", "at", "format", "pwcs_segment_s", "null_space", "rank_tol", "quiet"},
       &RunGauge},
      {"bench", "batch smoother against the EKF: the paper's figures, Monte Carlo, timing vs map size",
       "obslam bench [--out DIR] [--runs N] [--parts paper,monte_carlo,large_prior,real_imu,map_size]\n"
       "             [--scenario FILE] [--real_imu_scenario FILE]",
       "Benchmarks the batch smoother against the EKF, the FEJ-EKF and the invariant\n"
       "EKF and writes DIR\n"
       "(default ./obslam-bench; replaced only if bench wrote it):\n"
       "  paper: the paper's Section-6 flight (seeded noisy readings, true start):\n"
       "    standard deviations over time of position, velocity, roll, pitch, yaw,\n"
       "    feature 1, feature 2, feature 2 relative to the vehicle and between the\n"
       "    features (Figs. 2-9) for the covariance simulation (along the true r(t),\n"
       "    and with r frozen per 50 s segment as in the paper's PWCS analysis), the\n"
       "    EKF, the FEJ-EKF and the smoother's marginals: paper_std.csv,\n"
       "    paper_trajectories.csv;\n"
       "  monte_carlo: N seeded runs (default the paper's flight with a 1e-3 rad^2\n"
       "    attitude prior; --scenario to choose): average NEES of position,\n"
       "    velocity, attitude and yaw over time against the 95% chi-square bounds,\n"
       "    RMSE, wall time: monte_carlo_over_time.csv, monte_carlo_bounds.csv,\n"
       "    monte_carlo_table.csv;\n"
       "  large_prior: the same for the built-in large-attitude-error (a 15 deg\n"
       "    attitude prior, three surveyed landmarks): large_prior_monte_carlo_*.csv;\n"
       "  real_imu: the same with IMU bias states on --real_imu_scenario (the EuRoC\n"
       "    flight with its IMU's noise and bias random walks; 5.5 min for 50 runs):\n"
       "    real_imu_monte_carlo_*.csv, skipped with a message when the file or its\n"
       "    data is absent, unless --parts or --real_imu_scenario is given;\n"
       "  map_size: EKF and smoother wall time for 2 ... 1000 landmarks (--map_sizes)\n"
       "    on one flight: timing_vs_map_size.csv (the EKF needs ~2 minutes at 1000);\n"
       "figures/*.png drawn from the CSV files by plot_figures.py (python3-matplotlib),\n"
       "and summary.json (\"estimators\": ekf, fej_ekf, invariant_ekf, batch with RMSE,\n"
       "NEES and lost runs; \"large_prior\", \"real_imu\" the same for those parts).",
       {"out", "overwrite", "runs", "parts", "map_sizes", "scenario", "real_imu_scenario", "seed", "quiet"},
       &RunBench},
      {"demo", "the paper's Section-6 scenario end to end: observability, estimators, gauges, figures",
       "obslam demo [--out DIR] [--runs N]",
       "Runs the whole story on the paper's scenarios and writes DIR (default\n"
       "./obslam-demo; replaced only if demo wrote it):\n"
       "  observability/  PWCS and time-varying TOM of the Table-1 cases and the\n"
       "                  Section-6 scenario, and where they disagree (yaw)\n"
       "  dataset/        the simulated Section-6 flight (obslam simulate's folder)\n"
       "  paper_*.csv     covariance simulation, EKF, FEJ-EKF, invariant EKF and the\n"
       "                  smoother's marginals over time (the paper's Figs. 2-9)\n"
       "  monte_carlo_*   N seeded runs (default 25): RMSE and NEES against the\n"
       "                  95% chi-square bounds\n"
       "  gauge.txt/json  null space of the smoother's Jacobian, its match with the\n"
       "                  TOM, and what fixes each gauge\n"
       "  figures/*.png   drawn by plot_figures.py (python3-matplotlib)\n"
       "  summary.json    observability, estimators {ekf, fej_ekf, invariant_ekf,\n"
       "                  batch} with RMSE and NEES, paper, gauge\n"
       "and prints the summary tables. `obslam bench` adds the timing against map\n"
       "size and 50 Monte-Carlo runs.",
       {"out", "overwrite", "runs", "quiet"}, &RunDemo},
  };
  return kCommands;
}

int Fail(const std::string& message) {
  std::cerr << "obslam: " << EscapeForMessage(message, /*keep_newlines=*/true) << "\n";
  return 1;
}

StatusOr<Dataset> ReadDatasetOfFlags(const std::string& command) {
  std::vector<std::string> warnings;
  StatusOr<Dataset> dataset = ReadDataset(FLAGS_dataset, &warnings, DatasetUse::kEstimation);
  if (dataset.ok()) {
    for (const std::string& w : warnings) std::cerr << command << ": warning: " << EscapeForMessage(w) << "\n";
  }
  return dataset;
}

StatusOr<OutputFolder> PrepareFolder(const std::string& command, const std::string& dir,
                                     const std::vector<std::string>& inputs) {
  OutputFolderOptions options;
  options.command = command;
  options.overwrite = FLAGS_overwrite;
  options.inputs = inputs;
  options.notice = [command](const std::string& note) { std::cerr << command << ": note: " << EscapeForMessage(note) << "\n"; };
  return OutputFolder::Prepare(dir, std::move(options));
}

StatusOr<OutputFolder> PrepareOutFolder(const std::string& command, const std::string& default_dir,
                                        const std::vector<std::string>& inputs) {
  return PrepareFolder(command, FLAGS_out.empty() ? default_dir : FLAGS_out, inputs);
}

std::vector<std::string> ScenarioInputs(const std::string& path_or_name, const Scenario& scenario) {
  return {path_or_name, scenario.trajectory.pose_file, scenario.trajectory.imu_file};
}

void AddRmseRows(const TruthEvaluation& truth, TextTable* table) {
  const std::optional<TrajectoryRmse>& rmse = truth.rmse;
  if (!rmse) return;
  table->AddRow({"RMSE position [m]", FormatG(rmse->position_m, 4) + (rmse->alignment ? " (4-DoF aligned)" : "")});
  table->AddRow({"RMSE velocity [m/s]", FormatG(rmse->velocity_mps, 4)});
  table->AddRow({"RMSE attitude [deg]", FormatG(rmse->attitude_deg, 4)});
  if (truth.landmark_rmse_m) table->AddRow({"RMSE landmarks [m]", FormatG(*truth.landmark_rmse_m, 4)});
}

int UsageError(const std::string& message) {
  std::cerr << "obslam: " << EscapeForMessage(message, /*keep_newlines=*/true) << "\n(see 'obslam help')\n";
  return 2;
}

}  // namespace obslam::apps
