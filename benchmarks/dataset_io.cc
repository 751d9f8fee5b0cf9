// Simulating, writing and reading a dataset folder at scale: a 1,000 s flight
// with a 200 Hz IMU, a 25 Hz camera and 1,000 landmarks (about 20 in view).
// Target (issue 3): under 3 s each way, memory proportional to the files.
// Each phase runs in a child process so that its peak RSS is its own.
//
//   build/benchmarks/dataset_io [--runs=3] [--duration_s=1000] [--landmarks=1000] [--dir=/tmp/...]

#include <cstdio>
#include <filesystem>

#include <gflags/gflags.h>

#include "obslam/evaluation/benchmark_flights.h"
#include "obslam/evaluation/benchmark_utils.h"
#include "obslam/core/dataset_io.h"
#include "obslam/core/simulation.h"

DEFINE_int32(runs, 3, "timed runs per phase (the median is reported)");
DEFINE_double(duration_s, 1000.0, "flight duration [s]");
DEFINE_int32(landmarks, 1000, "number of landmarks");
DEFINE_string(dir, "", "dataset folder to write (default: a temporary directory, removed after)");

namespace obslam::evaluation {
namespace {

struct PhaseResult {
  double median_s = 0.0;
  double peak_rss_mb = 0.0;
  bool ok = false;
};

// Runs `phase` `runs` times in a child process: its median time and peak RSS.
template <typename Phase>
PhaseResult InChild(const Phase& phase) {
  return InChildProcess([&] {
           bool ok = true;
           const double t = MedianSeconds(FLAGS_runs, [&] { ok = ok && phase(); });
           return PhaseResult{t, PeakRssMb(), ok};
         })
      .value_or(PhaseResult{});
}

double FolderMb(const std::string& dir) {
  double bytes = 0.0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) bytes += static_cast<double>(e.file_size());
  return bytes / (1024.0 * 1024.0);
}

}  // namespace
}  // namespace obslam::evaluation

int main(int argc, char** argv) {
  using namespace obslam;
  using namespace obslam::evaluation;
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  const bool temporary = FLAGS_dir.empty();
  const std::string dir =
      temporary ? (std::filesystem::temp_directory_path() / ("obslam_dataset_io_" + std::to_string(getpid()))).string()
                : FLAGS_dir;
  const Scenario scenario = WeaveFlight(FLAGS_duration_s, FLAGS_landmarks, 200.0, 25.0, 1);

  const PhaseResult write = InChild([&] {
    StatusOr<SimulatedDataset> sim = SimulateDataset(scenario, {});
    return sim.ok() && WriteDataset(dir, sim.value().dataset).ok();
  });
  if (!write.ok) {
    std::printf("simulate + write failed\n");
    return 1;
  }
  std::size_t imu_rows = 0, observation_rows = 0;
  const PhaseResult read = InChild([&] {
    StatusOr<Dataset> d = ReadDataset(dir);
    if (d.ok()) {
      imu_rows = d.value().imu.size();
      observation_rows = d.value().observations.size();
    }
    return d.ok();
  });
  const StatusOr<Dataset> check = ReadDataset(dir);
  if (!read.ok || !check.ok()) {
    std::printf("read failed: %s\n", check.ok() ? "" : check.status().message().c_str());
    return 1;
  }
  const double mb = FolderMb(dir);
  std::printf("dataset: %.0f s, IMU %zu rows at 200 Hz, %zu observations (25 Hz camera, %d landmarks), "
              "%.1f MB on disk\n",
              FLAGS_duration_s, check.value().imu.size(), check.value().observations.size(), FLAGS_landmarks, mb);
  std::printf("simulate + write: median %.3f s over %d runs (target < 3 s), peak RSS %.0f MB\n", write.median_s,
              FLAGS_runs, write.peak_rss_mb);
  std::printf("read back:        median %.3f s over %d runs (target < 3 s), peak RSS %.0f MB "
              "(%.2f x the files)\n",
              read.median_s, FLAGS_runs, read.peak_rss_mb, read.peak_rss_mb / mb);
  if (temporary) std::filesystem::remove_all(dir);
  return 0;
}
