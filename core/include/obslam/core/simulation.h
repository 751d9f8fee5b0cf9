#ifndef OBSLAM_CORE_SIMULATION_H_
#define OBSLAM_CORE_SIMULATION_H_

// A dataset simulated from a scenario, as `obslam simulate` writes it:
//   - IMU samples along the true trajectory (imu_simulator.h) at imu.rate_hz;
//   - landmark observations at the camera epochs (observation_schedule.h,
//     camera_simulator.h);
//   - GPS-like position fixes when the scenario has `gps`;
//   - ground truth at every IMU sample (pose, velocity, true biases) and the
//     true landmarks;
//   - dataset.yaml: the scenario's gravity, IMU and camera noise, prior and
//     landmark prior, and the initial state *estimate*: the truth minus an
//     error drawn from the prior, dx ~ N(0, P0) (p_hat = p - dp,
//     v_hat = v - dv, C_hat = Exp(psi) C), or the truth itself when the scenario
//     has no prior or exact_initial is set.
// The random streams (IMU, camera, initial error, position fixes) are derived from one
// seed, so a seed reproduces the dataset bit for bit.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "obslam/core/dataset.h"
#include "obslam/core/scenario.h"
#include "obslam/core/stamped_pose.h"
#include "obslam/core/status.h"

namespace obslam {

struct SimulationOptions {
  std::uint64_t seed = 1;
  bool exact_initial = false;
  // Called with a short description of each stage, for progress output.
  std::function<void(const std::string&)> progress;
};

struct SimulatedDataset {
  Dataset dataset;
  std::vector<GroundTruthState> truth;  // at every IMU sample
};

StatusOr<SimulatedDataset> SimulateDataset(const Scenario& scenario, const SimulationOptions& options);

}  // namespace obslam

#endif  // OBSLAM_CORE_SIMULATION_H_
