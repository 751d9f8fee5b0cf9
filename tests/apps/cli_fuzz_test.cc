// Randomised bad input per subcommand, seeded: flags with random values
// (negative, huge, non-finite, binary, empty), spoiled dataset and scenario
// files (tests/fuzz_utils.h), --out at a user's folder or at the input. For
// every run: no death by a signal, no CHECK or assertion text, no file
// deleted or changed that obslam did not write, and a non-zero exit comes
// with a message on stderr that names a file or a flag.

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli_runner.h"
#include "fuzz_utils.h"

extern char** environ;

namespace obslam {
namespace {

namespace fs = std::filesystem;
using testing::ReadAll;

struct SpawnResult {
  bool signaled = false;
  int exit_code = -1;
  std::string err;
};

// Runs obslam with exactly these arguments (no shell), stdout discarded.
SpawnResult Obslam(const std::vector<std::string>& args, const std::string& scratch) {
  const std::string binary = std::string(OBSLAM_BINARY_DIR) + "/obslam";
  std::vector<char*> argv = {const_cast<char*>(binary.c_str())};
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const std::string err_path = scratch + "/stderr";
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  SpawnResult r;
  if (posix_spawn(&pid, binary.c_str(), &actions, nullptr, argv.data(), environ) == 0) {
    int status = 0;
    ::waitpid(pid, &status, 0);
    r.signaled = WIFSIGNALED(status);
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  posix_spawn_file_actions_destroy(&actions);
  r.err = ReadAll(err_path);
  return r;
}

// Every regular file under `dir` with its contents.
std::map<std::string, std::string> Snapshot(const std::string& dir) {
  std::map<std::string, std::string> files;
  for (auto it = fs::recursive_directory_iterator(dir); it != fs::recursive_directory_iterator(); ++it) {
    if (it->is_regular_file()) files[it->path().string()] = ReadAll(it->path().string());
  }
  return files;
}

// Flag values that a parser or a command must refuse (or accept) cleanly.
std::string RandomValue(std::mt19937* rng) {
  static const std::vector<std::string> kValues = {
      "-1", "-0.5", "0", "1", "3", "1e308", "-1e308", "nan", "inf", "", "abc", "\x1b[2J\x07", "\xff\xfe",
      std::string(3000, 'x'), "99999999999", "0x10", "--", "-", "true", "no", "1,2,x", "paper,plots", "auto",
      "free", "json", "/dev/zero", "/nonexistent"};
  return kValues[(*rng)() % kValues.size()];
}

class CliFuzz : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = new std::string(obslam::testing::FreshTempDir("cli_fuzz"));
    // A short flight, so that a run that happens to be valid is quick.
    std::ofstream(*root_ + "/short.yaml")
        << "initial: {position: [0, 0, 100], velocity: [0, 0.1, 0]}\n"
           "trajectory: {kind: segments, segments: [{duration: 2, specific_force: [0, 0, 9.81]},\n"
           "                                       {duration: 2, specific_force: [0.1, 0, 9.81]}]}\n"
           "landmarks: [{id: 1, position: [0, 10, 0]}, {id: 2, position: [100, 20, 0]}]\n"
           "visibility: [[1, 2], [1, 2]]\n"
           "imu: {rate_hz: 100, accel_noise: 0.01, gyro_noise_deg_s: 0.1}\n"
           "camera: {model: relative_position, rate_hz: 10, fov_half_angle_deg: 15, position_noise: 0.1}\n"
           "prior: {position_var: 1, velocity_var: 1, attitude_var: 0.0873}\n";
    const SpawnResult sim = Obslam({"simulate", "--quiet", "--scenario", *root_ + "/short.yaml", "--out", *root_ + "/base"},
                           *root_);
    ASSERT_EQ(sim.exit_code, 0) << sim.err;
  }
  static void TearDownTestSuite() {
    fs::remove_all(*root_);
    delete root_;
  }

