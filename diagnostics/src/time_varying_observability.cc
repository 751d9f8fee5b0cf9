#include "obslam/diagnostics/time_varying_observability.h"

namespace obslam {

void AppendTimeVaryingTomRows(const Trajectory& trajectory,
                              const std::vector<Eigen::Vector3d>& landmarks_n,
                              const ObservationSchedule& schedule, AttitudeSign sign,
                              TomRows* sink) {
  const TimeNs t0 = trajectory.start_ns();
  const NavState x0 = trajectory.Sample(t0).state;
  const Eigen::Vector3d g_n = trajectory.gravity_n();
  for (const CameraEpoch& epoch : schedule.epochs) {
    if (epoch.landmarks.empty()) continue;
    const NavState x = trajectory.Sample(epoch.t_ns).state;
    const Matrix9d Phi =
        ErrorTransitionAlong(x0.p_n, x0.v_n, x.p_n, x.v_n, ToSeconds(epoch.t_ns - t0), g_n);
    for (int l : epoch.landmarks) {
      const Eigen::Vector3d r = landmarks_n[static_cast<std::size_t>(l)] - x.p_n;
      sink->AddLandmarkRows(l, RelativePositionJacobianVehicle(r, sign) * Phi);
    }
  }
}

}  // namespace obslam
