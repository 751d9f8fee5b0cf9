#include "flags.h"

DEFINE_string(scenario, "", "scenario YAML file, or the name of a built-in scenario");
DEFINE_string(format, "text", "output format: text or json");
DEFINE_string(sign, "consistent",
              "sign of the attitude term of H: consistent (-[r x], default) or paper (+[r x])");
DEFINE_string(transition, "exact",
              "PWCS transition over a segment: exact (I + F dt + F^2 dt^2/2) or first_order "
              "(I + F dt, the paper's)");
DEFINE_string(method, "auto",
              "TOM rank method: auto, dense (SVD of the stacked matrix) or eliminated "
              "(landmarks projected out as rows stream in)");
DEFINE_double(rank_tol, 1e-9,
              "relative rank tolerance: singular values above rank_tol * sigma_1 of the "
              "column-scaled matrix count");
DEFINE_string(out, "", "output directory");
DEFINE_bool(overwrite, false,
            "write --out even if it holds files this command did not write, keeping them (never deletes them)");
DEFINE_bool(quiet, false, "no progress output on stderr");
DEFINE_int64(seed, 1, "random seed: the same seed reproduces the same data bit for bit");
DEFINE_bool(exact_initial, false,
            "write the true initial state as the estimate (default: truth minus a draw from the prior)");
DEFINE_string(dataset, "", "dataset folder (dataset.yaml, imu.csv, observations.csv, ...)");
DEFINE_string(gauge, "prior",
              "gauge: prior (dataset.yaml's prior on the first state), fixed (first position and yaw "
              "held) or free (nothing; covariances are pseudo-inverses)");
DEFINE_string(biases, "auto",
              "IMU bias model: auto (random_walk when dataset.yaml gives bias random walks, else none), "
              "none, constant or random_walk");
DEFINE_string(linear_solver, "auto", "Ceres linear solver: auto, sparse_schur or sparse_normal_cholesky");
DEFINE_string(pixel_landmarks, "inverse_depth",
              "coordinates in which the solve moves the landmarks of pixel tracks: inverse_depth (ray and inverse "
              "depth in the first camera that sees the track) or xyz (nav-frame position); outputs are xyz either way");
DEFINE_string(robust_loss, "none", "robust loss on landmark observations: none, huber or cauchy (scale 3 sigma)");
DEFINE_double(keyframe_interval, 0.0,
              "seconds between keyframes; the camera epochs between them are no keyframes, their pixels or "
              "landmark observations see the pose the IMU carries forward from the keyframe before (all stay "
              "in the problem; outputs are per keyframe). 0: every camera epoch is a keyframe");
DEFINE_bool(landmark_prior, false, "a prior on every landmark with dataset.yaml's landmark_prior_var");
DEFINE_int32(max_iterations, 100, "maximum Levenberg-Marquardt iterations");
DEFINE_int32(threads, 2,
             "threads of the solver's residual and Jacobian evaluation (Ceres num_threads); the results agree "
             "across thread counts to rounding");
DEFINE_string(noise_model, "estimated",
              "refine: the sensor noise the factors are weighted by: estimated (dataset.yaml's, with the IMU's and "
              "the camera's scaled by their variance factors at the solution where these differ from 1, solving "
              "again until they settle) or stated (dataset.yaml's as it is); summary.json: noise");
DEFINE_bool(covariance, true, "compute the marginal covariances (std_over_time.csv, landmarks_std.csv)");
DEFINE_string(at, "solution",
              "linearisation point of the gauge analysis: solution (after the smoother's solve) or initial "
              "(the INS initial estimate)");
DEFINE_double(pwcs_segment_s, 0.0,
              "segment length [s] of the PWCS model of a recorded flight; 0: the segments found in its "
              "specific force");
DEFINE_string(over_time, "",
              "observability: also write DIR/observability_over_time.csv and a figure of the standard deviation "
              "implied along each gauge and the weakest observable modes over time (PWCS and time-varying)");
DEFINE_string(null_space, "auto", "null-space method: auto, dense (SVD) or sparse (SuiteSparseQR shifted subspace iteration)");
DEFINE_string(variant, "standard",
              "EKF variant: standard (Jacobians at the current estimate), fej (first-estimates Jacobians where "
              "the unobservable directions need them), invariant (right-invariant correction and covariance "
              "reset) or truth (the paper's covariance simulation, linearised about the ground truth)");
