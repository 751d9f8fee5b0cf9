// What must never pass silently (issue: silent wrong results): an RMSE over
// no ground-truth sample, observations left out of the IMU log, a filter that
// rejects most observations.

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.h"

namespace obslam {
namespace {

using testing::ReadAll;
using testing::RunObslam;

// Rewrites each data line of a CSV or TUM file through `edit`.
void EditLines(const std::string& path, const std::function<std::string(const std::string&)>& edit) {
  std::istringstream in(ReadAll(path));
  std::ostringstream out;
  for (std::string line; std::getline(in, line);) out << (line.empty() || line[0] == '#' ? line : edit(line)) << "\n";
  std::ofstream(path) << out.str();
}

std::string Simulated(const std::string& tag, const std::string& flags = "") {
  const std::string dir = testing::FreshTempDir(tag);
  EXPECT_EQ(RunObslam("simulate --scenario paper-case-2 --out " + dir + "/data --quiet " + flags, tag + "_sim").exit_code,
            0);
  return dir;
}

TEST(SilentResultsCli, GroundTruthThatCoversNoKeyframeGivesNoRmse) {
  // From the true initial state: with the paper's 17 deg prior the standard
  // EKF is often lost (exit status 3), which is not this test's subject.
  const std::string dir = Simulated("norms", "--exact_initial");
  // Shift the ground truth by 1000 s.
  EditLines(dir + "/data/groundtruth.csv", [](const std::string& l) {
    const std::size_t c = l.find(',');
    return std::to_string(std::stoll(l.substr(0, c)) + 1'000'000'000'000LL) + l.substr(c);
  });
  EditLines(dir + "/data/groundtruth.tum", [](const std::string& l) {
    const std::size_t c = l.find(' ');
    std::ostringstream t;
    t.precision(12);
    t << std::stod(l.substr(0, c)) + 1000.0;
    return t.str() + l.substr(c);
  });
  for (const char* command : {"refine", "ekf"}) {
    const auto r = RunObslam(std::string(command) + " --dataset " + dir + "/data --out " + dir + "/" + command +
                                 " --quiet",
                             std::string("norms_") + command);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.out.find("RMSE position"), std::string::npos) << command << ": " << r.out;
    EXPECT_NE(r.err.find("no RMSE: no time of the estimate is covered by the ground truth"), std::string::npos)
        << command << ": " << r.err;
    const auto j = nlohmann::json::parse(ReadAll(dir + "/" + command + "/summary.json"));
    EXPECT_FALSE(j.contains("rmse")) << command;
    EXPECT_NE(j["rmse_note"].get<std::string>().find("1000.000"), std::string::npos) << command;
  }
  std::filesystem::remove_all(dir);
}

TEST(SilentResultsCli, ObservationsAfterTheImuLogAreReported) {
  const std::string dir = Simulated("dropped");
  // Keep the IMU log up to 80 s of the 100 s flight.
  std::istringstream in(ReadAll(dir + "/data/imu.csv"));
  std::ostringstream kept;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line[0] != '#' && std::stoll(line.substr(0, line.find(','))) > 80'000'000'000LL) continue;
    kept << line << "\n";
  }
  std::ofstream(dir + "/data/imu.csv") << kept.str();
  const auto r = RunObslam("refine --dataset " + dir + "/data --out " + dir + "/out --quiet", "dropped_refine");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("observations and position fixes outside the IMU log"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("to 99.960 s"), std::string::npos) << r.err;
  const auto j = nlohmann::json::parse(ReadAll(dir + "/out/summary.json"));
  EXPECT_GT(j["dropped_observations"].get<int>(), 0);
  EXPECT_EQ(j["warnings"].size(), 1u);
  std::filesystem::remove_all(dir);
}

TEST(SilentResultsCli, ALostFilterSaysSoWithItsOwnExitStatus) {
  const std::string dir = Simulated("lost");
  // Gravity wrong by half: the INS falls away and the gate rejects the rest.
  EditLines(dir + "/data/dataset.yaml", [](const std::string& l) {
    return l.rfind("gravity:", 0) == 0 ? std::string("gravity: 4.9") : l;
  });
  const auto r = RunObslam("ekf --dataset " + dir + "/data --out " + dir + "/out --quiet", "lost_ekf");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("the filter is lost"), std::string::npos) << r.err;
  // The outputs are written: a lost filter is a benchmark result.
  const auto j = nlohmann::json::parse(ReadAll(dir + "/out/summary.json"));
  ASSERT_TRUE(j["lost"].is_object()) << j.dump();
  EXPECT_GT(j["lost"]["at_s"].get<double>(), 0.0);
  EXPECT_LE(j["lost"]["at_s"].get<double>(), 100.0);
  EXPECT_NE(j["lost"]["why"].get<std::string>().find("the filter is lost"), std::string::npos);
  ASSERT_FALSE(j["warnings"].empty());
  // And a filter that keeps lock says nothing of the kind.
  const std::string good = Simulated("not_lost", "--exact_initial");
  const auto g = RunObslam("ekf --dataset " + good + "/data --out " + good + "/out --quiet", "notlost_ekf");
  ASSERT_EQ(g.exit_code, 0) << g.err;
  EXPECT_EQ(g.err.find("lost"), std::string::npos) << g.err;
  EXPECT_TRUE(nlohmann::json::parse(ReadAll(good + "/out/summary.json"))["lost"].is_null());
  std::filesystem::remove_all(dir);
  std::filesystem::remove_all(good);
}

}  // namespace
}  // namespace obslam
