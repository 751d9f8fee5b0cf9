// Writes that fail say why (errno, not "write failed"), and leave nothing;
// a simulation that would write a predictably huge dataset is refused or
// warned about before it draws a sample.

#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>

#include <gtest/gtest.h>

#include "io_test_utils.h"
#include "obslam/core/file_io.h"
#include "obslam/core/scenario_loader.h"
#include "obslam/core/simulation.h"

namespace obslam {
namespace {

using testing::ScratchDir;

TEST(WriteErrors, AFailedWriteNamesTheCauseAndLeavesNothing) {
  ScratchDir dir;
  const std::string path = dir.File("big.csv");
  // In a child limited to 4 KiB files (ulimit -f), SIGXFSZ ignored as obslam
  // does: write(2) fails with EFBIG, as it fails with ENOSPC on a full disk.
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{4096, 4096};
    ::setrlimit(RLIMIT_FSIZE, &limit);
    const Status s = WriteFileAtomically(path, std::string(100000, 'x'));
    ::_exit(s.message() == path + ": write failed: File too large" ? 0 : 1);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 0) << "the message did not name the cause";
  EXPECT_TRUE(std::filesystem::is_empty(dir.path())) << "a temporary file was left";
  EXPECT_EQ(WriteFileAtomically(dir.File("no/such/dir/f"), "x").message(),
            dir.File("no/such/dir/f") + ": cannot create file: No such file or directory");
}

Scenario Flight(double rate_hz, double duration_s) {
  const std::string yaml =
      "initial: {position: [0, 0, 100], velocity: [0, 0.1, 0]}\n"
      "trajectory: {kind: segments, segments: [{duration: " + std::to_string(duration_s) +
      ", specific_force: [0, 0, 9.81]}]}\n"
      "landmarks: [{id: 1, position: [0, 10, 0]}]\n"
      "visibility: [[1]]\n"
      "imu: {rate_hz: " + std::to_string(rate_hz) + ", accel_noise: 0.01, gyro_noise_deg_s: 0.1}\n"
      "camera: {model: relative_position, rate_hz: 25, position_noise: 0.1}\n";
  return LoadScenarioFromString(yaml, "flight.yaml").value();
}

TEST(WriteErrors, HugeDatasetsAreRefusedBeforeTheWork) {
  // Issue 11: 10 kHz for 1,000 s wrote 5.1 GB without a word.
  const Scenario huge = Flight(1e4, 1000.0);
  std::vector<std::string> warnings;
  SimulationOptions options;
  bool checked = false;
  options.check_size = [&](const DatasetSizeEstimate& e) {
    checked = true;
    EXPECT_EQ(e.imu_rows, 10'000'001u);
    EXPECT_EQ(e.observation_rows, 25'000u);
    EXPECT_NEAR(static_cast<double>(e.total_bytes), 5.1e9, 0.1e9);
    EXPECT_EQ(e.largest_file, "groundtruth.csv");
    return CheckDatasetSize(e, UINT64_MAX, &warnings);
  };
  const Status refused = SimulateDataset(huge, options).status();
  EXPECT_TRUE(checked);
  EXPECT_EQ(refused.message(),
            "the dataset would be about 5.1 GB: 10000001 IMU samples (10000 Hz over 1000 s), each with ground truth "
            "in groundtruth.tum and groundtruth.csv, 25000 observations; groundtruth.csv alone about 2.4 GB, more "
            "than the 2 GiB obslam reads in one file; lower imu.rate_hz or shorten the flight (the segments' "
            "durations, or duration_s)");

  // Readable but larger than the free space; large enough to warn.
  const Scenario large = Flight(2500.0, 1000.0);
  StatusOr<std::unique_ptr<Trajectory>> trajectory = MakeTrajectory(large);
  const DatasetSizeEstimate e =
      EstimateDatasetSize(large, *trajectory.value(), BuildObservationSchedule(large, *trajectory.value()).value());
  EXPECT_NE(CheckDatasetSize(e, e.total_bytes - 1, &warnings).message().find(", but only 1.3 GB are free where it goes"),
            std::string::npos);
  EXPECT_TRUE(warnings.empty());
  EXPECT_TRUE(CheckDatasetSize(e, UINT64_MAX, &warnings).ok());
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0].rfind("writing a large dataset, about 1.3 GB: 2500001 IMU samples (2500 Hz over 1000 s)", 0), 0u)
      << warnings[0];
  // The paper's flight passes without a word.
  warnings.clear();
  const Scenario paper = Flight(100.0, 100.0);
  options.check_size = [&](const DatasetSizeEstimate& s) { return CheckDatasetSize(s, UINT64_MAX, &warnings); };
  EXPECT_TRUE(SimulateDataset(paper, options).ok());
  EXPECT_TRUE(warnings.empty());
}

}  // namespace
}  // namespace obslam
