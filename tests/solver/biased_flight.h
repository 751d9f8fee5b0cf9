#ifndef OBSLAM_TESTS_SOLVER_BIASED_FLIGHT_H_
#define OBSLAM_TESTS_SOLVER_BIASED_FLIGHT_H_

// A 30 s flight that turns about every axis (so that every bias component
// is observable), recorded as a TUM pose file, with IMU biases that start
// away from zero and walk: the dataset the bias-estimating filters are
// tested on.

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <unistd.h>

#include "obslam/core/scenario_loader.h"
#include "obslam/core/simulation.h"
#include "obslam/core/so3.h"
#include "obslam/core/tum_io.h"

namespace obslam::testing {

inline StatusOr<Dataset> BiasedFlight(std::uint64_t seed, bool exact_initial = false) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("obslam_biased_flight_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::vector<StampedPose> poses;
  for (int k = 0; k <= 640; ++k) {
    const double t = 0.05 * k;
    StampedPose p;
    p.t_ns = 1'000'000'000'000 + FromSeconds(t);
    p.p_n = {8 * std::sin(0.25 * t), 4 * std::sin(0.5 * t), 4 + 0.5 * std::sin(0.3 * t)};
    p.q_nb = Eigen::Quaterniond(RotationFromRpy({0.3 * std::sin(0.6 * t), 0.2 * std::cos(0.5 * t), 0.3 * t}));
    poses.push_back(p);
  }
  if (Status s = WriteTum((dir / "poses.tum").string(), poses); !s.ok()) return s;
  const std::string yaml =
      "trajectory: {kind: tum, file: poses.tum, duration_s: 30}\n"
      "landmarks: {random: {count: 80, min: [-14, -9, 0], max: [14, 9, 1], seed: 5}}\n"
      "imu: {rate_hz: 200, accel_noise: 0.02, gyro_noise_deg_s: 0.1, accel_bias_random_walk: 0.003,\n"
      "      gyro_bias_random_walk_deg_s: 0.001, accel_bias: [0.08, -0.05, 0.1], gyro_bias_deg_s: [0.3, -0.2, 0.5]}\n"
      "camera: {model: relative_position, rate_hz: 10, fov_half_angle_deg: 60, mount_axis: [0, 0, -1],\n"
      "         position_noise: 0.05}\n"
      "prior: {position_var: 1.0e-4, velocity_var: 1.0e-4, attitude_var: 1.0e-4}\n"
      "bias_prior: {accel_var: 0.04, gyro_var: 1.0e-4}\n";
  StatusOr<Scenario> scenario = LoadScenarioFromString(yaml, "biased flight", dir.string());
  if (!scenario.ok()) return scenario.status();
  SimulationOptions o;
  o.seed = seed;
  o.exact_initial = exact_initial;
  StatusOr<SimulatedDataset> simulation = SimulateDataset(scenario.value(), o);
  std::filesystem::remove_all(dir);
  if (!simulation.ok()) return simulation.status();
  return std::move(simulation).value().dataset;
}

}  // namespace obslam::testing

#endif  // OBSLAM_TESTS_SOLVER_BIASED_FLIGHT_H_
