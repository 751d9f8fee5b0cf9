#include "obslam/solver/filter_divergence.h"

#include <algorithm>
#include <cstdio>

#include "obslam/core/chi_square.h"

namespace obslam {

void FilterDivergenceMonitor::AddEpoch(TimeNs t, int observations, int rejected, double nis_sum, int unscored) {
  window_.push_back({t, observations, rejected, unscored, nis_sum});
  observations_ += observations;
  rejected_ += rejected;
  unscored_ += unscored;
  nis_sum_ += nis_sum;
  while (ToSeconds(t - window_.front().t) > kDivergenceWindowS) {
    observations_ -= window_.front().observations;
    rejected_ -= window_.front().rejected;
    unscored_ -= window_.front().unscored;
    nis_sum_ -= window_.front().nis_sum;
    window_.pop_front();
  }
  if (lost_ || observations_ < kDivergenceMinObservations) return;
  const double start_s = ToSeconds(window_.front().t - t0_), end_s = ToSeconds(t - t0_);
  char text[256];
  if (2 * rejected_ > observations_) {
    std::snprintf(text, sizeof(text),
                  "the gate rejected %d of the %d observations from %.2f to %.2f s: the filter is lost (its estimate "
                  "is the INS alone)",
                  rejected_, observations_, start_s, end_s);
    lost_ = LostFilter{end_s, text};
    return;
  }
  const int accepted = observations_ - rejected_ - unscored_;
  if (accepted < kDivergenceMinObservations) return;
  const double mean_nis = nis_sum_ / accepted;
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
