// End-to-end tests of `obslam refine`.

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.h"
#include "test_utils.h"

namespace obslam {
namespace {

using testing::ReadAll;
using testing::RunObslam;

TEST(RefineCli, RefinesASimulatedDatasetAndWritesTheOutputs) {
  const std::string dir = testing::FreshTempDir("refine");
  ASSERT_EQ(RunObslam("simulate --scenario paper-case-2 --out " + dir + "/data --quiet", "ref_sim").exit_code, 0);
  const auto r = RunObslam("refine --dataset " + dir + "/data --out " + dir + "/out --quiet", "ref_run");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("RMSE position [m]"), std::string::npos) << r.out;
  for (const char* f : {"trajectory.tum", "landmarks.csv", "std_over_time.csv", "landmarks_std.csv", "summary.json"}) {
    EXPECT_TRUE(std::filesystem::exists(dir + "/out/" + f)) << f;
  }
  const auto j = nlohmann::json::parse(ReadAll(dir + "/out/summary.json"));
  EXPECT_EQ(j["estimator"], "batch");
  EXPECT_TRUE(j["converged"].get<bool>());
  EXPECT_EQ(j["keyframes"], 2500);
  EXPECT_LT(j["rmse"]["velocity_mps"].get<double>(), 1.0);
  EXPECT_GT(j["wall_time_s"].get<double>(), 0.0);
  // The INS from the prior's draw is replaced by the filter's pass, and the
  // summary says how.
  EXPECT_EQ(j["initialization"], "filter");
  ASSERT_TRUE(j.contains("initialization_note"));
  EXPECT_EQ(j["initialization_note"].get<std::string>().rfind("initialised by the invariant EKF (", 0), 0u)
      << j["initialization_note"];
  EXPECT_NE(j["initialization_note"].get<std::string>().find("mean NIS"), std::string::npos) << j["initialization_note"];
  // The peak resident memory of each phase, in order, and of the whole run,
  // where Linux lets a process read and reset its peak.
  const bool peaks = std::ifstream("/proc/self/status").good() && std::ofstream("/proc/self/clear_refs").good();
  const auto ordered = nlohmann::ordered_json::parse(ReadAll(dir + "/out/summary.json"));
  if (peaks) {
    ASSERT_TRUE(ordered.contains("peak_memory_mb")) << ordered.dump(2);
    std::vector<std::string> phases;
    double peak = 0.0;
    for (const auto& [phase, mb] : ordered["peak_memory_mb"]["phases"].items()) {
      phases.push_back(phase);
      EXPECT_GT(mb.get<double>(), 1.0) << phase;
      peak = std::max(peak, mb.get<double>());
    }
    EXPECT_EQ(phases, (std::vector<std::string>{"build", "first solve", "rounds", "last solve", "covariances"}));
    EXPECT_EQ(ordered["peak_memory_mb"]["whole"].get<double>(), peak);
    EXPECT_NE(r.out.find("peak memory [MB]"), std::string::npos) << r.out;
  } else {
    EXPECT_FALSE(ordered.contains("peak_memory_mb")) << "no figures where the peak cannot be reset";
  }
  // One TUM line per keyframe after the header.
  std::ifstream tum(dir + "/out/trajectory.tum");
  int lines = 0;
  for (std::string line; std::getline(tum, line);) lines += !line.empty() && line[0] != '#';
  EXPECT_EQ(lines, 2500);
  // The free gauge: aligned RMSE and the pseudo-inverse covariance.
  const auto free = RunObslam("refine --dataset " + dir + "/data --out " + dir + "/free --gauge free --quiet", "ref_free");
  ASSERT_EQ(free.exit_code, 0) << free.err;
  const auto jf = nlohmann::json::parse(ReadAll(dir + "/free/summary.json"));
  EXPECT_TRUE(jf["rmse"]["aligned_4dof"].get<bool>());
  EXPECT_NE(jf["covariance_gauge"].get<std::string>().find("pseudo-inverse"), std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST(RefineCli, EstimatesAnUnderstatedImuNoiseAndSaysSo) {
  const std::string dir = testing::FreshTempDir("refine_noise");
  ASSERT_EQ(RunObslam("simulate --scenario paper-section-6 --out " + dir + "/data --quiet", "refn_sim").exit_code, 0);
  testing::DivideYamlValue(dir + "/data/dataset.yaml", "accel_noise", 3.0);
  testing::DivideYamlValue(dir + "/data/dataset.yaml", "gyro_noise_deg_s", 3.0);

  const auto est = RunObslam("refine --dataset " + dir + "/data --out " + dir + "/est --covariance=false --quiet",
                             "refn_est");
  ASSERT_EQ(est.exit_code, 0) << est.err;
  EXPECT_NE(est.err.find("the imu noise of dataset.yaml does not explain its residuals"), std::string::npos) << est.err;
  const auto j = nlohmann::json::parse(ReadAll(dir + "/est/summary.json"));
  EXPECT_EQ(j["noise_model"], "estimated");
  EXPECT_NEAR(j["noise"]["sigma_scale"]["imu"].get<double>(), 3.0, 0.3);
  EXPECT_NEAR(j["noise"]["imu"]["variance_factor"].get<double>(), 1.0, 0.05);
  EXPECT_GT(j["noise"]["camera"]["redundancy"].get<double>(), 0.0);

  const auto stated = RunObslam("refine --dataset " + dir + "/data --out " + dir + "/stated --noise_model stated "
                                "--covariance=false --quiet", "refn_stated");
  ASSERT_EQ(stated.exit_code, 0) << stated.err;
  EXPECT_NE(stated.err.find("--noise_model estimated reweights them"), std::string::npos) << stated.err;
  const auto js = nlohmann::json::parse(ReadAll(dir + "/stated/summary.json"));
  EXPECT_GT(js["noise"]["imu"]["variance_factor"].get<double>(), 2.0);
  EXPECT_FALSE(js["noise"].contains("sigma_scale"));

  const auto bad = RunObslam("refine --dataset " + dir + "/data --out " + dir + "/bad --noise_model guessed", "refn_bad");
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.err.find("--noise_model must be stated or estimated"), std::string::npos) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/bad"));
  std::filesystem::remove_all(dir);
}

TEST(RefineCli, ThreadCountsAgreeToRounding) {
  const std::string dir = testing::FreshTempDir("refine_threads");
  ASSERT_EQ(RunObslam("simulate --scenario paper-case-1 --out " + dir + "/data --quiet", "reft_sim").exit_code, 0);
  nlohmann::json j[2];
  for (int threads : {1, 2}) {
    const std::string out = dir + "/out" + std::to_string(threads);
    const auto r = RunObslam("refine --dataset " + dir + "/data --out " + out + " --threads " +
                                 std::to_string(threads) + " --covariance=false --quiet",
                             "reft_run");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    j[threads - 1] = nlohmann::json::parse(ReadAll(out + "/summary.json"));
    EXPECT_EQ(j[threads - 1]["threads"], threads);
  }
  EXPECT_EQ(j[0]["iterations"], j[1]["iterations"]);
  const double c1 = j[0]["final_cost"].get<double>(), c2 = j[1]["final_cost"].get<double>();
  EXPECT_NEAR(c1, c2, 1e-9 * c1);
  EXPECT_EQ(RunObslam("refine --dataset " + dir + "/data --out " + dir + "/o --threads 0", "reft_zero").exit_code, 2);
  std::filesystem::remove_all(dir);
}

TEST(RefineCli, FailuresExitNonZeroAndWriteNothing) {
  const std::string dir = testing::FreshTempDir("refine_bad");
  ASSERT_EQ(RunObslam("simulate --scenario paper-case-2 --out " + dir + "/data --quiet", "refb_sim").exit_code, 0);
  const auto short_run = RunObslam(
      "refine --dataset " + dir + "/data --out " + dir + "/out --max_iterations 1 --quiet", "refb_iter");
  EXPECT_EQ(short_run.exit_code, 1);
  EXPECT_NE(short_run.err.find("did not converge"), std::string::npos) << short_run.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/out"));
  const auto missing = RunObslam("refine --dataset " + dir + "/nothing --out " + dir + "/out", "refb_missing");
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.err.find("nothing"), std::string::npos);
  EXPECT_EQ(RunObslam("refine --dataset " + dir + "/data --out " + dir + "/o --gauge loose", "refb_gauge").exit_code, 2);
  // A dataset without a prior needs the fixed or free gauge.
  std::string yaml = ReadAll(dir + "/data/dataset.yaml");
  yaml = yaml.substr(0, yaml.find("prior:"));
  std::ofstream(dir + "/data/dataset.yaml") << yaml;
  const auto no_prior = RunObslam("refine --dataset " + dir + "/data --out " + dir + "/out --quiet", "refb_prior");
  EXPECT_EQ(no_prior.exit_code, 1);
  EXPECT_NE(no_prior.err.find("no prior"), std::string::npos) << no_prior.err;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace obslam
