// Monte-Carlo consistency of the smoother and the EKFs on pixel tracks
// (monte_carlo.h): every run simulates a 12 s flight through a field of
// landmarks, seen by a stereo pair or one camera (1 px noise, tracks of 1-3
// s), with its own seed (the initial estimate drawn from the prior), runs
// the standard, FEJ and invariant EKFs and refines it, and compares the
// states at the camera epochs with the truth. A consistent estimator's NEES
// averaged over the runs lies in the 95% interval of chi2(N d) / N at 95% of
// the epochs.
//
//   build/benchmarks/pixel_consistency [--runs=25] [--cameras=stereo|mono|both]

#include <cstdio>
#include <string>

#include <gflags/gflags.h>

#include "obslam/core/scenario_loader.h"
#include "obslam/evaluation/benchmark_flights.h"
#include "obslam/evaluation/monte_carlo.h"

DEFINE_int32(runs, 25, "Monte-Carlo runs (seeds 1..runs)");
DEFINE_string(cameras, "both", "stereo, mono or both");
DEFINE_int32(threads, 2, "runs in parallel");

namespace obslam::evaluation {
namespace {

int Run() {
  if (FLAGS_cameras != "stereo" && FLAGS_cameras != "mono" && FLAGS_cameras != "both") {
    std::fprintf(stderr, "pixel_consistency: --cameras must be stereo, mono or both\n");
    return 2;
  }
  for (const bool stereo : {true, false}) {
    if (FLAGS_cameras == (stereo ? "mono" : "stereo")) continue;
    StatusOr<Scenario> scenario = LoadScenarioFromString(SwervePixelScenarioYaml(stereo), "pixel-consistency.yaml");
    if (!scenario.ok()) {
      std::fprintf(stderr, "pixel_consistency: %s\n", scenario.status().message().c_str());
      return 1;
    }
    MonteCarloOptions options;
    options.runs = FLAGS_runs;
    options.threads = FLAGS_threads;
    options.progress = [](int done, int total) { std::fprintf(stderr, "\r%d of %d runs", done, total); };
    StatusOr<MonteCarloResult> result = RunMonteCarlo(scenario.value(), options);
    std::fprintf(stderr, "\n");
    if (!result.ok()) {
      std::fprintf(stderr, "pixel_consistency: %s\n", result.status().message().c_str());
      return 1;
    }
    std::printf("%s, %d runs, %zu keyframes\n%s\n", scenario.value().name.c_str(), result.value().runs,
                result.value().t_ns.size(), FormatMonteCarloTable(result.value()).c_str());
  }
  return 0;
}

}  // namespace
}  // namespace obslam::evaluation

int main(int argc, char** argv) {
  gflags::SetUsageMessage("Monte-Carlo NEES of the smoother and the EKFs on pixel tracks (stereo and monocular)");
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  return obslam::evaluation::Run();
}
