#include "obslam/evaluation/monte_carlo.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <sstream>
#include <thread>
#include <unordered_map>

#include "obslam/core/file_io.h"
#include "obslam/core/simulation.h"
#include "obslam/core/so3.h"
#include "obslam/core/text_table.h"
#include "obslam/core/trajectory_evaluation.h"
#include "obslam/core/units.h"
#include "obslam/solver/ekf_run.h"
#include "obslam/solver/refine.h"

namespace obslam::evaluation {

namespace {

constexpr const char* kNames[] = {"ekf", "fej_ekf", "invariant_ekf", "batch"};
constexpr EkfVariant kFilters[] = {EkfVariant::kStandard, EkfVariant::kFej, EkfVariant::kInvariant};
constexpr int kNumFilters = 3;
constexpr int kEstimators = kNumFilters + 1;  // the filters, then the batch smoother

// One estimator in one run, per epoch.
struct RunSeries {
  bool ok = false;
  std::string error;
  std::vector<NeesVector> nees;
  std::vector<Eigen::Vector3d> squared_error;
  double wall_time_s = 0.0;
  bool lost = false;  // the filter was lost (filter_divergence.h)
};

struct RunResult {
  std::vector<TimeNs> t_ns;
  RunSeries series[kEstimators];
  std::string error;  // the simulation failed
};

// `biases`/`bias_covariances`: per epoch, or empty when not estimated.
void Evaluate(const std::vector<TimeNs>& t_ns, const std::vector<NavState>& states,
              const std::vector<Eigen::Matrix<double, 9, 9>>& covariances, const std::vector<ImuBiases>& biases,
              const std::vector<Eigen::Matrix<double, 6, 6>>& bias_covariances, const GroundTruth& truth,
              RunSeries* out) {
  for (std::size_t k = 0; k < t_ns.size(); ++k) {
    const Eigen::Matrix<double, 9, 1> e = NavErrorState(truth.At(t_ns[k]), states[k]);
    const Eigen::Matrix<double, 9, 9>& P = covariances[k];
    NeesVector nees;
    for (int b = 0; b < 3; ++b) {
      const Eigen::Vector3d eb = e.segment<3>(3 * b);
      nees[b] = eb.dot(P.block<3, 3>(3 * b, 3 * b).ldlt().solve(eb));
    }
    nees[3] = e[8] * e[8] / P(8, 8);
    nees[kNeesBias] = std::numeric_limits<double>::quiet_NaN();
    if (!biases.empty()) {
      const ImuBiases b = truth.BiasesAt(t_ns[k]);
      Eigen::Matrix<double, 6, 1> eb;
      eb << biases[k].accel - b.accel, biases[k].gyro - b.gyro;
      nees[kNeesBias] = eb.dot(bias_covariances[k].ldlt().solve(eb));
    }
    out->nees.push_back(nees);
    out->squared_error.push_back(
        {e.head<3>().squaredNorm(), e.segment<3>(3).squaredNorm(), std::pow(e.tail<3>().norm() * kRadToDeg, 2)});
  }
  out->ok = true;
}

RunResult RunOnce(const Scenario& scenario, std::uint64_t seed, int smoother_threads) {
  RunResult result;
  SimulationOptions sim_options;
  sim_options.seed = seed;
  StatusOr<SimulatedDataset> sim = SimulateDataset(scenario, sim_options);
  if (!sim.ok()) {
    result.error = sim.status().message();
    return result;
  }
  const Dataset& d = sim.value().dataset;
  const GroundTruth truth(sim.value().truth);
  for (int e = 0; e < kNumFilters; ++e) {
    EkfOptions options;
    options.variant = kFilters[e];
    StatusOr<EkfResult> r = RunEkf(d, options);
    if (!r.ok()) {
      result.series[e].error = r.status().message();
      continue;
    }
    const TrajectoryEstimate& est = r.value().estimate;
    if (e == 0) result.t_ns = est.t_ns;
    if (est.t_ns != result.t_ns) {
      result.series[e].error = "epochs differ between the filters";
      continue;
    }
    result.series[e].wall_time_s = r.value().wall_time_s;
    result.series[e].lost = r.value().lost.has_value();
    Evaluate(est.t_ns, est.states, est.covariances, est.biases, est.bias_covariances, truth, &result.series[e]);
  }
  RefineOptions options;
  options.smoother.progress = false;
  options.smoother.num_threads = smoother_threads;
  StatusOr<RefineResult> refined = Refine(d, options);
  RunSeries& batch = result.series[kNumFilters];
  if (!refined.ok()) {
    batch.error = refined.status().message();
  } else if (!refined.value().solve.converged) {
    batch.error = "did not converge: " + refined.value().solve.termination;
  } else if (!refined.value().covariances) {
    batch.error = "no covariance: " + refined.value().covariance_error;
  } else {
    const RefineResult& r = refined.value();
    std::unordered_map<TimeNs, int> keyframe_of;
    for (int k = 0; k < r.problem->num_keyframes(); ++k) keyframe_of[r.problem->keyframe_time(k)] = k;
    const TrajectoryEstimate estimate = r.Estimate();
    std::vector<NavState> states;
    std::vector<Eigen::Matrix<double, 9, 9>> covariances;
    std::vector<ImuBiases> biases;
    std::vector<Eigen::Matrix<double, 6, 6>> bias_covariances;
    for (TimeNs t : result.t_ns) {
      const auto it = keyframe_of.find(t);
      if (it == keyframe_of.end()) {
        batch.error = "no keyframe at a filter epoch";
        return result;
      }
      const std::size_t k = static_cast<std::size_t>(it->second);
      states.push_back(estimate.states[k]);
      covariances.push_back(estimate.covariances[k]);
      if (!estimate.bias_covariances.empty()) {
        biases.push_back(estimate.biases[k]);
        bias_covariances.push_back(estimate.bias_covariances[k]);
      }
    }
    batch.wall_time_s = r.wall_time_s;
    Evaluate(result.t_ns, states, covariances, biases, bias_covariances, truth, &batch);
  }
  return result;
}

}  // namespace

NeesVector MonteCarloEstimator::MeanNees() const {
  NeesVector sum = NeesVector::Zero();
  for (const NeesVector& n : nees) sum += n;
  return nees.empty() ? sum : NeesVector(sum / static_cast<double>(nees.size()));
}

NeesVector MonteCarloEstimator::FractionInside(const ChiSquareInterval& bounds3, const ChiSquareInterval& bounds1,
                                               const ChiSquareInterval& bounds6) const {
  NeesVector inside = NeesVector::Zero();
  for (const NeesVector& n : nees) {
    for (int i = 0; i < 5; ++i) {
      const ChiSquareInterval& b = i < 3 ? bounds3 : (i == 3 ? bounds1 : bounds6);
      inside[i] += n[i] >= b.lower && n[i] <= b.upper ? 1.0 : 0.0;
    }
  }
  if (!EstimatesBiases()) inside[kNeesBias] = std::numeric_limits<double>::quiet_NaN();
  return nees.empty() ? inside : NeesVector(inside / static_cast<double>(nees.size()));
}

Eigen::Vector3d MonteCarloEstimator::OverallRmse() const {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& r : rmse) sum += r.cwiseAbs2();
  return rmse.empty() ? sum : Eigen::Vector3d((sum / static_cast<double>(rmse.size())).cwiseSqrt());
}

