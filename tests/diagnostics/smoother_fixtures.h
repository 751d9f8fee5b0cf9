#ifndef OBSLAM_TESTS_DIAGNOSTICS_SMOOTHER_FIXTURES_H_
#define OBSLAM_TESTS_DIAGNOSTICS_SMOOTHER_FIXTURES_H_

// Smoother problems on short simulated flights, for the tests of the
// Jacobian null space and the gauge analysis.

#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "obslam/core/builtin_scenarios.h"
#include "obslam/core/simulation.h"
#include "obslam/core/so3.h"
#include "obslam/core/tum_io.h"
#include "obslam/solver/batch_smoother.h"
#include "obslam/solver/smoother_problem.h"

namespace obslam::testing {

// One of the built-in scenarios with its segments cut to `segment_s`.
inline Scenario Shortened(const std::string& name, double segment_s) {
  Scenario s = LoadScenario(name).value();
  for (auto& seg : s.trajectory.segments) seg.duration_s = segment_s;
  return s;
}

// A flight through a spline that turns and climbs, so the specific force
// changes direction, with `landmarks` placed under it.
inline Scenario TurningFlight(double duration_s, int landmarks, const std::string& tag) {
  Scenario s = LoadScenario("paper-case-2").value();
  std::vector<StampedPose> poses;
  for (int k = 0; k <= static_cast<int>(20 * duration_s); ++k) {
    const double t = 0.05 * k;
    poses.push_back({FromSeconds(t), {30 * std::sin(0.2 * t), 8 * t, 100 + 2 * std::sin(0.5 * t)},
                     Eigen::Quaterniond(RotationFromRpy({0.1 * std::sin(t), 0.1 * std::cos(0.7 * t), 0.4 * t}))});
  }
  const std::string path = ::testing::TempDir() + "/obslam_gauge_" + tag + ".tum";
  EXPECT_TRUE(WriteTum(path, poses).ok());
  s.trajectory.kind = TrajectorySpec::Kind::kTum;
  s.trajectory.pose_file = path;
  s.trajectory.segments.clear();
  s.visibility.reset();
  s.camera.fov_half_angle_rad = 1.4;
  s.landmarks.clear();
  for (int l = 0; l < landmarks; ++l) {
    s.landmarks.push_back({l + 1, {25.0 * std::sin(1.7 * l), 8.0 * duration_s * (l + 0.5) / landmarks, 0.0}, false});
  }
  return s;
}

struct BuiltProblem {
  SimulatedDataset sim;
  std::unique_ptr<SmootherProblem> problem;
};

inline BuiltProblem Build(const Scenario& scenario, GaugeMode gauge, bool solve = true,
                          const std::function<void(SmootherOptions*)>& configure = {}) {
  BuiltProblem b;
  b.sim = SimulateDataset(scenario, {}).value();
  SmootherOptions options;
  options.progress = false;
  options.gauge = gauge;
  if (configure) configure(&options);
  b.problem = SmootherProblem::Build(b.sim.dataset, options).value();
  if (solve) {
    EXPECT_TRUE(Solve(options, b.problem.get()).converged);
  }
  return b;
}

}  // namespace obslam::testing

#endif  // OBSLAM_TESTS_DIAGNOSTICS_SMOOTHER_FIXTURES_H_
