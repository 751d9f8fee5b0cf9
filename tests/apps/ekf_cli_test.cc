// End-to-end tests of `obslam ekf`.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.h"

namespace obslam {
namespace {

using testing::ReadAll;
using testing::RunObslam;

int TumLines(const std::string& path) {
  std::ifstream tum(path);
  int lines = 0;
  for (std::string line; std::getline(tum, line);) lines += !line.empty() && line[0] != '#';
  return lines;
}

// The noise refine estimated, read back: a dataset whose IMU noise is stated
// at a third of the truth makes the EKF overconfident (mean NIS above 3);
// weighted by refine's estimate it is consistent again.
TEST(EkfCli, NoiseFromRefineWeightsByTheEstimatedNoise) {
  const std::string dir = testing::FreshTempDir("ekf_noise_from");
  ASSERT_EQ(RunObslam("simulate --scenario paper-section-6 --out " + dir + "/data --quiet", "ekfn_sim").exit_code, 0);
  testing::DivideYamlValue(dir + "/data/dataset.yaml", "accel_noise", 3.0);
  testing::DivideYamlValue(dir + "/data/dataset.yaml", "gyro_noise_deg_s", 3.0);
  ASSERT_EQ(RunObslam("refine --dataset " + dir + "/data --out " + dir + "/refined --covariance=false --quiet",
                      "ekfn_refine")
                .exit_code,
            0);
  const auto run = [&](const std::string& out, const std::string& extra) {
    return RunObslam("ekf --dataset " + dir + "/data --out " + dir + "/" + out + " --variant invariant " + extra,
                     "ekfn_ekf");
  };
  const auto stated = run("stated", "--quiet");
  ASSERT_EQ(stated.exit_code, 0) << stated.err;
  const auto weighted = run("weighted", "--noise_from " + dir + "/refined");
  ASSERT_EQ(weighted.exit_code, 0) << weighted.err;
  EXPECT_NE(weighted.err.find("ekf: noise from " + dir + "/refined/summary.json: sigmas "), std::string::npos)
      << weighted.err;
  EXPECT_NE(weighted.err.find("imu x"), std::string::npos) << weighted.err;
  const auto js = nlohmann::json::parse(ReadAll(dir + "/stated/summary.json"));
  const auto jw = nlohmann::json::parse(ReadAll(dir + "/weighted/summary.json"));
  EXPECT_FALSE(js.contains("noise_from"));
  EXPECT_NEAR(jw["noise_from"]["sigma_scale"]["imu"].get<double>(), 3.0, 0.3);
  const double nis_stated = js["mean_nis"].get<double>();
  const double nis_weighted = jw["mean_nis"].get<double>();
  EXPECT_GT(nis_stated, 3.3);
  EXPECT_LT(std::abs(nis_weighted - 3.0), std::abs(nis_stated - 3.0)) << nis_weighted << " vs " << nis_stated;

  // What is not refine's estimate is refused, and nothing written.
  ASSERT_EQ(RunObslam("refine --dataset " + dir + "/data --out " + dir + "/as_stated --noise_model stated "
                      "--covariance=false --quiet", "ekfn_refine_stated")
                .exit_code,
            0);
  const std::pair<std::string, std::string> refused[] = {
      {dir + "/stated", "estimator: not refine's summary"},
      {dir + "/as_stated", "noise.sigma_scale: missing"},
      {dir + "/nowhere", "cannot read"}};
  for (const auto& [from, message] : refused) {
    const auto r = run("refused", "--noise_from " + from + " --quiet");
    EXPECT_NE(r.exit_code, 0) << from;
    EXPECT_NE(r.err.find(message), std::string::npos) << from << ": " << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir + "/refused")) << from;
  }
  std::ofstream(dir + "/refined/summary.json") << "{\"estimator\": \"batch\", \"noise\": {\"sigma_scale\": {\"imu\": -2}}}";
  const auto negative = run("refused", "--noise_from " + dir + "/refined --quiet");
  EXPECT_NE(negative.exit_code, 0);
  EXPECT_NE(negative.err.find("noise.sigma_scale.imu: must be a positive finite number, got -2"), std::string::npos)
      << negative.err;
  std::filesystem::remove_all(dir);
}

TEST(EkfCli, RunsEveryVariantAndWritesTheOutputsOfRefine) {
  const std::string dir = testing::FreshTempDir("ekf");
  ASSERT_EQ(RunObslam("simulate --scenario paper-section-6 --exact_initial --out " + dir + "/data --quiet", "ekf_sim")
                .exit_code,
            0);
  for (const auto& [variant, name] : {std::pair<std::string, std::string>{"standard", "ekf"},
                                      {"fej", "fej_ekf"},
                                      {"invariant", "invariant_ekf"},
                                      {"truth", "ekf_truth"}}) {
    const std::string out = dir + "/" + variant;
    const auto r = RunObslam("ekf --dataset " + dir + "/data --out " + out + " --variant " + variant, "ekf_" + variant);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("epochs, landmarks"), std::string::npos) << r.out;
    for (const char* f : {"trajectory.tum", "landmarks.csv", "std_over_time.csv", "landmarks_std.csv", "summary.json"}) {
      EXPECT_TRUE(std::filesystem::exists(out + "/" + f)) << variant << " " << f;
    }
    const auto j = nlohmann::json::parse(ReadAll(out + "/summary.json"));
    EXPECT_EQ(j["estimator"], name);
    EXPECT_EQ(j["epochs"], 2500);
    EXPECT_EQ(j["landmarks"], 2);
    EXPECT_EQ(j["observations"], j["updates"].get<int>() + j["initialized"].get<int>() + j["rejected"].get<int>());
    EXPECT_EQ(TumLines(out + "/trajectory.tum"), 2500);
    // The paper's 17 deg prior: the additive filters start aligned, and the
    // window's observations are in the start.
    if (variant == "standard" || variant == "fej") {
      ASSERT_TRUE(j["alignment"].is_object()) << variant;
      EXPECT_GT(j["alignment"]["observations"].get<int>(), 0);
      EXPECT_LE(j["alignment"]["tilt_sigma_deg"].get<double>(), 1.0);
      EXPECT_NE(r.out.find("aligned start"), std::string::npos) << r.out;
      EXPECT_NE(r.err.find("the start was aligned"), std::string::npos) << r.err;
    } else {
      EXPECT_TRUE(j["alignment"].is_null()) << variant;
    }
    if (variant == "truth") {
      EXPECT_FALSE(j.contains("rmse"));
    } else {
      EXPECT_LT(j["rmse"]["velocity_mps"].get<double>(), 0.5);
      EXPECT_NEAR(j["mean_nis"].get<double>(), 3.0, 0.2);
    }
  }
  std::filesystem::remove_all(dir);
}

