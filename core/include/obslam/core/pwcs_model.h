#ifndef OBSLAM_CORE_PWCS_MODEL_H_
#define OBSLAM_CORE_PWCS_MODEL_H_

// The paper's piecewise-constant system (PWCS): a flight cut into segments,
// each with a constant nav-frame specific force f_j over its duration and its
// geometry frozen at its start (r_cj = m_c - p(t_j)), and the landmarks seen
// in each segment (the paper's indicators a_cj). The PWCS observability
// analysis (diagnostics/pwcs_observability.h) and the linear error-state batch
// problem (solver/linear_error_state_problem.h) are both built from it.

#include <vector>

#include <Eigen/Core>

#include "obslam/core/nav_state.h"
#include "obslam/core/observation_schedule.h"
#include "obslam/core/segments_trajectory.h"
#include "obslam/core/time.h"

namespace obslam {

struct PwcsSegment {
  double duration_s = 0.0;
  Eigen::Vector3d f_n = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_start_n = Eigen::Vector3d::Zero();  // where r is frozen.
  Eigen::Vector3d v_start_n = Eigen::Vector3d::Zero();
  std::vector<int> seen;  // landmark indices seen in the segment, ascending.
};

struct PwcsModel {
  std::vector<PwcsSegment> segments;
  std::vector<Eigen::Vector3d> landmarks_n;
};

// The segments of a segments trajectory, with the landmarks the schedule sees
// in each.
PwcsModel MakePwcsModel(const SegmentsTrajectory& trajectory,
                        const std::vector<Eigen::Vector3d>& landmarks_n,
                        const ObservationSchedule& schedule);

// A PWCS approximation of any flight given as states at increasing times (an
// estimate): segments of about segment_s seconds between the given times,
// each with the mean specific force that reproduces its velocity change,
// f_j = (v(t_{j+1}) - v(t_j)) / Delta_j - g_n, and its start state.
// seen_at[k]: the landmark indices observed at times[k].
PwcsModel MakePwcsModelFromStates(const std::vector<TimeNs>& times, const std::vector<NavState>& states,
                                  const std::vector<std::vector<int>>& seen_at,
                                  const std::vector<Eigen::Vector3d>& landmarks_n,
                                  const Eigen::Vector3d& g_n, double segment_s);
// The same with segments between the given boundary times (each moved to the
// first time at or after it; boundaries before the second or at the last
// time are ignored), e.g. the change points of pwcs_segmentation.h.
PwcsModel MakePwcsModelFromStates(const std::vector<TimeNs>& times, const std::vector<NavState>& states,
                                  const std::vector<std::vector<int>>& seen_at,
                                  const std::vector<Eigen::Vector3d>& landmarks_n, const Eigen::Vector3d& g_n,
                                  const std::vector<TimeNs>& boundaries);

}  // namespace obslam

#endif  // OBSLAM_CORE_PWCS_MODEL_H_
