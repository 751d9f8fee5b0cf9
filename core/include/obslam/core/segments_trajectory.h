#ifndef OBSLAM_CORE_SEGMENTS_TRAJECTORY_H_
#define OBSLAM_CORE_SEGMENTS_TRAJECTORY_H_

// The paper's trajectory: piecewise-constant nav-frame specific force, attitude
// held at its initial value (omega_b = 0).
//
// Segment j covers [t_j, t_{j+1}) with t_0 = 0 and constant f_j, so
// a_j = f_j + g_n and, for tau = t - t_j,
//   p(t) = p_j + v_j tau + a_j tau^2 / 2,   v(t) = v_j + a_j tau.
// The last segment also includes its end time.

#include <vector>

#include <Eigen/Core>

#include "obslam/core/trajectory.h"

namespace obslam {

struct SpecificForceSegment {
  double duration_s = 0.0;                         // > 0
  Eigen::Vector3d f_n = Eigen::Vector3d::Zero();   // [m/s^2]
};

class SegmentsTrajectory final : public Trajectory {
 public:
  // Requires at least one segment, every duration positive.
  SegmentsTrajectory(const NavState& initial, const std::vector<SpecificForceSegment>& segments,
                     const Eigen::Vector3d& g_n);

  TimeNs start_ns() const override { return 0; }
  TimeNs end_ns() const override { return boundaries_ns_.back(); }
  Eigen::Vector3d gravity_n() const override { return g_n_; }
  TrajectorySample Sample(TimeNs t) const override;

  int num_segments() const { return static_cast<int>(segments_.size()); }
  const SpecificForceSegment& segment(int j) const { return segments_[j]; }
  // Start time of segment j; segment_start_ns(num_segments()) is the end.
  TimeNs segment_start_ns(int j) const { return boundaries_ns_[j]; }
  // Index of the segment containing t (the last one for t = end).
  int SegmentAt(TimeNs t) const;

 private:
  std::vector<SpecificForceSegment> segments_;
  std::vector<TimeNs> boundaries_ns_;            // num_segments + 1 entries.
  std::vector<Eigen::Vector3d> p_start_n_;       // state at each segment start.
  std::vector<Eigen::Vector3d> v_start_n_;
  Eigen::Matrix3d C_nb_;
  Eigen::Vector3d g_n_;
};

}  // namespace obslam

#endif  // OBSLAM_CORE_SEGMENTS_TRAJECTORY_H_
