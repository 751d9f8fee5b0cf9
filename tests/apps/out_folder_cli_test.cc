// What `--out DIR` replaces, end to end: never the input, never a folder
// another command or the user wrote, never a file obslam did not write; and
// a run killed at any moment leaves nothing the next run does not repair.

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <vector>
#include <thread>

#include <gtest/gtest.h>

#include "cli_runner.h"

namespace obslam {
namespace {

namespace fs = std::filesystem;
using testing::ReadAll;
using testing::RunObslam;

// Every file under `dir` with its contents.
std::map<std::string, std::string> Snapshot(const std::string& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_regular_file()) files[fs::relative(e.path(), dir).string()] = ReadAll(e.path().string());
  }
  return files;
}

TEST(OutFolderCli, NeverReplacesTheInput) {
  const std::string dir = testing::FreshTempDir("out_input");
  ASSERT_EQ(RunObslam("simulate --scenario paper-case-2 --exact_initial --quiet --out " + dir + "/d", "oi_sim").exit_code, 0);
  const auto before = Snapshot(dir);
  for (const char* command : {"refine", "ekf"}) {
    for (const char* extra : {"", " --overwrite"}) {
      const auto r = RunObslam(std::string(command) + " --dataset " + dir + "/d --out " + dir + "/d --quiet" + extra, std::string("oi_") + command);
      EXPECT_EQ(r.exit_code, 1) << r.err;
      EXPECT_NE(r.err.find(dir + "/d: holds the input " + dir + "/d;"), std::string::npos) << r.err;
    }
  }
  EXPECT_EQ(Snapshot(dir), before);
  // The dataset inside an output folder of the same command (issue 11: `demo
  // --out d` then `refine --dataset d/dataset --out d` deleted d/dataset).
  ASSERT_EQ(RunObslam("ekf --dataset " + dir + "/d --out " + dir + "/r --quiet", "oi_ekf").exit_code, 0);
  fs::copy(dir + "/d", dir + "/r/dataset", fs::copy_options::recursive);
  const auto r_before = Snapshot(dir + "/r");
  for (const char* extra : {"", " --overwrite"}) {
    const auto r = RunObslam("ekf --dataset " + dir + "/r/dataset --out " + dir + "/r --quiet" + extra, "oi_inside");
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_NE(r.err.find(dir + "/r: holds the input " + dir + "/r/dataset;"), std::string::npos) << r.err;
  }
  EXPECT_EQ(Snapshot(dir + "/r"), r_before);
  fs::remove_all(dir);
}

TEST(OutFolderCli, SimulateKeepsAUsersLogsNextToAHandWrittenDatasetYaml) {
  const std::string dir = testing::FreshTempDir("out_logs");
  const std::string logs = dir + "/logs";
  fs::create_directories(logs + "/raw");
  std::ofstream(logs + "/dataset.yaml") << "gravity: 9.81\n";
  std::ofstream(logs + "/imu.csv") << "#timestamp [ns],w_RS_S_x [rad s^-1]\n";
  std::ofstream(logs + "/raw/flight.bag") << "bag";
  const auto before = Snapshot(dir);
  const auto r = RunObslam("simulate --scenario paper-case-2 --quiet --out " + logs, "ol_sim");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("not an output folder of `obslam simulate` (no obslam-output.txt) and holds dataset.yaml, "
                       "imu.csv, raw/"),
            std::string::npos)
      << r.err;
  const auto o = RunObslam("simulate --scenario paper-case-2 --quiet --overwrite --out " + logs, "ol_over");
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_NE(o.err.find("dataset.yaml, imu.csv in it were not written by `obslam simulate` and would be overwritten"),
            std::string::npos)
      << o.err;
  EXPECT_EQ(Snapshot(dir), before);
  // A folder of another command is not simulate's to replace.
  ASSERT_EQ(RunObslam("simulate --scenario paper-case-2 --exact_initial --quiet --out " + dir + "/ds", "ol_ds").exit_code, 0);
  ASSERT_EQ(RunObslam("ekf --dataset " + dir + "/ds --out " + dir + "/e --quiet", "ol_ekf").exit_code, 0);
  const auto e = RunObslam("simulate --scenario paper-case-2 --quiet --out " + dir + "/e", "ol_e");
  EXPECT_EQ(e.exit_code, 1);
  EXPECT_NE(e.err.find("holds the output of `obslam ekf`, not of `obslam simulate`"), std::string::npos) << e.err;
  EXPECT_TRUE(fs::exists(dir + "/e/trajectory.tum"));
  fs::remove_all(dir);
}

