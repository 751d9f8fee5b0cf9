// The paper's figures: the smoother's relative uncertainties (through its
// cross-covariances) against the filter's joint covariance, and the CSV files.

#include "obslam/evaluation/paper_reproduction.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <algorithm>
#include <map>

#include <gtest/gtest.h>

#include "paper_flights.h"

namespace obslam::evaluation {
namespace {

const EstimatorSeries& Find(const PaperReproduction& r, const std::string& name) {
  for (const EstimatorSeries& s : r.estimators) {
    if (s.name == name) return s;
  }
  ADD_FAILURE() << "no estimator " << name;
  return r.estimators.front();
}

TEST(PaperReproduction, SmootherAndFilterAgreeOnEveryFigureAtTheLastEpoch) {
  // At the truth (exact data) the filter's posterior at the last epoch is the
  // smoother's joint marginal there, cross-covariances included: every
  // standard deviation of Figs. 3-9 must agree.
  const PaperReproduction r = ReproducePaperFigures(testing::ExactPaperFlight(), {}).value();
  const EpochUncertainty& filter = Find(r, "covariance_simulation").uncertainty.back();
  const EpochUncertainty& smoother = Find(r, "batch").uncertainty.back();
  const auto near = [](const Eigen::VectorXd& a, const Eigen::VectorXd& b, const char* what) {
    for (Eigen::Index i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i] / b[i], 1.0, 2e-3) << what << " " << i;
  };
  near(filter.vehicle_std, smoother.vehicle_std, "vehicle");
  near(filter.feature1_std, smoother.feature1_std, "feature 1");
  near(filter.feature2_std, smoother.feature2_std, "feature 2");
  near(filter.feature2_relative_std, smoother.feature2_relative_std, "m2 - p");
  near(filter.baseline_std, smoother.baseline_std, "m2 - m1");
  // The baseline is not the sum of the marginals: the features are correlated
  // (through the yaw gauge, mostly), which only the cross-covariance carries.
  const Eigen::Vector3d uncorrelated =
      (smoother.feature1_std.cwiseAbs2() + smoother.feature2_std.cwiseAbs2()).cwiseSqrt();
  EXPECT_LT(smoother.baseline_std.z(), 0.5 * uncorrelated.z());
}

TEST(PaperReproduction, FrozenGeometryGivesTheSpuriousYawInformation) {
  const PaperReproduction r = ReproducePaperFigures(testing::PaperFlight(/*exact_initial=*/true), {}).value();
  const double tv = Find(r, "covariance_simulation").uncertainty.back().vehicle_std[8];
  const double pwcs = Find(r, "covariance_simulation_pwcs").uncertainty.back().vehicle_std[8];
  const double standard = Find(r, "ekf").uncertainty.back().vehicle_std[8];
  EXPECT_LT(pwcs, 0.05 * tv);
  EXPECT_LT(standard, 0.05 * tv);
  EXPECT_NEAR(Find(r, "invariant_ekf").uncertainty.back().vehicle_std[8] / tv, 1.0, 0.02);
  EXPECT_NEAR(Find(r, "batch").uncertainty.back().vehicle_std[8] / tv, 1.0, 0.02);
  // A feature's entries are NaN until it is first seen (feature 2 at ~50 s).
  const EstimatorSeries& ekf = Find(r, "ekf");
  EXPECT_TRUE(std::isnan(ekf.uncertainty.front().feature2_std.x()));
  EXPECT_TRUE(std::isfinite(ekf.uncertainty.back().feature2_std.x()));
}

TEST(PaperReproduction, CsvFilesHoldEverySeries) {
  const PaperReproduction r = ReproducePaperFigures(testing::PaperFlight(/*exact_initial=*/true), {}).value();
  const std::string dir = ::testing::TempDir() + "/obslam_paper_csv";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  ASSERT_TRUE(WritePaperCsv(dir, r).ok());
  std::ifstream in(dir + "/paper_std.csv");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line.rfind("#t [s],estimator,dp_x [m]", 0), 0u) << line;
  std::map<std::string, std::size_t> rows;
  std::string last_batch_row;
  while (std::getline(in, line)) {
    const std::string name = line.substr(line.find(',') + 1, line.find(',', line.find(',') + 1) - line.find(',') - 1);
    ++rows[name];
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), 22) << line;
    if (name == "batch") last_batch_row = line;
  }
  for (const EstimatorSeries& s : r.estimators) EXPECT_EQ(rows[s.name], s.t_ns.size()) << s.name;
  // The last batch row's first standard deviation, as written.
  const std::size_t third = last_batch_row.find(',', last_batch_row.find(',') + 1);
  EXPECT_NEAR(std::stod(last_batch_row.substr(third + 1)), Find(r, "batch").uncertainty.back().vehicle_std[0], 1e-8);
  EXPECT_TRUE(std::filesystem::exists(dir + "/paper_trajectories.csv"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace obslam::evaluation
