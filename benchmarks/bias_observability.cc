// IMU biases through the analysis and the smoother, on flights at constant
// attitude (the built-in segment scenarios and random ones): the
// time-varying TOM with constant bias errors (observability_analysis.h's
// biases option) and whether its null space is named by the gauges and the
// tilt/accelerometer-bias pairs only; then `refine` with a constant bias and
// with a random-walk bias, from the exact initial state and from a draw of
// the prior, and how many iterations it took (initialisation included); and
// whether the pairs become observable when the same flight rotates; and the
// data Jacobian's null space at the solution against the TOM's.
// With ../shared/data present, also the EuRoC V1_02 example (a real, rotating
// trajectory): its TOM with biases, where the pairs are observable, and
// refine's random-walk bias estimates against the reference biases of
// groundtruth.csv, per component: the largest |error| / sigma over the
// keyframes and the share within 3 sigma. Twice: with the real IMU log
// (the reference is then EuRoC's own estimate) and with an IMU simulated
// along the same trajectory with known biases (--euroc_simulated).
//
//   build/benchmarks/bias_observability [--random=20] [--seed=1]
//   build/benchmarks/bias_observability --only=random-5 --write=/tmp/r5   # one flight, its datasets kept

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <gflags/gflags.h>

#include "obslam/core/builtin_scenarios.h"
#include "obslam/core/dataset_io.h"
#include "obslam/core/scenario_loader.h"
#include "obslam/core/simulation.h"
#include "obslam/core/text_table.h"
#include "obslam/core/trajectory_evaluation.h"
#include "obslam/core/so3.h"
#include "obslam/diagnostics/dataset_gauges.h"
#include "obslam/diagnostics/observability_analysis.h"
#include "obslam/diagnostics/observed_flight.h"
#include "obslam/solver/refine.h"

DEFINE_int32(random, 20, "random constant-attitude flights besides the built-in ones");
DEFINE_int32(seed, 1, "seed of the random flights and of the prior draws");
DEFINE_string(euroc, "examples/euroc-v1-02.yaml", "the EuRoC example (skipped when its data are absent)");
DEFINE_string(euroc_simulated, "examples/euroc-v1-02-simulated-imu.yaml",
              "the EuRoC trajectory with a simulated IMU (known biases)");
DEFINE_string(only, "", "run only the flight of this name (e.g. random-5), printing refine's iterations");
DEFINE_string(write, "", "with --only: also write its four datasets as DIR/{constant,random_walk}_{exact,draw} "
              "(dataset folders for obslam refine / gauge)");

