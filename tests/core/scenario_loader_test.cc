#include "obslam/core/scenario_loader.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>

#include <gtest/gtest.h>

#include "obslam/core/builtin_scenarios.h"

namespace obslam {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

const char* kValid = R"(name: test
initial: {position: [0, 0, 100], velocity: [0, 0.1, 0]}
trajectory:
  kind: segments
  segments:
    - {duration: 50, specific_force: [0, 0, 9.81]}
    - {duration: 50, specific_force: [0.1, 0, 9.81]}
landmarks:
  - {id: 1, position: [0, 10, 0]}
  - {id: 2, position: [100, 20, 0], known: true}
imu: {rate_hz: 100, accel_noise: 0.01, gyro_noise_deg_s: 0.1}
camera: {model: relative_position, rate_hz: 25, fov_half_angle_deg: 15, position_noise: 0.1}
)";

TEST(ScenarioLoader, LoadsEveryBuiltinScenario) {
  ASSERT_GE(BuiltinScenarios().size(), 5u);
  for (const BuiltinScenario& b : BuiltinScenarios()) {
    const StatusOr<Scenario> s = LoadScenarioFromString(b.yaml, b.name);
    ASSERT_TRUE(s.ok()) << s.status().message();
    EXPECT_EQ(s.value().name, b.name);
  }
}

TEST(ScenarioLoader, PaperSectionSixValuesInProgramUnits) {
  const Scenario s = LoadScenario("paper-section-6").value();
  EXPECT_EQ(s.camera.model, CameraModel::kRangeBearingElevation);
  EXPECT_DOUBLE_EQ(s.camera.bearing_noise_rad, 0.1 * kDeg);
  EXPECT_DOUBLE_EQ(s.imu.gyro_noise, 0.1 * kDeg);
  EXPECT_DOUBLE_EQ(s.camera.range_noise, 5.0);
  ASSERT_TRUE(s.prior.has_value());
  EXPECT_DOUBLE_EQ(s.prior->attitude_var, 0.0873);
  EXPECT_DOUBLE_EQ(*s.landmark_prior_var, 1e9);
  ASSERT_TRUE(s.visibility.has_value());
  EXPECT_EQ((*s.visibility)[1], std::vector<int>({1, 2}));
  EXPECT_EQ(s.landmarks[1].m_n, Eigen::Vector3d(100, 20, 0));
  EXPECT_EQ(s.initial.v_n, Eigen::Vector3d(0, 0.1, 0));
}

TEST(ScenarioLoader, DefaultsOfOptionalKeys) {
  const Scenario s = LoadScenarioFromString(kValid, "valid.yaml").value();
  EXPECT_DOUBLE_EQ(s.gravity, 9.81);
  EXPECT_FALSE(s.prior.has_value());
  EXPECT_FALSE(s.landmark_prior_var.has_value());
  EXPECT_FALSE(s.visibility.has_value());
  EXPECT_TRUE(s.initial.C_nb.isIdentity(0.0));
  EXPECT_TRUE(s.landmarks[1].known);
  EXPECT_FALSE(s.landmarks[0].known);
  EXPECT_EQ(s.camera.mount_axis_b, Eigen::Vector3d(0, 0, -1));
  EXPECT_FALSE(s.gps.has_value());
  const Scenario g = LoadScenarioFromString(std::string(kValid) + "gps: {rate_hz: 2, noise: 0.5}\n", "gps.yaml").value();
  ASSERT_TRUE(g.gps.has_value());
  EXPECT_DOUBLE_EQ(g.gps->rate_hz, 2.0);
  EXPECT_DOUBLE_EQ(g.gps->noise, 0.5);
}

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

struct BadCase {
  std::string from, to;
  std::string location;  // ":line:" the message must name, or empty
  std::string expected;  // text the message must contain
};

