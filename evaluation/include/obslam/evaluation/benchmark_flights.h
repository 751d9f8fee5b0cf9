#ifndef OBSLAM_EVALUATION_BENCHMARK_FLIGHTS_H_
#define OBSLAM_EVALUATION_BENCHMARK_FLIGHTS_H_

// Synthetic flights shared by the benchmark programs.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>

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

}  // namespace obslam::evaluation

#endif  // OBSLAM_EVALUATION_BENCHMARK_FLIGHTS_H_