TEST(EkfCli, BadInputExitsNonZeroAndWritesNothing) {
  const std::string dir = testing::FreshTempDir("ekf_bad");
  ASSERT_EQ(RunObslam("simulate --scenario paper-case-2 --out " + dir + "/data --quiet", "ekfb_sim").exit_code, 0);
  EXPECT_EQ(RunObslam("ekf --dataset " + dir + "/data --out " + dir + "/o --variant kalman", "ekfb_v").exit_code, 2);
  EXPECT_EQ(RunObslam("ekf --dataset " + dir + "/data --out " + dir + "/o --nis_gate 1.5", "ekfb_g").exit_code, 2);
  EXPECT_EQ(RunObslam("ekf --dataset " + dir + "/data", "ekfb_out").exit_code, 2);
  EXPECT_EQ(RunObslam("ekf --dataset " + dir + "/data --out " + dir + "/o --biases drifting", "ekfb_b").exit_code, 2);
  EXPECT_EQ(RunObslam("ekf --dataset " + dir + "/data --out " + dir + "/o --alignment maybe", "ekfb_a").exit_code, 2);
  const auto walk = RunObslam("ekf --dataset " + dir + "/data --out " + dir + "/o --biases random_walk", "ekfb_rw");
  EXPECT_EQ(walk.exit_code, 1);
  EXPECT_NE(walk.err.find("imu.accel_bias_random_walk"), std::string::npos) << walk.err;
  const auto frozen = RunObslam("ekf --dataset " + dir + "/data --out " + dir + "/o --frozen_geometry_s 10", "ekfb_f");
  EXPECT_EQ(frozen.exit_code, 1);
  EXPECT_NE(frozen.err.find("truth"), std::string::npos) << frozen.err;
  {
    // The covariance simulation with an observed landmark landmarks.csv lacks.
    const std::string landmarks = ReadAll(dir + "/data/landmarks.csv");
    std::ofstream(dir + "/data/landmarks.csv") << landmarks.substr(0, landmarks.find('\n') + 1);  // the header only
    const auto truth = RunObslam("ekf --dataset " + dir + "/data --out " + dir + "/o --variant truth", "ekfb_lm");
    EXPECT_EQ(truth.exit_code, 1) << truth.err;
    EXPECT_NE(truth.err.find("observations.csv:2: column 2 (landmark_id): unknown landmark id"), std::string::npos)
        << truth.err;
    std::ofstream(dir + "/data/landmarks.csv") << landmarks;
  }
  std::string yaml = ReadAll(dir + "/data/dataset.yaml");
  std::ofstream(dir + "/data/dataset.yaml") << yaml.substr(0, yaml.find("prior:"));
  const auto no_prior = RunObslam("ekf --dataset " + dir + "/data --out " + dir + "/o", "ekfb_prior");
  EXPECT_EQ(no_prior.exit_code, 1);
  EXPECT_NE(no_prior.err.find("prior"), std::string::npos) << no_prior.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/o"));
  std::filesystem::remove_all(dir);
}

TEST(EkfCli, EstimatedBiasesAreWrittenPerEpochWithTheirSigmas) {
  const std::string dir = testing::FreshTempDir("ekf_biases");
  ASSERT_EQ(RunObslam("simulate --scenario paper-section-6 --exact_initial --out " + dir + "/data --quiet", "ekfbi_sim")
                .exit_code,
            0);
  const auto held = RunObslam("ekf --dataset " + dir + "/data --out " + dir + "/held --quiet", "ekfbi_held");
  ASSERT_EQ(held.exit_code, 0) << held.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/held/biases.csv")) << "auto: no random walks, biases held";
  // The invariant EKF: the standard one and FEJ are lost on this flight with
  // biases estimated (issue 12, open).
  const auto r = RunObslam("ekf --dataset " + dir + "/data --out " + dir + "/o --biases constant --variant invariant",
                           "ekfbi_c");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("final gyro bias [deg/s]"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(ReadAll(dir + "/o/summary.json"));
  EXPECT_EQ(j["biases"], "constant");
  ASSERT_TRUE(j.contains("final_biases"));
  EXPECT_EQ(j["final_biases"]["error_sigmas"].size(), 6u);  // groundtruth.csv has the true biases
  std::ifstream csv(dir + "/o/biases.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("#timestamp [ns],b_a_x [m s^-2]", 0), 0u) << header;
  int rows = 0, columns = 0;
  for (std::string line; std::getline(csv, line); ++rows) columns = 1 + static_cast<int>(std::count(line.begin(), line.end(), ','));
  EXPECT_EQ(rows, j["epochs"].get<int>());
  EXPECT_EQ(columns, 13);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace obslam
