// `obslam observability --dataset DIR` and `--over_time DIR` end to end.

#include <algorithm>
#include <filesystem>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.h"

namespace obslam {
namespace {

using testing::ReadAll;
using testing::RunObslam;

TEST(ObservabilityDatasetCli, RecordedFlightGetsBothAnalysesAndTheirHistory) {
  const std::string dir = testing::FreshTempDir("obs_dataset");
  ASSERT_EQ(RunObslam("simulate --scenario paper-case-2 --out " + dir + "/data --quiet", "obsd_sim").exit_code, 0);
  const auto r = RunObslam("observability --dataset " + dir + "/data --format json", "obsd_json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["source"], "the ground truth");
  EXPECT_EQ(j["time_varying"]["nullity"], 4);
  EXPECT_EQ(j["pwcs"]["nullity"], 3);
  EXPECT_EQ(j["pwcs"]["segments"].size(), 2u);
  EXPECT_NE(j["pwcs"]["segments_source"].get<std::string>().find("found"), std::string::npos);

  // With constant biases, along the recorded states (camera-rate steps): the
  // flight holds its attitude, so the tilt/bias pairs are free.
  const auto b = RunObslam("observability --dataset " + dir + "/data --format json --biases constant", "obsd_bias");
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const auto jb = nlohmann::json::parse(b.out);
  EXPECT_EQ(jb["with_biases"]["nullity"], 6);
  const auto& null = jb["with_biases"]["null_space"];
  EXPECT_NE(std::find(null.begin(), null.end(), "roll_accel_bias"), null.end()) << null;
  EXPECT_NE(std::find(null.begin(), null.end(), "pitch_accel_bias"), null.end()) << null;

  const auto t = RunObslam("observability --dataset " + dir + "/data --over_time " + dir + "/history", "obsd_time");
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_NE(t.out.find("yaw (time_varying): never below half its prior"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("yaw (pwcs): below half its prior from t = 50"), std::string::npos) << t.out;
  EXPECT_TRUE(std::filesystem::exists(dir + "/history/observability_over_time.csv"));
  EXPECT_NE(ReadAll(dir + "/history/observability_over_time.csv").find("time_varying,yaw,"), std::string::npos);

  // With biases, the bias axes too: across gravity the accelerometer bias
  // stays at its prior on this level flight, along gravity it is observed.
  const auto tb = RunObslam("observability --dataset " + dir + "/data --biases constant --over_time " + dir +
                                "/history_biases", "obsd_time_biases");
  ASSERT_EQ(tb.exit_code, 0) << tb.err;
  EXPECT_NE(tb.out.find("accel_bias_x (time_varying): never below half its prior"), std::string::npos) << tb.out;
  EXPECT_NE(tb.out.find("accel_bias_z (time_varying): below half its prior from t = "), std::string::npos) << tb.out;
  EXPECT_NE(ReadAll(dir + "/history_biases/observability_over_time.csv").find("time_varying,gyro_bias_z,"),
            std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST(ObservabilityDatasetCli, ScenarioOrDatasetExactlyOne) {
  EXPECT_EQ(RunObslam("observability", "obsd_none").exit_code, 2);
  EXPECT_EQ(RunObslam("observability --scenario paper-case-1 --dataset x", "obsd_both").exit_code, 2);
  const auto missing = RunObslam("observability --dataset /nonexistent/obslam", "obsd_missing");
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.err.find("/nonexistent/obslam"), std::string::npos) << missing.err;
}

}  // namespace
}  // namespace obslam