// SIGKILLs `obslam simulate` after a seeded random delay, many times over the
// same --out: whatever the moment, the next run leaves DIR complete and no
// hidden sibling behind.
TEST(OutFolderCli, ARunKilledAtAnyMomentIsRepairedByTheNext) {
  const std::string dir = testing::FreshTempDir("out_kill");
  const std::string out = dir + "/out";
  ASSERT_EQ(RunObslam("simulate --scenario paper-section-6 --quiet --out " + out, "ok_first").exit_code, 0);
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> delay_ms(0, 150);  // simulate takes ~0.1 s (Release)
  for (int trial = 0; trial < 6; ++trial) {
    const pid_t pid = ::fork();
    if (pid == 0) {
      std::freopen("/dev/null", "w", stdout);
      std::freopen("/dev/null", "w", stderr);
      const std::string binary = std::string(OBSLAM_BINARY_DIR) + "/obslam";
      ::execl(binary.c_str(), binary.c_str(), "simulate", "--scenario", "paper-section-6", "--quiet", "--seed",
              std::to_string(trial + 2).c_str(), "--out", out.c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms(rng)));
    ::kill(pid, SIGKILL);
    int status = 0;
    ::waitpid(pid, &status, 0);
    const auto again = RunObslam("simulate --scenario paper-case-1 --quiet --out " + out, "ok_again");
    ASSERT_EQ(again.exit_code, 0) << again.err;
    for (const auto& e : fs::directory_iterator(dir)) EXPECT_EQ(e.path().filename(), "out") << again.err;
    for (const char* f : {"dataset.yaml", "imu.csv", "observations.csv", "obslam-output.txt"}) {
      EXPECT_TRUE(fs::exists(out + "/" + f)) << f;
    }
    // A note for each repair, naming what was done.
    if (!again.err.empty()) {
      EXPECT_NE(again.err.find("simulate: note: "), std::string::npos) << again.err;
    }
  }
  fs::remove_all(dir);
}

// Two runs writing one --out at once: both succeed one after the other, or
// the one that finishes second refuses, saying another process replaced the
// folder; either way DIR is one complete output and nothing is left beside it.
TEST(OutFolderCli, ConcurrentWritersLeaveOneCompleteOutput) {
  const std::string dir = testing::FreshTempDir("out_concurrent");
  const std::string out = dir + "/out";
  for (int trial = 0; trial < 3; ++trial) {
    std::vector<pid_t> pids;
    for (int seed : {1, 2}) {
      const pid_t pid = ::fork();
      if (pid == 0) {
        std::freopen("/dev/null", "w", stdout);
        std::freopen((dir + "/err" + std::to_string(seed)).c_str(), "w", stderr);
        const std::string binary = std::string(OBSLAM_BINARY_DIR) + "/obslam";
        ::execl(binary.c_str(), binary.c_str(), "simulate", "--scenario", "paper-case-2", "--quiet", "--seed",
                std::to_string(seed).c_str(), "--out", out.c_str(), static_cast<char*>(nullptr));
        ::_exit(127);
      }
      pids.push_back(pid);
    }
    int failures = 0;
    for (std::size_t i = 0; i < pids.size(); ++i) {
      int status = 0;
      ::waitpid(pids[i], &status, 0);
      ASSERT_TRUE(WIFEXITED(status));
      const std::string err = ReadAll(dir + "/err" + std::to_string(i + 1));
      if (WEXITSTATUS(status) != 0) {
        ++failures;
        EXPECT_EQ(WEXITSTATUS(status), 1);
        EXPECT_NE(err.find("another obslam process (`obslam simulate`, pid "), std::string::npos) << err;
      }
    }
    EXPECT_LE(failures, 1);
    for (const char* f : {"dataset.yaml", "imu.csv", "observations.csv", "obslam-output.txt"}) {
      EXPECT_TRUE(fs::exists(out + "/" + f)) << f;
    }
    for (const auto& e : fs::directory_iterator(dir)) {
      EXPECT_EQ(e.path().filename().string().rfind(".out", 0), std::string::npos) << e.path();
    }
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace obslam
