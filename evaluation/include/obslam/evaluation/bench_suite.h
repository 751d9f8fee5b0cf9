#ifndef OBSLAM_EVALUATION_BENCH_SUITE_H_
#define OBSLAM_EVALUATION_BENCH_SUITE_H_

// The batch-vs-EKF benchmark of `obslam bench` (and the estimator part of
// `obslam demo`): the paper's Section-6 figures (paper_reproduction.h), the
// Monte Carlo (monte_carlo.h), the Monte Carlo of large initial attitude
// errors (the built-in large-attitude-error: three surveyed landmarks, a
// 15 deg prior; its files prefixed large_prior_), the Monte Carlo of a
// real-IMU case with bias states (a scenario file, by default
// examples/euroc-v1-02-simulated-imu.yaml: the EuRoC flight, its IMU's noise
// and bias random walks; files prefixed real_imu_) and the timing against map
// size (map_size_timing.h), with their CSV files, figures and summary.json.
//
// Two departures from the paper's numbers, both because its attitude prior,
// 0.0873 rad^2 per axis (17 deg 1-sigma; 0.0873 rad is 5 deg, perhaps what
// was meant), is meant for a covariance simulation, not for estimators that
// start from a draw of it:
//  - the figures' dataset starts from the true state (exact_initial): noisy
//    readings, the paper's P0, linearisation points near the truth;
//  - the Monte Carlo's default scenario is the paper's with an attitude prior
//    of 1e-3 rad^2 (1.8 deg). With the paper's (`obslam bench --parts
//    monte_carlo --scenario paper-section-6`) the standard and FEJ filters
//    need their aligned start (ekf_options.h's StartAlignment; from the prior
//    they are lost in 17 and 20 of 20 runs), and a yaw error of tens of
//    degrees bends the nav-frame errors off the straight lines any
//    first-order covariance describes (the smoother's velocity NEES is
//    ~1700), so the NEES would measure the linearisation, not the
//    estimators.
//
// summary.json: "estimators" {ekf, fej_ekf, batch}: Monte-Carlo averages
// (monte_carlo.h's EstimatorsJson); "monte_carlo" {scenario, runs,
// bounds_95 {dof3, dof1, dof6}}; "large_prior" and "real_imu" {scenario,
// runs, estimators}, or "real_imu" {skipped: why} when its scenario could
// not be loaded;
// "paper" {name: {summary (the estimator's own),
// final_std {position_m, velocity_mps, roll_deg, pitch_deg, yaw_deg}}};
// "map_size" [{landmarks, observations, ekf_state, ekf_s, batch_s}].

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "obslam/evaluation/map_size_timing.h"
#include "obslam/evaluation/monte_carlo.h"
#include "obslam/evaluation/paper_reproduction.h"
#include "obslam/core/dataset.h"
#include "obslam/core/scenario.h"
#include "obslam/core/status.h"

namespace obslam::evaluation {

// paper-section-6 with the attitude prior of the Monte Carlo (above).
Scenario MonteCarloPaperScenario();

struct BenchSuiteOptions {
  bool paper = true;
  bool monte_carlo = true;
  bool large_prior = true;
  bool map_size = true;
  std::uint64_t seed = 1;  // of the figures' dataset and the first Monte-Carlo run
  MonteCarloOptions monte_carlo_options;
  std::optional<Scenario> monte_carlo_scenario;  // default MonteCarloPaperScenario()
  std::optional<Scenario> real_imu_scenario;     // the real_imu part runs when set
  std::string real_imu_skipped;                  // else, why it did not (empty: not asked for)
  MapSizeOptions map_size_options;
  std::function<void(const std::string&)> progress;  // stage lines
};

struct BenchSuiteResult {
  std::optional<Dataset> paper_dataset;
  std::optional<PaperReproduction> paper;
  std::optional<MonteCarloResult> monte_carlo;
  std::optional<MonteCarloResult> large_prior;
  std::optional<MonteCarloResult> real_imu;
  std::string real_imu_skipped;
  std::optional<std::vector<MapSizePoint>> map_size;

  nlohmann::ordered_json Summary() const;
  // Tables of the parts that ran.
  std::string Text() const;
};

StatusOr<BenchSuiteResult> RunBenchSuite(const BenchSuiteOptions& options);

// The CSV files of the parts that ran.
Status WriteBenchCsv(const std::string& dir, const BenchSuiteResult& result);

}  // namespace obslam::evaluation

#endif  // OBSLAM_EVALUATION_BENCH_SUITE_H_
