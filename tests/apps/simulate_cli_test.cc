// End-to-end tests of `obslam simulate`.

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "cli_runner.h"
#include "test_utils.h"

namespace obslam {
namespace {

using testing::ReadAll;
using testing::RunObslam;

TEST(SimulateCli, WritesTheDatasetFolderReproducibly) {
  const std::string dir = testing::FreshTempDir("simulate");
  const auto a = RunObslam("simulate --scenario paper-section-6 --out " + dir + "/a --seed 7 --quiet", "sim_a");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_TRUE(a.err.empty());
  EXPECT_NE(a.out.find("10001 IMU samples"), std::string::npos) << a.out;
  EXPECT_NE(a.out.find("3750 observations of 2 landmarks"), std::string::npos) << a.out;
  for (const char* f : {"dataset.yaml", "imu.csv", "observations.csv", "groundtruth.tum", "groundtruth.csv", "landmarks.csv"}) {
    EXPECT_TRUE(std::filesystem::exists(dir + "/a/" + f)) << f;
  }
  const auto b = RunObslam("simulate --scenario paper-section-6 --out " + dir + "/b --seed 7", "sim_b");
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_NE(b.err.find("simulate: writing"), std::string::npos);  // progress without --quiet
  const auto c = RunObslam("simulate --scenario paper-section-6 --out " + dir + "/c --seed 8 --quiet", "sim_c");
  ASSERT_EQ(c.exit_code, 0) << c.err;
  for (const char* f : {"dataset.yaml", "imu.csv", "observations.csv"}) {
    EXPECT_EQ(ReadAll(dir + "/a/" + f), ReadAll(dir + "/b/" + f)) << f << " differs for the same seed";
    EXPECT_NE(ReadAll(dir + "/a/" + f), ReadAll(dir + "/c/" + f)) << f << " equal for another seed";
  }
  // Overwriting a dataset folder is allowed; its contents are replaced.
  const auto again = RunObslam("simulate --scenario paper-case-1 --out " + dir + "/a --quiet", "sim_again");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(ReadAll(dir + "/a/observations.csv").find("x [m]"), std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST(SimulateCli, RefusesBadInputWithoutWritingAnything) {
  const std::string dir = testing::FreshTempDir("simulate_bad");
  std::ofstream(dir + "/bad.yaml") << "name: x\n";
  const auto bad = RunObslam("simulate --scenario " + dir + "/bad.yaml --out " + dir + "/out", "sim_bad");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("bad.yaml"), std::string::npos) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/out"));
  // A folder that is not a dataset is never replaced.
  std::filesystem::create_directories(dir + "/precious");
  std::ofstream(dir + "/precious/notes.txt") << "keep me";
  const auto refuse = RunObslam("simulate --scenario paper-case-2 --out " + dir + "/precious --quiet", "sim_refuse");
  EXPECT_EQ(refuse.exit_code, 1);
  EXPECT_EQ(ReadAll(dir + "/precious/notes.txt"), "keep me");
  EXPECT_EQ(RunObslam("simulate --scenario paper-case-2", "sim_noout").exit_code, 2);
  EXPECT_EQ(RunObslam("simulate --scenario paper-case-2 --out " + dir + "/x --seed -3", "sim_seed").exit_code, 2);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace obslam
