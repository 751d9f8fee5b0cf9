#include "obslam/core/camera_simulator.h"

#include <cmath>

#include <gtest/gtest.h>

#include "obslam/core/builtin_scenarios.h"
#include "test_utils.h"

namespace obslam {
namespace {

TEST(CameraSimulator, NoiseFreeObservationsAreTheModel) {
  for (const char* name : {"paper-case-2", "paper-section-6"}) {
    const Scenario s = LoadScenario(name).value();
    const auto traj = MakeTrajectory(s).value();
    const ObservationSchedule sched = BuildObservationSchedule(s, *traj).value();
    CameraSpec camera = s.camera;
    camera.position_noise = camera.range_noise = camera.bearing_noise_rad = camera.elevation_noise_rad = 0;
    const std::vector<Observation> obs = SimulateObservations(camera, s.landmarks, *traj, sched, 3);
    ASSERT_EQ(obs.size(), sched.num_observations);
    for (std::size_t k = 0; k < obs.size(); k += 101) {
      const Observation& o = obs[k];
      const NavState x = traj->Sample(o.t_ns).state;
      const Eigen::Vector3d y = x.C_nb.transpose() * (s.landmarks[static_cast<std::size_t>(s.LandmarkIndex(o.landmark_id))].m_n - x.p_n);
      EXPECT_TRUE(testing::MatricesNear(o.z, PredictMeasurement(s.camera.model, y), 1e-12)) << name;
    }
    for (std::size_t k = 1; k < obs.size(); ++k) EXPECT_LE(obs[k - 1].t_ns, obs[k].t_ns);
  }
}

TEST(CameraSimulator, NoiseHasTheConfiguredSigma) {
  const Scenario s = LoadScenario("paper-section-6").value();
  const auto traj = MakeTrajectory(s).value();
  const ObservationSchedule sched = BuildObservationSchedule(s, *traj).value();
  CameraSpec exact = s.camera;
  exact.range_noise = exact.bearing_noise_rad = exact.elevation_noise_rad = 0;
  const auto noisy = SimulateObservations(s.camera, s.landmarks, *traj, sched, 11);
  const auto clean = SimulateObservations(exact, s.landmarks, *traj, sched, 11);
  Eigen::Vector3d var = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < noisy.size(); ++k) {
    var += MeasurementResidual(s.camera.model, noisy[k].z, clean[k].z).cwiseAbs2() / static_cast<double>(noisy.size());
  }
  EXPECT_NEAR(std::sqrt(var[0]), s.camera.range_noise, 0.05 * s.camera.range_noise);
  EXPECT_NEAR(std::sqrt(var[1]), s.camera.bearing_noise_rad, 0.05 * s.camera.bearing_noise_rad);
  EXPECT_NEAR(std::sqrt(var[2]), s.camera.elevation_noise_rad, 0.05 * s.camera.elevation_noise_rad);
}

TEST(CameraSimulator, ReadingsStayInRange) {
  // A landmark 1 m below with 5 m range noise: ranges clamp at zero.
  Scenario s = LoadScenario("paper-section-6").value();
  s.landmarks[0].m_n = {0, 0, 99};
  const auto traj = MakeTrajectory(s).value();
  const ObservationSchedule sched = BuildObservationSchedule(s, *traj).value();
  const auto obs = SimulateObservations(s.camera, s.landmarks, *traj, sched, 2);
  int clamped = 0;
  for (const Observation& o : obs) {
    EXPECT_GE(o.z.x(), 0.0);
    EXPECT_LE(std::abs(o.z.y()), 3.14159265358979323846);
    EXPECT_LE(std::abs(o.z.z()), 3.14159265358979323846 / 2);
    clamped += o.z.x() == 0.0;
  }
  EXPECT_GT(clamped, 0);
}

}  // namespace
}  // namespace obslam
