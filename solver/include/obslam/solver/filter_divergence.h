#ifndef OBSLAM_SOLVER_FILTER_DIVERGENCE_H_
#define OBSLAM_SOLVER_FILTER_DIVERGENCE_H_

// When a filter is lost: judged over a sliding window of the last
// kDivergenceWindowS seconds of camera epochs holding at least
// kDivergenceMinObservations observations, the filter is lost as soon as
//   - the gate rejected more than half of the window's observations (the
//     INS then runs open loop), or
//   - the mean NIS of the window's accepted observations is far outside its
//     chi-square bounds: above both 3 kDivergenceNisFactor (3 per
//     observation when consistent) and the 1 - 1e-9 quantile of
//     chi2(3 k) / k for k accepted observations (3: the degrees of freedom
//     of an observation, 2 for a pixel), or
//   - the window's pixel tracks (at least kDivergenceMinTrackTests) failed
//     the test of their initialisation more often than not: a frontend's
//     mismatches are a minority of its tracks, and a filter that starts
//     from its first tracks' failures (no in-state updates yet, far tracks
//     waiting) has too few tests to be judged.
// An inconsistent filter that keeps lock (the standard EKF's spurious yaw
// information) shows in its NEES, not here.

#include <deque>
#include <utility>
#include <optional>
#include <string>

#include "obslam/core/time.h"

namespace obslam {

inline constexpr double kDivergenceWindowS = 10.0;
inline constexpr int kDivergenceMinObservations = 10;
inline constexpr double kDivergenceNisFactor = 3.0;
inline constexpr int kDivergenceMinTrackTests = 20;

struct LostFilter {
  double at_s = 0.0;  // seconds from the first IMU sample
  std::string why;
};

class FilterDivergenceMonitor {
 public:
  // dof: of one observation (3, or 2 for a pixel).
  explicit FilterDivergenceMonitor(TimeNs t0, int dof = 3) : t0_(t0), dof_(dof) {}

  // One camera epoch.
  struct EpochCounts {
    int observations = 0;  // gated, and the unscored
    int rejected = 0;      // by the gate
    double nis_sum = 0.0;  // of the accepted ones but the unscored
    int unscored = 0;      // accepted by a test of their own and not in nis_sum (the
                           // pixels of tracks entering the state)
    int tracks_tested = 0;    // pixel tracks tested at their initialisation
    int tracks_rejected = 0;  // of those, failed
  };
  void AddEpoch(TimeNs t, const EpochCounts& counts);
  void AddEpoch(TimeNs t, int observations, int rejected, double nis_sum) {
    AddEpoch(t, EpochCounts{observations, rejected, nis_sum});
  }
  // The first time the filter was judged lost, if it was.
  const std::optional<LostFilter>& lost() const { return lost_; }

 private:
  TimeNs t0_;
  int dof_;
  std::deque<std::pair<TimeNs, EpochCounts>> window_;
  EpochCounts sum_;  // over the window
  std::optional<LostFilter> lost_;
};

}  // namespace obslam

#endif  // OBSLAM_SOLVER_FILTER_DIVERGENCE_H_
