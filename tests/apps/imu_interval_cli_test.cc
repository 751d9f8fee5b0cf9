// `refine` and `gauge` on datasets whose keyframes are closer than the IMU
// samples (issue: preintegration over 0 or 1 samples aborted): position fixes
// off the camera epochs, an IMU gap longer than a camera interval, an IMU
// rate at or below the camera rate.

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.h"

namespace obslam {
namespace {

using testing::ReadAll;
using testing::RunObslam;

std::string Flight(double imu_hz, double camera_hz, double gps_hz) {
  std::ostringstream s;
  s << "initial: {position: [0, 0, 100], velocity: [0, 1, 0]}\n"
       "trajectory: {kind: segments, segments: [{duration: 4, specific_force: [0, 0, 9.81]},\n"
       "                                        {duration: 4, specific_force: [0.2, 0, 9.81]}]}\n"
       "landmarks: [{id: 1, position: [0, 3, 0]}, {id: 2, position: [10, 6, 0]}]\n"
       "visibility: [[1, 2], [1, 2]]\n"
       "imu: {rate_hz: " << imu_hz << ", accel_noise: 0.01, gyro_noise_deg_s: 0.1}\n"
       "camera: {model: relative_position, rate_hz: " << camera_hz << ", position_noise: 0.1}\n"
       "prior: {position_var: 1, velocity_var: 1, attitude_var: 0.01}\n";
  if (gps_hz > 0) s << "gps: {rate_hz: " << gps_hz << ", noise: 0.5}\n";
  return s.str();
}

// Simulates `yaml`, then refines and analyses the gauge: both exit 0, and the
// position RMSE is within `rmse_bound_m` (about 3 sigma of what fixes the
// absolute position: the fixes, or else the 1 m prior on the first state).
void ExpectRefinesAndAnalyses(const std::string& yaml, const std::string& tag, double rmse_bound_m,
                              void (*edit)(const std::string& dataset) = nullptr) {
  const std::string dir = testing::FreshTempDir(tag);
  std::ofstream(dir + "/s.yaml") << yaml;
  const auto sim = RunObslam("simulate --scenario " + dir + "/s.yaml --out " + dir + "/data --quiet", tag + "_sim");
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  if (edit != nullptr) edit(dir + "/data");
  const auto refine = RunObslam("refine --dataset " + dir + "/data --out " + dir + "/out --quiet", tag + "_refine");
  EXPECT_EQ(refine.exit_code, 0) << refine.err;
  if (refine.exit_code == 0) {
    const auto j = nlohmann::json::parse(ReadAll(dir + "/out/summary.json"));
    EXPECT_TRUE(j["converged"].get<bool>());
    EXPECT_LT(j["rmse"]["position_m"].get<double>(), rmse_bound_m) << tag;
  }
  const auto gauge = RunObslam("gauge --dataset " + dir + "/data --quiet", tag + "_gauge");
  EXPECT_EQ(gauge.exit_code, 0) << gauge.err;
  std::filesystem::remove_all(dir);
}

TEST(ImuIntervalCli, PositionFixesOffTheCameraEpochs) {
  // 3 Hz fixes on a 10 Hz camera: fixes 1 ns and 33 ms off the epochs.
  ExpectRefinesAndAnalyses(Flight(100, 10, 3), "fix3", 1.0);
  // 7 Hz on 10 Hz: fixes within and beyond one IMU period of an epoch.
  ExpectRefinesAndAnalyses(Flight(100, 10, 7), "fix7", 1.0);
}

TEST(ImuIntervalCli, ImuGapLongerThanACameraInterval) {
  ExpectRefinesAndAnalyses(Flight(100, 10, 0), "gap", 5.0, [](const std::string& dataset) {
    // Drop the IMU samples in (3.0 s, 3.35 s).
    std::ifstream in(dataset + "/imu.csv");
    std::ostringstream kept;
    for (std::string line; std::getline(in, line);) {
      if (!line.empty() && line[0] != '#') {
        const long long t = std::stoll(line.substr(0, line.find(',')));
        if (t > 3'000'000'000LL && t < 3'350'000'000LL) continue;
      }
      kept << line << "\n";
    }
    in.close();
    std::ofstream(dataset + "/imu.csv") << kept.str();
  });
}

TEST(ImuIntervalCli, ImuRateAtOrBelowTheCameraRate) {
  ExpectRefinesAndAnalyses(Flight(10, 10, 0), "imu10", 5.0);
  ExpectRefinesAndAnalyses(Flight(8, 10, 0), "imu8", 5.0);
}

}  // namespace
}  // namespace obslam
