// The smoother at visual-inertial density (issue 13's first target): the
// dense room flight of benchmark_flights.h (about 45 landmarks in view at a
// time, each tracked for most of the flight, 20 Hz relative-position
// observations, random-walk biases estimated), refined as the command line
// runs it (filter initialisation, solve, noise check, covariances of every
// state and landmark), in a child process for its peak memory. Targets: for
// 145 s, <= 3 s and <= 250 MB. Printed: the scaling against the flight's
// length at 20 Hz, and against the observations per landmark (the camera
// rate) at a fixed length, each with its log-log slope.
//
//   build/benchmarks/dense_flight [--lengths=36,72,145] [--rates=5,10,20] [--rate_length=72] [--runs=1]

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include <gflags/gflags.h>

#include "obslam/core/scenario_loader.h"
#include "obslam/core/simulation.h"
#include "obslam/core/trajectory_evaluation.h"
#include "obslam/evaluation/benchmark_flights.h"
#include "obslam/evaluation/benchmark_utils.h"
#include "obslam/solver/refine.h"

DEFINE_string(lengths, "36,72,145", "flight lengths [s] at 20 Hz, comma-separated");
DEFINE_string(rates, "5,10,20", "camera rates [Hz] of the observations-per-landmark sweep, comma-separated");
DEFINE_double(rate_length, 72.0, "flight length [s] of the camera-rate sweep");
DEFINE_int32(landmarks, 150, "landmarks in the field");
DEFINE_int32(runs, 1, "timed runs per flight (the median is reported)");

namespace obslam::evaluation {
namespace {

struct Figures {
  double wall_s = 0.0, init_s = 0.0, solve_s = 0.0, covariance_s = 0.0, rss_mb = 0.0, rmse_m = 0.0;
  int keyframes = 0, observations = 0, iterations = 0;
  bool ok = false;
};

Figures RunOnce(const Dataset& d) {
  Figures f;
  RefineOptions options;
  options.smoother.progress = false;
  const auto start = std::chrono::steady_clock::now();
  StatusOr<RefineResult> r = Refine(d, options);
  f.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!r.ok() || !r.value().solve.converged || !r.value().covariances) return f;
  const RefineResult& result = r.value();
  f.ok = true;
  f.init_s = result.solve.initialization_s;
  f.solve_s = result.solve.total_s;
  f.covariance_s = result.covariances->seconds;
  f.iterations = result.solve.iterations;
  f.keyframes = result.problem->num_keyframes();
  f.observations = result.problem->num_observations();
  const TruthEvaluation e = EvaluateAgainstTruth(d, result.Estimate(), /*align=*/true);
  if (e.rmse) f.rmse_m = e.rmse->position_m;
  f.rss_mb = PeakRssMb();
  return f;
}

std::vector<double> List(const std::string& text) {
  std::vector<double> out;
  std::stringstream s(text);
  for (std::string item; std::getline(s, item, ',');) out.push_back(std::stod(item));
  return out;
}

// The median figures of FLAGS_runs refinements of the flight, or nothing.
std::optional<Figures> Measure(double length_s, double camera_hz) {
  const StatusOr<Scenario> s =
      LoadScenarioFromString(DenseRoomScenarioYaml(length_s, FLAGS_landmarks, camera_hz), "dense-room.yaml");
  if (!s.ok()) {
    std::fprintf(stderr, "dense_flight: %s\n", s.status().message().c_str());
    return std::nullopt;
  }
  SimulationOptions sim;
  sim.seed = 1;
  const StatusOr<SimulatedDataset> simulated = SimulateDataset(s.value(), sim);
  if (!simulated.ok()) {
    std::fprintf(stderr, "dense_flight: %s\n", simulated.status().message().c_str());
    return std::nullopt;
  }
  std::vector<Figures> runs;
  for (int i = 0; i < std::max(1, FLAGS_runs); ++i) {
    const std::optional<Figures> f = InChildProcess([&] { return RunOnce(simulated.value().dataset); });
    if (f && f->ok) runs.push_back(*f);
  }
  if (runs.empty()) return std::nullopt;
  std::sort(runs.begin(), runs.end(), [](const Figures& a, const Figures& b) { return a.wall_s < b.wall_s; });
  return runs[runs.size() / 2];
}

// One table: a flight per value, with the log-log slope of the wall time.
void Sweep(const char* title, const char* column, const std::vector<double>& values,
           const std::function<std::optional<Figures>(double)>& measure) {
  std::printf("\n%s\n  %8s %9s %12s %8s %10s %10s %10s %10s %8s %9s %9s\n", title, column, "keyframes",
              "observations", "per lm", "wall [s]", "init [s]", "solve [s]", "cov [s]", "iters", "peak MB",
              "RMSE 4dof");
  std::vector<double> x, wall_s;
  for (double v : values) {
    const std::optional<Figures> f = measure(v);
    if (!f) {
      std::printf("  %8g  refine failed or did not converge\n", v);
      continue;
    }
    std::printf("  %8g %9d %12d %8.0f %10.2f %10.2f %10.2f %10.2f %8d %9.0f %6.1f cm\n", v, f->keyframes,
                f->observations, static_cast<double>(f->observations) / FLAGS_landmarks, f->wall_s, f->init_s,
                f->solve_s - f->init_s, f->covariance_s, f->iterations, f->rss_mb, 100.0 * f->rmse_m);
    std::fflush(stdout);
    x.push_back(v);
    wall_s.push_back(f->wall_s);
  }
  if (x.size() >= 2) std::printf("  log-log slope of the wall time: %.2f\n", LogLogSlope(x, wall_s));
}

int Main() {
  std::printf("Dense room flight, %d landmarks, refine with covariances (median of %d run(s); targets for 145 s: "
              "<= 3 s, <= 250 MB)\n",
              FLAGS_landmarks, FLAGS_runs);
  Sweep("against the length, 20 Hz:", "length", List(FLAGS_lengths),
        [](double length) { return Measure(length, 20.0); });
  char title[96];
  std::snprintf(title, sizeof(title), "against the observations per landmark (camera rate), %.0f s:", FLAGS_rate_length);
  Sweep(title, "rate", List(FLAGS_rates), [](double rate) { return Measure(FLAGS_rate_length, rate); });
  std::printf("init: the EKF pass and every solve before the last (noise rounds); solve: the last; cov: covariances "
              "of every state and landmark; per lm: observations per landmark\n");
  return 0;
}

}  // namespace
}  // namespace obslam::evaluation

int main(int argc, char** argv) {
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  return obslam::evaluation::Main();
}
