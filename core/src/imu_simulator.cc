#include "obslam/core/imu_simulator.h"

#include <cmath>

#include "obslam/core/gaussian_noise.h"

namespace obslam {

namespace {
// Offset of the two Gauss-Legendre nodes from the interval midpoint, in
// units of the interval: 1 / (2 sqrt(3)).
constexpr double kGaussNode = 0.28867513459481287;
}  // namespace

SimulatedImu SimulateImu(const Trajectory& trajectory, const ImuSpec& spec, std::uint64_t seed) {
  const TimeNs period = std::max<TimeNs>(1, FromSeconds(1.0 / spec.rate_hz));
  const double dt = ToSeconds(period);
  const TimeNs start = trajectory.start_ns();
  const TimeNs end = trajectory.end_ns();
  const auto count = static_cast<std::size_t>((end - start) / period) + 1;
  GaussianNoise noise(seed);
  SimulatedImu imu;
  imu.samples.reserve(count);
  imu.true_biases.reserve(count);
  ImuBiases bias = spec.bias;
  const TimeNs half_span = FromSeconds(kGaussNode * dt);
  for (std::size_t k = 0; k < count; ++k) {
    const TimeNs t = start + static_cast<TimeNs>(k) * period;
    ImuSample s;
    s.t_ns = t;
    if (t + period <= end) {
      const TimeNs mid = t + period / 2;
      const TrajectorySample a = trajectory.Sample(mid - half_span);
      const TrajectorySample b = trajectory.Sample(mid + half_span);
      s.omega_b = 0.5 * (a.omega_b + b.omega_b);
      s.f_b = 0.5 * (a.state.C_nb.transpose() * a.f_n + b.state.C_nb.transpose() * b.f_n);
    } else {  // the last sample: no interval after it.
      const TrajectorySample a = trajectory.Sample(t);
      s.omega_b = a.omega_b;
      s.f_b = a.state.C_nb.transpose() * a.f_n;
    }
    s.omega_b += bias.gyro + noise.Vector3(spec.gyro_noise);
    s.f_b += bias.accel + noise.Vector3(spec.accel_noise);
    imu.samples.push_back(s);
    imu.true_biases.push_back(bias);
    bias.gyro += noise.Vector3(spec.gyro_bias_random_walk * std::sqrt(dt));
    bias.accel += noise.Vector3(spec.accel_bias_random_walk * std::sqrt(dt));
  }
  return imu;
}

}  // namespace obslam