DEFINE_string(landmark_init, "first_observation",
              "how the EKF adds a landmark: first_observation (from the measurement, with its covariance) or "
              "augmented_prior (the paper's eq. 17 with dataset.yaml's landmark_prior_var, default 1e9 m^2)");
DEFINE_string(update, "iterated",
              "EKF update of a camera epoch: iterated (all observations at once, relinearised until the step "
              "settles), stacked (all at once, one linearisation) or sequential (one after the other)");
DEFINE_string(noise_from, "",
              "EKF: weight the data by the noise `obslam refine` estimated, read from DIR/summary.json "
              "(noise.sigma_scale: each sensor's stated sigmas times its scale)");
DEFINE_string(alignment, "auto",
              "EKF start: on aligns the tilt and velocity with the landmark observations of the first seconds "
              "(until the tilt sigma is 1 deg, at most 10 s; those observations are then in the start, not "
              "updates); auto does so for the standard and FEJ filters when the attitude prior's sigma exceeds "
              "5 deg and landmarks are estimated; off starts from dataset.yaml's estimate");
DEFINE_double(nis_gate, 0.9999,
              "EKF innovation gate: reject observations whose NIS exceeds this chi-square(3) probability "
              "(0: no gate)");
DEFINE_double(frozen_geometry_s, 0.0,
              "covariance simulation only: freeze r = m - p at the start of segments of this length [s], as the "
              "paper's PWCS model does (0: the true r(t))");
DEFINE_int32(runs, 50, "Monte-Carlo runs, each simulating the scenario with its own seed (obslam demo: 25 unless given)");
DEFINE_string(parts, "paper,monte_carlo,large_prior,real_imu,map_size",
              "benchmark parts, comma-separated: paper (Section-6 figures), monte_carlo (NEES and RMSE), "
              "large_prior (the same for large initial attitude errors, built-in large-attitude-error), real_imu "
              "(the same with IMU bias states, --real_imu_scenario; skipped with a message when that file or its "
              "data is absent and --parts is not given), map_size (EKF and smoother wall time against the "
              "number of landmarks)");
DEFINE_string(real_imu_scenario, "examples/euroc-v1-02-simulated-imu.yaml",
              "scenario of bench's real_imu part: the EuRoC V1_02 flight with its IMU's noise and bias random "
              "walks (needs ../shared/data)");
DEFINE_string(map_sizes, "2,5,10,20,50,100,200,500,1000",
              "numbers of landmarks of the map_size benchmark, comma-separated");
DEFINE_double(track_depth_sigma, 0.1,
              "EKF, pixel tracks: a track enters the state once its triangulated point's depth sigma is at most "
              "this fraction of its depth");
DEFINE_double(landmark_window_s, 0.0,
              "EKF: marginalise a landmark out of the state once it has not been seen for this long [s], keeping "
              "the state to the landmarks in view (0: keep every landmark, EKF-SLAM; for pixel tracks 0.5 s)");

namespace obslam::apps {

const std::vector<FlagRange>& FlagRanges() {
  // Times are bounded by the longest flight a scenario may describe (1e6 s).
  static const std::vector<FlagRange> kRanges = {
      {"rank_tol", 0.0, 1.0, true, true, "", "a tolerance relative to the largest singular value"},
      {"seed", 0.0, 9.2e18, false, false, "", "a seed is a non-negative integer"},
      {"max_iterations", 1.0, 1e6, false, false, "", "Levenberg-Marquardt iterations"},
      {"threads", 1.0, 256.0, false, false, "", "threads"},
      {"pwcs_segment_s", 0.0, 1e6, false, false, "s", "the length of a PWCS segment; 0 finds them in the specific force"},
      {"nis_gate", 0.0, 1.0, false, true, "", "a chi-square probability; 0 turns the gate off"},
      {"frozen_geometry_s", 0.0, 1e6, false, false, "s", "a segment length; 0 is the true r(t)"},
      {"landmark_window_s", 0.0, 1e6, false, false, "s", "a time since the last observation; 0 keeps every landmark"},
      {"keyframe_interval", 0.0, 1e6, false, false, "s", "a time between keyframes; 0 makes every camera epoch one"},
      {"track_depth_sigma", 0.0, 1e6, true, false, "", "a fraction of the depth"},
      {"runs", 2.0, 10000.0, false, false, "", "Monte-Carlo runs"},
  };
  return kRanges;
}

}  // namespace obslam::apps
