#ifndef OBSLAM_TESTS_PAPER_FLIGHTS_H_
#define OBSLAM_TESTS_PAPER_FLIGHTS_H_

// The paper's Section-6 flight as datasets for the estimator tests.

#include <cstdint>

#include "obslam/core/builtin_scenarios.h"
#include "obslam/core/simulation.h"

namespace obslam::testing {

// Noisy readings; the initial estimate is the truth or a draw from the prior.
inline Dataset PaperFlight(bool exact_initial, std::uint64_t seed = 7) {
  const Scenario s = LoadScenario("paper-section-6").value();
  SimulationOptions o;
  o.seed = seed;
  o.exact_initial = exact_initial;
  return SimulateDataset(s, o).value().dataset;
}

// Exact readings, the estimators told the paper's noise: every estimate is
// the truth, so all of them linearise at the same point.
inline Dataset ExactPaperFlight() {
  Scenario s = LoadScenario("paper-section-6").value();
  const ImuSpec imu = s.imu;
  const CameraSpec camera = s.camera;
  s.imu.accel_noise = s.imu.gyro_noise = 0.0;
  s.camera.range_noise = s.camera.bearing_noise_rad = s.camera.elevation_noise_rad = 0.0;
  SimulationOptions o;
  o.exact_initial = true;
  Dataset d = SimulateDataset(s, o).value().dataset;
  d.config.imu = imu;
  d.config.camera = camera;
  return d;
}

}  // namespace obslam::testing

#endif  // OBSLAM_TESTS_PAPER_FLIGHTS_H_
