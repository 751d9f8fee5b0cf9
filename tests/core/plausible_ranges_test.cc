// Physical inputs outside their plausible ranges (plausible_ranges.h) are
// refused by every reader, naming file, line and field; the declared IMU rate
// is checked against the log; noise values of 0 and an empty observations.csv
// are refused for estimation, naming where they are.

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "io_test_utils.h"
#include "obslam/core/dataset_io.h"
#include "obslam/core/euroc_groundtruth.h"
#include "obslam/core/imu_csv.h"
#include "obslam/core/landmarks_csv.h"
#include "obslam/core/observations_csv.h"
#include "obslam/core/position_fixes_csv.h"
#include "obslam/core/scenario_loader.h"
#include "obslam/core/simulation.h"
#include "obslam/core/trajectory_evaluation.h"
#include "obslam/core/tum_io.h"

namespace obslam {
namespace {

using testing::BadInput;
using testing::ExpectRejected;
using testing::ReadText;
using testing::ScratchDir;
using testing::WriteText;

using testing::kImuHeader;

TEST(PlausibleRanges, CsvReadersRefuseAbsurdMagnitudes) {
  ScratchDir dir;
  const std::string imu = std::string(kImuHeader) + "1000,0,0,0,0,0,9.81\n";
  ExpectRejected({{imu + "2000,1e308,0,0,0,0,9.81\n", ":3: ",
                   "column 2 (w_RS_S_x [rad s^-1]): 1e308 is outside the plausible range [-100, 100] rad/s of an "
                   "angular rate"},
                  {imu + "2000,0,0,-100.5,0,0,9.81\n", ":3: ", "column 4 (w_RS_S_z [rad s^-1]): -100.5 is outside"},
                  {imu + "2000,0,0,0,0,0,1001\n", ":3: ",
                   "column 7 (a_RS_S_z [m s^-2]): 1001 is outside the plausible range [-1000, 1000] m/s^2 of a "
                   "specific force"},
                  {imu + "4611686018427387905,0,0,0,0,0,9.81\n", ":3: ",
                   "column 1 (timestamp [ns]): timestamp '4611686018427387905' after 2^62 ns (the year 2116)"}},
                 dir.File("imu.csv"), [](const std::string& p) { return ReadImuCsv(p).status(); });
  // The bounds themselves are plausible.
  WriteText(dir.File("edge.csv"), imu + "2000,100,-100,0,1000,-1000,0\n4611686018427387904,0,0,0,0,0,0\n");
  EXPECT_TRUE(ReadImuCsv(dir.File("edge.csv")).ok());

  ExpectRejected({{"#timestamp [ns],landmark_id,x [m],y [m],z [m]\n1,1,1e8,0,0\n", ":2: ",
                   "column 3 (x [m]): 1e8 is outside the plausible range [-1e7, 1e7] m of a position"}},
                 dir.File("obs.csv"),
                 [](const std::string& p) { return ReadObservationsCsv(p, CameraModel::kRelativePosition).status(); });
  ExpectRejected({{"#timestamp [ns],landmark_id,range [m],bearing [rad],elevation [rad]\n1,1,2e7,0,0\n", ":2: ",
                   "column 3 (range [m]): 2e7 is outside the plausible range [0, 1e7] m of a range"}},
                 dir.File("obs.csv"), [](const std::string& p) {
                   return ReadObservationsCsv(p, CameraModel::kRangeBearingElevation).status();
                 });
  ExpectRejected({{"#id,x [m],y [m],z [m],known\n1,0,1e308,0,0\n", ":2: ",
                   "column 3 (y [m]): 1e308 is outside the plausible range [-1e7, 1e7] m of a position"}},
                 dir.File("lm.csv"), [](const std::string& p) { return ReadLandmarksCsv(p).status(); });
  ExpectRejected({{"#timestamp [ns],x [m],y [m],z [m],sigma [m]\n1,0,0,-2e7,1\n", ":2: ", "column 4 (z [m]): -2e7"},
                  {"#timestamp [ns],x [m],y [m],z [m],sigma [m]\n1,0,0,0,1e9\n", ":2: ",
                   "column 5 (sigma [m]): 1e9 is outside the plausible range [1e-6, 1e6] m of a position-fix "
                   "sigma"}},
                 dir.File("fixes.csv"), [](const std::string& p) { return ReadPositionFixesCsv(p).status(); });
  ExpectRejected({{"0 1e308 0 0 0 0 0 1\n", ":1: ", "column 2 (tx [m]): 1e308 is outside"},
                  {"4611686018 0 0 0 0 0 0 1\n", ":1: ", "column 1 (timestamp [s]): time out of range"}},
                 dir.File("t.tum"), [](const std::string& p) { return ReadTum(p).status(); });
  const std::string gt_header =
      "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y [], q_RS_z [], "
      "v_RS_R_x [m s^-1], v_RS_R_y [m s^-1], v_RS_R_z [m s^-1], b_w_RS_S_x [rad s^-1], b_w_RS_S_y [rad s^-1], "
      "b_w_RS_S_z [rad s^-1], b_a_RS_S_x [m s^-2], b_a_RS_S_y [m s^-2], b_a_RS_S_z [m s^-2]\n";
  ExpectRejected({{gt_header + "1,0,0,0,1,0,0,0,2e4,0,0,0,0,0,0,0,0\n", ":2: ",
                   "column 9 (v_RS_R_x [m s^-1]): 20000 is outside the plausible range [-10000, 10000] m/s of a "
                   "velocity"},
                  {gt_header + "1,0,0,0,1,0,0,0,0,0,0,0,11,0,0,0,0\n", ":2: ",
                   "column 13 (b_w_RS_S_y [rad s^-1]): 11 is outside the plausible range [-10, 10] rad/s of a gyro "
                   "bias"},
                  {gt_header + "1,0,0,0,1,0,0,0,0,0,0,0,0,0,0,0,101\n", ":2: ",
                   "column 17 (b_a_RS_S_z [m s^-2]): 101 is outside"}},
                 dir.File("gt.csv"), [](const std::string& p) { return ReadEurocGroundTruth(p).status(); });
}

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

const char kDatasetYaml[] =
    "gravity: 9.81\n"
    "initial: {position: [0, 0, 100], velocity: [0, 0.1, 0]}\n"
    "imu: {rate_hz: 100, accel_noise: 0.01, gyro_noise_deg_s: 0.1}\n"
    "camera: {model: relative_position, rate_hz: 25, position_noise: 0.1}\n"
    "prior: {position_var: 1, velocity_var: 1, attitude_var: 0.0873}\n";

TEST(PlausibleRanges, DatasetYamlRefusesAbsurdMagnitudes) {
  ScratchDir dir;
  const std::string y = kDatasetYaml;
  ExpectRejected(
      {{Replace(y, "position: [0, 0, 100]", "position: [1e308, 0, 0]"), ":2:22: ",
        "initial.position[0]: 1e308 is outside the plausible range [-1e7, 1e7] m of a position"},
       {Replace(y, "velocity: [0, 0.1, 0]", "velocity: [0, 3e4, 0]"), ":2:48: ", "initial.velocity[1]: 30000"},
       {Replace(y, "gravity: 9.81", "gravity: 981"), ":1:10: ",
        "gravity: 981 is outside the plausible range [0.1, 100] m/s^2 of gravity"},
       {Replace(y, "rate_hz: 100", "rate_hz: 0.5"), ":3:16: ", "imu.rate_hz: 0.5 is outside the plausible range [1, 10000]"},
       {Replace(y, "accel_noise: 0.01", "accel_noise: 1e5"), ":3:34: ", "imu.accel_noise: 1e5 is outside"},
       {Replace(y, "gyro_noise_deg_s: 0.1", "gyro_noise_deg_s: 720"), ":3:58: ", "imu.gyro_noise_deg_s: 720 is outside"},
       {Replace(y, "position_noise: 0.1", "position_noise: 1e300"), ":4:65: ", "camera.position_noise: 1e300 is outside"},
       {Replace(y, "position_var: 1,", "position_var: 1e300,"), ":5:23: ",
        "prior.position_var: 1e300 is outside the plausible range [1e-12, 1e14] m^2 of a position variance"},
       {Replace(y, "attitude_var: 0.0873", "attitude_var: 1e-300"), ":5:57: ", "prior.attitude_var: 1e-300 is outside"},
       {y + "landmark_prior_var: 1e20\n", ":6:21: ", "landmark_prior_var: 1e20 is outside"},
       {y + "biases: {accel: [0, 0, 0], gyro_deg_s: [0, 0, 1000]}\n", ":6:47: ", "biases.gyro_deg_s[2]: 1000 is outside the "
        "plausible range [-500, 500] deg/s of a gyro bias"}},
      dir.File("dataset.yaml"), [](const std::string& p) { return ReadDatasetConfig(p).status(); });
}

TEST(PlausibleRanges, ScenarioFilesRefuseAbsurdMagnitudes) {
  const std::string s =
      "initial: {position: [0, 0, 100], velocity: [0, 0.1, 0]}\n"
      "trajectory: {kind: segments, segments: [{duration: 50, specific_force: [0, 0, 9.81]}]}\n"
      "landmarks: [{id: 1, position: [0, 10, 0]}]\n"
      "visibility: [[1]]\n"
      "imu: {rate_hz: 100, accel_noise: 0.01, gyro_noise_deg_s: 0.1}\n"
      "camera: {model: relative_position, rate_hz: 25, position_noise: 0.1}\n";
  ASSERT_TRUE(LoadScenarioFromString(s, "s.yaml").ok());
  const std::vector<std::pair<std::string, std::string>> cases = {
      {Replace(s, "position: [0, 10, 0]", "position: [1e308, 10, 0]"),
       "s.yaml:3:32: landmarks[0].position[0]: 1e308 is outside the plausible range [-1e7, 1e7] m of a position"},
      {Replace(s, "specific_force: [0, 0, 9.81]", "specific_force: [0, 0, 1e4]"),
       "s.yaml:2:79: trajectory.segments[0].specific_force[2]: 10000 is outside the plausible range [-1000, 1000] "
       "m/s^2 of a specific force"},
      // Each value plausible, the flight not: 100 m/s^2 for 500 s.
      {Replace(s, "duration: 50, specific_force: [0, 0, 9.81]", "duration: 500, specific_force: [100, 0, 9.81]"),
       "s.yaml:2:41: trajectory.segments[0]: the flight reaches position x at t = 500 s: 12500000 is outside the "
       "plausible range [-1e7, 1e7] m of a position"},
      {Replace(s, "duration: 50, specific_force: [0, 0, 9.81]", "duration: 200, specific_force: [60, 0, 9.81]"),
       "s.yaml:2:41: trajectory.segments[0]: the flight reaches velocity x at t = 200 s: 12000 is outside the "
       "plausible range [-10000, 10000] m/s of a velocity"},
      {Replace(s, "imu: {", "gps: {rate_hz: 1e9, noise: 1}\nimu: {"), "s.yaml:5:16: gps.rate_hz: 1e9 is outside the plausible range [0.001, 1000] Hz of a position-fix rate"},
  };
  for (const auto& [text, expected] : cases) {
    const Status status = LoadScenarioFromString(text, "s.yaml").status();
    EXPECT_EQ(status.message(), expected) << text;
  }
  // A pose-file window offset that would overflow the nanosecond clock.
  const Status start = LoadScenarioFromString(
      "trajectory: {kind: tum, file: x.tum, start_s: 1e300}\nlandmarks: [{id: 1, position: [0, 0, 0]}]\n"
      "imu: {rate_hz: 100, accel_noise: 0, gyro_noise_deg_s: 0}\n"
      "camera: {model: relative_position, rate_hz: 25, position_noise: 0, fov_half_angle_deg: 30}\n",
      "p.yaml").status();
  EXPECT_EQ(start.message(), "p.yaml:1:47: trajectory.start_s: 1e300 is outside the plausible range [0, 1e6] s of a "
                             "time offset");
}

TEST(PlausibleRanges, APoseFileThatImpliesAbsurdImuReadingsIsRefused) {
  // Plausible poses (10 m swings) a millisecond apart, as when times are
  // written in the wrong unit: 1e5 m/s^2 between them.
  ScratchDir dir;
  std::string tum;
  for (int k = 0; k < 400; ++k) {
    const double t = 0.001 * k;
    tum += std::to_string(t) + " " + std::to_string(10.0 * std::sin(100.0 * t)) + " " + std::to_string(t) +
           " 100 0 0 0 1\n";
  }
  WriteText(dir.File("fast.tum"), tum);
  const std::string yaml =
      "trajectory: {kind: tum, file: fast.tum}\nlandmarks: [{id: 1, position: [0, 10, 0]}]\n"
      "imu: {rate_hz: 1000, accel_noise: 0.01, gyro_noise_deg_s: 0.1}\n"
      "camera: {model: relative_position, rate_hz: 10, fov_half_angle_deg: 60, position_noise: 0.1}\n";
  const StatusOr<Scenario> scenario = LoadScenarioFromString(yaml, "fast.yaml", dir.path());
  ASSERT_TRUE(scenario.ok()) << scenario.status().message();
  const Status s = SimulateDataset(scenario.value(), {}).status();
  EXPECT_EQ(s.message().rfind(dir.File("fast.tum") + ": the trajectory implies an IMU reading at t = ", 0), 0u)
      << s.message();
  EXPECT_NE(s.message().find("is outside the plausible range [-1000, 1000] m/s^2 of a specific force; check the pose "
                             "file's timestamps and units"),
            std::string::npos)
      << s.message();
}

// A small dataset folder: 100 Hz IMU samples, observations of landmark 1.
void WriteFolder(const std::string& dir, const std::string& yaml, bool observations = true) {
  std::filesystem::create_directories(dir);
  WriteText(dir + "/dataset.yaml", yaml);
  std::string imu = kImuHeader;
  for (int k = 0; k < 50; ++k) imu += std::to_string(10'000'000LL * k) + ",0,0,0,0,0,9.81\n";
  WriteText(dir + "/imu.csv", imu);
  std::string obs = "#timestamp [ns],landmark_id,x [m],y [m],z [m]\n";
  if (observations) obs += "40000000,1,0,10,-100\n";
  WriteText(dir + "/observations.csv", obs);
}

TEST(PlausibleRanges, DeclaredImuRateIsCheckedAgainstTheLog) {
  ScratchDir dir;
  for (const auto& [rate, warns] : std::vector<std::pair<std::string, bool>>{
           {"100", false}, {"100.9", false}, {"99.1", false}, {"101.5", true}, {"7", true}, {"200", true}}) {
    const std::string ds = dir.File("ds" + rate);
    WriteFolder(ds, Replace(kDatasetYaml, "rate_hz: 100", "rate_hz: " + rate));
    std::vector<std::string> warnings;
    ASSERT_TRUE(ReadDataset(ds, &warnings).ok());
    ASSERT_EQ(warnings.size(), warns ? 1u : 0u) << rate;
    if (rate == "7") {
      EXPECT_EQ(warnings[0], ds + "/dataset.yaml:3:16: imu.rate_hz: 7 Hz, but the median sample interval of " + ds +
                                 "/imu.csv is 0.01 s (100 Hz); they disagree by more than 1%: imu.rate_hz and the "
                                 "per-sample noise values describe the log's rate, so check both");
    }
  }
}

TEST(PlausibleRanges, EstimationNeedsPositiveNoiseAndObservations) {
  ScratchDir dir;
  const std::string ds = dir.File("ds");
  for (const auto& [from, to, expected] : std::vector<std::tuple<std::string, std::string, std::string>>{
           {"accel_noise: 0.01", "accel_noise: 0", ":3:34: imu.accel_noise: must be positive for estimation, got 0"},
           {"gyro_noise_deg_s: 0.1", "gyro_noise_deg_s: 0", ":3:58: imu.gyro_noise_deg_s: must be positive"},
           {"position_noise: 0.1", "position_noise: 1e-12", ":4:65: camera.position_noise: must be positive for "
                                                            "estimation, got 1e-12"}}) {
    WriteFolder(ds, Replace(kDatasetYaml, from, to));
    EXPECT_TRUE(ReadDataset(ds).ok()) << "exact simulated data are a dataset";
    const Status status = ReadDataset(ds, nullptr, DatasetUse::kEstimation).status();
    EXPECT_EQ(status.message().rfind(ds + "/dataset.yaml" + expected, 0), 0u) << status.message();
    EXPECT_NE(status.message().find("refine, ekf and gauge weight measurements by 1 / noise"), std::string::npos);
  }
  WriteFolder(ds, kDatasetYaml, /*observations=*/false);
  EXPECT_TRUE(ReadDataset(ds).ok());
  EXPECT_EQ(ReadDataset(ds, nullptr, DatasetUse::kEstimation).status().message(),
            ds + "/observations.csv:1: no observations after the header; refine, ekf and gauge need landmark "
                 "observations");
  // Observations only outside the IMU log (0 to 0.49 s): the EKF ran over no
  // epoch and reported an RMSE of 0 with exit status 0.
  WriteFolder(ds, kDatasetYaml, /*observations=*/false);
  WriteText(ds + "/observations.csv", "#timestamp [ns],landmark_id,x [m],y [m],z [m]\n0,1,0,10,-100\n"
                                      "900000000,1,0,10,-100\n");
  std::vector<std::string> warnings;
  EXPECT_TRUE(ReadDataset(ds, &warnings).ok());
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0], ds + "/observations.csv: 1 of 2 observations lie outside the time of " + ds +
                             "/imu.csv and are not used");
  EXPECT_EQ(ReadDataset(ds, nullptr, DatasetUse::kEstimation).status().message(),
            ds + "/observations.csv: no observation (nor position fix) after the first sample of " + ds +
                "/imu.csv and up to its last (0 s to 0.49 s); refine, ekf and gauge need measurements inside the "
                "IMU log");
}

TEST(PlausibleRanges, NoRmseOfNothing) {
  GroundTruthState g;
  g.t_ns = 0;
  const GroundTruth truth({g, [] {
                             GroundTruthState h;
                             h.t_ns = 1'000'000'000;
                             return h;
                           }()});
  const TrajectoryRmse r = ComputeRmse({5'000'000'000}, {NavState{}}, truth, false);
  EXPECT_EQ(r.samples, 0);
  EXPECT_TRUE(std::isnan(r.position_m) && std::isnan(r.velocity_mps) && std::isnan(r.attitude_deg));
}

}  // namespace
}  // namespace obslam
