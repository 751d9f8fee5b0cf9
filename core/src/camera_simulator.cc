#include "obslam/core/camera_simulator.h"

#include <algorithm>
#include <cmath>

#include "obslam/core/gaussian_noise.h"

namespace obslam {

namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

std::vector<Observation> SimulateObservations(const CameraSpec& camera,
                                              const std::vector<LandmarkSpec>& landmarks,
                                              const Trajectory& trajectory,
                                              const ObservationSchedule& schedule,
                                              std::uint64_t seed) {
  GaussianNoise noise(seed);
  std::vector<Observation> out;
  out.reserve(schedule.num_observations);
  for (const CameraEpoch& epoch : schedule.epochs) {
    if (epoch.landmarks.empty()) continue;
    const NavState x = trajectory.Sample(epoch.t_ns).state;
    for (int l : epoch.landmarks) {
      const LandmarkSpec& lm = landmarks[static_cast<std::size_t>(l)];
      const Eigen::Vector3d y_b = x.C_nb.transpose() * (lm.m_n - x.p_n);
      Observation o;
      o.t_ns = epoch.t_ns;
      o.landmark_id = lm.id;
      o.z = PredictMeasurement(camera.model, y_b);
      if (camera.model == CameraModel::kRelativePosition) {
        o.z += noise.Vector3(camera.position_noise);
      } else {
        o.z.x() = std::max(0.0, o.z.x() + camera.range_noise * noise.Standard());
        o.z.y() = std::remainder(o.z.y() + camera.bearing_noise_rad * noise.Standard(), 2.0 * kPi);
        if (o.z.y() <= -kPi) o.z.y() += 2.0 * kPi;
        o.z.z() = std::clamp(o.z.z() + camera.elevation_noise_rad * noise.Standard(), -kPi / 2, kPi / 2);
      }
      out.push_back(o);
    }
  }
  return out;
}

}  // namespace obslam
