#ifndef OBSLAM_EVALUATION_MONTE_CARLO_H_
#define OBSLAM_EVALUATION_MONTE_CARLO_H_

// Monte-Carlo consistency of the estimators (EKF, FEJ-EKF, invariant EKF,
// batch smoother) on
// one scenario: every run simulates it with its own seed (the initial estimate
// drawn from the prior, noisy readings), runs the three, and compares each
// with the truth at every camera epoch:
//   NEES of position, velocity and attitude (3 dof each: e^T P^-1 e with e the
//   error state of trajectory_evaluation.h's NavErrorState and P the block of
//   the estimator's covariance), of yaw alone (psi_z, 1 dof) and, when the
//   estimator estimates IMU biases, of the biases (6 dof: b_hat - b_true);
//   squared errors for the RMSE over runs (position, velocity, attitude angle).
// The averages over N runs of a consistent estimator lie in the 95% interval
// of chi2(N d) / N (chi_square.h) at each epoch, pixel tracks included.
//
// Files (WriteMonteCarloCsv):
//   monte_carlo_over_time.csv  t [s] (from the first camera epoch),
//                              estimator, nees_position, nees_velocity,
//                              nees_attitude, nees_yaw, nees_bias (nan when
//                              biases are not estimated), rmse_position [m],
//                              rmse_velocity [m/s], rmse_attitude [deg]
//   monte_carlo_bounds.csv     dof (3, 1, 6), runs, lower, upper (95%)
//   monte_carlo_table.csv      estimator, runs, lost runs (filter_divergence.h),
//                              rmse (3), time-averaged nees (5), median wall
//                              time [s]

#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "obslam/core/chi_square.h"
#include "obslam/core/scenario.h"
#include "obslam/core/status.h"
#include "obslam/core/time.h"

namespace obslam::evaluation {

struct MonteCarloOptions {
  int runs = 50;
  std::uint64_t first_seed = 1;
  int threads = 2;  // runs in parallel (each smoother then single-threaded)
  std::function<void(int done, int total)> progress;
};

// Average NEES of position, velocity, attitude (3 dof each), yaw (1) and the
// IMU biases (6; NaN when not estimated).
using NeesVector = Eigen::Matrix<double, 5, 1>;
inline constexpr int kNeesBias = 4;
inline constexpr const char* kNeesNames[] = {"position", "velocity", "attitude", "yaw", "bias"};

struct MonteCarloEstimator {
  std::string name;  // "ekf", "fej_ekf", "invariant_ekf", "batch"
  // Per epoch, averaged over the runs.
  std::vector<NeesVector> nees;
  std::vector<Eigen::Vector3d> rmse;  // position [m], velocity [m/s], attitude [deg]
  std::vector<double> wall_time_s;    // per run
  int lost_runs = 0;  // filter runs judged lost (filter_divergence.h)

  NeesVector MeanNees() const;  // over epochs
  // Share of the epochs whose average NEES lies inside its 95% interval.
  NeesVector FractionInside(const ChiSquareInterval& bounds3, const ChiSquareInterval& bounds1,
                            const ChiSquareInterval& bounds6) const;
  bool EstimatesBiases() const { return !nees.empty() && std::isfinite(nees.front()[kNeesBias]); }
  Eigen::Vector3d OverallRmse() const;
  double MedianWallTime() const;
};

struct MonteCarloResult {
  std::string scenario;
  int runs = 0;
  std::vector<TimeNs> t_ns;  // the camera epochs
  std::vector<MonteCarloEstimator> estimators;
  ChiSquareInterval bounds3, bounds1, bounds6;  // 95%, for the averages of 3-, 1- and 6-dof NEES

  // summary.json's "estimators": {name: {wall_time_s, runs, lost_runs, rmse {position_m,
// velocity_mps, attitude_deg}, nees {position, velocity, attitude, yaw[, bias]},
// nees_inside_95 {...}}} (time averages of the run averages).
  nlohmann::ordered_json EstimatorsJson() const;
};

// A table a person reads at a glance: RMSE, time-averaged NEES with the
// share of epochs inside the bounds, and median wall time per estimator.
std::string FormatMonteCarloTable(const MonteCarloResult& result);

StatusOr<MonteCarloResult> RunMonteCarlo(const Scenario& scenario, const MonteCarloOptions& options);

// `prefix` precedes each file name (bench_suite.h's second Monte Carlo).
Status WriteMonteCarloCsv(const std::string& dir, const MonteCarloResult& result, const std::string& prefix = "");

}  // namespace obslam::evaluation

#endif  // OBSLAM_EVALUATION_MONTE_CARLO_H_
