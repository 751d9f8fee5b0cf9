// Pixel-track datasets from the command line: simulate writes them, refine
// and every EKF variant estimate from them, gauge and observability analyse
// them, and the EKF's start aligns from their stereo pairs.

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.h"

namespace obslam {
namespace {

using testing::ReadAll;
using testing::RunObslam;

// A 6 s stereo flight through a field of landmarks.
constexpr char kScenario[] = R"(name: pinhole-cli
initial: {position: [0, 0, 2], velocity: [1.5, 0, 0]}
trajectory: {kind: segments, segments: [{duration: 3, specific_force: [0, 0.4, 9.81]},
                                        {duration: 3, specific_force: [0.3, -0.4, 10.1]}]}
landmarks: {random: {count: 1500, min: [-2, -12, -4], max: [30, 12, 8], seed: 2}}
imu: {rate_hz: 100, accel_noise: 0.01, gyro_noise_deg_s: 0.05}
prior: {position_var: 1.0e-4, velocity_var: 1.0e-4, attitude_var: 1.0e-4}
camera:
  model: pinhole
  rate_hz: 10
  pixel_noise: 1
  cameras:
    - {T_BS: [0, 0, 1, 0.1, -1, 0, 0, 0.05, 0, -1, 0, 0, 0, 0, 0, 1], resolution: [640, 480],
       intrinsics: [400, 400, 319.5, 239.5], distortion_model: radial-tangential,
       distortion_coefficients: [-0.25, 0.06, 0.0005, -0.0003]}
    - {T_BS: [0, 0, 1, 0.1, -1, 0, 0, -0.05, 0, -1, 0, 0, 0, 0, 0, 1], resolution: [640, 480],
       intrinsics: [405, 402, 321, 238], distortion_model: none}
  tracks: {per_frame: 30, length_s: [1, 3], outlier_fraction: 0.1, range: [0.5, 30]}
)";

TEST(PinholeCli, SimulateRefineEkfAlignAndAnalyse) {
  const std::string dir = testing::FreshTempDir("pinhole_cli");
  const std::string scenario = dir + "/pinhole.yaml";
  std::ofstream(scenario) << kScenario;
  const auto sim = RunObslam("simulate --scenario " + scenario + " --out " + dir + "/ds --quiet", "pinhole_sim");
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  EXPECT_NE(sim.out.find("pixel observations of"), std::string::npos) << sim.out;
  EXPECT_NE(sim.out.find("(pinhole, stereo)"), std::string::npos) << sim.out;
  for (const char* f : {"dataset.yaml", "tracks.csv", "cam0_sensor.yaml", "cam1_sensor.yaml", "landmarks.csv"}) {
    EXPECT_TRUE(std::filesystem::exists(dir + "/ds/" + f)) << f;
  }
  EXPECT_EQ(ReadAll(dir + "/ds/tracks.csv").rfind("#timestamp [ns],camera,track_id,u [px],v [px]\n", 0), 0u);

  const auto refine = RunObslam("refine --dataset " + dir + "/ds --out " + dir + "/refined --quiet", "pinhole_refine");
  ASSERT_EQ(refine.exit_code, 0) << refine.err;
  const std::string summary = ReadAll(dir + "/refined/summary.json");
  EXPECT_NE(summary.find("\"converged\": true"), std::string::npos) << summary;
  // A tenth of the tracks are mismatches, displaced by 10-50 px.
  EXPECT_NE(summary.find("\"rejected_tracks\": ["), std::string::npos) << summary;
  EXPECT_NE(refine.err.find("rejected as outliers"), std::string::npos) << refine.err;
  EXPECT_TRUE(std::filesystem::exists(dir + "/refined/trajectory.tum"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/refined/landmarks.csv"));

  // The gauge analysis: the Jacobian of the reprojection factors against the
  // TOM with bearing rows, the scale named.
  const auto gauge = RunObslam("gauge --dataset " + dir + "/ds --quiet", "pinhole_gauge");
  ASSERT_EQ(gauge.exit_code, 0) << gauge.err;
  EXPECT_NE(gauge.out.find("null space: translation_x, translation_y, translation_z, yaw\n"), std::string::npos)
      << gauge.out;
  EXPECT_NE(gauge.out.find("rad: agree"), std::string::npos) << gauge.out;
  EXPECT_NE(gauge.out.find("\n  scale "), std::string::npos) << gauge.out;
  EXPECT_NE(gauge.out.find("PWCS: not compared"), std::string::npos) << gauge.out;
  // The tracks the problem leaves out are said, on stderr and in the report:
  // every track of tracks.csv is in the problem or counted there.
  const auto gauge_json = RunObslam("gauge --dataset " + dir + "/ds --quiet --format json", "pinhole_gauge_json");
  ASSERT_EQ(gauge_json.exit_code, 0) << gauge_json.err;
  const nlohmann::json jg = nlohmann::json::parse(gauge_json.out);
  std::set<std::string> track_ids;
  std::istringstream tracks(ReadAll(dir + "/ds/tracks.csv"));
  for (std::string line; std::getline(tracks, line);) {
    if (line.empty() || line[0] == '#') continue;
    const std::size_t a = line.find(',', line.find(',') + 1);
    track_ids.insert(line.substr(a + 1, line.find(',', a + 1) - a - 1));
  }
  const int left_out = static_cast<int>(track_ids.size()) - jg["landmarks"].get<int>();
  ASSERT_GT(left_out, 0);
  const std::string said = std::to_string(left_out) + " of " + std::to_string(track_ids.size()) + " pixel tracks (";
  ASSERT_TRUE(jg["warnings"].is_array());
  bool in_report = false;
  for (const auto& w : jg["warnings"]) in_report = in_report || w.get<std::string>().rfind(said, 0) == 0;
  EXPECT_TRUE(in_report) << jg["warnings"].dump() << " (expected \"" << said << "\")";
  EXPECT_NE(gauge_json.err.find("gauge: warning: " + said), std::string::npos) << gauge_json.err;
  EXPECT_NE(gauge.out.find("  warning: " + said), std::string::npos) << gauge.out;

  // The observability analysis along the truth, bearing rows, no PWCS (the
  // scenario with fewer landmarks: every one in view is analysed).
  std::string small = kScenario;
  small.replace(small.find("count: 1500"), 11, "count: 200");
  std::ofstream(dir + "/small.yaml") << small;
  // With --over_time, the time-varying analysis over time: translation and
  // yaw never observed, roll and pitch soon.
  int run = 0;
  for (const std::string& source : {"--dataset " + dir + "/ds", "--scenario " + dir + "/small.yaml"}) {
    const std::string over_time = dir + "/over_time_" + std::to_string(run++);
    const auto o = RunObslam("observability " + source + " --over_time " + over_time, "pinhole_observability");
    ASSERT_EQ(o.exit_code, 0) << source << ": " << o.err;
    const std::string csv = ReadAll(over_time + "/observability_over_time.csv");
    EXPECT_NE(csv.find(",time_varying,roll,"), std::string::npos) << source;
    EXPECT_EQ(csv.find(",pwcs,"), std::string::npos) << source;
    for (const char* note : {"position_x (time_varying): never below half its prior",
                             "yaw (time_varying): never below half its prior",
                             "roll (time_varying): below half its prior from t = ", "pwcs: not applied"}) {
      EXPECT_NE(o.out.find(note), std::string::npos) << source << ": " << note << "\n" << o.out;
    }
    const std::size_t line = o.out.find("null space:       translation_x, translation_y, translation_z, yaw");
    ASSERT_NE(line, std::string::npos) << source << ": " << o.out;
    const std::string null_space = o.out.substr(line, o.out.find('\n', line) - line);
    EXPECT_EQ(null_space.find("scale"), std::string::npos) << source << ": stereo fixes the scale: " << null_space;
    EXPECT_NE(o.out.find("no PWCS analysis"), std::string::npos) << source;
  }

  // Every EKF variant on the pixel tracks: the outlier tracks fail the
  // gate of their first update.
  for (const std::string variant : {"standard", "fej", "invariant", "truth"}) {
    const std::string out = dir + "/ekf-" + variant;
    const auto ekf = RunObslam("ekf --dataset " + dir + "/ds --out " + out + " --variant " + variant, "pinhole_ekf");
    ASSERT_EQ(ekf.exit_code, 0) << variant << ": " << ekf.err;
    if (variant != "truth") {
      EXPECT_NE(ekf.out.find("(2 when consistent)"), std::string::npos) << variant << ": " << ekf.out;
    }
    const std::string ekf_summary = ReadAll(out + "/summary.json");
    EXPECT_NE(ekf_summary.find("\"nis_dof\": 2"), std::string::npos) << ekf_summary;
    EXPECT_NE(ekf_summary.find("\"untriangulated_tracks\""), std::string::npos) << ekf_summary;
    EXPECT_NE(ekf_summary.find("\"lost\": null"), std::string::npos) << variant << ": " << ekf_summary;
    if (variant != "truth") {
      EXPECT_EQ(ekf_summary.find("\"rejected\": 0,"), std::string::npos) << ekf_summary;
    }
    for (const char* f : {"trajectory.tum", "landmarks.csv", "std_over_time.csv"}) {
      EXPECT_TRUE(std::filesystem::exists(out + "/" + f)) << variant << ": " << f;
    }
  }

  // The start aligned from the stereo pairs: the window's pixels are in it.
  const auto aligned = RunObslam("ekf --dataset " + dir + "/ds --out " + dir + "/ekf-aligned --alignment on --quiet",
                                 "pinhole_aligned");
  ASSERT_EQ(aligned.exit_code, 0) << aligned.err;
  EXPECT_NE(aligned.err.find("the start was aligned with the"), std::string::npos) << aligned.err;
  const std::string aligned_summary = ReadAll(dir + "/ekf-aligned/summary.json");
  EXPECT_NE(aligned_summary.find("\"tilt_sigma_deg\""), std::string::npos) << aligned_summary;
  // A tenth of the tracks are mismatches: the alignment leaves some out and says so.
  EXPECT_NE(aligned.err.find("pixel tracks of its window as mismatches"), std::string::npos) << aligned.err;
  EXPECT_EQ(aligned_summary.find("\"mismatched_tracks\": 0"), std::string::npos) << aligned_summary;
  EXPECT_NE(aligned_summary.find("\"lost\": null"), std::string::npos) << aligned_summary;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace obslam
