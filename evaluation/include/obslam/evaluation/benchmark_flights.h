#ifndef OBSLAM_EVALUATION_BENCHMARK_FLIGHTS_H_
#define OBSLAM_EVALUATION_BENCHMARK_FLIGHTS_H_

// Synthetic flights shared by the benchmark programs.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>

#include "obslam/core/scenario.h"
#include "obslam/core/units.h"

namespace obslam::evaluation {

// Level flight east at 7 m/s, 100 m up, weaving north and south (segments of
// 10 s with lateral specific force +-0.2 m/s^2 in the pattern + - - +), a
// downward camera with a 45 deg half-angle, landmarks scattered on the ground
// along the track (about 20-25 in view at a time for 1 landmark per 7 m of track).
// IMU and camera noise are the paper's Table 2 values.
inline Scenario WeaveFlight(double duration_s, int num_landmarks, double imu_hz, double camera_hz,
                            std::uint32_t seed) {
  Scenario s;
  s.name = "weave";
  s.source = "benchmark";
  s.initial.p_n = {0, 0, 100};
  s.initial.v_n = {7, 0, 0};
  const int segments = std::max(1, static_cast<int>(std::round(duration_s / 10.0)));
  const double pattern[4] = {0.2, -0.2, -0.2, 0.2};
  for (int j = 0; j < segments; ++j) {
    s.trajectory.segments.push_back({duration_s / segments, {0.0, pattern[j % 4], 9.81}});
  }
  const SegmentsTrajectory trajectory(s.initial, s.trajectory.segments, s.gravity_n());
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> lateral(-90.0, 90.0);
  for (int l = 0; l < num_landmarks; ++l) {
    const TimeNs t = trajectory.end_ns() * (2 * l + 1) / (2 * static_cast<TimeNs>(num_landmarks));
    const Eigen::Vector3d p = trajectory.Sample(t).state.p_n;
    s.landmarks.push_back({l + 1, {p.x(), p.y() + lateral(rng), 0.0}, false});
  }
  s.imu.rate_hz = imu_hz;
  s.imu.accel_noise = 0.01;
  s.imu.gyro_noise = 0.1 * kDegToRad;
  s.camera.model = CameraModel::kRangeBearingElevation;
  s.camera.rate_hz = camera_hz;
  s.camera.fov_half_angle_rad = 45.0 * kDegToRad;
  s.camera.range_noise = 5.0;
  s.camera.bearing_noise_rad = 0.1 * kDegToRad;
  s.camera.elevation_noise_rad = 0.1 * kDegToRad;
  s.prior = PriorSpec{1.0, 1.0, 0.0873};
  return s;
}

// The smoother benchmark's flight (the shape the GTSAM reference figures were
// measured on): the weave above at 10 m/s, a camera at camera_hz with a
// narrow downward cone (half-angle 6 deg, a 21 m footprint at 100 m) and the
// landmarks within +-8 m of the track, so that each is seen for about 2 s
// (~20 keyframes at 10 Hz) and 3-4 are in view at a time. A 100 Hz IMU with
// Table-2 noise, a relative-position camera with 0.1 m noise, and a prior of
// 1 m / 0.1 m/s / 0.6 deg on the first state (yaw fixed only by that loose
// prior).
inline Scenario CorridorFlight(double duration_s, int num_landmarks, double camera_hz, std::uint32_t seed) {
  Scenario s = WeaveFlight(duration_s, 0, 100.0, camera_hz, seed);
  s.initial.v_n = {10, 0, 0};
  const SegmentsTrajectory trajectory(s.initial, s.trajectory.segments, s.gravity_n());
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> lateral(-8.0, 8.0);
  for (int l = 0; l < num_landmarks; ++l) {
    const TimeNs t = trajectory.end_ns() * (2 * l + 1) / (2 * static_cast<TimeNs>(num_landmarks));
    const Eigen::Vector3d p = trajectory.Sample(t).state.p_n;
    s.landmarks.push_back({l + 1, {p.x(), p.y() + lateral(rng), 0.0}, false});
  }
  s.camera.model = CameraModel::kRelativePosition;
  s.camera.position_noise = 0.1;
  s.camera.fov_half_angle_rad = 6.0 * kDegToRad;
  s.prior = PriorSpec{1.0, 0.01, 1e-4};
  return s;
}

// Pixel tracks (scenario YAML, scenario_loader.h): a 12 s flight east at
// 1.5 m/s, 2 m up, swerving north and climbing (three segments of different
// specific force, so the accelerometer sees the motion change), through
// 2,500 landmarks, seen at 10 Hz by forward pinhole cameras (camera z = body
// x forward, camera x = -body y; 640 x 480, radial-tangential distortion),
// one, or two 10 cm apart; 40 tracks per frame of 1-3 s.
inline std::string SwervePixelScenarioYaml(bool stereo, double pixel_noise_px = 1.0, double outlier_fraction = 0.0) {
  std::string yaml =
      "name: swerve-pixels-" + std::string(stereo ? "stereo" : "mono") + "\n"
      "initial: {position: [0, 0, 2], velocity: [1.5, 0, 0]}\n"
      "trajectory: {kind: segments, segments: [{duration: 4, specific_force: [0, 0.4, 9.81]},"
      " {duration: 4, specific_force: [0.3, -0.4, 10.1]}, {duration: 4, specific_force: [-0.2, 0, 9.6]}]}\n"
      "landmarks: {random: {count: 2500, min: [-2, -15, -4], max: [40, 15, 8], seed: 2}}\n"
      "imu: {rate_hz: 100, accel_noise: 0.01, gyro_noise_deg_s: 0.05}\n"
      "prior: {position_var: 1.0e-4, velocity_var: 1.0e-4, attitude_var: 1.0e-4}\n"
      "camera:\n  model: pinhole\n  rate_hz: 10\n  pixel_noise: " + std::to_string(pixel_noise_px) + "\n"
      "  cameras:\n"
      "    - {T_BS: [0, 0, 1, 0.1, -1, 0, 0, 0.05, 0, -1, 0, 0, 0, 0, 0, 1], resolution: [640, 480],\n"
      "       intrinsics: [400, 400, 319.5, 239.5], distortion_model: radial-tangential,\n"
      "       distortion_coefficients: [-0.25, 0.06, 0.0005, -0.0003]}\n";
  if (stereo) {
    yaml +=
        "    - {T_BS: [0, 0, 1, 0.1, -1, 0, 0, -0.05, 0, -1, 0, 0, 0, 0, 0, 1], resolution: [640, 480],\n"
        "       intrinsics: [405, 402, 321, 238], distortion_model: radial-tangential,\n"
        "       distortion_coefficients: [-0.24, 0.05, -0.0004, 0.0002]}\n";
  }
  return yaml + "  tracks: {per_frame: 40, length_s: [1, 3], range: [0.5, 30], outlier_fraction: " +
         std::to_string(outlier_fraction) + "}\n";
}

// Stereo pixel tracks over a long flight (scenario YAML): east at 1.5 m/s,
// 2 m up, weaving (segments of 4 s with lateral specific force
// +-0.3 m/s^2 in the pattern + - - +, and a slight climb and sink), through a
// corridor of landmarks 30 m wide and 12 m high (25 per metre of track), seen
// by a forward stereo pair 10 cm apart at 20 Hz (640 x 480, 400 px focal
// length); 20 tracks per frame of 1-3 s, 1 px noise. A 200 Hz IMU with the
// noise it states and random-walk biases; a prior of 1 cm, 1 cm/s and 0.6 deg.
inline std::string PixelCorridorScenarioYaml(double duration_s) {
  const int segments = std::max(1, static_cast<int>(std::round(duration_s / 4.0)));
  const double pattern[4] = {0.3, -0.3, -0.3, 0.3};
  std::string yaml =
      "name: pixel-corridor\n"
      "initial: {position: [0, 0, 2], velocity: [1.5, 0, 0]}\n"
      "trajectory: {kind: segments, segments: [";
  for (int j = 0; j < segments; ++j) {
    yaml += std::string(j > 0 ? ", " : "") + "{duration: " + std::to_string(duration_s / segments) +
            ", specific_force: [0, " + std::to_string(pattern[j % 4]) + ", " + (j % 2 == 0 ? "9.83" : "9.79") + "]}";
  }
  const double length_m = 1.5 * duration_s;
  yaml += "]}\n"
          "landmarks: {random: {count: " + std::to_string(static_cast<int>(25.0 * (length_m + 40.0))) +
          ", min: [-5, -15, -4], max: [" + std::to_string(length_m + 35.0) + ", 15, 8], seed: 7}}\n"
          "imu: {rate_hz: 200, accel_noise: 0.02, gyro_noise_deg_s: 0.1, accel_bias_random_walk: 0.002,\n"
          "      gyro_bias_random_walk_deg_s: 0.001}\n"
          "prior: {position_var: 1.0e-4, velocity_var: 1.0e-4, attitude_var: 1.0e-4}\n"
          "camera:\n  model: pinhole\n  rate_hz: 20\n  pixel_noise: 1\n  cameras:\n"
          "    - {T_BS: [0, 0, 1, 0.1, -1, 0, 0, 0.05, 0, -1, 0, 0, 0, 0, 0, 1], resolution: [640, 480],\n"
          "       intrinsics: [400, 400, 319.5, 239.5], distortion_model: none}\n"
          "    - {T_BS: [0, 0, 1, 0.1, -1, 0, 0, -0.05, 0, -1, 0, 0, 0, 0, 0, 1], resolution: [640, 480],\n"
          "       intrinsics: [400, 400, 319.5, 239.5], distortion_model: none}\n"
          "  tracks: {per_frame: 20, length_s: [1, 3], range: [0.5, 30]}\n";
  return yaml;
}

// The dense visual-inertial kind of flight (scenario YAML), as in a room: the
// vehicle 7 m above a 40 m x 34 m field of landmarks, swinging east-west over
// +-6.4 m (+-0.8 m/s^2 for 8 s each way) and north-south over +-3.6 m (6 s
// each way), at level attitude; a downward relative-position camera at
// camera_hz with a 60 deg half-angle (a 12 m footprint radius), so that about
// 46 of the landmarks are in view at a time and each is tracked for most of
// the flight; a 200 Hz IMU with EuRoC's noise and random-walk biases, stated
// as simulated; a prior of 1 cm, 1 cm/s and 0.6 deg.
inline std::string DenseRoomScenarioYaml(double duration_s, int landmarks, double camera_hz) {
  // Segments of 2 s (the last one shorter when duration_s is not a multiple).
  const int segments = std::max(1, static_cast<int>(std::ceil(duration_s / 2.0 - 1e-9)));
  const double a = 0.8;  // [m/s^2]
  std::string yaml =
      "name: dense-room\n"
      "initial: {position: [0, 0, 7], velocity: [" + std::to_string(-4.0 * a) + ", " + std::to_string(-3.0 * a) +
      ", 0]}\n"
      "trajectory: {kind: segments, segments: [";
  for (int j = 0; j < segments; ++j) {
    const double f_x = (j % 8) < 4 ? a : -a;
    const double f_y = (j % 6) < 3 ? a : -a;
    const double duration = std::min(2.0, duration_s - 2.0 * j);
    yaml += std::string(j > 0 ? ", " : "") + "{duration: " + std::to_string(duration) + ", specific_force: [" +
            std::to_string(f_x) + ", " + std::to_string(f_y) + ", 9.81]}";
  }
  yaml += "]}\n"
          "landmarks: {random: {count: " + std::to_string(landmarks) + ", min: [-20, -17, 0], max: [20, 17, 1], "
          "seed: 3}}\n"
          "imu: {rate_hz: 200, accel_noise: 0.0283, gyro_noise_deg_s: 0.1375, accel_bias_random_walk: 0.003,\n"
          "      gyro_bias_random_walk_deg_s: 0.00111}\n"
          "prior: {position_var: 1.0e-4, velocity_var: 1.0e-4, attitude_var: 1.0e-4}\n"
          "camera: {model: relative_position, rate_hz: " + std::to_string(camera_hz) +
          ", fov_half_angle_deg: 60, position_noise: 0.02}\n";
  return yaml;
}

}  // namespace obslam::evaluation

#endif  // OBSLAM_EVALUATION_BENCHMARK_FLIGHTS_H_
