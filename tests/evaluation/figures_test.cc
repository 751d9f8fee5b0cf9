// The figure script draws every figure from the CSV files of a benchmark run.

#include "obslam/evaluation/figures.h"

#include <cstdlib>
#include <filesystem>

#include <gtest/gtest.h>

#include "obslam/evaluation/map_size_timing.h"
#include "obslam/evaluation/paper_reproduction.h"
#include "paper_flights.h"

namespace obslam::evaluation {
namespace {

TEST(Figures, DrawsThePaperFiguresAndTheTimingCurve) {
  if (std::system("/usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1") != 0 &&
      std::system("python3 -c 'import matplotlib' >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "python3 with matplotlib is not installed";
  }
  const std::string dir = ::testing::TempDir() + "/obslam_figures";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const PaperReproduction r = ReproducePaperFigures(testing::PaperFlight(/*exact_initial=*/true), {}).value();
  ASSERT_TRUE(WritePaperCsv(dir, r).ok());
  ASSERT_TRUE(WriteMapSizeCsv(dir, {{2, 20, 15, 0.01, 0.02}, {20, 200, 69, 0.1, 0.05}}).ok());
  std::string note;
  const Status s = DrawFigures(dir, "/final", &note);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_NE(note.find("/final/figures"), std::string::npos) << note;
  for (const char* f : {"fig2_trajectories.png", "fig3_position_std.png", "fig4_velocity_std.png",
                        "fig5_attitude_std.png", "fig6_feature1_std.png", "fig7_feature2_std.png",
                        "fig8_feature2_relative_std.png", "fig9_baseline_std.png", "timing_vs_map_size.png"}) {
    EXPECT_GT(std::filesystem::file_size(dir + "/figures/" + f), 10000u) << f;
  }
  EXPECT_FALSE(std::filesystem::exists(dir + "/figures/monte_carlo_nees.png"));  // no Monte-Carlo CSV
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace obslam::evaluation
