// The gauge analysis of pixel-track datasets (dataset_gauges.h): the data
// Jacobian of the reprojection factors against the time-varying TOM with
// bearing rows, for stereo and monocular cameras, general motion and a
// monocular flight at constant velocity (where the metric scale is free in
// the data and only the first-state prior's velocity holds it).

#include <algorithm>
#include <optional>
#include <string>

#include <gtest/gtest.h>

#include "obslam/core/scenario_loader.h"
#include "obslam/core/simulation.h"
#include "obslam/diagnostics/dataset_gauges.h"

namespace obslam {
namespace {

constexpr char kCamera[] =
    "    - {T_BS: [0, 0, 1, 0.1, -1, 0, 0, 0.05, 0, -1, 0, 0, 0, 0, 0, 1], resolution: [640, 480],\n"
    "       intrinsics: [400, 400, 319.5, 239.5], distortion_model: radial-tangential,\n"
    "       distortion_coefficients: [-0.25, 0.06, 0.0005, -0.0003]}\n";
constexpr char kSecondCamera[] =
    "    - {T_BS: [0, 0, 1, 0.1, -1, 0, 0, -0.05, 0, -1, 0, 0, 0, 0, 0, 1], resolution: [640, 480],\n"
    "       intrinsics: [405, 402, 321, 238], distortion_model: none}\n";

// A 6 s flight east through a field of landmarks; `segments` sets the
// motion. The IMU is simulated without noise (so the initial estimate, the
// strapdown INS from the exact start, is the true trajectory) and the
// dataset then given a noise model to weight it.
Dataset PixelDataset(bool stereo, const std::string& segments) {
  const std::string yaml =
      "name: pixel-gauges\n"
      "initial: {position: [0, 0, 2], velocity: [1.5, 0.3, 0]}\n"
      "trajectory: {kind: segments, segments: " + segments + "}\n"
      "landmarks: {random: {count: 800, min: [-2, -12, -4], max: [30, 12, 8], seed: 2}}\n"
      "imu: {rate_hz: 100, accel_noise: 0, gyro_noise_deg_s: 0}\n"
      "prior: {position_var: 1.0e-4, velocity_var: 1.0e-4, attitude_var: 1.0e-4}\n"
      "camera:\n  model: pinhole\n  rate_hz: 10\n  pixel_noise: 1\n  cameras:\n" +
      std::string(kCamera) + (stereo ? kSecondCamera : "") +
      "  tracks: {per_frame: 30, length_s: [1, 3], range: [0.5, 30]}\n";
  const Scenario s = LoadScenarioFromString(yaml, "pixel-gauges.yaml").value();
  SimulationOptions sim;
  sim.exact_initial = true;
  Dataset d = SimulateDataset(s, sim).value().dataset;
  d.config.imu.accel_noise = 0.01;
  d.config.imu.gyro_noise = 0.05 * 3.14159265358979 / 180.0;  // [rad/s]
  return d;
}

GaugeReport Analyze(const Dataset& d, std::optional<BiasMode> biases = std::nullopt, double keyframe_interval_s = 0.0) {
  SmootherOptions smoother;
  smoother.progress = false;
  smoother.biases = biases;
  smoother.keyframe_interval_s = keyframe_interval_s;
  StatusOr<GaugeReport> r = AnalyzeDatasetGauges(d, smoother, GaugeOptions{}, Linearization::kInitial);
  EXPECT_TRUE(r.ok()) << r.status().message();
  return std::move(r).value();
}

const GaugeEntry& Entry(const GaugeReport& r, const std::string& name) {
  const auto it = std::find_if(r.gauges.begin(), r.gauges.end(), [&](const GaugeEntry& e) { return e.name == name; });
  EXPECT_NE(it, r.gauges.end()) << name;
  return *it;
}

bool Contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

constexpr char kManoeuvres[] =
    "[{duration: 2, specific_force: [0, 0.4, 9.81]}, {duration: 2, specific_force: [0.3, -0.4, 10.1]},"
    " {duration: 2, specific_force: [-0.2, 0, 9.6]}]";
constexpr char kConstantVelocity[] = "[{duration: 6, specific_force: [0, 0, 9.81]}]";

void ExpectTheFourGauges(const GaugeReport& r, const std::string& what) {
  EXPECT_EQ(r.data.nullity(), 4) << what;
  EXPECT_EQ(r.data_description.gauges,
            (std::vector<std::string>{"translation_x", "translation_y", "translation_z", "yaw"}))
      << what;
  ASSERT_TRUE(r.time_varying.computed) << what;
  EXPECT_TRUE(r.time_varying.agree) << what;
  EXPECT_LT(r.time_varying.max_principal_angle_rad, 1e-6) << what;
  EXPECT_EQ(r.time_varying.tom_nullity, 4) << what;
  // The scale is the data's: a stereo baseline or the accelerometer.
  const GaugeEntry& scale = Entry(r, "scale");
  EXPECT_EQ(scale.free_in_data, 0) << what;
  ASSERT_FALSE(scale.fixed_by.empty()) << what;
  EXPECT_EQ(scale.fixed_by.front().rfind("the data", 0), 0u) << what << ": " << scale.fixed_by.front();
  // The PWCS comparisons do not apply to bearings, and say so.
  EXPECT_FALSE(r.pwcs.computed);
  EXPECT_FALSE(r.pwcs.skipped.empty());
}

TEST(PixelGauges, GeneralMotionLeavesTranslationAndYawForStereoAndMonocular) {
  ExpectTheFourGauges(Analyze(PixelDataset(true, kManoeuvres)), "stereo");
  ExpectTheFourGauges(Analyze(PixelDataset(false, kManoeuvres)), "monocular");
}

// With a constant bias block the Jacobian meets the TOM with bias errors
// (bearing rows as well); at constant attitude the tilt/bias pairs are free in
// the data and held by the priors.
TEST(PixelGauges, ConstantBiasesMatchTheBiasedTomWithBearingRows) {
  const GaugeReport r = Analyze(PixelDataset(true, kManoeuvres), BiasMode::kConstant);
  EXPECT_EQ(r.bias_blocks, 1);
  ASSERT_TRUE(r.time_varying_biases.computed);
  EXPECT_TRUE(r.time_varying_biases.agree);
  EXPECT_LT(r.time_varying_biases.max_principal_angle_rad, 1e-6);
  EXPECT_TRUE(Contains(r.time_varying_biases.tom_description.gauges, "roll_accel_bias"));
  EXPECT_TRUE(Contains(r.time_varying_biases.tom_description.gauges, "pitch_accel_bias"));
  EXPECT_EQ(Entry(r, "roll_accel_bias").free_in_data, 1);
}

// Keyframes 0.35 s apart, the frames between them seen from the IMU's
// prediction (propagated_reprojection_factor.h; their TOM epochs at the
// predicted states): the same gauges, the Jacobian and the TOM agreeing, with
// constant biases too.
TEST(PixelGauges, KeyframesApartFromTheFramesLeaveTheSameGauges) {
  ExpectTheFourGauges(Analyze(PixelDataset(true, kManoeuvres), std::nullopt, 0.35), "stereo, keyframes 0.35 s apart");
  ExpectTheFourGauges(Analyze(PixelDataset(false, kManoeuvres), std::nullopt, 0.35), "monocular, keyframes apart");
  const GaugeReport biased = Analyze(PixelDataset(true, kManoeuvres), BiasMode::kConstant, 0.35);
  ASSERT_TRUE(biased.time_varying_biases.computed);
  EXPECT_TRUE(biased.time_varying_biases.agree);
  EXPECT_LT(biased.time_varying_biases.max_principal_angle_rad, 1e-6);
  const GaugeReport constant_velocity = Analyze(PixelDataset(false, kConstantVelocity), std::nullopt, 0.35);
  EXPECT_EQ(constant_velocity.data.nullity(), 5);
  ASSERT_TRUE(constant_velocity.time_varying.computed);
  EXPECT_EQ(constant_velocity.time_varying.tom_nullity, 5);
  EXPECT_LT(constant_velocity.time_varying.max_principal_angle_rad, 1e-6);
}

TEST(PixelGauges, StereoAtConstantVelocityKeepsTheScale) {
  ExpectTheFourGauges(Analyze(PixelDataset(true, kConstantVelocity)), "stereo, constant velocity");
}

TEST(PixelGauges, MonocularAtConstantVelocityLeavesTheScaleToTheVelocityPrior) {
  const GaugeReport r = Analyze(PixelDataset(false, kConstantVelocity));
  EXPECT_EQ(r.data.nullity(), 5);
  EXPECT_EQ(r.data_description.gauges,
            (std::vector<std::string>{"translation_x", "translation_y", "translation_z", "yaw", "scale"}));
  EXPECT_TRUE(r.data_description.unexplained.empty());
  ASSERT_TRUE(r.time_varying.computed);
  EXPECT_EQ(r.time_varying.tom_nullity, 5);
  EXPECT_TRUE(r.time_varying.agree);
  EXPECT_LT(r.time_varying.max_principal_angle_rad, 1e-6);
  EXPECT_TRUE(Contains(r.time_varying.tom_description.gauges, "scale"));
  // The first-state prior's velocity (0.01 m/s of 1.5 m/s) holds it: about 0.7%.
  const GaugeEntry& scale = Entry(r, "scale");
  EXPECT_EQ(scale.free_in_data, 1);
  EXPECT_EQ(scale.status, GaugeStatus::kFixed);
  EXPECT_EQ(scale.fixed_by, (std::vector<std::string>{"the first-state prior"}));
  EXPECT_GT(scale.std, 0.003);
  EXPECT_LT(scale.std, 0.01);
  EXPECT_EQ(r.posed.nullity(), 0);
}

}  // namespace
}  // namespace obslam