double MonteCarloEstimator::MedianWallTime() const {
  if (wall_time_s.empty()) return 0.0;
  std::vector<double> t = wall_time_s;
  std::nth_element(t.begin(), t.begin() + static_cast<long>(t.size() / 2), t.end());
  return t[t.size() / 2];
}

nlohmann::ordered_json MonteCarloResult::EstimatorsJson() const {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (const MonteCarloEstimator& e : estimators) {
    const Eigen::Vector3d rmse = e.OverallRmse();
    const NeesVector nees = e.MeanNees();
    const NeesVector inside = e.FractionInside(bounds3, bounds1, bounds6);
    nlohmann::ordered_json n = nlohmann::ordered_json::object(), in = nlohmann::ordered_json::object();
    for (int i = 0; i < (e.EstimatesBiases() ? 5 : 4); ++i) {
      n[kNeesNames[i]] = nees[i];
      in[kNeesNames[i]] = inside[i];
    }
    j[e.name] = {{"wall_time_s", e.MedianWallTime()},
                 {"runs", e.wall_time_s.size()},
                 {"lost_runs", e.lost_runs},
                 {"rmse", {{"position_m", rmse[0]}, {"velocity_mps", rmse[1]}, {"attitude_deg", rmse[2]}}},
                 {"nees", n},
                 {"nees_inside_95", in}};
  }
  return j;
}

