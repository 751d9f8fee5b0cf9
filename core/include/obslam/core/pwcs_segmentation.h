#ifndef OBSLAM_CORE_PWCS_SEGMENTATION_H_
#define OBSLAM_CORE_PWCS_SEGMENTATION_H_

// The piecewise-constant segments of a recorded flight, found in its
// nav-frame specific force f_n(t) = C_nb(t) (f_b - b_a) [m/s^2], for the
// paper's PWCS analysis of data that were not flown as segments.
//
// Change points by binary segmentation of a piecewise-constant mean in white
// noise of known standard deviation sigma per axis (the accelerometer noise
// per sample): splitting the samples [a, b) at s lowers the residual sum of
// squares by
//   D(s) = n_L n_R / (n_L + n_R) |mean_L - mean_R|^2 / sigma^2,
// chi-square with 3 degrees of freedom when the mean does not change. The
// best split of a segment is kept when D exceeds `penalty` (default
// 2 * 3 * ln(n) + 40, a Schwarz criterion made stricter so that a flight of
// constant f_n is one segment with probability above 1 - 1e-9) and both parts
// last at least min_duration_s; kept splits are split again until none
// passes. Each segment reports its start, duration and mean f_n.

#include <vector>

#include <Eigen/Core>

#include "obslam/core/imu_sample.h"
#include "obslam/core/time.h"

namespace obslam {

struct SpecificForceSample {
  TimeNs t_ns = 0;
  Eigen::Vector3d f_n = Eigen::Vector3d::Zero();  // [m/s^2]
};

struct FoundSegment {
  TimeNs start_ns = 0;
  double duration_s = 0.0;
  Eigen::Vector3d mean_f_n = Eigen::Vector3d::Zero();
};

struct SegmentationOptions {
  double sigma = 0.01;          // [m/s^2] per sample and axis (floored at 1e-4)
  double min_duration_s = 2.0;
  double penalty = -1.0;        // < 0: the default above
};

// The nav-frame specific force of every IMU sample inside [times.front(),
// times.back()]: f_n = C_nb(t) (f_b - b_a), with C_nb(t) the attitude of the
// last keyframe at or before t carried to t by the held gyro readings
// (omega_b - b_g). times ascending; C_nb one per time.
std::vector<SpecificForceSample> SpecificForceInNav(const std::vector<ImuSample>& imu,
                                                    const std::vector<TimeNs>& times,
                                                    const std::vector<Eigen::Matrix3d>& C_nb,
                                                    const ImuBiases& biases);

// Samples in increasing time, at least 2. The segments cover
// [samples.front().t_ns, samples.back().t_ns] without gaps.
std::vector<FoundSegment> FindSpecificForceSegments(const std::vector<SpecificForceSample>& samples,
                                                    const SegmentationOptions& options = {});

}  // namespace obslam

#endif  // OBSLAM_CORE_PWCS_SEGMENTATION_H_
