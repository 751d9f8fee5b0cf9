// End-to-end tests of `obslam help`, `obslam observability` and `obslam demo`.

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.h"
#include "test_utils.h"

namespace obslam {
namespace {

using testing::RunObslam;

TEST(ObservabilityCli, HelpListsCommandsAndExitsZero) {
  const auto r = RunObslam("help", "help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("observability"), std::string::npos);
  EXPECT_NE(r.out.find("demo"), std::string::npos);
  const auto c = RunObslam("observability --help", "cmd_help");
  EXPECT_EQ(c.exit_code, 0);
  EXPECT_NE(c.out.find("usage: obslam observability (--scenario FILE | --dataset DIR)"), std::string::npos);
  EXPECT_NE(c.out.find("--rank_tol"), std::string::npos);
  EXPECT_EQ(c.out.find("--out "), std::string::npos);  // only its own flags
}

TEST(ObservabilityCli, UsageErrorsExitTwo) {
  EXPECT_EQ(RunObslam("", "none").exit_code, 2);
  EXPECT_EQ(RunObslam("frobnicate", "unknown").exit_code, 2);
  EXPECT_EQ(RunObslam("observability", "missing").exit_code, 2);
  const auto r = RunObslam("observability --scenario paper-case-2 --out /tmp/x", "foreign_flag");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("has no flag --out"), std::string::npos);
  EXPECT_EQ(RunObslam("observability --scenario paper-case-2 --format xml", "format").exit_code, 2);
  EXPECT_EQ(RunObslam("observability --scenario paper-case-2 extra", "extra").exit_code, 2);
}

TEST(ObservabilityCli, BadScenarioFileNamesLineAndKeyAndPrintsNothing) {
  const std::string dir = testing::FreshTempDir("bad_scenario");
  const std::string path = dir + "/bad.yaml";
  std::ifstream in(testing::SourcePath("scenarios/paper-case-2.yaml"));
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  yaml.replace(yaml.find("rate_hz: 25"), 11, "rate_hz: -25");
  std::ofstream(path) << yaml;
  const auto r = RunObslam("observability --scenario " + path, "bad");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find(path + ":18:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("camera.rate_hz: must be positive"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
  const auto missing = RunObslam("observability --scenario " + dir + "/none.yaml", "missing_file");
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.err.find("none.yaml: no such file"), std::string::npos) << missing.err;
  std::filesystem::remove_all(dir);
}

TEST(ObservabilityCli, JsonReportOfThePaperCase) {
  const auto r = RunObslam("observability --scenario " + testing::SourcePath("scenarios/paper-case-2.yaml") +
                               " --format json",
                           "json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["states"], 15);
  EXPECT_EQ(j["pwcs"]["rank"], 12);
  EXPECT_EQ(j["pwcs"]["nullity"], 3);
  EXPECT_EQ(j["pwcs"]["segments"][0]["rank"], 8);
  EXPECT_EQ(j["time_varying"]["rank"], 11);
  EXPECT_EQ(j["time_varying"]["nullity"], 4);
  EXPECT_EQ(j["time_varying"]["null_space"],
            nlohmann::json({"translation_x", "translation_y", "translation_z", "yaw"}));
}

TEST(ObservabilityCli, PaperSignOptionChangesTheTimeVaryingAnswer) {
  const auto r = RunObslam("observability --scenario paper-case-2 --format json --sign paper", "sign");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["time_varying"]["rank"], 12);
}

TEST(ObservabilityCli, WithConstantBiasesTheTiltBiasPairsOfAConstantAttitudeFlightAreNamed) {
  const auto r = RunObslam("observability --scenario paper-case-2 --format json --biases constant", "biases");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  // The bias-free answer is unchanged; the analysis with biases adds its own.
  EXPECT_EQ(j["time_varying"]["nullity"], 4);
  EXPECT_EQ(j["with_biases"]["states"], 21);
  EXPECT_EQ(j["with_biases"]["nullity"], 6);
  EXPECT_EQ(j["with_biases"]["null_space"], nlohmann::json({"translation_x", "translation_y", "translation_z", "yaw",
                                                             "roll_accel_bias", "pitch_accel_bias"}));
  for (const auto& d : j["with_biases"]["directions"]) {
    if (d["name"] == "roll" || d["name"] == "pitch") {
      EXPECT_EQ(d["time_varying"], "observable") << d;
    }
    if (d["name"] == "pitch_accel_bias") {
      EXPECT_LT(d["angle_rad"].get<double>(), 1e-6) << d;
    }
  }
  const auto text = RunObslam("observability --scenario paper-case-2 --biases constant", "biases_text");
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("With constant IMU biases"), std::string::npos) << text.out;
  // Without --biases no such section.
  EXPECT_FALSE(nlohmann::json::parse(RunObslam("observability --scenario paper-case-2 --format json", "nobiases").out)
                   .contains("with_biases"));
}

TEST(ObservabilityCli, BiasesWithThePaperSignOrAnUnknownModelAreUsageErrors) {
  const auto paper = RunObslam("observability --scenario paper-case-2 --biases constant --sign paper", "bias_sign");
  EXPECT_EQ(paper.exit_code, 2);
  EXPECT_NE(paper.err.find("consistent"), std::string::npos) << paper.err;
  EXPECT_TRUE(paper.out.empty()) << paper.out;
  EXPECT_EQ(RunObslam("observability --scenario paper-case-2 --biases sometimes", "bias_bad").exit_code, 2);
}

}  // namespace
}  // namespace obslam
