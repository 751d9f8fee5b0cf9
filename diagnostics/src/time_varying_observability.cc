#include "obslam/diagnostics/time_varying_observability.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace obslam {

namespace {

// The rows of epoch's observations, A = H(r) Phi_x0 with Phi_x0 the (dp, dv,
// psi) rows of the transition from x0: relative-position or bearing rows.
template <int V>
void AppendObservationRows(const StateEpoch& epoch, const std::vector<Eigen::Vector3d>& landmarks_n,
                           const Eigen::Matrix<double, 9, V>& Phi_x0, AttitudeSign sign, BasicTomRows<V>* sink) {
  const NavState& x = epoch.state;
  for (std::size_t i = 0; i < epoch.landmarks.size(); ++i) {
    const int l = epoch.landmarks[i];
    const Eigen::Vector3d r = landmarks_n[static_cast<std::size_t>(l)] - x.p_n;
    const Eigen::Matrix<double, 3, V> A = RelativePositionJacobianVehicle(r, sign).lazyProduct(Phi_x0);
    if (epoch.r_bc.empty()) {
      sink->AddLandmarkRows(l, A);
    } else {
      sink->AddBearingRows(l, BearingProjection(r - x.C_nb * epoch.r_bc[i]), A);
    }
  }
}

void AppendEpochRows(const StateEpoch& first, const StateEpoch& epoch, const std::vector<Eigen::Vector3d>& landmarks_n,
                     const Eigen::Vector3d& g_n, AttitudeSign sign, TomRows* sink) {
  const NavState& x0 = first.state;
  const NavState& x = epoch.state;
  const Matrix9d Phi = ErrorTransitionAlong(x0.p_n, x0.v_n, x.p_n, x.v_n, ToSeconds(epoch.t_ns - first.t_ns), g_n);
  AppendObservationRows<kVehicleErrorDim>(epoch, landmarks_n, Phi, sign, sink);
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
  // The rows of `epoch`'s observations, at the chain's state.
  void AppendRows(const StateEpoch& epoch, const std::vector<Eigen::Vector3d>& landmarks_n,
                  BiasedTomRows* sink) const {
    StateEpoch at = epoch;
    at.state = x_;
    const Eigen::Matrix<double, 9, kBiasedVehicleErrorDim> Phi_x0 = Phi_.topRows<9>();
    AppendObservationRows<kBiasedVehicleErrorDim>(at, landmarks_n, Phi_x0, AttitudeSign::kConsistent, sink);
  }

 private:
  Eigen::Vector3d g_n_;
  TimeNs t_;
  NavState x_;
  Matrix15d Phi_ = Matrix15d::Identity();
};

}  // namespace

Eigen::Matrix<double, 2, 3> BearingProjection(const Eigen::Vector3d& rho_n) {
  const double range = rho_n.norm();
  const Eigen::Vector3d u = rho_n / range;
  // The axis least aligned with u, crossed with it.
  Eigen::Index axis = 0;
  u.cwiseAbs().minCoeff(&axis);
  const Eigen::Vector3d e1 = u.cross(Eigen::Vector3d::Unit(axis)).normalized();
  const Eigen::Vector3d e2 = u.cross(e1);
  Eigen::Matrix<double, 2, 3> M;
  M.row(0) = e1.transpose() / range;
  M.row(1) = e2.transpose() / range;
  return M;
}

void AppendTimeVaryingTomRows(const Trajectory& trajectory,
                              const std::vector<Eigen::Vector3d>& landmarks_n,
                              const ObservationSchedule& schedule, AttitudeSign sign,
                              TomRows* sink) {
  const StateEpoch first{trajectory.start_ns(), trajectory.Sample(trajectory.start_ns()).state, {}, {}};
  for (const CameraEpoch& epoch : schedule.epochs) {
    if (epoch.landmarks.empty()) continue;
    AppendEpochRows(first, {epoch.t_ns, trajectory.Sample(epoch.t_ns).state, epoch.landmarks, {}}, landmarks_n,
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
    chain.AppendRows({epoch.t_ns, {}, epoch.landmarks, {}}, landmarks_n, sink);
  }
}

void AppendBiasedTimeVaryingTomRows(const StateEpoch& first, const std::vector<StateEpoch>& epochs,
                                    const std::vector<Eigen::Vector3d>& landmarks_n, const Eigen::Vector3d& g_n,
                                    BiasedTomRows* sink) {
  BiasedTransitionChain chain(g_n, first.t_ns, first.state);
  for (const StateEpoch& epoch : epochs) {
    if (epoch.t_ns > chain.t()) chain.Advance(epoch.t_ns, epoch.state);
    chain.AppendRows(epoch, landmarks_n, sink);
  }
}

}  // namespace obslam
