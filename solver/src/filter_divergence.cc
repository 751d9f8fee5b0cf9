#include "obslam/solver/filter_divergence.h"

#include <algorithm>
#include <cstdio>

#include "obslam/core/chi_square.h"

namespace obslam {

namespace {
void Add(const FilterDivergenceMonitor::EpochCounts& c, int sign, FilterDivergenceMonitor::EpochCounts* sum) {
  sum->observations += sign * c.observations;
  sum->rejected += sign * c.rejected;
  sum->nis_sum += sign * c.nis_sum;
  sum->unscored += sign * c.unscored;
  sum->tracks_tested += sign * c.tracks_tested;
  sum->tracks_rejected += sign * c.tracks_rejected;
}
}  // namespace

void FilterDivergenceMonitor::AddEpoch(TimeNs t, const EpochCounts& counts) {
  window_.emplace_back(t, counts);
  Add(counts, 1, &sum_);
  while (ToSeconds(t - window_.front().first) > kDivergenceWindowS) {
    Add(window_.front().second, -1, &sum_);
    window_.pop_front();
  }
  if (lost_) return;
  const double start_s = ToSeconds(window_.front().first - t0_), end_s = ToSeconds(t - t0_);
  char text[256];
  if (sum_.tracks_tested >= kDivergenceMinTrackTests && 2 * sum_.tracks_rejected > sum_.tracks_tested) {
    std::snprintf(text, sizeof(text),
                  "%d of the %d pixel tracks tested from %.2f to %.2f s failed the test of their initialisation: "
                  "the filter is lost (or the tracks are mostly mismatches)",
                  sum_.tracks_rejected, sum_.tracks_tested, start_s, end_s);
    lost_ = LostFilter{end_s, text};
    return;
  }
  const int observations = sum_.observations, rejected = sum_.rejected;
  if (observations < kDivergenceMinObservations) return;
  if (2 * rejected > observations) {
    std::snprintf(text, sizeof(text),
                  "the gate rejected %d of the %d observations from %.2f to %.2f s: the filter is lost (its estimate "
                  "is the INS alone)",
                  rejected, observations, start_s, end_s);
    lost_ = LostFilter{end_s, text};
    return;
  }
  const int accepted = observations - rejected - sum_.unscored;
  if (accepted < kDivergenceMinObservations) return;
  const double mean_nis = sum_.nis_sum / accepted;
  const double bound = std::max(dof_ * kDivergenceNisFactor,
                                ChiSquareQuantile(1.0 - 1e-9, static_cast<double>(dof_ * accepted)) / accepted);
  if (mean_nis > bound) {
    std::snprintf(text, sizeof(text),
                  "the mean NIS of the %d observations accepted from %.2f to %.2f s is %.3g (%d when consistent, "
                  "bound %.3g): the filter is lost",
                  accepted, start_s, end_s, mean_nis, dof_, bound);
    lost_ = LostFilter{end_s, text};
  }
}

}  // namespace obslam