std::string FormatMonteCarloTable(const MonteCarloResult& r) {
  bool biases = false;
  for (const MonteCarloEstimator& e : r.estimators) biases = biases || e.EstimatesBiases();
  std::vector<std::string> header = {"estimator", "RMSE p [m]", "v [m/s]", "att [deg]", "NEES p", "v", "att", "yaw"};
  if (biases) header.push_back("bias");
  header.insert(header.end(), {"lost", "time [s]"});
  TextTable table(header);
  const auto nees = [](double value, double inside) {
    if (!std::isfinite(inside)) return std::string("-");
    return FormatG(value, 3) + " (" + FormatF(100.0 * inside, 0) + "%)";
  };
  for (const MonteCarloEstimator& e : r.estimators) {
    const Eigen::Vector3d rmse = e.OverallRmse();
    const NeesVector n = e.MeanNees();
    const NeesVector in = e.FractionInside(r.bounds3, r.bounds1, r.bounds6);
    std::vector<std::string> row = {e.name,           FormatG(rmse[0], 3), FormatG(rmse[1], 3), FormatG(rmse[2], 3),
                                    nees(n[0], in[0]), nees(n[1], in[1]),  nees(n[2], in[2]),  nees(n[3], in[3])};
    if (biases) row.push_back(nees(n[kNeesBias], in[kNeesBias]));
    row.insert(row.end(), {std::to_string(e.lost_runs), FormatF(e.MedianWallTime(), 3)});
    table.AddRow(row);
  }
  return table.Render() + "NEES: time average of the " + std::to_string(r.runs) +
         "-run average (in brackets: share of epochs inside the 95% bounds,\n[" + FormatG(r.bounds3.lower, 3) +
         ", " + FormatG(r.bounds3.upper, 3) + "] for 3 dof, [" + FormatG(r.bounds1.lower, 3) + ", " +
         FormatG(r.bounds1.upper, 3) + "] for yaw" +
         (biases ? ", [" + FormatG(r.bounds6.lower, 3) + ", " + FormatG(r.bounds6.upper, 3) + "] for the biases" : "") +
         "). lost: runs in which the filter was lost (more than half\n"
         "of 10 s of observations rejected, or their NIS far outside its bounds). time: median per run.\n";
}

