// The real EuRoC V1_02_medium excerpt of ../shared/data: the IMU against
// gravity, the INS against the ground truth, and the "real IMU, simulated
// landmarks" scenario. Skipped with a message when the data are absent.

#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "obslam/core/euroc_groundtruth.h"
#include "obslam/core/imu_csv.h"
#include "obslam/core/scenario_loader.h"
#include "obslam/core/simulation.h"
#include "obslam/core/strapdown_ins.h"
#include "test_utils.h"

namespace obslam {
namespace {

const std::string kDir = "euroc/V1_02_medium_40s";

class EurocData : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(testing::SharedDataPath(kDir + "/imu0_data.csv"))) {
      GTEST_SKIP() << "EuRoC data not found at " << testing::SharedDataPath(kDir)
                   << " (set OBSLAM_DATA_DIR); skipping";
    }
    imu_ = ReadImuCsv(testing::SharedDataPath(kDir + "/imu0_data.csv")).value();
    gt_ = ReadEurocGroundTruth(testing::SharedDataPath(kDir + "/gt0_data.csv")).value();
  }
  std::vector<ImuSample> imu_;
  std::vector<GroundTruthState> gt_;
};

TEST_F(EurocData, FirstStationarySecondMeasuresGravity) {
  Eigen::Vector3d f = Eigen::Vector3d::Zero(), w = Eigen::Vector3d::Zero();
  int n = 0;
  for (const ImuSample& s : imu_) {
    if (s.t_ns - imu_.front().t_ns >= kNanosecondsPerSecond) break;
    f += s.f_b;
    w += s.omega_b;
    ++n;
  }
  f /= n;
  w /= n;
  EXPECT_EQ(n, 200);
  // |f| is gravity (the bias is a few cm/s^2); the gyro reads its bias.
  EXPECT_NEAR(f.norm(), 9.81, 0.05);
  EXPECT_LT((w - gt_.front().biases.gyro).norm(), 3e-3);
  // Stationary on the ground: |f| spreads by rotor vibration (0.13 m/s^2),
  // not by motion (a hover or a take-off would show metres per second squared).
  double var = 0.0;
  for (int k = 0; k < n; ++k) var += std::pow(imu_[static_cast<std::size_t>(k)].f_b.norm() - f.norm(), 2) / n;
  EXPECT_LT(std::sqrt(var), 0.3);
}

TEST_F(EurocData, InsWithGroundTruthBiasesDriftsAsExpected) {
  // Start at the first ground-truth state inside the IMU log.
  const GroundTruthState& g0 = gt_.front();
  std::vector<ImuSample> window;
  for (const ImuSample& s : imu_) {
    if (s.t_ns >= g0.t_ns) window.push_back(s);
  }
  ASSERT_GT(window.size(), 7000u);
  // Align the start exactly: integrate the first partial sample from g0.
  NavState x0;
  x0.p_n = g0.p_n;
  x0.v_n = g0.v_n;
  x0.C_nb = g0.q_nb.toRotationMatrix();
  window.front().t_ns = g0.t_ns;
  const InsTrajectory ins = Mechanize(x0, window, GravityNav(9.81), g0.biases);
  double worst_10s = 0.0, final_error = 0.0, final_time = 0.0;
  std::size_t k = 0;
  for (const GroundTruthState& g : gt_) {
    if (g.t_ns > ins.t_ns.back()) break;
    while (k + 1 < ins.t_ns.size() && ins.t_ns[k + 1] <= g.t_ns) ++k;
    const NavState x = StateAt(ins, window, g.t_ns, GravityNav(9.81), g0.biases);
    const double e = (x.p_n - g.p_n).norm();
    const double t = ToSeconds(g.t_ns - g0.t_ns);
    if (t <= 10.0) worst_10s = std::max(worst_10s, e);
    final_error = e;
    final_time = t;
  }
  std::printf("EuRoC V1_02 INS alone, ground-truth biases removed: %.2f m after 10 s, %.1f m after %.0f s\n",
              worst_10s, final_error, final_time);
  EXPECT_GT(final_time, 38.0);
  // A tactical-grade ADIS16448 with biases removed: metres after 10 s, tens
  // of metres after 39 s (unaided drift grows like t^3 with gyro error).
  EXPECT_LT(worst_10s, 5.0);
  EXPECT_LT(final_error, 200.0);
  EXPECT_GT(final_error, 0.1);  // it is unaided: it must drift
}

TEST_F(EurocData, RealImuSimulatedLandmarksScenario) {
  const Scenario s = LoadScenarioFile(testing::SourcePath("examples/euroc-v1-02.yaml")).value();
  ASSERT_EQ(s.trajectory.kind, TrajectorySpec::Kind::kEuroc);
  SimulationOptions options;
  options.exact_initial = true;
  const SimulatedDataset sim = SimulateDataset(s, options).value();
  const Dataset& d = sim.dataset;
  // The real samples, unchanged, over the window the ground truth covers.
  ASSERT_GT(d.imu.size(), 7700u);
  EXPECT_GE(d.imu.front().t_ns, gt_.front().t_ns);
  const auto it = std::find_if(imu_.begin(), imu_.end(), [&](const ImuSample& x) { return x.t_ns == d.imu[100].t_ns; });
  ASSERT_NE(it, imu_.end());
  EXPECT_EQ(it->f_b, d.imu[100].f_b);
  EXPECT_EQ(it->omega_b, d.imu[100].omega_b);
  // Observations along the ground truth, several landmarks in view.
  EXPECT_GT(d.observations.size(), 20u * 700u);
  ASSERT_TRUE(d.groundtruth.has_value());
  EXPECT_EQ(d.groundtruth->size(), d.imu.size());
  const GroundTruthState& first = sim.truth.front();
  EXPECT_LT((first.p_n - gt_.front().p_n).norm(), 0.05);
  EXPECT_EQ(first.biases.gyro, gt_.front().biases.gyro);
  EXPECT_LT((d.config.initial.p_n - first.p_n).norm(), 1e-12);
}

}  // namespace
}  // namespace obslam
