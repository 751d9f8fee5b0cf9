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
//                                 [--threads=2] [--keyframe_interval=S]
//   build/benchmarks/dense_flight --lengths=145 --write_scenario=dense.yaml   (then obslam simulate --scenario)

#include <algorithm>  // std::max
#include <cstdio>
#include <fstream>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <gflags/gflags.h>

#include "obslam/core/scenario_loader.h"
#include "obslam/core/simulation.h"
#include "obslam/evaluation/benchmark_flights.h"
#include "obslam/evaluation/benchmark_utils.h"
#include "obslam/evaluation/refine_figures.h"

DEFINE_string(lengths, "36,72,145", "flight lengths [s] at 20 Hz, comma-separated");
DEFINE_string(rates, "5,10,20", "camera rates [Hz] of the observations-per-landmark sweep, comma-separated");
DEFINE_double(rate_length, 72.0, "flight length [s] of the camera-rate sweep");
DEFINE_int32(landmarks, 150, "landmarks in the field");
DEFINE_int32(runs, 1, "timed runs per flight (the median is reported)");
DEFINE_int32(threads, 2, "Ceres threads");
DEFINE_double(keyframe_interval, 0.0,
              "seconds between keyframes (refine --keyframe_interval); 0: every camera epoch is one");
DEFINE_string(write_scenario, "",
              "write the scenario YAML of a --lengths[0] s flight at 20 Hz to this file (for obslam simulate) and exit");

namespace obslam::evaluation {
namespace {

// The median figures of FLAGS_runs refinements of the flight, or nothing.
std::optional<RefineFigures> Measure(double length_s, double camera_hz) {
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
  SmootherOptions options;
  options.num_threads = FLAGS_threads;
  options.keyframe_interval_s = FLAGS_keyframe_interval;
  return MedianRefine(simulated.value().dataset, options, FLAGS_runs);
}

// One table: a flight per value, with the log-log slope of the wall time.
void Sweep(const char* title, const char* column, const std::vector<double>& values,
           const std::function<std::optional<RefineFigures>(double)>& measure) {
  std::printf("\n%s\n  %8s %9s %12s %8s %10s %10s %10s %10s %8s %9s %9s\n", title, column, "keyframes",
              "observations", "per lm", "wall [s]", "init [s]", "solve [s]", "cov [s]", "iters", "peak MB",
              "RMSE 4dof");
  std::vector<double> x, wall_s;
  for (double v : values) {
    const std::optional<RefineFigures> f = measure(v);
    if (!f) {
      std::printf("  %8g  refine failed or did not converge\n", v);
      continue;
    }
    std::printf("  %8g %9d %12d %8.0f %10.2f %10.2f %10.2f %10.2f %8d %9.0f %6.1f cm\n", v, f->keyframes,
                f->observations, static_cast<double>(f->observations) / std::max(1, f->landmarks), f->wall_s, f->init_s,
                f->solve_s - f->init_s, f->covariance_s, f->iterations, f->rss_mb, 100.0 * f->rmse_m);
    const std::string phases = PhaseMemoryText(f->phase_mb);
    if (!phases.empty()) std::printf("  %8s peak memory per phase [MB]: %s\n", "", phases.c_str());
    std::fflush(stdout);
    x.push_back(v);
    wall_s.push_back(f->wall_s);
  }
  if (x.size() >= 2) std::printf("  log-log slope of the wall time: %.2f\n", LogLogSlope(x, wall_s));
}

// --write_scenario: the first length's flight, never over an existing file.
int WriteScenario(const std::string& path) {
  const std::optional<std::vector<double>> lengths = ParseList(FLAGS_lengths);
  if (!lengths || lengths->empty() || std::ifstream(path).good()) {
    const std::string why =
        !lengths || lengths->empty() ? "--lengths needs a positive length" : path + " exists; not replaced";
    std::fprintf(stderr, "dense_flight: %s\n", why.c_str());
    return 1;
  }
  std::ofstream out(path);
  out << DenseRoomScenarioYaml(lengths->front(), FLAGS_landmarks, 20.0);
  if (!out.flush()) {
    std::fprintf(stderr, "dense_flight: could not write %s\n", path.c_str());
    return 1;
  }
  return 0;
}

int Main() {
  if (!FLAGS_write_scenario.empty()) return WriteScenario(FLAGS_write_scenario);
  const std::optional<std::vector<double>> lengths = ParseList(FLAGS_lengths), rates = ParseList(FLAGS_rates);
  if (!lengths || !rates) {
    std::fprintf(stderr, "dense_flight: --lengths and --rates are comma-separated positive numbers\n");
    return 1;
  }
  std::printf("Dense room flight, %d landmarks, refine with covariances (keyframe interval %g s, median of %d "
              "run(s); targets for 145 s: <= 3 s, <= 250 MB)\n",
              FLAGS_landmarks, FLAGS_keyframe_interval, FLAGS_runs);
  Sweep("against the length, 20 Hz:", "length", *lengths,
        [](double length) { return Measure(length, 20.0); });
  char title[96];
  std::snprintf(title, sizeof(title), "against the observations per landmark (camera rate), %.0f s:",
                FLAGS_rate_length);
  Sweep(title, "rate", *rates, [](double rate) { return Measure(FLAGS_rate_length, rate); });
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
