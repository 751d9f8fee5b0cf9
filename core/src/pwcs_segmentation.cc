#include "obslam/core/pwcs_segmentation.h"

#include <algorithm>
#include <cmath>

#include "obslam/core/so3.h"

namespace obslam {

namespace {

// Prefix sums of f_n for O(1) segment means.
struct PrefixSums {
  std::vector<Eigen::Vector3d> sum;  // sum[i] = f_0 + ... + f_{i-1}
  explicit PrefixSums(const std::vector<SpecificForceSample>& s) : sum(s.size() + 1, Eigen::Vector3d::Zero()) {
    for (std::size_t i = 0; i < s.size(); ++i) sum[i + 1] = sum[i] + s[i].f_n;
  }
  Eigen::Vector3d Mean(std::size_t a, std::size_t b) const { return (sum[b] - sum[a]) / static_cast<double>(b - a); }
};

struct Split {
  std::size_t at = 0;
  double decrease = 0.0;
};

// The best split of [a, b) whose parts both last min_duration.
Split BestSplit(const std::vector<SpecificForceSample>& s, const PrefixSums& p, std::size_t a, std::size_t b,
                TimeNs min_duration, double inv_var) {
  Split best;
  for (std::size_t m = a + 1; m < b; ++m) {
    if (s[m].t_ns - s[a].t_ns < min_duration) continue;
    if (s[b - 1].t_ns - s[m].t_ns < min_duration) break;
    const double nl = static_cast<double>(m - a), nr = static_cast<double>(b - m);
    const double d = nl * nr / (nl + nr) * (p.Mean(a, m) - p.Mean(m, b)).squaredNorm() * inv_var;
    if (d > best.decrease) best = {m, d};
  }
  return best;
}

}  // namespace

std::vector<SpecificForceSample> SpecificForceInNav(const std::vector<ImuSample>& imu,
                                                    const std::vector<TimeNs>& times,
                                                    const std::vector<Eigen::Matrix3d>& C_nb,
                                                    const ImuBiases& biases) {
  std::vector<SpecificForceSample> out;
  if (times.empty()) return out;
  std::size_t k = 0;
  Eigen::Matrix3d C = C_nb.front();
  TimeNs t_attitude = times.front();
  for (std::size_t i = 0; i < imu.size(); ++i) {
    const ImuSample& s = imu[i];
    if (s.t_ns < times.front()) continue;
    if (s.t_ns > times.back()) break;
    while (k + 1 < times.size() && times[k + 1] <= s.t_ns) {
      ++k;
      C = C_nb[k];
      t_attitude = times[k];
    }
    // Carry the attitude from t_attitude to the sample by the held reading
    // before it.
    if (s.t_ns > t_attitude && i > 0) {
      C = C * Exp((imu[i - 1].omega_b - biases.gyro) * ToSeconds(s.t_ns - t_attitude));
      t_attitude = s.t_ns;
    }
    out.push_back({s.t_ns, C * (s.f_b - biases.accel)});
  }
  return out;
}

std::vector<FoundSegment> FindSpecificForceSegments(const std::vector<SpecificForceSample>& samples,
                                                    const SegmentationOptions& options) {
  std::vector<FoundSegment> out;
  if (samples.size() < 2) return out;
  const double sigma = std::max(options.sigma, 1e-4);
  const double inv_var = 1.0 / (sigma * sigma);
  const double n = static_cast<double>(samples.size());
  const double penalty = options.penalty >= 0.0 ? options.penalty : 6.0 * std::log(n) + 40.0;
  const TimeNs min_duration = FromSeconds(options.min_duration_s);
  const PrefixSums sums(samples);

  std::vector<std::size_t> cuts = {0, samples.size()};
  std::vector<std::pair<std::size_t, std::size_t>> open = {{0, samples.size()}};
  while (!open.empty()) {
    const auto [a, b] = open.back();
    open.pop_back();
    const Split split = BestSplit(samples, sums, a, b, min_duration, inv_var);
    if (split.at == 0 || !(split.decrease > penalty)) continue;
    cuts.push_back(split.at);
    open.push_back({a, split.at});
    open.push_back({split.at, b});
  }
  std::sort(cuts.begin(), cuts.end());
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
    const std::size_t a = cuts[i], b = cuts[i + 1];
    FoundSegment seg;
    seg.start_ns = samples[a].t_ns;
    const TimeNs end = b < samples.size() ? samples[b].t_ns : samples.back().t_ns;
    seg.duration_s = ToSeconds(end - seg.start_ns);
    seg.mean_f_n = sums.Mean(a, b);
    out.push_back(seg);
  }
  return out;
}

}  // namespace obslam
