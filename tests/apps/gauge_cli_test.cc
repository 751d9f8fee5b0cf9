// End-to-end tests of `obslam gauge`, and the gauge line of `obslam refine`.

#include <filesystem>
#include <map>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.h"
#include "test_utils.h"

namespace obslam {
namespace {

using testing::RunObslam;

TEST(GaugeCli, JsonReportOfTheFreeGauge) {
  const std::string dir = testing::FreshTempDir("gauge");
  ASSERT_EQ(RunObslam("simulate --scenario paper-case-2 --out " + dir + "/data --quiet", "gauge_sim").exit_code, 0);
  const auto r = RunObslam("gauge --dataset " + dir + "/data --gauge free --format json --quiet", "gauge_json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["jacobian"]["columns"], 2500 * 9 + 6);
  EXPECT_EQ(j["jacobian"]["nullity"], 4);
  EXPECT_EQ(j["tom_match"]["nullity"], 4);
  EXPECT_LT(j["tom_match"]["max_principal_angle_rad"].get<double>(), 1e-6);
  EXPECT_EQ(j["pwcs"]["nullity"], 3);
  std::map<std::string, std::string> status;
  for (const auto& g : j["gauges"]) status[g["name"]] = g["status"];
  for (const char* free : {"translation_x", "translation_y", "translation_z", "yaw"}) EXPECT_EQ(status[free], "free");
  for (const char* fixed : {"roll", "pitch"}) EXPECT_EQ(status[fixed], "fixed");
  EXPECT_NE(j["covariance_gauge"].get<std::string>().find("pseudo-inverse"), std::string::npos);

  // The text table, with the prior gauge: fixed by the first-state prior.
  const auto t = RunObslam("gauge --dataset " + dir + "/data --quiet", "gauge_text");
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_NE(t.out.find("translation_x  fixed   the first-state prior"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("differs: yaw: free in the Jacobian, observable in the PWCS TOM"), std::string::npos) << t.out;

  // refine prints the one-line gauge summary.
  const auto refine = RunObslam("refine --dataset " + dir + "/data --out " + dir + "/out --gauge free --quiet", "gauge_ref");
  ASSERT_EQ(refine.exit_code, 0) << refine.err;
  EXPECT_NE(refine.out.find("gauge free: translation_x, translation_y, translation_z, yaw"), std::string::npos)
      << refine.out;
  std::filesystem::remove_all(dir);
}

TEST(GaugeCli, BadInputExitsNonZero) {
  EXPECT_EQ(RunObslam("gauge", "gauge_none").exit_code, 2);
  EXPECT_EQ(RunObslam("gauge --dataset /nonexistent --format xml", "gauge_fmt").exit_code, 2);
  EXPECT_EQ(RunObslam("gauge --dataset /nonexistent --at somewhere", "gauge_at").exit_code, 2);
  const auto missing = RunObslam("gauge --dataset /nonexistent", "gauge_missing");
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.err.find("/nonexistent"), std::string::npos) << missing.err;
}

}  // namespace
}  // namespace obslam
