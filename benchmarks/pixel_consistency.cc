// Monte-Carlo consistency of the smoother on pixel tracks (monte_carlo.h):
// every run simulates a 12 s flight through a field of landmarks, seen by a
// stereo pair or one camera (1 px noise, tracks of 1-3 s), with its own seed
// (the initial estimate drawn from the prior), refines it, and compares the
// keyframe states with the truth. A consistent smoother's NEES averaged over
// the runs lies in the 95% interval of chi2(N d) / N at 95% of the keyframes.
//
//   build/benchmarks/pixel_consistency [--runs=25] [--cameras=stereo|mono|both]

#include <cstdio>
#include <string>

#include <gflags/gflags.h>

#include "obslam/core/scenario_loader.h"
#include "obslam/evaluation/monte_carlo.h"

DEFINE_int32(runs, 25, "Monte-Carlo runs (seeds 1..runs)");
DEFINE_string(cameras, "both", "stereo, mono or both");
DEFINE_int32(threads, 2, "runs in parallel");

namespace obslam::evaluation {
namespace {

// Three segments of different specific force (the accelerometer sees the
// motion change), forward cameras 10 cm apart (camera z = body x).
std::string PixelScenario(bool stereo) {
  std::string yaml =
      "name: pixel-consistency-" + std::string(stereo ? "stereo" : "mono") + "\n"
      "initial: {position: [0, 0, 2], velocity: [1.5, 0, 0]}\n"
      "trajectory: {kind: segments, segments: [{duration: 4, specific_force: [0, 0.4, 9.81]},"
      " {duration: 4, specific_force: [0.3, -0.4, 10.1]}, {duration: 4, specific_force: [-0.2, 0, 9.6]}]}\n"
      "landmarks: {random: {count: 2500, min: [-2, -15, -4], max: [40, 15, 8], seed: 2}}\n"
      "imu: {rate_hz: 100, accel_noise: 0.01, gyro_noise_deg_s: 0.05}\n"
      "prior: {position_var: 1.0e-4, velocity_var: 1.0e-4, attitude_var: 1.0e-4}\n"
      "camera:\n  model: pinhole\n  rate_hz: 10\n  pixel_noise: 1\n  cameras:\n"
      "    - {T_BS: [0, 0, 1, 0.1, -1, 0, 0, 0.05, 0, -1, 0, 0, 0, 0, 0, 1], resolution: [640, 480],\n"
      "       intrinsics: [400, 400, 319.5, 239.5], distortion_model: radial-tangential,\n"
      "       distortion_coefficients: [-0.25, 0.06, 0.0005, -0.0003]}\n";
  if (stereo) {
    yaml +=
        "    - {T_BS: [0, 0, 1, 0.1, -1, 0, 0, -0.05, 0, -1, 0, 0, 0, 0, 0, 1], resolution: [640, 480],\n"
        "       intrinsics: [405, 402, 321, 238], distortion_model: none}\n";
  }
  return yaml + "  tracks: {per_frame: 40, length_s: [1, 3], range: [0.5, 30]}\n";
}

int Run() {
  if (FLAGS_cameras != "stereo" && FLAGS_cameras != "mono" && FLAGS_cameras != "both") {
    std::fprintf(stderr, "pixel_consistency: --cameras must be stereo, mono or both\n");
    return 2;
  }
  for (const bool stereo : {true, false}) {
    if (FLAGS_cameras == (stereo ? "mono" : "stereo")) continue;
    StatusOr<Scenario> scenario = LoadScenarioFromString(PixelScenario(stereo), "pixel-consistency.yaml");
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
  gflags::SetUsageMessage("Monte-Carlo NEES of the smoother on pixel tracks (stereo and monocular)");
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  return obslam::evaluation::Run();
}
