#ifndef OBSLAM_TESTS_SOLVER_ABSOLUTE_FACTOR_FLIGHTS_H_
#define OBSLAM_TESTS_SOLVER_ABSOLUTE_FACTOR_FLIGHTS_H_

// A short flight with every kind of absolute factor (factor_kind.h) switched
// on or off, and every gauge mode: the cases of the solve-form and covariance
// tests.

#include <cctype>
#include <cstdint>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "obslam/core/scenario_loader.h"
#include "obslam/core/simulation.h"
#include "obslam/solver/smoother_options.h"

namespace obslam::testing {

// Three constant-attitude segments whose specific force turns, four
// landmarks, relative-position camera at 5 Hz; position fixes at 2 Hz;
// landmark priors of 100 m (around the first observation from the INS, which
// drifts by tens of metres with the prior's attitude error).
inline constexpr char kFlight[] = R"(
name: three-segments
initial: {position: [0, 0, 100], velocity: [1, 2, 0], attitude_rpy_deg: [0, 0, 20]}
trajectory:
  kind: segments
  segments:
    - {duration: 5, specific_force: [0, 0, 9.81]}
    - {duration: 4, specific_force: [0.3, 0, 9.81]}
    - {duration: 4, specific_force: [0, -0.2, 9.91]}
landmarks:
  - {id: 1, position: [0, 10, 0]}
  - {id: 2, position: [20, 20, 0]}
  - {id: 3, position: [-10, 30, 5]}
  - {id: 4, position: [15, -5, 2]}
visibility: [[1, 4], [1, 2], [2, 3, 4]]
imu: {rate_hz: 100, accel_noise: 0.01, gyro_noise_deg_s: 0.1}
camera: {model: relative_position, rate_hz: 5, position_noise: 0.1}
prior: {position_var: 1, velocity_var: 1, attitude_var: 0.0873}
landmark_prior_var: 1.0e4
gps: {rate_hz: 2, noise: 0.5}
)";

enum AbsoluteFactors : unsigned {
  kFixesOnEpochs = 1,      // every fix on a camera epoch
  kFixesOffEpochs = 2,     // fixes 3.3 ms and 37 ms off the camera epochs
  kOneKnownLandmark = 4,   // landmark 2 surveyed (leaves yaw about it free)
  kTwoKnownLandmarks = 8,  // landmarks 2 and 3 surveyed
  kLandmarkPriors = 16,
};

struct AbsoluteFactorCase {
  GaugeMode gauge;
  unsigned absolute;
  BiasMode biases = BiasMode::kNone;
  std::string Name() const {
    std::string name = ToString(gauge);
    if (biases != BiasMode::kNone) name += "+biases-" + ToString(biases);
    const std::pair<unsigned, const char*> flags[] = {{kFixesOnEpochs, "fixes"},
                                                      {kFixesOffEpochs, "fixes-off-epoch"},
                                                      {kOneKnownLandmark, "one-known"},
                                                      {kTwoKnownLandmarks, "two-known"},
                                                      {kLandmarkPriors, "landmark-priors"}};
    for (const auto& [flag, text] : flags) {
      if ((absolute & flag) != 0) name += std::string("+") + text;
    }
    return name;
  }
};

inline Dataset MakeAbsoluteFactorDataset(unsigned absolute, std::uint64_t seed) {
  Scenario s = LoadScenarioFromString(kFlight, "three-segments").value();
  if ((absolute & (kFixesOnEpochs | kFixesOffEpochs)) == 0) s.gps.reset();
  SimulationOptions o;
  o.seed = seed;
  Dataset d = SimulateDataset(s, o).value().dataset;
  if ((absolute & kFixesOffEpochs) != 0) {
    for (std::size_t i = 0; i < d.position_fixes.size(); ++i) {
      d.position_fixes[i].t_ns += i % 2 == 0 ? 3'300'000 : 37'000'000;  // not re-simulated: a small bias, no matter
    }
    d.position_fixes.pop_back();  // the last one would leave the log
  }
  for (LandmarkSpec& lm : *d.landmarks) {
    lm.known = ((absolute & kOneKnownLandmark) != 0 && lm.id == 2) ||
               ((absolute & kTwoKnownLandmarks) != 0 && (lm.id == 2 || lm.id == 3));
  }
  return d;
}

inline std::vector<AbsoluteFactorCase> AllAbsoluteFactorCases() {
  std::vector<AbsoluteFactorCase> cases;
  const unsigned absolute[] = {0u,
                               kFixesOnEpochs,
                               kFixesOffEpochs,
                               kOneKnownLandmark,
                               kTwoKnownLandmarks,
                               kLandmarkPriors,
                               kFixesOffEpochs | kOneKnownLandmark | kLandmarkPriors};
  for (GaugeMode gauge : {GaugeMode::kPrior, GaugeMode::kFixed, GaugeMode::kFree}) {
    for (unsigned a : absolute) cases.push_back({gauge, a});
  }
  return cases;
}

// Constant biases estimated: the solve form's tilted gauge block
// (gauge_block.h) in the gauges that use it, with and without absolute
// factors.
inline std::vector<AbsoluteFactorCase> BiasedAbsoluteFactorCases() {
  std::vector<AbsoluteFactorCase> cases;
  const unsigned absolute[] = {0u, kFixesOnEpochs, kOneKnownLandmark, kFixesOffEpochs | kOneKnownLandmark | kLandmarkPriors};
  for (GaugeMode gauge : {GaugeMode::kPrior, GaugeMode::kFree}) {
    for (unsigned a : absolute) cases.push_back({gauge, a, BiasMode::kConstant});
  }
  return cases;
}

inline std::string AbsoluteFactorCaseName(const ::testing::TestParamInfo<AbsoluteFactorCase>& param) {
  std::string name = param.param.Name();
  for (char& ch : name) {
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  }
  return name;
}

}  // namespace obslam::testing

#endif  // OBSLAM_TESTS_SOLVER_ABSOLUTE_FACTOR_FLIGHTS_H_