namespace obslam::evaluation {
namespace {

// 2-4 segments of 10-30 s, specific force within 0.3 m/s^2 of hover, 3-6
// landmarks under the track, every landmark seen in every segment.
Scenario RandomFlight(std::mt19937& rng, int index) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Scenario s = LoadScenario("paper-case-2").value();
  s.name = "random-" + std::to_string(index);
  s.initial.v_n = {3.0 * u(rng), 3.0 * u(rng), 0.2 * u(rng)};
  s.trajectory.segments.clear();
  const int segments = 2 + static_cast<int>(rng() % 3);
  for (int j = 0; j < segments; ++j) {
    s.trajectory.segments.push_back({20.0 + 10.0 * u(rng), {0.3 * u(rng), 0.3 * u(rng), 9.81 + 0.1 * u(rng)}});
  }
  s.landmarks.clear();
  const int landmarks = 3 + static_cast<int>(rng() % 4);
  std::vector<int> ids;
  for (int l = 0; l < landmarks; ++l) {
    s.landmarks.push_back({l + 1, {60.0 * u(rng), 60.0 * u(rng), 5.0 * u(rng)}, false});
    ids.push_back(l + 1);
  }
  s.visibility = std::vector<std::vector<int>>(static_cast<std::size_t>(segments), ids);
  return s;
}

bool Contains(const std::vector<std::string>& v, const std::string& x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

// The TOM with biases of the same positions flown while rocking and turning
// (roll and pitch within 17 and 11 degrees, a slow yaw): any attitude history
// goes with the same translational motion, the IMU reading what it must.
// "yes" when its null space is the four gauges alone (the pairs observable).
std::string PairsObservableWhenRotating(const Scenario& s) {
  StatusOr<ObservedFlight> flight = ObservedFlightOfScenario(s);
  if (!flight.ok()) return "error: " + flight.status().message();
  ObservedFlight& f = flight.value();
  for (StateEpoch& e : f.epochs) {
    const double t = ToSeconds(e.t_ns - f.first.t_ns);
    e.state.C_nb = RotationFromRpy({0.3 * std::sin(0.4 * t), 0.2 * std::sin(0.3 * t), 0.05 * t});
  }
  ObservabilityOptions options;
  options.biases = true;
  StatusOr<ObservabilityReport> r = AnalyzeObservability(f, options);
  if (!r.ok()) return "error: " + r.status().message();
  const NullSpaceDescription& null = r.value().biased.null_space;
  const bool observable = r.value().biased.rank.nullity() == 4 && !Contains(null.gauges, "roll_accel_bias") &&
                          !Contains(null.gauges, "pitch_accel_bias") && null.unexplained.empty() &&
                          r.value().biased.rank.weak == 0;
  return (observable ? "yes (nullity " : "NO (nullity ") + std::to_string(r.value().biased.rank.nullity()) + ")";
}

// The flight's dataset (seed --seed), weighed with the bias model.
StatusOr<Dataset> FlightDataset(const Scenario& s, bool exact, BiasMode biases) {
  SimulationOptions so;
  so.seed = static_cast<std::uint64_t>(FLAGS_seed);
  so.exact_initial = exact;
  StatusOr<SimulatedDataset> sim = SimulateDataset(s, so);
  if (!sim.ok()) return sim.status();
  Dataset d = std::move(sim).value().dataset;
  if (biases == BiasMode::kRandomWalk) {
    d.config.imu.accel_bias_random_walk = 1e-3;  // [m/s^2/sqrt(s)]
    d.config.imu.gyro_bias_random_walk = 1e-5;   // [rad/s/sqrt(s)]
  }
  if (!FLAGS_only.empty() && !FLAGS_write.empty()) {
    const std::string dir = FLAGS_write + "/" + ToString(biases) + (exact ? "_exact" : "_draw");
    if (Status w = WriteDataset(dir, d); !w.ok()) std::fprintf(stderr, "bias_observability: %s\n", w.message().c_str());
  }
  return d;
}

// "7" (iterations, initialisation included) or "no (100+)".
std::string RefineIterations(const Dataset& d, BiasMode biases, int* failures) {
  RefineOptions o;
  o.smoother.progress = !FLAGS_only.empty();
  o.smoother.biases = biases;
  o.covariance = false;
  StatusOr<RefineResult> r = Refine(d, o);
  if (!r.ok()) {
    ++*failures;
    return "error";
  }
  const int iterations = r.value().solve.iterations + r.value().solve.initialization_iterations;
  if (!r.value().solve.converged) {
    ++*failures;
    return "no (" + std::to_string(iterations) + ")";
  }
  return std::to_string(iterations);
}

// The data Jacobian's null space with a constant bias block, at the
// smoother's solution, against the time-varying TOM's with constant bias
// errors at the same estimate (gauge_analysis.h): "4 = 4, 3e-12" (the
// nullities and the largest principal angle [rad]), or "6 ~ 4 (2 near the
// tolerance), 2e-13" when only the exact null spaces agree.
std::string JacobianAgainstTom(const Dataset& d, int* agreed, int* agreed_exact) {
  SmootherOptions smoother;
  smoother.progress = false;
  smoother.biases = BiasMode::kConstant;
  StatusOr<GaugeReport> g = AnalyzeDatasetGauges(d, smoother, {}, Linearization::kSolution);
  if (!g.ok()) return "error: " + g.status().message();
  const TomComparison& c = g.value().time_varying_biases;
  if (!c.computed) return "not computed";
  *agreed += c.agree ? 1 : 0;
  *agreed_exact += c.agree_exact ? 1 : 0;
  const std::string near = c.near_tolerance.count > 0
                               ? " (" + std::to_string(c.near_tolerance.count) + " near the tolerance)"
                               : std::string();
  return std::to_string(c.jacobian_nullity) + (c.agree ? " = " : c.agree_exact ? " ~ " : " != ") +
         std::to_string(c.tom_nullity) + near + ", " + FormatG(c.max_principal_angle_rad, 2);
}

// Refine of the scenario's dataset (its own bias model) against the biases of
// its ground truth: one row per bias component.
void BiasesAgainstReference(const std::string& file, TextTable* table) {
  StatusOr<Scenario> scenario = LoadScenarioFile(file);
  if (!scenario.ok()) {
    std::printf("%s: skipped (%s)\n", file.c_str(), scenario.status().message().c_str());
    return;
  }
  StatusOr<SimulatedDataset> sim = SimulateDataset(scenario.value(), {});
  if (!sim.ok()) {
    std::printf("%s: %s\n", file.c_str(), sim.status().message().c_str());
    return;
  }
  RefineOptions options;
  options.smoother.progress = false;
  StatusOr<RefineResult> r = Refine(sim.value().dataset, options);
  StatusOr<GroundTruth> truth = GroundTruth::FromDataset(sim.value().dataset);
  if (!r.ok() || !r.value().solve.converged || !truth.ok() || !truth.value().has_biases()) {
    std::printf("%s: no bias comparison (%s)\n", file.c_str(),
                !r.ok() ? r.status().message().c_str() : "not converged, or no reference biases");
    return;
  }
  const TrajectoryEstimate e = r.value().Estimate();
  if (e.biases.empty() || e.bias_covariances.size() != e.biases.size()) {
    std::printf("%s: no bias estimates (biases not estimated, or no covariances)\n", file.c_str());
    return;
  }
  for (int i = 0; i < 6; ++i) {
    double worst = 0.0;
    int within = 0, n = 0;
    for (std::size_t k = 0; k < e.biases.size(); ++k) {
      if (!truth.value().Covers(e.t_ns[k])) continue;
      const ImuBiases ref = truth.value().BiasesAt(e.t_ns[k]);
      const double est = i < 3 ? e.biases[k].accel[i] : e.biases[k].gyro[i - 3];
      const double tru = i < 3 ? ref.accel[i] : ref.gyro[i - 3];
      const double z = std::abs(est - tru) / std::sqrt(e.bias_covariances[k](i, i));
      worst = std::max(worst, z);
      within += z < 3.0 ? 1 : 0;
      ++n;
    }
    table->AddRow({scenario.value().name, kBiasComponentNames[static_cast<std::size_t>(i)], FormatF(worst, 2),
                   FormatF(100.0 * within / std::max(1, n), 1) + "%"});
  }
}

int Main() {
  std::vector<Scenario> flights;
  for (const char* name : {"paper-case-1", "paper-case-2", "paper-case-3", "paper-case-4", "paper-section-6"}) {
    flights.push_back(LoadScenario(name).value());
  }
  std::mt19937 rng(static_cast<std::uint32_t>(FLAGS_seed));
  for (int i = 0; i < FLAGS_random; ++i) flights.push_back(RandomFlight(rng, i + 1));

  TextTable table({"flight", "TOM nullity (with biases)", "tilt/bias pairs free", "rotating: pairs observable",
                   "constant: exact", "constant: draw", "random walk: exact", "random walk: draw",
                   "Jacobian vs TOM (constant, exact)"});
  int named = 0, rotating_observed = 0, tom_agreed = 0, tom_agreed_exact = 0, failures = 0, runs = 0;
  for (const Scenario& s : flights) {
    if (!FLAGS_only.empty() && s.name != FLAGS_only) continue;
    ObservabilityOptions options;
    options.biases = true;
    StatusOr<ObservabilityReport> r = AnalyzeObservability(s, options);
    if (!r.ok()) {
      std::fprintf(stderr, "bias_observability: %s: %s\n", s.name.c_str(), r.status().message().c_str());
      return 1;
    }
    const NullSpaceDescription& null = r.value().biased.null_space;
    const bool pairs = Contains(null.gauges, "roll_accel_bias") && Contains(null.gauges, "pitch_accel_bias") &&
                       null.unexplained.empty() && r.value().biased.rank.weak == 0;
    named += pairs ? 1 : 0;
    const std::string rotating = PairsObservableWhenRotating(s);
    rotating_observed += rotating.rfind("yes", 0) == 0 ? 1 : 0;
    std::vector<std::string> row = {s.name, std::to_string(r.value().biased.rank.nullity()), pairs ? "yes" : "NO",
                                    rotating};
    std::string against_tom;
    for (BiasMode biases : {BiasMode::kConstant, BiasMode::kRandomWalk}) {
      for (bool exact : {true, false}) {
        StatusOr<Dataset> d = FlightDataset(s, exact, biases);
        if (!d.ok()) {
          std::fprintf(stderr, "bias_observability: %s: %s\n", s.name.c_str(), d.status().message().c_str());
          return 1;
        }
        row.push_back(RefineIterations(d.value(), biases, &failures));
        ++runs;
        if (biases == BiasMode::kConstant && exact) {
          against_tom = JacobianAgainstTom(d.value(), &tom_agreed, &tom_agreed_exact);
        }
      }
    }
    row.push_back(against_tom);
    table.AddRow(row);
    std::fflush(stdout);
  }
  std::printf("IMU biases at constant attitude (seed %d): the TOM with constant bias errors, and refine's iterations "
              "(initialisation included; 'no' = did not converge in 100)\n%s",
              FLAGS_seed, table.Render().c_str());
  std::printf("tilt/accelerometer-bias pairs named free in %d of %zu flights, observable when the same flight "
              "rotates in %d; refine converged in %d of %d runs; at the solution (constant bias, exact start), the "
              "data Jacobian's null space agrees with the TOM's with bias errors in %d, their exact null spaces "
              "in %d\n",
              named, flights.size(), rotating_observed, runs - failures, runs, tom_agreed, tom_agreed_exact);

  if (std::filesystem::exists(FLAGS_euroc)) {
    StatusOr<Scenario> euroc = LoadScenarioFile(FLAGS_euroc);
    if (euroc.ok()) {
      ObservabilityOptions options;
      options.biases = true;
      StatusOr<ObservabilityReport> r = AnalyzeObservability(euroc.value(), options);
      if (r.ok()) {
        const ObservabilityReport& e = r.value();
        std::printf("\n%s (real rotating trajectory): TOM with biases nullity %d (%d never-seen landmarks x 3 + %d), "
                    "null space %s\n",
                    e.scenario.c_str(), e.biased.rank.nullity(), static_cast<int>(e.never_seen_ids.size()),
                    e.biased.rank.nullity() - 3 * static_cast<int>(e.never_seen_ids.size()),
                    Contains(e.biased.null_space.gauges, "roll_accel_bias") ? "with the tilt/bias pairs"
                                                                            : "without the tilt/bias pairs");
      } else {
        std::printf("\n%s: %s\n", FLAGS_euroc.c_str(), r.status().message().c_str());
      }
    } else {
      std::printf("\n%s: skipped (%s)\n", FLAGS_euroc.c_str(), euroc.status().message().c_str());
    }
  } else {
    std::printf("\n%s not found: the EuRoC row is skipped\n", FLAGS_euroc.c_str());
  }
  if (std::filesystem::exists(FLAGS_euroc) && std::filesystem::exists(FLAGS_euroc_simulated)) {
    TextTable biases({"dataset", "bias", "max |error| / sigma", "within 3 sigma"});
    BiasesAgainstReference(FLAGS_euroc, &biases);
    BiasesAgainstReference(FLAGS_euroc_simulated, &biases);
    std::printf("\nrefine's bias estimates (random walk) against groundtruth.csv's, over the keyframes\n%s",
                biases.Render().c_str());
  }
  return 0;
}

}  // namespace
}  // namespace obslam::evaluation

int main(int argc, char** argv) {
  gflags::SetUsageMessage("IMU biases at constant attitude: the TOM with bias errors and refine's convergence");
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  return obslam::evaluation::Main();
}
