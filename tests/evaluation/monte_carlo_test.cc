// Monte-Carlo consistency on a short paper flight: what the benchmark must
// show (the standard EKF's yaw NEES leaves the bounds; the invariant EKF and
// the smoother stay inside), and its files.

#include "obslam/evaluation/monte_carlo.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "obslam/evaluation/bench_suite.h"

namespace obslam::evaluation {
namespace {

const MonteCarloEstimator& Find(const MonteCarloResult& r, const std::string& name) {
  for (const MonteCarloEstimator& e : r.estimators) {
    if (e.name == name) return e;
  }
  ADD_FAILURE() << "no estimator " << name;
  return r.estimators.front();
}

MonteCarloResult ShortRun(int runs) {
  Scenario s = MonteCarloPaperScenario();
  for (auto& segment : s.trajectory.segments) segment.duration_s = 15.0;
  MonteCarloOptions o;
  o.runs = runs;
  return RunMonteCarlo(s, o).value();
}

TEST(MonteCarlo, StandardEkfYawLeavesTheBoundsInvariantAndSmootherStayInside) {
  const MonteCarloResult r = ShortRun(30);
  ASSERT_EQ(r.estimators.size(), 4u);
  EXPECT_NEAR(r.bounds1.lower, ChiSquareQuantile(0.025, 30) / 30, 1e-12);
  const NeesVector ekf = Find(r, "ekf").MeanNees();
  const NeesVector invariant = Find(r, "invariant_ekf").MeanNees();
  const NeesVector batch = Find(r, "batch").MeanNees();
  EXPECT_GT(ekf[3], 5.0 * r.bounds1.upper);
  for (const NeesVector& n : {invariant, batch}) {
    EXPECT_GT(n[3], r.bounds1.lower);
    EXPECT_LT(n[3], r.bounds1.upper);
    EXPECT_LT(n[2], r.bounds3.upper);  // attitude
  }
  for (int i = 0; i < 3; ++i) {
    EXPECT_GT(batch[i], r.bounds3.lower) << i;
    EXPECT_LT(batch[i], r.bounds3.upper) << i;
  }
  EXPECT_GT(Find(r, "batch").FractionInside(r.bounds3, r.bounds1, r.bounds6)[3], 0.9);
  // The paper's flight has no biases: none estimated, no bias NEES.
  for (const MonteCarloEstimator& e : r.estimators) EXPECT_FALSE(e.EstimatesBiases()) << e.name;
  EXPECT_EQ(Find(r, "invariant_ekf").lost_runs, 0);
  // The smoother is the most accurate in velocity.
  EXPECT_LT(Find(r, "batch").OverallRmse()[1], Find(r, "ekf").OverallRmse()[1]);
}

TEST(MonteCarlo, TableFileMatchesTheResult) {
  const MonteCarloResult r = ShortRun(4);
  const std::string dir = ::testing::TempDir() + "/obslam_mc_csv";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  ASSERT_TRUE(WriteMonteCarloCsv(dir, r).ok());
  std::ifstream in(dir + "/monte_carlo_table.csv");
  std::string line;
  std::getline(in, line);
  int rows = 0;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    ASSERT_EQ(f.size(), 12u) << line;
    const MonteCarloEstimator& e = Find(r, f[0]);
    EXPECT_EQ(std::stoi(f[1]), 4);
    EXPECT_NEAR(std::stod(f[3]), e.OverallRmse()[0], 1e-5 * e.OverallRmse()[0]);
    EXPECT_NEAR(std::stod(f[9]), e.MeanNees()[3], 1e-5 * e.MeanNees()[3]);  // yaw
    ++rows;
  }
  EXPECT_EQ(rows, 4);
  std::ifstream over_time(dir + "/monte_carlo_over_time.csv");
  int lines = -1;
  for (std::string l; std::getline(over_time, l);) ++lines;
  EXPECT_EQ(lines, static_cast<int>(4 * r.t_ns.size()));
  std::filesystem::remove_all(dir);
}

TEST(MonteCarlo, RejectsAScenarioWithoutPrior) {
  Scenario s = MonteCarloPaperScenario();
  s.prior.reset();
  EXPECT_FALSE(RunMonteCarlo(s, {}).ok());
}

}  // namespace
}  // namespace obslam::evaluation