StatusOr<MonteCarloResult> RunMonteCarlo(const Scenario& scenario, const MonteCarloOptions& options) {
  if (options.runs < 1) return Status::Error("Monte Carlo needs at least one run");
  if (!scenario.prior) return Status::Error(scenario.source + ": Monte Carlo needs a prior on the initial state");
  const int threads = std::max(1, std::min(options.threads, options.runs));
  std::vector<RunResult> runs(static_cast<std::size_t>(options.runs));
  std::atomic<int> next{0};
  std::mutex mutex;
  int done = 0;
  const auto worker = [&] {
    for (int i = next++; i < options.runs; i = next++) {
      runs[static_cast<std::size_t>(i)] =
          RunOnce(scenario, options.first_seed + static_cast<std::uint64_t>(i), threads > 1 ? 1 : 2);
      const std::lock_guard<std::mutex> lock(mutex);
      ++done;
      if (options.progress) options.progress(done, options.runs);
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();

  MonteCarloResult out;
  out.scenario = scenario.name;
  out.runs = options.runs;
  out.bounds3 = MeanChiSquareInterval(3, options.runs);
  out.bounds1 = MeanChiSquareInterval(1, options.runs);
  out.bounds6 = MeanChiSquareInterval(6, options.runs);
  for (const RunResult& r : runs) {
    if (!r.error.empty()) return Status::Error("simulation: " + r.error);
  }
  out.t_ns = runs.front().t_ns;
  for (int e = 0; e < kEstimators; ++e) {
    MonteCarloEstimator est;
    est.name = kNames[e];
    const std::size_t n = out.t_ns.size();
    std::vector<NeesVector> nees(n, NeesVector::Zero());
    std::vector<Eigen::Vector3d> sq(n, Eigen::Vector3d::Zero());
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const RunSeries& s = runs[i].series[e];
      if (!s.ok) return Status::Error(std::string(kNames[e]) + ", run " + std::to_string(i) + ": " + s.error);
      if (runs[i].t_ns != out.t_ns) return Status::Error("run " + std::to_string(i) + " has other camera epochs");
      for (std::size_t k = 0; k < n; ++k) {
        nees[k] += s.nees[k];
        sq[k] += s.squared_error[k];
      }
      est.wall_time_s.push_back(s.wall_time_s);
      est.lost_runs += s.lost ? 1 : 0;
    }
    const double runs_d = static_cast<double>(runs.size());
    for (std::size_t k = 0; k < n; ++k) {
      est.nees.push_back(nees[k] / runs_d);
      est.rmse.push_back((sq[k] / runs_d).cwiseSqrt());
    }
    out.estimators.push_back(std::move(est));
  }
  return out;
}

Status WriteMonteCarloCsv(const std::string& dir, const MonteCarloResult& r, const std::string& prefix) {
  std::ostringstream over_time;
  over_time.precision(8);
  over_time << "#t [s],estimator,nees_position,nees_velocity,nees_attitude,nees_yaw,nees_bias,rmse_position [m],"
               "rmse_velocity [m/s],rmse_attitude [deg]\n";
  for (const MonteCarloEstimator& e : r.estimators) {
    for (std::size_t k = 0; k < r.t_ns.size(); ++k) {
      over_time << ToSeconds(r.t_ns[k] - r.t_ns.front()) << ',' << e.name;
      for (int i = 0; i < 5; ++i) over_time << ',' << e.nees[k][i];
      for (int i = 0; i < 3; ++i) over_time << ',' << e.rmse[k][i];
      over_time << '\n';
    }
  }
  if (Status s = WriteFileAtomically(dir + "/" + prefix + "monte_carlo_over_time.csv", over_time.str()); !s.ok()) return s;
  std::ostringstream bounds;
  bounds.precision(10);
  bounds << "#dof,runs,lower,upper\n"
         << 3 << ',' << r.runs << ',' << r.bounds3.lower << ',' << r.bounds3.upper << '\n'
         << 1 << ',' << r.runs << ',' << r.bounds1.lower << ',' << r.bounds1.upper << '\n'
         << 6 << ',' << r.runs << ',' << r.bounds6.lower << ',' << r.bounds6.upper << '\n';
  if (Status s = WriteFileAtomically(dir + "/" + prefix + "monte_carlo_bounds.csv", bounds.str()); !s.ok()) return s;
  std::ostringstream table;
  table.precision(6);
  table << "#estimator,runs,lost_runs,rmse_position [m],rmse_velocity [m/s],rmse_attitude [deg],nees_position,"
           "nees_velocity,nees_attitude,nees_yaw,nees_bias,wall_time_median [s]\n";
  for (const MonteCarloEstimator& e : r.estimators) {
    const Eigen::Vector3d rmse = e.OverallRmse();
    const NeesVector nees = e.MeanNees();
    table << e.name << ',' << e.wall_time_s.size() << ',' << e.lost_runs << ',' << rmse[0] << ',' << rmse[1] << ',' << rmse[2];
    for (int i = 0; i < 5; ++i) table << ',' << nees[i];
    table << ',' << e.MedianWallTime() << '\n';
  }
  return WriteFileAtomically(dir + "/" + prefix + "monte_carlo_table.csv", table.str());
}

}  // namespace obslam::evaluation
