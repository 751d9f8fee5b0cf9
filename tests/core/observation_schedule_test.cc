#include "obslam/core/observation_schedule.h"

#include <gtest/gtest.h>

#include "obslam/core/builtin_scenarios.h"

namespace obslam {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

TEST(ObservationSchedule, ExplicitVisibilityFollowsSegments) {
  const Scenario s = LoadScenario("paper-case-2").value();
  const auto traj = MakeTrajectory(s).value();
  const ObservationSchedule schedule = BuildObservationSchedule(s, *traj).value();
  ASSERT_EQ(schedule.epochs.size(), 2500u);  // [0, 100) s at 25 Hz
  EXPECT_EQ(schedule.epochs[0].t_ns, 0);
  EXPECT_EQ(schedule.epochs[1].t_ns, 40'000'000);
  EXPECT_EQ(schedule.epochs[1249].landmarks, std::vector<int>({0}));
  EXPECT_EQ(schedule.epochs[1250].landmarks, std::vector<int>({0, 1}));  // t = 50 s
  EXPECT_EQ(schedule.num_observations, 1250u + 2u * 1250u);
}

TEST(ObservationSchedule, FieldOfViewConeAboutTheMountAxis) {
  CameraSpec c;
  c.fov_half_angle_rad = 15 * kDeg;
  EXPECT_TRUE(InFieldOfView(c, {0, 0, -10}));
  EXPECT_TRUE(InFieldOfView(c, {std::tan(14.9 * kDeg) * 10, 0, -10}));
  EXPECT_FALSE(InFieldOfView(c, {std::tan(15.1 * kDeg) * 10, 0, -10}));
  EXPECT_FALSE(InFieldOfView(c, {0, 0, 10}));
  EXPECT_FALSE(InFieldOfView(c, {0, 0, 0}));
  c.mount_axis_b = {1, 0, 0};
  EXPECT_TRUE(InFieldOfView(c, {10, 1, 0}));
}

TEST(ObservationSchedule, PaperFieldOfViewCannotGiveCaseTwo) {
  // DESIGN.md: with a downward +-15 deg camera, feature 2 is about 45 deg off
  // nadir at t = 50 s, where case 2 starts seeing it. It enters the cone only
  // once the vehicle has drifted east to x > 75 m (t > 88.8 s).
  Scenario s = LoadScenario("paper-section-6").value();
  s.visibility.reset();
  const auto traj = MakeTrajectory(s).value();
  const ObservationSchedule schedule = BuildObservationSchedule(s, *traj).value();
  double first_sighting_s = -1.0;
  for (const CameraEpoch& e : schedule.epochs) {
    for (int l : e.landmarks) {
      if (l == 1 && first_sighting_s < 0.0) first_sighting_s = ToSeconds(e.t_ns);
    }
  }
  EXPECT_GT(first_sighting_s, 88.0);
  EXPECT_LT(first_sighting_s, 90.0);
  // Feature 1 (5.7 deg off nadir at the start) is seen from t = 0.
  EXPECT_EQ(schedule.epochs[0].landmarks, std::vector<int>({0}));
}

TEST(ObservationSchedule, RefusesOversizedSchedules) {
  const Scenario s = LoadScenario("paper-case-2").value();
  const auto traj = MakeTrajectory(s).value();
  const StatusOr<ObservationSchedule> schedule = BuildObservationSchedule(s, *traj, 1000);
  ASSERT_FALSE(schedule.ok());
  EXPECT_NE(schedule.status().message().find("limit"), std::string::npos);
}

}  // namespace
}  // namespace obslam
