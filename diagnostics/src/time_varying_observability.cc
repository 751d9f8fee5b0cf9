#include "obslam/diagnostics/time_varying_observability.h"

namespace obslam {

namespace {

void AppendEpochRows(const StateEpoch& first, const StateEpoch& epoch, const std::vector<Eigen::Vector3d>& landmarks_n,
                     const Eigen::Vector3d& g_n, AttitudeSign sign, TomRows* sink) {
  const NavState& x0 = first.state;
  const NavState& x = epoch.state;
  const Matrix9d Phi = ErrorTransitionAlong(x0.p_n, x0.v_n, x.p_n, x.v_n, ToSeconds(epoch.t_ns - first.t_ns), g_n);
  for (int l : epoch.landmarks) {
    const Eigen::Vector3d r = landmarks_n[static_cast<std::size_t>(l)] - x.p_n;
    sink->AddLandmarkRows(l, RelativePositionJacobianVehicle(r, sign) * Phi);
  }
}

}  // namespace

void AppendTimeVaryingTomRows(const Trajectory& trajectory,
                              const std::vector<Eigen::Vector3d>& landmarks_n,
                              const ObservationSchedule& schedule, AttitudeSign sign,
                              TomRows* sink) {
  const StateEpoch first{trajectory.start_ns(), trajectory.Sample(trajectory.start_ns()).state, {}};
  for (const CameraEpoch& epoch : schedule.epochs) {
    if (epoch.landmarks.empty()) continue;
    AppendEpochRows(first, {epoch.t_ns, trajectory.Sample(epoch.t_ns).state, epoch.landmarks}, landmarks_n,
                    trajectory.gravity_n(), sign, sink);
  }
}

void AppendTimeVaryingTomRows(const StateEpoch& first, const std::vector<StateEpoch>& epochs,
                              const std::vector<Eigen::Vector3d>& landmarks_n, const Eigen::Vector3d& g_n,
                              AttitudeSign sign, TomRows* sink) {
  for (const StateEpoch& epoch : epochs) AppendEpochRows(first, epoch, landmarks_n, g_n, sign, sink);
}

}  // namespace obslam
