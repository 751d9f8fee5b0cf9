#ifndef OBSLAM_CORE_STRAPDOWN_INS_H_
#define OBSLAM_CORE_STRAPDOWN_INS_H_

// Strapdown inertial navigation ("INS alone"): the IMU log integrated from an
// initial state with imu_integration.h's second-order step, optionally after
// removing known biases. The trajectory it produces is the INS-alone curve of
// the paper's Fig. 2 and the nominal trajectory of the error-state models.
//
// states[k] is the state at imu[k].t_ns; states[0] = initial. The attitude is
// re-orthonormalised every 1,000 steps against round-off drift.

#include <vector>

#include <Eigen/Core>

#include "obslam/core/imu_sample.h"
#include "obslam/core/nav_state.h"
#include "obslam/core/time.h"

namespace obslam {

struct InsTrajectory {
  std::vector<TimeNs> t_ns;
  std::vector<NavState> states;
};

InsTrajectory Mechanize(const NavState& initial, const std::vector<ImuSample>& imu,
                        const Eigen::Vector3d& g_n, const ImuBiases& biases = {});

// The state at time t by integrating from the sample at or before t, part of
// one sample interval (t within [t.front(), t.back()]).
NavState StateAt(const InsTrajectory& ins, const std::vector<ImuSample>& imu, TimeNs t,
                 const Eigen::Vector3d& g_n, const ImuBiases& biases = {});

}  // namespace obslam

#endif  // OBSLAM_CORE_STRAPDOWN_INS_H_