TEST(ScenarioLoader, BadFilesNameLineColumnAndKey) {
  const std::vector<BadCase> cases = {
      {"rate_hz: 100", "rate_hz: -3", ":11:", "imu.rate_hz: must be positive"},
      {"rate_hz: 100", "rate_hz: abc", ":11:", "imu.rate_hz: expected a number, got 'abc'"},
      {"rate_hz: 100", "rate_hz: nan", ":11:", "imu.rate_hz: must be finite"},
      {"accel_noise: 0.01", "accel_noise: -1", ":11:", "imu.accel_noise: must not be negative"},
      {"duration: 50,", "duration: 0,", ":6:", "trajectory.segments[0].duration: must be positive"},
      {"[0, 0, 100]", "[0, 0]", ":2:", "initial.position: expected a list of 3 numbers"},
      {"id: 2,", "id: 1,", ":10:", "landmarks[1].id: duplicate landmark id"},
      {"id: 2,", "id: 1.5,", ":10:", "landmarks[1].id: expected an integer"},
      {"known: true", "known: maybe", ":10:", "landmarks[1].known: expected true or false"},
      {"name: test", "name: test\nvisibility: [[1], [3]]", ":2:", "visibility[1][0]: unknown landmark id 3"},
      {"name: test", "name: test\nvisibility: [[1]]", ":2:", "visibility: has 1 entries for 2 segments"},
      {"name: test", "name: test\nspeed: 3", ":2:1:", "speed: unknown key"},
      {"kind: segments", "kind: spline", ":4:", "trajectory.kind: unknown kind 'spline'"},
      {"model: relative_position", "model: omni", ":12:", "camera.model: unknown model 'omni'"},
      {"position_noise: 0.1", "range_noise: 0.1", ":12:", "camera.range_noise: unknown key"},
      {"fov_half_angle_deg: 15, ", "", ":12:", "camera.fov_half_angle_deg: required when"},
      {"imu: {rate_hz: 100, accel_noise: 0.01, gyro_noise_deg_s: 0.1}\n", "", ":1:", "imu: missing required key"},
      {"name: test", "name: [unclosed", "", "not valid YAML"},
      {"name: test", "name: test\ngps: {rate_hz: 1, noise: 0}", ":2:", "gps.noise: must be positive"},
      {"name: test", "name: test\ngps: {rate_hz: 1}", ":2:", "gps.noise: missing required key"},
      {"name: test", "name: test\ngps: {rate_hz: 1, noise: 1, sigma: 2}", ":2:", "gps.sigma: unknown key"},
      {"name: test", "name: test\nname: again", ":", "name"},
      {"gyro_noise_deg_s: 0.1", "gyro_noise_deg_s: [0.1]", ":11:", "imu.gyro_noise_deg_s: expected a number, got a list"},
      {"segments:\n    - {duration: 50, specific_force: [0, 0, 9.81]}\n    - {duration: 50, specific_force: [0.1, 0, 9.81]}",
       "segments: []", ":5:", "trajectory.segments: needs at least one segment"},
  };
  for (const BadCase& c : cases) {
    const std::string text = Replace(kValid, c.from, c.to);
    const StatusOr<Scenario> s = LoadScenarioFromString(text, "bad.yaml");
    ASSERT_FALSE(s.ok()) << "accepted: " << c.to;
    const std::string& message = s.status().message();
    EXPECT_NE(message.find(c.expected), std::string::npos)
        << "message: " << message << "\nexpected: " << c.expected;
    EXPECT_NE(message.find("bad.yaml" + c.location), std::string::npos)
        << "message: " << message << "\nexpected location: bad.yaml" << c.location;
    EXPECT_EQ(s.status().message().rfind("bad.yaml", 0), 0u) << s.status().message();
  }
}

TEST(ScenarioLoader, FileErrorsNameThePath) {
  const StatusOr<Scenario> missing = LoadScenarioFile("/nonexistent/scenario.yaml");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.status().message().find("/nonexistent/scenario.yaml: cannot open"),
            std::string::npos);
  const StatusOr<Scenario> unknown = LoadScenario("no-such-scenario");
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(unknown.status().message().find("paper-case-2"), std::string::npos);
  EXPECT_FALSE(LoadScenarioFromString("", "empty.yaml").ok());
  EXPECT_FALSE(LoadScenarioFromString("[1, 2]", "list.yaml").ok());
  EXPECT_FALSE(LoadScenarioFromString(std::string(200, '['), "deep.yaml").ok());
}

// Randomised corruption: no mutation of a valid file may crash the loader;
// every rejection names the source.
TEST(ScenarioLoader, RandomCorruptionNeverCrashes) {
  std::mt19937 rng(7);
  const std::string alphabet = "{}[]:,-#'\"\n 0123456789.eE+-abcxyz_&*!|>%@`\t\\";
  int accepted = 0;
  for (const BuiltinScenario& b : BuiltinScenarios()) {
    const std::string base = b.yaml;
    for (int trial = 0; trial < 400; ++trial) {
      std::string text = base;
      const int edits = 1 + static_cast<int>(rng() % 4);
      for (int e = 0; e < edits && !text.empty(); ++e) {
        const std::size_t at = rng() % text.size();
        switch (rng() % 4) {
          case 0: text.erase(at, 1 + rng() % 8); break;
          case 1: text.insert(at, 1, alphabet[rng() % alphabet.size()]); break;
          case 2: text[at] = alphabet[rng() % alphabet.size()]; break;
          default: text.insert(at, text.substr(rng() % text.size(), rng() % 40)); break;
        }
      }
      const StatusOr<Scenario> s = LoadScenarioFromString(text, "fuzz.yaml");
      if (s.ok()) {
        ++accepted;
        for (const auto& seg : s.value().trajectory.segments) EXPECT_GT(seg.duration_s, 0.0);
        EXPECT_GT(s.value().imu.rate_hz, 0.0);
      } else {
        EXPECT_EQ(s.status().message().rfind("fuzz.yaml", 0), 0u) << s.status().message();
      }
    }
  }
  EXPECT_GT(accepted, 0);  // harmless edits (in comments, numbers) still load.
}

}  // namespace
}  // namespace obslam
