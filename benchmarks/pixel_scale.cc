// The smoother's speed and memory on stereo pixel tracks against the flight's
// length (issue 15's target: a 600 s stereo flight at 20 Hz, refine with
// covariances <= 10 s on 2 cores). The flight (PixelCorridorScenarioYaml):
// east at 1.5 m/s through a corridor of landmarks, weaving, seen by a forward
// stereo pair at 20 Hz, 20 tracks per frame of 1-3 s (about 10 new tracks a
// second: 6,000 over 600 s), 1 px noise, an IMU at 200 Hz with the noise it
// states (so the noise estimate finds nothing to correct), random-walk biases,
// from a draw of the first-state prior. Per length: refine as the command
// line runs it (filter initialisation, solve, re-triangulation, outlier test,
// noise check, covariances), in a child process for its peak memory; the
// phases' times from RefineResult, the position RMSE after the 4-DoF
// alignment (the prior draw's yaw, unobservable, turns the whole flight), and
// the log-log slope of the wall time against the length.
//
//   build/benchmarks/pixel_scale [--lengths=30,60,120,240] [--runs=1] [--keyframe_interval=S]
//   build/benchmarks/pixel_scale --lengths=600 --keyframe_interval=0.25

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include <gflags/gflags.h>

#include "obslam/core/scenario_loader.h"
#include "obslam/core/simulation.h"
#include "obslam/evaluation/benchmark_flights.h"
#include "obslam/evaluation/benchmark_utils.h"
#include "obslam/evaluation/refine_figures.h"

DEFINE_string(lengths, "30,60,120,240", "flight lengths [s], comma-separated");
DEFINE_int32(runs, 1, "timed runs per length (the median is reported)");
DEFINE_int32(threads, 2, "Ceres threads");
DEFINE_double(keyframe_interval, 0.0,
              "seconds between keyframes (refine --keyframe_interval); 0: every camera frame is one");

namespace obslam::evaluation {
namespace {

int Main() {
  std::printf("Stereo pixel tracks, refine with covariances (%d threads, keyframe interval %g s; median of %d "
              "run(s) per length)\n",
              FLAGS_threads, FLAGS_keyframe_interval, FLAGS_runs);
  SmootherOptions options;
  options.num_threads = FLAGS_threads;
  options.keyframe_interval_s = FLAGS_keyframe_interval;
  std::printf("  %8s %9s %9s %9s %10s %10s %10s %10s %8s %9s %8s\n", "length", "keyframes", "landmarks", "pixels",
              "wall [s]", "init [s]", "solve [s]", "cov [s]", "iters", "peak MB", "RMSE 4dof");
  const std::optional<std::vector<double>> lengths = ParseList(FLAGS_lengths);
  if (!lengths) {
    std::fprintf(stderr, "pixel_scale: --lengths is comma-separated positive numbers\n");
    return 1;
  }
  std::vector<double> measured_lengths, wall_s;
  for (double length : *lengths) {
    const StatusOr<Scenario> s = LoadScenarioFromString(PixelCorridorScenarioYaml(length), "pixel-corridor.yaml");
    if (!s.ok()) {
      std::fprintf(stderr, "pixel_scale: %s\n", s.status().message().c_str());
      return 1;
    }
    SimulationOptions sim;
    sim.seed = 1;
    const StatusOr<SimulatedDataset> simulated = SimulateDataset(s.value(), sim);
    if (!simulated.ok()) {
      std::fprintf(stderr, "pixel_scale: %s\n", simulated.status().message().c_str());
      return 1;
    }
    const Dataset& d = simulated.value().dataset;
    const std::optional<RefineFigures> median = MedianRefine(d, options, FLAGS_runs);
    if (!median) {
      std::printf("  %7.0fs  refine failed or did not converge\n", length);
      continue;
    }
    const RefineFigures& m = *median;
    std::printf("  %7.0fs %9d %9d %9zu %10.2f %10.2f %10.2f %10.2f %8d %9.0f %6.1f cm\n", length, m.keyframes,
                m.landmarks, d.pixel_observations.size(), m.wall_s, m.init_s, m.solve_s - m.init_s, m.covariance_s,
                m.iterations, m.rss_mb, 100.0 * m.rmse_m);
    std::fflush(stdout);
    measured_lengths.push_back(length);
    wall_s.push_back(m.wall_s);
  }
  if (measured_lengths.size() >= 2) {
    std::printf("log-log slope of the wall time against the length: %.2f\n", LogLogSlope(measured_lengths, wall_s));
  }
  std::printf("init: the EKF pass and every solve before the last (noise and outlier rounds); solve: the last; "
              "cov: covariances of every state and landmark\n");
  return 0;
}

}  // namespace
}  // namespace obslam::evaluation

int main(int argc, char** argv) {
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  return obslam::evaluation::Main();
}
