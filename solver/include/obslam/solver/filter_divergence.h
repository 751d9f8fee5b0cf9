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
//     of an observation, 2 for a pixel).
// An inconsistent filter that keeps lock (the standard EKF's spurious yaw
// information) shows in its NEES, not here.

#include <deque>
#include <optional>
#include <string>

#include "obslam/core/time.h"

namespace obslam {

inline constexpr double kDivergenceWindowS = 10.0;
inline constexpr int kDivergenceMinObservations = 10;
inline constexpr double kDivergenceNisFactor = 3.0;

struct LostFilter {
  double at_s = 0.0;  // seconds from the first IMU sample
  std::string why;
};

class FilterDivergenceMonitor {
 public:
  // dof: of one observation (3, or 2 for a pixel).
  explicit FilterDivergenceMonitor(TimeNs t0, int dof = 3) : t0_(t0), dof_(dof) {}

  // One camera epoch: its observations, how many the gate rejected, and the
  // NIS sum of the accepted ones but the `unscored` (accepted by a test of
  // their own and not in nis_sum: the pixels of tracks entering the state).
  void AddEpoch(TimeNs t, int observations, int rejected, double nis_sum, int unscored = 0);
  // The first time the filter was judged lost, if it was.
  const std::optional<LostFilter>& lost() const { return lost_; }

 private:
  struct Epoch {
    TimeNs t;
    int observations, rejected, unscored;
    double nis_sum;
  };
  TimeNs t0_;
  int dof_;
  std::deque<Epoch> window_;
  int observations_ = 0, rejected_ = 0, unscored_ = 0;
  double nis_sum_ = 0.0;
  std::optional<LostFilter> lost_;
};

}  // namespace obslam

#endif  // OBSLAM_SOLVER_FILTER_DIVERGENCE_H_
