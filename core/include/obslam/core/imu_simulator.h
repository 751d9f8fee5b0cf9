#ifndef OBSLAM_CORE_IMU_SIMULATOR_H_
#define OBSLAM_CORE_IMU_SIMULATOR_H_

// IMU readings along a true trajectory.
//
// Samples are taken at t_k = start + k T, T = 1/rate rounded to the
// nanosecond, for t_k <= end. Sample k is the mean of the true body angular
// rate and specific force over [t_k, t_k + T) (two-point Gauss-Legendre, exact
// for cubic motion and for piecewise-constant motion whose changes fall on
// sample times), plus the bias at t_k and white noise:
//   omega_m = omega + b_g + n_g,  f_m = f_b + b_a + n_a,  n ~ N(0, sigma^2 I) per sample,
// with sigma the per-sample values of ImuSpec. Biases start at ImuSpec::bias
// and random-walk: b_{k+1} = b_k + random_walk * sqrt(T) * N(0, I).
// The same seed gives the same samples bit for bit (gaussian_noise.h); zero
// noise gives exact data.

#include <cstdint>
#include <vector>

#include "obslam/core/imu_sample.h"
#include "obslam/core/scenario.h"
#include "obslam/core/trajectory.h"

namespace obslam {

struct SimulatedImu {
  std::vector<ImuSample> samples;
  std::vector<ImuBiases> true_biases;  // bias of each sample
};

SimulatedImu SimulateImu(const Trajectory& trajectory, const ImuSpec& spec, std::uint64_t seed);

}  // namespace obslam

#endif  // OBSLAM_CORE_IMU_SIMULATOR_H_
