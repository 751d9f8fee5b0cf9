#include "obslam/diagnostics/time_varying_observability.h"

#include <algorithm>
#include <cmath>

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

// Phi_15(t, t0) of ins_bias_error_model.h, advanced one held IMU step at a time.
class BiasedTransitionChain {
 public:
  BiasedTransitionChain(const Eigen::Vector3d& g_n, TimeNs t0, const NavState& x0) : g_n_(g_n), t_(t0), x_(x0) {}

  TimeNs t() const { return t_; }
  void Advance(TimeNs t, const NavState& x) {
    Phi_ = BiasedErrorTransitionAlong(x_, x, ToSeconds(t - t_), g_n_) * Phi_;
    t_ = t;
    x_ = x;
  }
  void AppendRows(const std::vector<int>& seen, const std::vector<Eigen::Vector3d>& landmarks_n,
                  BiasedTomRows* sink) const {
    for (int l : seen) {
      const Eigen::Vector3d r = landmarks_n[static_cast<std::size_t>(l)] - x_.p_n;
      sink->AddLandmarkRows(l, RelativePositionJacobianVehicle(r, AttitudeSign::kConsistent) * Phi_.topRows<9>());
    }
  }

 private:
  Eigen::Vector3d g_n_;
  TimeNs t_;
  NavState x_;
  Matrix15d Phi_ = Matrix15d::Identity();
};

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

void AppendBiasedTimeVaryingTomRows(const Trajectory& trajectory, const std::vector<Eigen::Vector3d>& landmarks_n,
                                    const ObservationSchedule& schedule, double imu_rate_hz, BiasedTomRows* sink) {
  const TimeNs step = std::max<TimeNs>(1, static_cast<TimeNs>(std::llround(1e9 / imu_rate_hz)));
  BiasedTransitionChain chain(trajectory.gravity_n(), trajectory.start_ns(), trajectory.Sample(trajectory.start_ns()).state);
  for (const CameraEpoch& epoch : schedule.epochs) {
    while (chain.t() < epoch.t_ns) {
      const TimeNs next = std::min(chain.t() + step, epoch.t_ns);
      chain.Advance(next, trajectory.Sample(next).state);
    }
    chain.AppendRows(epoch.landmarks, landmarks_n, sink);
  }
}

void AppendBiasedTimeVaryingTomRows(const StateEpoch& first, const std::vector<StateEpoch>& epochs,
                                    const std::vector<Eigen::Vector3d>& landmarks_n, const Eigen::Vector3d& g_n,
                                    BiasedTomRows* sink) {
  BiasedTransitionChain chain(g_n, first.t_ns, first.state);
  for (const StateEpoch& epoch : epochs) {
    if (epoch.t_ns > chain.t()) chain.Advance(epoch.t_ns, epoch.state);
    chain.AppendRows(epoch.landmarks, landmarks_n, sink);
  }
}

}  // namespace obslam