  // One random invocation of `command`: some of its flags with random values,
  // a spoiled copy of the dataset or scenario, --out somewhere risky. With
  // `must_fail`, at least one flag or file is certainly bad (for commands
  // whose valid runs take long).
  void RunOnce(const std::string& command, const std::vector<std::string>& flags, bool must_fail,
               std::mt19937* rng, int trial) {
    const std::string dir = *root_ + "/" + command + std::to_string(trial);
    fs::create_directories(dir);
    // The user's files: a spoiled dataset and scenario, a folder of notes.
    fs::copy(*root_ + "/base", dir + "/data", fs::copy_options::recursive);
    fs::remove(dir + "/data/obslam-output.txt");  // the user's copy, not obslam's
    const char* files[] = {"dataset.yaml", "imu.csv", "observations.csv", "groundtruth.csv", "landmarks.csv"};
    const std::string spoiled = dir + "/data/" + files[(*rng)() % std::size(files)];
    std::ofstream(spoiled + ".new") << obslam::testing::CorruptHarder(ReadAll(spoiled), rng);
    fs::rename(spoiled + ".new", spoiled);
    std::ofstream(dir + "/scenario.yaml") << obslam::testing::CorruptHarder(ReadAll(*root_ + "/short.yaml"), rng);
    fs::create_directories(dir + "/notes");
    std::ofstream(dir + "/notes/thesis.tex") << "precious";

    std::vector<std::string> args = {command};
    for (const std::string& f : flags) {
      const std::uint32_t pick = (*rng)() % 8;
      if (f == "dataset" && pick < 7) {
        args.insert(args.end(), {"--dataset", dir + "/data"});
      } else if (f == "scenario" && pick < 6) {
        args.insert(args.end(), {"--scenario", pick < 3 ? dir + "/scenario.yaml" : *root_ + "/short.yaml"});
      } else if (f == "out" && pick < 7) {
        const std::string outs[] = {dir + "/out", dir + "/notes", dir + "/data", dir + "/out/"};
        args.insert(args.end(), {"--out", outs[(*rng)() % std::size(outs)]});
      } else if (f == "dataset" || f == "scenario" || f == "out" || (*rng)() % 8 != 0) {
        continue;  // most runs should reach the files
      } else if (f == "quiet" || f == "overwrite") {
        args.push_back(pick < 6 ? "--" + f : "--" + f + "=" + RandomValue(rng));
      } else if (pick < 4) {
        args.push_back("--" + f + "=" + RandomValue(rng));
      } else {
        args.insert(args.end(), {"--" + f, RandomValue(rng)});
      }
    }
    if (must_fail || (*rng)() % 4 == 0) {
      // Certainly bad: an unknown flag, a stray argument, a bad value.
      const std::string bad[] = {"--bogus", "stray", "--runs=1"};
      args.push_back(bad[(*rng)() % std::size(bad)]);
    }
    const auto before = Snapshot(dir);
    const SpawnResult r = Obslam(args, *root_);
    std::string shown;
    for (const std::string& a : args) {
      shown += " '";
      for (const char c : a.substr(0, 80)) shown += (c >= 0x20 && c < 0x7f) ? std::string(1, c) : std::string("?");
      shown += "'";
    }
    SCOPED_TRACE("obslam" + shown + "\nstderr: " + r.err);
    EXPECT_FALSE(r.signaled);
    // 3: `obslam ekf`'s filter was lost (commands.h's kExitFilterLost), said on stderr.
    const bool lost = command == "ekf" && r.exit_code == 3;
    EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 1 || r.exit_code == 2 || lost) << r.exit_code;
    if (lost) EXPECT_NE(r.err.find("the filter is lost"), std::string::npos);
    for (const char* crash : {"Check failed", "terminate called", "Assertion", "runtime error", "Sanitizer"}) {
      EXPECT_EQ(r.err.find(crash), std::string::npos) << crash;
    }
    if (r.exit_code != 0 && !lost) {
      EXPECT_EQ(r.err.rfind("obslam: ", 0), 0u);
      const bool names_something = r.err.find(dir) != std::string::npos || r.err.find(*root_) != std::string::npos ||
                                   r.err.find("--") != std::string::npos || r.err.find("argument") != std::string::npos ||
                                   r.err.find("obslam " + command) != std::string::npos;
      EXPECT_TRUE(names_something);
    }
    // Nothing obslam did not write is gone or changed; only --out DIR/ may be new.
    for (const auto& [path, contents] : before) {
      ASSERT_TRUE(fs::exists(path)) << path << " was deleted";
      EXPECT_EQ(ReadAll(path), contents) << path << " was changed";
    }
    fs::remove_all(dir);
  }

  static std::string* root_;
};

std::string* CliFuzz::root_ = nullptr;

// Each subcommand with every flag it takes (apps/commands.cc), 10 seeded
// runs; bench and demo only with a certainly bad argument (their valid runs
// take minutes).
constexpr int kRuns = 10;

TEST_F(CliFuzz, Observability) {
  std::mt19937 rng(101);
  for (int t = 0; t < kRuns; ++t) {
    RunOnce("observability", {"scenario", "format", "sign", "transition", "method", "rank_tol"}, false, &rng, t);
  }
}

TEST_F(CliFuzz, Simulate) {
  std::mt19937 rng(102);
  for (int t = 0; t < kRuns; ++t) {
    RunOnce("simulate", {"scenario", "out", "overwrite", "seed", "exact_initial", "quiet"}, false, &rng, t);
  }
}

TEST_F(CliFuzz, Refine) {
  std::mt19937 rng(103);
  for (int t = 0; t < kRuns; ++t) {
    RunOnce("refine",
            {"dataset", "out", "overwrite", "gauge", "biases", "linear_solver", "robust_loss", "landmark_prior",
             "max_iterations", "covariance", "quiet"},
            false, &rng, t);
  }
}

TEST_F(CliFuzz, Ekf) {
  std::mt19937 rng(104);
  for (int t = 0; t < kRuns; ++t) {
    RunOnce("ekf",
            {"dataset", "out", "overwrite", "variant", "landmark_init", "nis_gate", "sign", "frozen_geometry_s",
             "landmark_window_s", "quiet"},
            false, &rng, t);
  }
}

TEST_F(CliFuzz, Gauge) {
  std::mt19937 rng(105);
  for (int t = 0; t < kRuns; ++t) {
    RunOnce("gauge",
            {"dataset", "gauge", "biases", "linear_solver", "robust_loss", "landmark_prior", "max_iterations", "at",
             "format", "pwcs_segment_s", "null_space", "rank_tol", "quiet"},
            false, &rng, t);
  }
}

TEST_F(CliFuzz, Bench) {
  std::mt19937 rng(106);
  for (int t = 0; t < kRuns; ++t) {
    RunOnce("bench", {"out", "overwrite", "runs", "parts", "map_sizes", "scenario", "seed", "quiet"}, true, &rng, t);
  }
}

TEST_F(CliFuzz, Demo) {
  std::mt19937 rng(107);
  for (int t = 0; t < kRuns; ++t) RunOnce("demo", {"out", "overwrite", "runs", "quiet"}, true, &rng, t);
}

}  // namespace
}  // namespace obslam
