#include "obslam/core/observation_schedule.h"

#include <random>

#include <gtest/gtest.h>

#include "obslam/core/builtin_scenarios.h"
#include "obslam/core/so3.h"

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

TEST(ObservationSchedule, EverySightingIsALandmarkInTheBodyFrameCone) {
  // The schedule tests all landmarks at once; InFieldOfView tests one, in the
  // body frame. They agree at every epoch for cones narrower and wider than a
  // half space, on a flight that accelerates at a tilted, turned attitude,
  // with landmarks all around.
  Scenario s = LoadScenario("paper-case-2").value();
  s.visibility.reset();
  s.initial.C_nb = RotationFromRpy(Eigen::Vector3d(20, -35, 70) * kDeg);
  s.trajectory.segments = {{3.0, {2.0, -1.0, 9.0}}, {3.0, {-3.0, 2.0, 11.0}}};
  s.camera.rate_hz = 10.0;
  s.camera.mount_axis_b = Eigen::Vector3d(0.3, -0.2, 1.0).normalized();
  s.landmarks.clear();
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-150.0, 150.0);
  for (int l = 0; l < 400; ++l) s.landmarks.push_back({l + 1, {u(rng), u(rng), 100.0 + u(rng)}, false});
  s.landmarks.push_back({1000, s.initial.p_n, false});  // at the camera: never in view
  const auto traj = MakeTrajectory(s).value();
  for (double half_angle_deg : {10.0, 60.0, 90.0, 135.0}) {
    s.camera.fov_half_angle_rad = half_angle_deg * kDeg;
    const ObservationSchedule schedule = BuildObservationSchedule(s, *traj).value();
    ASSERT_EQ(schedule.epochs.size(), 60u);
    std::size_t sightings = 0;
    for (const CameraEpoch& e : schedule.epochs) {
      const NavState x = traj->Sample(e.t_ns).state;
      std::vector<int> expected;
      for (std::size_t l = 0; l < s.landmarks.size(); ++l) {
        if (InFieldOfView(s.camera, x.C_nb.transpose() * (s.landmarks[l].m_n - x.p_n))) {
          expected.push_back(static_cast<int>(l));
        }
      }
      EXPECT_EQ(e.landmarks, expected) << half_angle_deg << " deg, t = " << ToSeconds(e.t_ns);
      sightings += e.landmarks.size();
    }
    EXPECT_GT(sightings, 0u) << half_angle_deg;
    EXPECT_LT(sightings, 60u * 400u) << half_angle_deg;
  }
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
