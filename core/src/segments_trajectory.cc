#include "obslam/core/segments_trajectory.h"

#include <algorithm>

#include <glog/logging.h>

namespace obslam {

SegmentsTrajectory::SegmentsTrajectory(const NavState& initial,
                                       const std::vector<SpecificForceSegment>& segments,
                                       const Eigen::Vector3d& g_n)
    : segments_(segments), C_nb_(initial.C_nb), g_n_(g_n) {
  CHECK(!segments_.empty()) << "a segments trajectory needs at least one segment";
  boundaries_ns_.push_back(0);
  Eigen::Vector3d p = initial.p_n;
  Eigen::Vector3d v = initial.v_n;
  for (const SpecificForceSegment& s : segments_) {
    CHECK_GT(s.duration_s, 0.0) << "segment durations must be positive";
    p_start_n_.push_back(p);
    v_start_n_.push_back(v);
    const TimeNs duration_ns = FromSeconds(s.duration_s);
    CHECK_GT(duration_ns, 0) << "segment shorter than a nanosecond";
    boundaries_ns_.push_back(boundaries_ns_.back() + duration_ns);
    // Propagate with the rounded duration so that Sample() is continuous.
    const double tau = ToSeconds(duration_ns);
    const Eigen::Vector3d a = s.f_n + g_n_;
    p += v * tau + 0.5 * a * tau * tau;
    v += a * tau;
  }
}

int SegmentsTrajectory::SegmentAt(TimeNs t) const {
  CHECK(t >= start_ns() && t <= end_ns()) << "time " << t << " ns outside the trajectory";
  const auto it = std::upper_bound(boundaries_ns_.begin(), boundaries_ns_.end(), t);
  const int j = static_cast<int>(it - boundaries_ns_.begin()) - 1;
  return std::min(j, num_segments() - 1);
}

TrajectorySample SegmentsTrajectory::Sample(TimeNs t) const {
  const int j = SegmentAt(t);
  const double tau = ToSeconds(t - boundaries_ns_[j]);
  TrajectorySample s;
  s.f_n = segments_[j].f_n;
  s.a_n = s.f_n + g_n_;
  s.state.p_n = p_start_n_[j] + v_start_n_[j] * tau + 0.5 * s.a_n * tau * tau;
  s.state.v_n = v_start_n_[j] + s.a_n * tau;
  s.state.C_nb = C_nb_;
  s.omega_b.setZero();
  return s;
}

}  // namespace obslam
