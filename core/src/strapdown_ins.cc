#include "obslam/core/strapdown_ins.h"

#include <algorithm>

#include <glog/logging.h>

#include "obslam/core/imu_integration.h"

namespace obslam {

namespace {
constexpr int kOrthonormalizeEvery = 1000;
}  // namespace

InsTrajectory Mechanize(const NavState& initial, const std::vector<ImuSample>& imu,
                        const Eigen::Vector3d& g_n, const ImuBiases& biases) {
  InsTrajectory ins;
  if (imu.empty()) return ins;
  ins.t_ns.reserve(imu.size());
  ins.states.reserve(imu.size());
  ins.t_ns.push_back(imu.front().t_ns);
  ins.states.push_back(initial);
  NavState x = initial;
  for (std::size_t k = 0; k + 1 < imu.size(); ++k) {
    const double dt = ToSeconds(imu[k + 1].t_ns - imu[k].t_ns);
    x = ImuStep(x, imu[k].omega_b - biases.gyro, imu[k].f_b - biases.accel, dt, g_n);
    if ((k + 1) % kOrthonormalizeEvery == 0) x.C_nb = Orthonormalize(x.C_nb);
    ins.t_ns.push_back(imu[k + 1].t_ns);
    ins.states.push_back(x);
  }
  return ins;
}

NavState StateAt(const InsTrajectory& ins, const std::vector<ImuSample>& imu, TimeNs t,
                 const Eigen::Vector3d& g_n, const ImuBiases& biases) {
  CHECK(!ins.t_ns.empty() && t >= ins.t_ns.front() && t <= ins.t_ns.back())
      << "time " << t << " ns outside the INS trajectory";
  const auto it = std::upper_bound(ins.t_ns.begin(), ins.t_ns.end(), t);
  const auto k = static_cast<std::size_t>(it - ins.t_ns.begin()) - 1;
  if (ins.t_ns[k] == t) return ins.states[k];
  return ImuStep(ins.states[k], imu[k].omega_b - biases.gyro, imu[k].f_b - biases.accel,
                 ToSeconds(t - ins.t_ns[k]), g_n);
}

}  // namespace obslam
