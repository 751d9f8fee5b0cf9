// Scenarios whose flight is a recorded pose file (kind: tum), generated
// landmarks, and the datasets simulated from them.

#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "obslam/core/scenario_loader.h"
#include "obslam/core/simulation.h"
#include "obslam/core/so3.h"
#include "obslam/core/spline_trajectory.h"
#include "obslam/core/strapdown_ins.h"
#include "obslam/core/tum_io.h"
#include "test_utils.h"

namespace obslam {
namespace {

class PoseFileScenario : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("obslam_pose_scenario_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
    std::vector<StampedPose> poses;
    for (int k = 0; k <= 400; ++k) {
      const double t = 0.05 * k;
      StampedPose p;
      p.t_ns = 1'000'000'000'000 + FromSeconds(t);
      p.p_n = {8 * std::sin(0.25 * t), 4 * std::sin(0.5 * t), 3 + 0.5 * std::sin(0.3 * t)};
      p.q_nb = Eigen::Quaterniond(RotationFromRpy({0.1 * std::sin(t), 0.05 * std::cos(0.7 * t), 0.2 * t}));
      poses.push_back(p);
    }
    ASSERT_TRUE(WriteTum((dir_ / "poses.tum").string(), poses).ok());
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::string WriteScenario(const std::string& trajectory_extra, const std::string& more = "") {
    const std::string path = (dir_ / "scenario.yaml").string();
    std::ofstream(path) << "trajectory: {kind: tum, file: poses.tum" << trajectory_extra << "}\n"
                        << "landmarks: {random: {count: 40, min: [-10, -6, 0], max: [10, 6, 1], seed: 3}}\n"
                        << "imu: {rate_hz: 200, accel_noise: 0, gyro_noise_deg_s: 0}\n"
                        << "camera: {model: relative_position, rate_hz: 10, fov_half_angle_deg: 70, position_noise: 0}\n"
                        << more;
    return path;
  }

  std::filesystem::path dir_;
};

TEST_F(PoseFileScenario, LoadsAWindowOfTheFileThroughASpline) {
  const Scenario s = LoadScenarioFile(WriteScenario(", start_s: 2, duration_s: 10")).value();
  EXPECT_EQ(s.trajectory.kind, TrajectorySpec::Kind::kTum);
  EXPECT_EQ(s.trajectory.pose_file, (dir_ / "poses.tum").string());
  const auto traj = MakeTrajectory(s).value();
  EXPECT_EQ(traj->start_ns(), 1'000'000'000'000 + 2 * kNanosecondsPerSecond);
  EXPECT_EQ(traj->end_ns() - traj->start_ns(), 10 * kNanosecondsPerSecond);
  const NavState x = traj->Sample(traj->start_ns() + kNanosecondsPerSecond).state;  // t = 3 s
  EXPECT_NEAR(x.p_n.x(), 8 * std::sin(0.75), 1e-9);
}

TEST_F(PoseFileScenario, RandomLandmarksAreSeededAndInTheBox) {
  const Scenario a = LoadScenarioFile(WriteScenario("")).value();
  const Scenario b = LoadScenarioFile(WriteScenario("")).value();
  ASSERT_EQ(a.landmarks.size(), 40u);
  for (std::size_t i = 0; i < a.landmarks.size(); ++i) {
    EXPECT_EQ(a.landmarks[i].id, static_cast<int>(i) + 1);
    EXPECT_EQ(a.landmarks[i].m_n, b.landmarks[i].m_n);
    EXPECT_LE(std::abs(a.landmarks[i].m_n.x()), 10.0);
    EXPECT_GE(a.landmarks[i].m_n.z(), 0.0);
    EXPECT_LE(a.landmarks[i].m_n.z(), 1.0);
  }
  EXPECT_NE(a.landmarks[0].m_n, a.landmarks[1].m_n);
}

TEST_F(PoseFileScenario, RejectsInitialStateAndVisibilitySchedule) {
  const auto with_initial = LoadScenarioFile(WriteScenario("", "initial: {position: [0, 0, 0], velocity: [0, 0, 0]}\n"));
  ASSERT_FALSE(with_initial.ok());
  EXPECT_NE(with_initial.status().message().find("initial: not allowed"), std::string::npos);
  const auto with_visibility = LoadScenarioFile(WriteScenario("", "visibility: [[1]]\n"));
  ASSERT_FALSE(with_visibility.ok());
  EXPECT_NE(with_visibility.status().message().find("visibility: needs a segments trajectory"), std::string::npos);
  const auto missing = LoadScenarioFile(WriteScenario(", file: other.tum"));
  EXPECT_FALSE(missing.ok());
  std::ofstream((dir_ / "bad.yaml").string()) << "trajectory: {kind: tum, file: nowhere.tum}\n"
                                               << "landmarks: []\nimu: {rate_hz: 100, accel_noise: 0, gyro_noise_deg_s: 0}\n"
                                               << "camera: {model: relative_position, rate_hz: 10, fov_half_angle_deg: 40, position_noise: 0}\n";
  const Scenario s = LoadScenarioFile((dir_ / "bad.yaml").string()).value();
  const auto traj = MakeTrajectory(s);
  ASSERT_FALSE(traj.ok());
  EXPECT_NE(traj.status().message().find("nowhere.tum"), std::string::npos);
}

TEST_F(PoseFileScenario, NoiseFreeDatasetIntegratesBackToTheSpline) {
  const Scenario s = LoadScenarioFile(WriteScenario(", duration_s: 10")).value();
  SimulationOptions options;
  options.exact_initial = true;
  const SimulatedDataset sim = SimulateDataset(s, options).value();
  const Dataset& d = sim.dataset;
  ASSERT_EQ(d.imu.size(), 2001u);
  EXPECT_GT(d.observations.size(), 100u);
  const InsTrajectory ins = Mechanize(d.config.initial, d.imu, GravityNav(9.81));
  // Second-order scheme at 200 Hz on this motion: millimetres after 10 s.
  EXPECT_LT((ins.states.back().p_n - sim.truth.back().p_n).norm(), 0.01);
  EXPECT_LT(Log(ins.states.back().C_nb.transpose() * sim.truth.back().q_nb.toRotationMatrix()).norm(), 1e-4);
}

}  // namespace
}  // namespace obslam
