#include "obslam/core/pwcs_model.h"

#include <algorithm>
#include <set>

#include <glog/logging.h>

namespace obslam {

PwcsModel MakePwcsModel(const SegmentsTrajectory& trajectory,
                        const std::vector<Eigen::Vector3d>& landmarks_n,
                        const ObservationSchedule& schedule) {
  PwcsModel model;
  model.landmarks_n = landmarks_n;
  std::vector<std::set<int>> seen(static_cast<std::size_t>(trajectory.num_segments()));
  for (const CameraEpoch& epoch : schedule.epochs) {
    auto& s = seen[static_cast<std::size_t>(trajectory.SegmentAt(epoch.t_ns))];
    s.insert(epoch.landmarks.begin(), epoch.landmarks.end());
  }
  for (int j = 0; j < trajectory.num_segments(); ++j) {
    PwcsSegment seg;
    seg.duration_s = ToSeconds(trajectory.segment_start_ns(j + 1) - trajectory.segment_start_ns(j));
    seg.f_n = trajectory.segment(j).f_n;
    const NavState start = trajectory.Sample(trajectory.segment_start_ns(j)).state;
    seg.p_start_n = start.p_n;
    seg.v_start_n = start.v_n;
    const auto& s = seen[static_cast<std::size_t>(j)];
    seg.seen.assign(s.begin(), s.end());
    model.segments.push_back(std::move(seg));
  }
  return model;
}

namespace {

// The model with segments between the keyframe indices `cuts` (ascending,
// from 0 to the last keyframe).
PwcsModel FromCuts(const std::vector<TimeNs>& times, const std::vector<NavState>& states,
                   const std::vector<std::vector<int>>& seen_at, const std::vector<Eigen::Vector3d>& landmarks_n,
                   const Eigen::Vector3d& g_n, const std::vector<std::size_t>& cuts) {
  PwcsModel model;
  model.landmarks_n = landmarks_n;
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
    const std::size_t start = cuts[i], end = cuts[i + 1];
    PwcsSegment seg;
    seg.duration_s = ToSeconds(times[end] - times[start]);
    seg.f_n = (states[end].v_n - states[start].v_n) / seg.duration_s - g_n;
    seg.p_start_n = states[start].p_n;
    seg.v_start_n = states[start].v_n;
    std::set<int> seen;
    for (std::size_t k = start; k < end; ++k) seen.insert(seen_at[k].begin(), seen_at[k].end());
    if (end + 1 == times.size()) seen.insert(seen_at[end].begin(), seen_at[end].end());
    seg.seen.assign(seen.begin(), seen.end());
    model.segments.push_back(std::move(seg));
  }
  return model;
}

}  // namespace

PwcsModel MakePwcsModelFromStates(const std::vector<TimeNs>& times, const std::vector<NavState>& states,
                                  const std::vector<std::vector<int>>& seen_at,
                                  const std::vector<Eigen::Vector3d>& landmarks_n,
                                  const Eigen::Vector3d& g_n, double segment_s) {
  CHECK_EQ(times.size(), states.size());
  CHECK_EQ(times.size(), seen_at.size());
  CHECK_GT(segment_s, 0.0);
  std::vector<std::size_t> cuts = {0};
  std::size_t start = 0;
  while (start + 1 < times.size()) {
    // The segment ends at the first time at least segment_s after its start,
    // or at the last time when less than half a segment would remain.
    std::size_t end = start + 1;
    while (end + 1 < times.size() && ToSeconds(times[end] - times[start]) < segment_s) ++end;
    if (end + 1 < times.size() && ToSeconds(times.back() - times[end]) < 0.5 * segment_s) end = times.size() - 1;
    cuts.push_back(end);
    start = end;
  }
  return FromCuts(times, states, seen_at, landmarks_n, g_n, cuts);
}

PwcsModel MakePwcsModelFromStates(const std::vector<TimeNs>& times, const std::vector<NavState>& states,
                                  const std::vector<std::vector<int>>& seen_at,
                                  const std::vector<Eigen::Vector3d>& landmarks_n, const Eigen::Vector3d& g_n,
                                  const std::vector<TimeNs>& boundaries) {
  CHECK_EQ(times.size(), states.size());
  CHECK_EQ(times.size(), seen_at.size());
  CHECK_GE(times.size(), 2u);
  std::vector<std::size_t> cuts = {0};
  for (TimeNs b : boundaries) {
    const std::size_t k = static_cast<std::size_t>(std::lower_bound(times.begin(), times.end(), b) - times.begin());
    if (k > cuts.back() && k + 1 < times.size()) cuts.push_back(k);
  }
  cuts.push_back(times.size() - 1);
  return FromCuts(times, states, seen_at, landmarks_n, g_n, cuts);
}

}  // namespace obslam
